// The smoother's track made as the recovery walks the epochs (graph/internal/recovery.h RecoverTrack), against the
// recovery at given times (RecoverPositions at PointsAtEpochBoundaries' times) as the oracle: the same points and
// ellipses, byte for byte, on every thread count, with the epochs kept and given up; the smoother given its epochs
// up against the smoother that keeps them; and the boundaries between threads swept through a page of epochs.
#include "graph/internal/recovery.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "graph/internal/odometry.h"
#include "graph/internal/preparation.h"
#include "graph/smoother.h"
#include "sim/synthetic.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

constexpr double kT0_s = 1.7e9;

// Epoch k of a winding walk from kT0_s: 2 s long, speed and heading varying smoothly, a rest bout every 997 epochs.
Epoch WindingEpoch(int k) {
  Epoch e;
  e.t_s = kT0_s + 2.0 * k;
  e.dt_s = 2.0F;
  e.vedba_g = static_cast<float>(0.2 + 0.1 * std::sin(0.013 * k));
  e.heading_rad = StoredHeading(std::fmod(0.002 * k + 0.4 * std::sin(0.05 * k) + 10.0, 2.0 * kPi));
  e.stationary = k % 997 < 30;
  return e;
}

// 200,000 epochs of 2 s (three slabs of pages a thread could give back: core/pages.h ReleaseBehind), winding, with
// stationary bouts and two gaps, one of them near the middle where two threads' stretches meet.
std::vector<Epoch> WindingEpochs() {
  std::vector<Epoch> epochs;
  for (int k = 0; k < 200000; ++k) {
    if ((k >= 70000 && k < 70010) || (k >= 100001 && k < 100004)) continue;
    epochs.push_back(WindingEpoch(k));
  }
  return epochs;
}

// A fix every 10 minutes from 1,000 s in (points before the first fix), inside epochs, on an epoch's start every
// seventh, one inside the first gap; none in the last hour (points after the last).
std::vector<double> FixTimes() {
  std::vector<double> times;
  for (int i = 0; 1000.0 + 600.0 * i < 2.0 * 200000 - 3600.0; ++i) {
    times.push_back(kT0_s + 1000.0 + 600.0 * i + (i % 7 == 0 ? 0.0 : 0.7));
  }
  times.push_back(kT0_s + 2.0 * 70004 + 0.3);  // In the gap.
  std::sort(times.begin(), times.end());
  return times;
}

// A solution with a node, a bias and marginals per fix (made up, but positive definite), and its segments.
struct Solution {
  ProblemState state;
  std::vector<OdometrySums> segments;
  ChainMarginals marginals;
  WeightingModel weighting{2.5, 0.3, 0.8, 1.0};
};

Solution MakeSolution(const std::vector<Epoch>& epochs, const std::vector<double>& times,
                      const SmootherOptions& options) {
  Solution s;
  const std::size_t k = times.size();
  for (std::size_t i = 0; i < k; ++i) {
    s.state.positions.push_back(30.0 * std::sin(0.01 * i) + 5.0 * i);
    s.state.positions.push_back(-20.0 * std::cos(0.02 * i));
    s.state.bias.push_back(0.05 * std::sin(0.1 * i));
    s.marginals.node.push_back(Eigen::Matrix3d(Eigen::Vector3d(4.0 + i % 3, 3.0, 1e-3).asDiagonal()));
    s.marginals.global.push_back(Eigen::Matrix<double, 3, 2>::Constant(1e-4));
    if (i + 1 < k) s.marginals.next.push_back(Eigen::Matrix3d(Eigen::Vector3d(1.0, 0.5, 1e-4).asDiagonal()));
  }
  s.marginals.speed_model = Eigen::Matrix2d(Eigen::Vector2d(1e-3, 1e-3).asDiagonal());
  s.state.log_m = std::log(2.4);
  s.state.c_mps = 0.25;
  s.segments = CollapseSegments(epochs, times, s.weighting, options, 1);
  return s;
}

template <typename T>
void ExpectSameBytes(const std::vector<T>& actual, const std::vector<T>& expected, const char* what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (std::memcmp(&actual[i], &expected[i], sizeof(T)) != 0) {
      ADD_FAILURE() << what << " " << i << " of " << actual.size() << " differs";
      return;
    }
  }
}

class RecoverTrackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    prep_.fix_times_s = FixTimes();
    solution_ = MakeSolution(epochs_, prep_.fix_times_s, options_);
    oracle_points_ = PointsAtEpochBoundaries(epochs_);
    const SmootherContext ctx{epochs_, fixes_, options_, prep_, 1};
    RecoverPositions(ctx, Collapsed(), &oracle_points_, &oracle_ellipses_);
    ASSERT_EQ(oracle_ellipses_.size(), oracle_points_.size());
  }
  CollapsedSolution Collapsed() const {
    return CollapsedSolution{solution_.state, solution_.segments, solution_.weighting, &solution_.marginals};
  }

  const std::vector<Epoch> epochs_ = WindingEpochs();
  const std::vector<LocalFix> fixes_{};  // The recovery reads only the fixes' times, from the preparation.
  const SmootherOptions options_{};
  Preparation prep_;
  Solution solution_;
  std::vector<TrackPoint> oracle_points_;
  std::vector<EllipseShape> oracle_ellipses_;
};

TEST_F(RecoverTrackTest, IsTheRecoveryAtTheEpochBoundariesOnEveryThreadCount) {
  // Points before the first fix and after the last, a fix on an epoch's start, and the ends of epochs before gaps.
  ASSERT_LT(oracle_points_.front().t_s, prep_.fix_times_s.front());
  ASSERT_GT(oracle_points_.back().t_s, prep_.fix_times_s.back());
  ASSERT_EQ(oracle_points_.size(), epochs_.size() + 3);
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE(threads);
    const SmootherContext ctx{epochs_, fixes_, options_, prep_, threads};
    Track track;
    RecoverTrack(ctx, Collapsed(), false, &track);
    ExpectSameBytes(track.points, oracle_points_, "point");
    ExpectSameBytes(track.ellipses, oracle_ellipses_, "ellipse");
  }
}

