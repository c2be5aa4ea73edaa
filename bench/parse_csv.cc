// How fast reckon reads a day of raw accelerometer data: writes one day of 50 Hz accel.csv (4.32 million rows,
// Unix-second times with 2 decimals, values with 4 decimals) to a temporary file and times ReadVec3Csv over it.
// Usage: bench_parse_csv [FILE]   (default: a file in the system's temporary folder, removed at the end)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/io/readers.h"

int main(int argc, char** argv) {
  constexpr std::size_t kRows = 86400 * 50;
  constexpr int kRepeats = 3;
  const std::string path = argc > 1 ? argv[1]
                                    : (std::filesystem::temp_directory_path() /
                                       ("reckon_bench_parse_csv_" + std::to_string(::getpid()) + ".csv"))
                                          .string();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    std::fputs("time,x,y,z\n", f);
    std::string buffer;
    buffer.reserve(1 << 20);
    char line[128];
    // Times as integer hundredths so that they print exactly; values are a walking animal's plausible g readings.
    const long long t0_cs = 170000000000LL;
    for (std::size_t i = 0; i < kRows; ++i) {
      const long long t_cs = t0_cs + 2 * static_cast<long long>(i);
      const double phase = 0.01 * static_cast<double>(i);
      const int n = std::snprintf(line, sizeof line, "%lld.%02lld,%.4f,%.4f,%.4f\n", t_cs / 100, t_cs % 100,
                                  0.2 * std::sin(phase), 0.1 * std::cos(1.3 * phase), -1.0 + 0.15 * std::sin(2 * phase));
      buffer.append(line, static_cast<std::size_t>(n));
      if (buffer.size() > (1 << 20) - 256) {
        std::fwrite(buffer.data(), 1, buffer.size(), f);
        buffer.clear();
      }
    }
    std::fwrite(buffer.data(), 1, buffer.size(), f);
    std::fclose(f);
  }
  const double megabytes = static_cast<double>(std::filesystem::file_size(path)) / 1e6;

  reckon::Vec3ReadOptions options;
  options.units = "g";
  double best_s = INFINITY;
  std::size_t rows = 0;
  for (int r = 0; r < kRepeats; ++r) {
    reckon::ReadReport report;
    const auto start = std::chrono::steady_clock::now();
    const reckon::Vec3Series series = reckon::ReadVec3Csv(path, options, &report);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    best_s = std::min(best_s, elapsed.count());
    rows = series.size();
  }
  if (argc <= 1) std::filesystem::remove(path);
  std::printf("ReadVec3Csv: %zu rows, %.1f MB, best of %d: %.3f s = %.2f million rows/s, %.0f MB/s\n", rows,
              megabytes, kRepeats, best_s, static_cast<double>(rows) / best_s / 1e6, megabytes / best_s);
  return rows == kRows ? 0 : 1;
}
