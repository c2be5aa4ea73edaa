// Benchmark of the collapsed smoother (graph/smoother.h) against DCDR (baselines/dcdr.h) on synthetic trials of
// growing length: a 2-hour trial, a day, a week, a month (2 s epochs, 12 fixes per hour). Prints wall-clock times
// (median of repeats), the smoother's stages, and the process's peak resident memory after each size.
// Usage: bench_smoother [max_days=30] [threads=1] [function_tolerance]   (max_days 90 adds 3 months, 365 a year:
// ~1 and ~4 GB; function_tolerance replaces SmootherOptions' default, to measure what the solve's stopping rule costs)
#include "graph/smoother.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "baselines/dcdr.h"
#include "core/time.h"
#include "sim/synthetic.h"

namespace {

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports kilobytes.
}

template <class F>
double MedianSeconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    t.push_back(reckon::Seconds(start));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using reckon::sim::MakeTrial;
  using reckon::sim::SyntheticOptions;
  const double max_days = argc > 1 ? std::atof(argv[1]) : 30.0;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const double function_tolerance = argc > 3 ? std::atof(argv[3]) : reckon::SmootherOptions{}.function_tolerance;
  struct Size {
    const char* name;
    std::size_t epochs;
    double target_s;  // The target, 0 = none.
  };
  const std::vector<Size> sizes = {{"2 hours", 3600, 0.5},    {"1 day", 43200, 5.0},      {"1 week", 302400, 0.0},
                                   {"1 month", 1296000, 0.0}, {"3 months", 3888000, 0.0}, {"1 year", 15768000, 0.0}};
  std::printf("smoother vs DCDR, 2 s epochs, 12 fixes/h, %d thread(s) for the per-epoch passes, function_tolerance %g\n",
              threads, function_tolerance);
  std::printf("%-8s %9s %6s | %9s %8s %8s %8s %8s | %8s | %8s %s\n", "trial", "epochs", "fixes", "smoother", "prepare",
              "solve", "uncert", "recover", "DCDR", "peakRSS", "");
  for (const Size& size : sizes) {
    if (static_cast<double>(size.epochs) * 2.0 > max_days * 86400.0 + 1.0) break;
    SyntheticOptions so;
    so.epochs = size.epochs;
    so.seed = 2026;
    const reckon::sim::SyntheticTrial trial = MakeTrial(so);
    const int repeats = size.epochs <= 43200 ? 7 : 3;
    reckon::SmootherOptions options;
    options.num_threads = threads;
    options.function_tolerance = function_tolerance;
    reckon::SmootherResult result;
    const double t_smooth =
        MedianSeconds(repeats, [&] { result = reckon::Smooth(trial.epochs, trial.fixes, options, nullptr); });
    const reckon::SpeedModel model{so.m_mps_per_g, so.c_mps, reckon::kNaN, 0};
    const double t_dcdr = MedianSeconds(repeats, [&] {
      reckon::DcdrSummary summary;
      reckon::Track t = reckon::Dcdr(trial.epochs, model, trial.fixes, &summary);
      if (t.points.empty()) std::abort();
    });
    const reckon::SmootherSummary& s = result.summary;
    char verdict[64] = "";
    if (size.target_s > 0.0) {
      std::snprintf(verdict, sizeof(verdict), "(target <= %.1f s: %s)", size.target_s,
                    t_smooth <= size.target_s ? "met" : "MISSED");
    }
    std::printf("%-8s %9zu %6zu | %8.3fs %7.3fs %7.3fs %7.3fs %7.3fs | %7.3fs | %6.0fMB %s\n", size.name, size.epochs,
                trial.fixes.size(), t_smooth, s.time_prepare_s, s.time_solve_s, s.time_uncertainty_s, s.time_recover_s,
                t_dcdr, PeakRssMb(), verdict);
    std::printf("         %s\n", s.BriefReport().c_str());
  }
  return 0;
}
