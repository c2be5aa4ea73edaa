// RecoverTrack (graph/internal/recovery.h) with the epochs given up, against the same recovery with them kept, where
// one thread's run of segments ends at a fix moved through a page of epochs (128 epochs of 32 bytes): every offset
// for a fix inside an epoch, and each end of the page for the other layouts where a thread's first and last epochs
// are awkward (the fix on an epoch's start, on an epoch's end before a gap, inside a gap, two fixes inside one
// epoch). A page given back that the neighbouring thread's cursor or walker still reads shows as a changed point:
// with recovery.cc's kRangeMargin at 0 the sweep fails (at an offset that depends on where the vector starts).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "graph/internal/odometry.h"
#include "graph/internal/preparation.h"
#include "graph/internal/recovery.h"

namespace reckon {
namespace {

using namespace graph_internal;

constexpr double kT0 = 1.7e9;
// Enough epochs that each thread's range is longer than a slab given back (65,536 epochs).
constexpr int kEpochsPerThread = 72000;

enum class Case { kInside, kAtStart, kAtEndBeforeGap, kInGap, kTwoInOneEpoch };

struct Layout {
  std::vector<Epoch> epochs;
  std::vector<double> fixes;
};

Layout MakeLayout(Case c, int delta, int threads) {
  const int epochs = kEpochsPerThread * threads;
  // Fixes every 300 epochs; the boundary fixes (where ParallelChunks cuts) moved by delta epochs.
  std::vector<int> fix_epoch;
  for (int e = 150; e < epochs - 400; e += 300) fix_epoch.push_back(e);
  const std::size_t n = fix_epoch.size() - 1;
  const Chunking chunks = ChunksOf(n, threads);
  std::vector<std::size_t> boundaries;
  for (std::size_t b = chunks.size; b < n; b += chunks.size) boundaries.push_back(b);
  std::vector<bool> removed(epochs, false);
  Layout l;
  std::vector<double> t(fix_epoch.size());
  for (std::size_t i = 0; i < fix_epoch.size(); ++i) t[i] = kT0 + 2.0 * fix_epoch[i] + 0.7;
  for (std::size_t b : boundaries) {
    const int e = fix_epoch[b] + delta;
    const double te = kT0 + 2.0 * e;
    switch (c) {
      case Case::kInside: t[b] = te + 0.7; break;
      case Case::kAtStart: t[b] = te; break;
      case Case::kAtEndBeforeGap:
        for (int g = e; g < e + 3; ++g) removed[g] = true;
        t[b] = te;  // The end of epoch e - 1, a gap after it.
        break;
      case Case::kInGap:
        for (int g = e; g < e + 3; ++g) removed[g] = true;
        t[b] = te + 1.3;
        break;
      case Case::kTwoInOneEpoch:
        t[b - 1] = te + 0.2;
        t[b] = te + 0.9;
        break;
    }
  }
  for (int k = 0; k < epochs; ++k) {
    if (removed[k]) continue;
    Epoch e;
    e.t_s = kT0 + 2.0 * k;
    e.dt_s = 2.0F;
    e.vedba_g = static_cast<float>(0.2 + 0.1 * std::sin(0.013 * k));
    e.heading_rad = StoredHeading(std::fmod(0.002 * k + 0.4 * std::sin(0.05 * k) + 10.0, 2.0 * kPi));
    e.stationary = k % 997 < 30;
    l.epochs.push_back(e);
  }
  l.fixes = t;
  return l;
}

// The recovery of the layout with the epochs given up must be the one with them kept, byte for byte, and more than a
// third of the epochs must read as zeros afterwards (their pages went back).
void ExpectGivenUpEqualsKept(Case c, int delta, int threads) {
  SCOPED_TRACE(::testing::Message() << "threads " << threads << " case " << static_cast<int>(c) << " delta " << delta);
  const SmootherOptions options;
  const std::vector<LocalFix> no_fixes;
  const WeightingModel weighting{2.5, 0.3, 0.8, 1.0};
  const Layout l = MakeLayout(c, delta, threads);
  Preparation prep;
  prep.fix_times_s = l.fixes;
  const std::size_t k = l.fixes.size();
  ProblemState state;
  ChainMarginals marginals;
  for (std::size_t i = 0; i < k; ++i) {
    state.positions.push_back(5.0 * i);
    state.positions.push_back(-20.0 * std::cos(0.02 * i));
    state.bias.push_back(0.05 * std::sin(0.1 * i));
    marginals.node.push_back(Eigen::Matrix3d(Eigen::Vector3d(4.0, 3.0, 1e-3).asDiagonal()));
    marginals.global.push_back(Eigen::Matrix<double, 3, 2>::Constant(1e-4));
    if (i + 1 < k) marginals.next.push_back(Eigen::Matrix3d(Eigen::Vector3d(1.0, 0.5, 1e-4).asDiagonal()));
  }
  marginals.speed_model = Eigen::Matrix2d(Eigen::Vector2d(1e-3, 1e-3).asDiagonal());
  state.log_m = std::log(2.4);
  state.c_mps = 0.25;
  const std::vector<OdometrySums> segments = CollapseSegments(l.epochs, l.fixes, weighting, options, 1);
  const CollapsedSolution sol{state, segments, weighting, &marginals};
  Track kept, given;
  RecoverTrack(SmootherContext{l.epochs, no_fixes, options, prep, threads}, sol, false, &kept);
  std::vector<Epoch> copy = l.epochs;
  RecoverTrack(SmootherContext{copy, no_fixes, options, prep, threads}, sol, true, &given);
  ASSERT_EQ(kept.points.size(), given.points.size());
  std::size_t zeroed = 0;
  for (const Epoch& e : copy) zeroed += e.t_s == 0.0 ? 1 : 0;
  ASSERT_GT(zeroed, copy.size() / 3);
  for (std::size_t j = 0; j < kept.points.size(); ++j) {
    ASSERT_EQ(0, std::memcmp(&kept.points[j], &given.points[j], sizeof(TrackPoint))) << "point " << j;
  }
  ASSERT_EQ(0,
            std::memcmp(kept.ellipses.data(), given.ellipses.data(), kept.ellipses.size() * sizeof(EllipseShape)));
}

// Every offset in a page: where a page boundary falls against the boundary's epochs depends on where the vector
// happens to start, which the test does not choose, so the whole page is swept.
TEST(RecoverTrackBoundary, TheBoundaryFixAtEveryOffsetInAPage) {
  for (int delta = 0; delta < 128; ++delta) ExpectGivenUpEqualsKept(Case::kInside, delta, 2);
}

TEST(RecoverTrackBoundary, EachAwkwardLayoutAtEitherEndOfAPage) {
  for (int threads : {2, 3}) {
    for (Case c : {Case::kAtStart, Case::kAtEndBeforeGap, Case::kInGap, Case::kTwoInOneEpoch}) {
      for (int delta : {0, 1, 126, 127}) ExpectGivenUpEqualsKept(c, delta, threads);
    }
  }
}

}  // namespace
}  // namespace reckon