TEST_F(RecoverTrackTest, EpochsGivenUpGiveTheSameTrackAndTheirPagesBack) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    std::vector<Epoch> given_up = epochs_;
    const SmootherContext ctx{given_up, fixes_, options_, prep_, threads};
    Track track;
    RecoverTrack(ctx, Collapsed(), true, &track);
    ExpectSameBytes(track.points, oracle_points_, "point");
    ExpectSameBytes(track.ellipses, oracle_ellipses_, "ellipse");
#if defined(__linux__)
    // A page given back reads as zeros: most of the epochs were, and none that a walker still read (else the track
    // would differ above).
    std::size_t zeroed = 0;
    for (const Epoch& e : given_up) zeroed += e.t_s == 0.0 ? 1 : 0;
    EXPECT_GT(zeroed, given_up.size() / 2);
#endif
  }
}

TEST_F(RecoverTrackTest, OneFixGivesAHeadAndATailOnly) {
  // No segment: the first thread's stretch is DR backwards from the fix and forwards from it.
  Preparation one;
  one.fix_times_s = {kT0_s + 2.0 * 123456 + 0.7};
  const Solution solution = MakeSolution(epochs_, one.fix_times_s, options_);
  const CollapsedSolution collapsed{solution.state, solution.segments, solution.weighting, &solution.marginals};
  std::vector<TrackPoint> points = PointsAtEpochBoundaries(epochs_);
  std::vector<EllipseShape> ellipses;
  RecoverPositions(SmootherContext{epochs_, fixes_, options_, one, 1}, collapsed, &points, &ellipses);
  for (bool give_back : {false, true}) {
    std::vector<Epoch> epochs = epochs_;
    Track track;
    RecoverTrack(SmootherContext{epochs, fixes_, options_, one, 2}, collapsed, give_back, &track);
    ExpectSameBytes(track.points, points, "point");
    ExpectSameBytes(track.ellipses, ellipses, "ellipse");
  }
}

TEST_F(RecoverTrackTest, WithoutMarginalsHasNoSigmaAndNoEllipses) {
  const SmootherContext ctx{epochs_, fixes_, options_, prep_, 2};
  Track track;
  RecoverTrack(ctx, CollapsedSolution{solution_.state, solution_.segments, solution_.weighting, nullptr}, false,
               &track);
  ASSERT_EQ(track.points.size(), oracle_points_.size());
  EXPECT_TRUE(track.ellipses.empty());
  for (std::size_t j = 0; j < track.points.size(); j += 997) {
    EXPECT_EQ(track.points[j].east_m, oracle_points_[j].east_m);  // The marginals change only the 1-σ.
    EXPECT_TRUE(std::isnan(track.points[j].sigma_m));
  }
}

TEST(Smoother, EpochsGivenUpGiveTheSameResultBitForBit) {
  // 200,000 epochs: the recovery gives slabs of their pages back on both threads (graph/internal/recovery.h).
  sim::SyntheticOptions so;
  so.epochs = 200000;
  so.seed = 43;
  const sim::SyntheticTrial trial = sim::MakeTrial(so);
  SmootherOptions options;
  options.num_threads = 2;
  const SmootherResult kept = Smooth(trial.epochs, trial.fixes, options, nullptr);
  std::vector<Epoch> given_up = trial.epochs;
  const SmootherResult given = Smooth(std::move(given_up), trial.fixes, options, nullptr);
  EXPECT_TRUE(given_up.empty());
  ASSERT_EQ(given.track.points.size(), kept.track.points.size());
  EXPECT_EQ(0, std::memcmp(given.track.points.data(), kept.track.points.data(),
                           kept.track.points.size() * sizeof(TrackPoint)));
  ASSERT_EQ(given.track.ellipses.size(), kept.track.ellipses.size());
  EXPECT_EQ(0, std::memcmp(given.track.ellipses.data(), kept.track.ellipses.data(),
                           kept.track.ellipses.size() * sizeof(EllipseShape)));
  EXPECT_EQ(given.speed_model.m_mps_per_g, kept.speed_model.m_mps_per_g);
  EXPECT_EQ(given.speed_model.n, kept.speed_model.n);
  EXPECT_EQ(given.summary.final_cost, kept.summary.final_cost);
}

// The boundaries between threads. RecoverTrack with the epochs given up, against the same recovery with them kept,
// where one thread's run of segments ends at a fix moved through a page of epochs (128 epochs of 32 bytes): every
// offset for a fix inside an epoch, and each end of the page for the other layouts where a thread's first and last
// epochs are awkward (the fix on an epoch's start, on an epoch's end before a gap, inside a gap, two fixes inside one
// epoch). A page given back that the neighbouring thread's cursor or walker still reads shows as a changed point:
// with recovery.cc's kRangeMargin at 0 the sweep fails (at an offset that depends on where the vector starts), where
// the tests above pass. Each thread's range is longer than a slab given back (65,536 epochs).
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
  for (std::size_t i = 0; i < fix_epoch.size(); ++i) t[i] = kT0_s + 2.0 * fix_epoch[i] + 0.7;
  for (std::size_t b : boundaries) {
    const int e = fix_epoch[b] + delta;
    const double te = kT0_s + 2.0 * e;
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
    if (!removed[k]) l.epochs.push_back(WindingEpoch(k));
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
