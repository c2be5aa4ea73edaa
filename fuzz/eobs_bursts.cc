// A Movebank export (core/io/eobs_reader.h, core/io/movebank.h, core/io/movebank_bursts.h) on arbitrary bytes, read
// as one of its two sensor layouts: bit 1 of the first byte picks the e-obs acceleration bursts (`[accel] layout =
// "movebank"`) or the magnetometer (`[mag] layout = "movebank"`: sensor-type "magnetometer", its rows of
// mag:magnetic-field-raw-x/-y/-z or its bursts of mag:magnetic-fields-raw, as the deployment reader chooses), and
// bit 0 whether the file must hold one animal or the rows of "Anna" are chosen. Either read
// may refuse the file (InputError); what it returns must be timed strictly increasingly inside the valid range,
// with every value finite and inside its stream's range.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/io/eobs_reader.h"
#include "core/io/movebank.h"
#include "core/io/ranges.h"
#include "fuzz/fuzz_support.h"

namespace {

using namespace reckon;

void CheckSeries(const Vec3Series& s, const ValueRange& range) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.t_s[i] >= kMinTime_s - 1.0 && s.t_s[i] <= kMaxTime_s + 1.0)) std::abort();
    if (i > 0 && !(s.t_s[i] > s.t_s[i - 1])) std::abort();
    if (!range.Contains(s.x[i]) || !range.Contains(s.y[i]) || !range.Contains(s.z[i])) std::abort();
  }
}

void ReadBursts(const std::string& path, const std::string& individual) {
  EobsReadOptions o;
  o.individual = individual;
  o.zero_count = {2048, 2048, 2048};
  o.slope_g_per_count = {0.001, 0.001, 0.001};
  ReadReport report;
  CheckSeries(ReadEobsAccelerations(path, o, &report), kAccelerationRange_g);
}

// As the deployment reader does for `[mag] layout = "movebank"` (core/io/deployment.cc, ReadCsvStreams), from an
// empty [mag] section: the layout's own columns and row filters, then the bursts where the animal's rows hold them,
// the rows otherwise.
void ReadMagnetometer(const std::string& path, const std::string& individual) {
  static const toml::table no_keys;
  static const std::string description = "deployment.toml";
  const TomlSection mag(&no_keys, "mag", &description);
  constexpr double kGap_s = 5.0;
  const Vec3ReadOptions o = MovebankMagOptions(mag, individual, kGap_s);
  ReadReport report;
  if (HoldsMagnetometerBursts(path, o)) {
    CheckSeries(ReadMagnetometerBursts(path, {individual, kGap_s, o.skip_lines, ""}, &report), kMagneticRange);
  } else {
    CheckSeries(ReadVec3Csv(path, o, &report), kMagneticRange);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = fuzz::AsFile(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  const std::string individual = data[0] % 2 == 0 ? "" : "Anna";
  try {
    if (data[0] & 2) {
      ReadMagnetometer(path, individual);
    } else {
      ReadBursts(path, individual);
    }
  } catch (const InputError&) {
  }
  return 0;
}
