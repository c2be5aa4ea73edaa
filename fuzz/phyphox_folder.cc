// ReadPhyphoxFolder on an arbitrary export: the input is split at "\n===\n" into Accelerometer.csv, Location.csv,
// Magnetometer.csv and meta/time.csv (an absent part is an absent file). Refusals are InputErrors; anything else is
// a bug. Times returned must be sorted, as the readers promise.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/readers.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const std::string d = reckon::fuzz::ScratchFolder() + "/phyphox";
    fs::create_directories(d + "/meta");
    return d;
  }();
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (const char* name : {"Accelerometer.csv", "Location.csv", "Magnetometer.csv", "meta/time.csv"}) {
    const bool present = !rest.empty();
    const std::string_view part = reckon::fuzz::SplitAt(&rest, "\n===\n");
    const std::string path = dir + "/" + name;
    if (present) {
      reckon::fuzz::WriteInPlace(path, part);
    } else {
      fs::remove(path);
    }
  }
  try {
    reckon::ReadReport report;
    const reckon::PhyphoxRecording rec = reckon::ReadPhyphoxFolder(dir, 5.0, &report);
    for (std::size_t i = 1; i < rec.accel_g.t_s.size(); ++i) {
      if (!(rec.accel_g.t_s[i] > rec.accel_g.t_s[i - 1])) std::abort();
    }
  } catch (const reckon::InputError&) {
  }
  return 0;
}
