// Every CSV reader on arbitrary bytes: the first byte picks the reader and its layout, the rest is the file. A
// reader may refuse the file (InputError); anything else (a crash, a sanitizer report, another exception, a hang)
// is a bug. What a reader returns is checked against its contract: times sorted and inside the valid range; the
// on-collar epochs read in pieces on threads against the serial read.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/ranges.h"
#include "core/io/readers.h"
#include "core/io/truth.h"
#include "core/local_frame.h"
#include "core/prep/depth_rate.h"
#include "fuzz/fuzz_support.h"

namespace {

using namespace reckon;

void CheckTimes(const std::vector<double>& t) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= kMinTime_s - 1.0 && t[i] <= kMaxTime_s + 1.0)) std::abort();
    if (i > 0 && !(t[i] > t[i - 1])) std::abort();
  }
}

// What the pipeline does next with a depth column (core/prep/depth_rate.h): each epoch's depth rate, on epochs of
// 2 s (or 0.5 s) tiling the stream's span, with a window of 6 s or of one epoch (bit 5 of the selector). Every
// epoch is counted once, with a finite rate or none (NaN).
void CheckDepthRates(DepthSeries depth, const Vec3Series& stream, std::uint8_t choice) {
  if (stream.empty()) return;
  depth.rate_window_s = (choice & 32) ? 1e-3 : 6.0;
  const double dt_s = (choice & 64) ? 0.5 : 2.0;
  std::vector<Epoch> epochs;
  // Bounded: the span is an input's, and a far stamp would make it years. An input of at most 8 KB has a few
  // hundred rows, 16 to a second: 2,000 epochs reach past every depth sample of one without a gap, and epochs
  // without samples only take the NaN branch (100,000 held the target to 500 executions/s under load, 700 now).
  for (double t = stream.t_s.front(); t + dt_s <= stream.t_s.back() && epochs.size() < 2000; t += dt_s) {
    Epoch e;
    e.t_s = t;
    e.dt_s = dt_s;
    epochs.push_back(e);
  }
  const DepthRateSummary s = AttachDepthRates(depth, &epochs);
  if (s.epochs_with_rate + s.epochs_without_rate != epochs.size() || s.samples != depth.size()) std::abort();
  for (const Epoch& e : epochs) {
    if (std::isinf(e.depth_rate_mps)) std::abort();
  }
}

// Everything ReadCollarEpochsCsv gives, exactly, or its error: what the read in pieces must reproduce.
std::string CollarEpochsOutcome(const std::string& path, const ParallelRead& parallel) {
  try {
    ReadReport report;
    std::string s;
    for (const CollarEpoch& e : ReadCollarEpochsCsv(path, &report, 5.0, parallel)) {
      s.append(reinterpret_cast<const char*>(&e.t_s), sizeof e.t_s);
      for (float v : {e.vedba_g, e.mean_acc_g.x, e.mean_acc_g.y, e.mean_acc_g.z, e.mean_mag.x, e.mean_mag.y,
                      e.mean_mag.z}) {
        s.append(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
    s += "|" + std::to_string(report.rows_read) + " " + std::to_string(report.nan_rows_dropped) + " " +
         std::to_string(report.duplicate_rows_dropped) + " " + std::to_string(report.gaps);
    for (const std::string& note : report.notes) s += "|" + note;
    return s;
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

void ReadOne(std::uint8_t choice, const std::string& path) {
  ReadReport report;
  switch (choice % 8) {
    case 0: {
      const std::vector<GpsFix> fixes = ReadGpsCsv(path, &report);
      for (const GpsFix& f : fixes) {
        if (!kLatitudeRange.Contains(f.lat_deg) || !kLongitudeRange.Contains(f.lon_deg)) std::abort();
      }
      break;
    }
    case 1: {
      GpsReadOptions o;  // phyphox's Location.csv: -1 means missing.
      o.negative_means_missing = true;
      o.skip_lines = {3, 5};
      ReadGpsCsv(path, o, &report);
      break;
    }
    case 2:
    case 3: {
      Vec3ReadOptions o;
      o.units = choice % 8 == 2 ? "g" : "m/s2";
      CheckTimes(ReadVec3Csv(path, o, &report).t_s);
      break;
    }
    case 4: {
      Vec3ReadOptions o;  // Whole-second stamps spread at 16 Hz, as the fur seal's logger writes them.
      o.stream = "mag";
      o.rate_hz = 16;
      DepthSeries depth;
      if (choice & 8) {  // With its depth column, in metres or as pressure (docs/formats.md, "Depth ...").
        o.depth_column = "Depth";
        o.depth_is_pressure = (choice & 16) != 0;
        o.depth_m_per_unit = o.depth_is_pressure ? kMetresPerDecibar : 1.0;
      }
      const Vec3Series mag = ReadVec3Csv(path, o, &report, &depth);
      CheckTimes(mag.t_s);
      CheckTimes(depth.t_s);
      // Each depth inside its column's range, in metres (a pressure times kMetresPerDecibar: rounding is monotone).
      const double k = o.depth_m_per_unit;
      const ValueRange& range = o.depth_is_pressure ? kPressureRange_dbar : kDepthRange_m;
      for (double z : depth.depth_m) {
        if (!(z >= range.min * k && z <= range.max * k)) std::abort();
      }
      if (choice & 8) CheckDepthRates(depth, mag, choice);
      break;
    }
    case 5: {
      Vec3ReadOptions o;  // Declared columns and time format (the "columns" layout).
      o.time_columns = {"Date", "Time"};
      o.time_format = "%d-%b-%Y %H:%M:%S";
      o.value_columns = {"A", "B", "C"};
      o.units = "m/s2";
      o.rate_hz = 2;
      CheckTimes(ReadVec3Csv(path, o, &report).t_s);
      break;
    }
    case 6: {
      // The read in pieces (2 or 3 threads, pieces of 1 to 61 bytes from the selector's high bits) must be the
      // serial read: the same epochs and counts, or the same error.
      const ParallelRead pieces{(choice & 8) ? 3u : 2u, 1 + static_cast<std::size_t>(choice >> 4) * 4};
      if (CollarEpochsOutcome(path, pieces) != CollarEpochsOutcome(path, ParallelRead{})) std::abort();
      break;
    }
    default:
      ReadTruePath(path, LocalFrame(51.76, -0.24));
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = reckon::fuzz::AsFile(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    ReadOne(data[0], path);
  } catch (const reckon::InputError&) {
  }
  return 0;
}
