// Timing of the baselines on synthetic epochs: DR and DCDR on one 2-hour trial (3,600 epochs of 2 s) and one day
// (43,200 epochs), DCDR with fixes at 12 per hour; plus scoring one track against 1 Hz truth. The smoother's
// benchmark prints its figures beside these.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "eval/evaluator.h"

namespace {

using reckon::Epoch;
using reckon::LocalFix;

// Epochs of a random walk with gait-like speeds; positions at 1 Hz on the same path for scoring.
struct Synthetic {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
  std::vector<reckon::TrackPoint> truth;
};

Synthetic Make(std::size_t n_epochs, double fixes_per_hour) {
  std::mt19937_64 rng(7);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Synthetic s;
  double heading = 0.0, x = 0.0, y = 0.0;
  const double interval_s = 3600.0 / fixes_per_hour;
  double next_fix = 0.0;
  for (std::size_t k = 0; k < n_epochs; ++k) {
    Epoch e;
    e.t_s = 2.0 * static_cast<double>(k);
    e.vedba_g = 0.1 + 0.4 * uniform();
    heading = reckon::WrapTwoPi(heading + 0.3 * (uniform() - 0.5));
    e.heading_rad = heading;
    s.epochs.push_back(e);
    const double v = 2.0 * e.vedba_g;
    for (int i = 0; i < 2; ++i) {
      const double t = e.t_s + i;
      s.truth.push_back({t, x, y, reckon::kNaN});
      if (t >= next_fix) {
        LocalFix f;
        f.t_s = t;
        f.east_m = x + 3.0 * (uniform() - 0.5);
        f.north_m = y + 3.0 * (uniform() - 0.5);
        s.fixes.push_back(f);
        next_fix += interval_s;
      }
      x += v * std::sin(heading);
      y += v * std::cos(heading);
    }
  }
  return s;
}

reckon::SpeedModel Model() {
  reckon::SpeedModel m;
  m.m_mps_per_g = 2.1;
  m.c_mps = 0.05;
  return m;
}

void BM_DeadReckon(benchmark::State& state) {
  const Synthetic s = Make(static_cast<std::size_t>(state.range(0)), 12.0);
  const auto model = Model();
  for (auto _ : state) {
    reckon::Track t = reckon::DeadReckon(s.epochs, model, s.fixes.front());
    benchmark::DoNotOptimize(t.points.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["epochs"] = static_cast<double>(state.range(0));
}

void BM_Dcdr(benchmark::State& state) {
  const Synthetic s = Make(static_cast<std::size_t>(state.range(0)), 12.0);
  const auto model = Model();
  for (auto _ : state) {
    reckon::DcdrSummary summary;
    reckon::Track t = reckon::Dcdr(s.epochs, model, s.fixes, &summary);
    benchmark::DoNotOptimize(t.points.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["epochs"] = static_cast<double>(state.range(0));
  state.counters["fixes"] = static_cast<double>(s.fixes.size());
}

void BM_ScoreDcdr(benchmark::State& state) {
  const Synthetic s = Make(static_cast<std::size_t>(state.range(0)), 12.0);
  const reckon::Track t = reckon::Dcdr(s.epochs, Model(), s.fixes, nullptr);
  for (auto _ : state) {
    reckon::TrackScore score = reckon::ScoreTrack(t, s.truth, s.fixes.front().t_s, s.fixes.back().t_s);
    benchmark::DoNotOptimize(score.rms_m);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.truth.size()));
  state.counters["truth_s"] = static_cast<double>(s.truth.size());
}

BENCHMARK(BM_DeadReckon)->Arg(3600)->Arg(43200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dcdr)->Arg(3600)->Arg(43200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ScoreDcdr)->Arg(3600)->Arg(43200)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
