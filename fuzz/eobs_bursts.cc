// The Movebank burst reader (core/io/movebank_bursts.h) on arbitrary bytes: one Movebank export, read as e-obs
// acceleration bursts (core/io/eobs_reader.h) or, where the first byte's second bit is set, as magnetometer bursts
// (core/io/movebank.h), of any animal (the first bit picks whether the file must hold one animal or the bursts of
// "Anna" are chosen). It may refuse the file (InputError); what it returns must be timed strictly increasingly
// inside the valid range, with every value finite and inside its stream's range.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/eobs_reader.h"
#include "core/io/movebank.h"
#include "core/io/ranges.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reckon;
  if (size == 0) return 0;
  const std::string path = fuzz::AsFile(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  const std::string individual = data[0] % 2 == 0 ? "" : "Anna";
  const bool magnetometer = (data[0] & 2) != 0;
  EobsReadOptions o;
  o.individual = individual;
  o.zero_count = {2048, 2048, 2048};
  o.slope_g_per_count = {0.001, 0.001, 0.001};
  try {
    ReadReport report;
    const Vec3Series s = magnetometer ? ReadMagnetometerBursts(path, {individual, 5.0, {}, ""}, &report)
                                      : ReadEobsAccelerations(path, o, &report);
    const ValueRange& range = magnetometer ? kMagneticRange : kAccelerationRange_g;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(s.t_s[i] >= kMinTime_s - 1.0 && s.t_s[i] <= kMaxTime_s + 1.0)) std::abort();
      if (i > 0 && !(s.t_s[i] > s.t_s[i - 1])) std::abort();
      if (!range.Contains(s.x[i]) || !range.Contains(s.y[i]) || !range.Contains(s.z[i])) std::abort();
    }
  } catch (const InputError&) {
  }
  return 0;
}
