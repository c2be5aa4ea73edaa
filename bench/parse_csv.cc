// How fast reckon reads a day of raw accelerometer data: writes one day of 50 Hz accel.csv (4.32 million rows,
// Unix-second times with 2 decimals, values with 4 decimals) to a temporary file and times ReadVec3Csv over it; then
// ParseCsvNumber beside std::from_chars on the same 4 million fields.
// Usage: bench_parse_csv [FILE]   (default: a file in the system's temporary folder, removed at the end)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/io/csv.h"
#include "core/io/readers.h"

namespace {

// ParseCsvNumber (with its direct path for plain decimals) beside std::from_chars alone on the same fields, in one
// run: 4 million numbers shaped as the sample's columns and the year's epochs (times with 1-2 decimals, readings
// with 4, magnetometer counts with 2). Prints ns a number for each, best of three, and checks that both give the
// same bits.
bool CompareNumberParsers() {
  std::vector<std::string> fields;
  char text[64];
  for (int i = 0; i < 1000000; ++i) {
    const double phase = 0.01 * static_cast<double>(i);
    std::snprintf(text, sizeof text, "%.1f", 1700038800.0 + 2.0 * i);
    fields.emplace_back(text);
    std::snprintf(text, sizeof text, "%.4f", 0.2 * std::sin(phase));
    fields.emplace_back(text);
    std::snprintf(text, sizeof text, "%.4f", -1.0 + 0.15 * std::sin(2 * phase));
    fields.emplace_back(text);
    std::snprintf(text, sizeof text, "%.2f", 686.32 * std::cos(phase));
    fields.emplace_back(text);
  }
  std::vector<double> a(fields.size()), b(fields.size());
  const auto time_ns = [&](auto parse, std::vector<double>* out) {
    double best = INFINITY;
    for (int r = 0; r < 3; ++r) {
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < fields.size(); ++i) parse(fields[i], &(*out)[i]);
      const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
      best = std::min(best, elapsed.count());
    }
    return best / static_cast<double>(fields.size()) * 1e9;
  };
  const double from_chars_ns = time_ns(
      [](const std::string& f, double* v) { std::from_chars(f.data(), f.data() + f.size(), *v); }, &a);
  const double parse_ns = time_ns([](const std::string& f, double* v) { reckon::ParseCsvNumber(f, v); }, &b);
  const bool same = std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  std::printf("%zu numbers, best of 3: std::from_chars %.1f ns a number, ParseCsvNumber %.1f ns; %s\n",
              fields.size(), from_chars_ns, parse_ns, same ? "the same bits" : "DIFFERENT BITS");
  return same;
}

}  // namespace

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
  const bool same = CompareNumberParsers();
  return rows == kRows && same ? 0 : 1;
}
