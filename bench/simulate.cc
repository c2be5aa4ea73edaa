// Prints how fast the simulator writes: one dog-day at full rate (50 Hz accelerometer, 15 Hz magnetometer, 5 Hz
// GPS, 1 Hz truth; issue 3's target <= 10 s) and one year of on-collar epochs plus 12 fixes/h (target <= 30 s).
// Usage: bench_simulate [OUT_DIR] (default: a folder under /tmp; the files are removed afterwards).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/time.h"
#include "sim/simulate.h"

namespace {


}  // namespace

using reckon::Seconds;

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using reckon::sim::SimulationOptions;
  const std::string root = argc > 1 ? argv[1] : "/tmp/bench_simulate." + std::to_string(::getpid());
  const std::string day_dir = root + "/day", year_dir = root + "/year";
  fs::create_directories(day_dir);
  fs::create_directories(year_dir);

  SimulationOptions options;
  options.seed = 1;
  const reckon::sim::Individual dog = reckon::sim::DrawIndividual("d01", options.seed);

  auto t0 = std::chrono::steady_clock::now();
  const reckon::sim::SimulatedTrial day = reckon::sim::SimulateTrial(options, dog, "day", options.start_unix_s, 86400.0);
  const double simulate_s = Seconds(t0);
  auto t1 = std::chrono::steady_clock::now();
  const reckon::sim::DeploymentSummary written = reckon::sim::WriteTrial(day, day_dir);
  const double write_s = Seconds(t1);
  const double total_s = Seconds(t0);
  const double rows = static_cast<double>(written.accel_rows + written.mag_rows + written.gps_rows +
                                          written.truth_rows + written.mag_cal_rows);
  std::printf("dog-day (24 h raw): accel %zu rows, mag %zu, gps %zu, truth %zu; %.1f MB\n", written.accel_rows,
              written.mag_rows, written.gps_rows, written.truth_rows, written.bytes / 1e6);
  std::printf("  simulate %.2f s + write CSV %.2f s = %.2f s (target <= 10 s); %.2f M rows/s overall\n", simulate_s,
              write_s, total_s, rows / total_s / 1e6);

  options.long_days = 365.0;
  options.fixes_per_hour = 12.0;
  t0 = std::chrono::steady_clock::now();
  const reckon::sim::DeploymentSummary year =
      reckon::sim::SimulateLongDeployment(options, dog, "year", year_dir, false);
  const double year_s = Seconds(t0);
  std::printf("year (365 d epochs + 12 fixes/h): %zu epochs, %zu fixes; %.1f MB\n", year.epoch_rows, year.gps_rows,
              year.bytes / 1e6);
  std::printf("  simulate + write %.2f s (target <= 30 s); %.2f M epochs/s\n", year_s,
              static_cast<double>(year.epoch_rows) / year_s / 1e6);
  if (argc <= 1) fs::remove_all(root);
  return 0;
}
