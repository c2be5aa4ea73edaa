// Benchmark of the main job: `reckon compare` on the full default simulated study (9 individuals, 3-8 trials each,
// every method at all nine fix rates), with one worker thread and with all cores, beside the time to simulate it.
// Prints wall-clock seconds; the target (issue 4) is at most 2 minutes on this machine.
//   build/bench/bench_compare_study [--seed S] [--no-smoother]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "core/parallel.h"
#include "core/time.h"
#include "eval/compare.h"
#include "sim/simulate.h"


using reckon::Seconds;

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  bool smoother = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) seed = std::stoull(argv[++i]);
    if (std::strcmp(argv[i], "--no-smoother") == 0) smoother = false;
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("reckon-bench-compare-" + std::to_string(seed));
  fs::remove_all(dir);
  fs::create_directories(dir);

  reckon::sim::SimulationOptions sim;
  sim.seed = seed;
  auto t0 = std::chrono::steady_clock::now();
  const reckon::sim::Summary s = reckon::sim::SimulateStudy(sim, (dir / "study").string());
  const double simulate_s = Seconds(t0);
  std::printf("simulated default study (seed %llu): %zu deployments in %.2f s\n",
              static_cast<unsigned long long>(seed), s.deployments.size(), simulate_s);

  const unsigned cores = reckon::WorkerThreads(0);
  for (unsigned threads : {1u, cores}) {
    reckon::CompareOptions o;
    o.threads = threads;
    o.smoother = smoother;
    o.make_figures = false;
    o.tracks = reckon::TrackSelection::kNone;
    t0 = std::chrono::steady_clock::now();
    const reckon::CompareResult result = reckon::CompareStudy((dir / "study").string(), o);
    const fs::path out = dir / ("out" + std::to_string(threads));
    fs::create_directories(out);
    reckon::WriteComparison(result, out.string());
    const std::size_t scored = result.scored;
    const double compare_s = Seconds(t0);
    std::printf("compare (%s, 9 rates, %zu trials scored), %u thread(s): %.2f s\n",
                smoother ? "gps, dr, dcdr, smoother, smoother_selfcal" : "gps, dr, dcdr", scored, threads,
                compare_s);
    if (threads == cores) break;
  }
  fs::remove_all(dir);
  return 0;
}
