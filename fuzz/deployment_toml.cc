// ReadDeployment on an arbitrary description, in a folder holding small valid recordings (gps.csv, accel.csv,
// mag.csv, epochs.csv, dive.csv with depth columns, a phyphox export) that a description may name, so that the
// formats "reckon", "columns" and "phyphox" and the depth keys are all reached. Refusals are InputErrors; anything
// else is a bug.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/deployment.h"
#include "fuzz/fuzz_support.h"

namespace {

void WriteRecordings(const std::string& dir) {
  using reckon::fuzz::WriteInPlace;
  std::string accel = "time,x,y,z\n", mag = "time,x,y,z\n", gps = "time,lat_deg,lon_deg,h_acc_m,speed_mps\n";
  // A diving animal's accelerometer with its depth gauge, in metres and as pressure, once a second ([accel]
  // depth_m_column, pressure_dbar_column: docs/formats.md, "Depth of a diving animal").
  std::string dive = "time,x,y,z,depth,pressure\n";
  for (int i = 0; i < 40; ++i) {
    const std::string t = std::to_string(1700000000 + i / 4) + "." + std::to_string(25 * (i % 4));
    accel += t + ",0.1,0.0" + std::to_string(i % 7) + ",-0.98\n";
    dive += t + ",0.1,0.0" + std::to_string(i % 7) + ",-0.98," +
            (i % 4 == 0 ? std::to_string(i / 2) + ".5," + std::to_string(i / 2 + 10) : std::string(",")) + "\n";
    mag += t + ",20,0." + std::to_string(i % 9) + ",-40\n";
    if (i % 4 == 0) gps += t + ",51.76,-0.24,3,1.2\n";
  }
  WriteInPlace(dir + "/accel.csv", accel);
  WriteInPlace(dir + "/mag.csv", mag);
  WriteInPlace(dir + "/dive.csv", dive);
  WriteInPlace(dir + "/gps.csv", gps);
  WriteInPlace(dir + "/epochs.csv", "time,vedba_g,acc_x_g,acc_y_g,acc_z_g,mag_x,mag_y,mag_z\n"
                                    "1700000000,0.1,0,0,-1,20,0,-40\n1700000002,0.2,0,0.1,-1,20,1,-40\n");
  WriteInPlace(dir + "/raw.csv", "Date,Time,A,B,C\n22-Jul-2009,01:18:55,0,0,9.8\n22-Jul-2009,01:18:55,0,0.1,9.8\n"
                                 "22-Jul-2009,01:18:56,0,0,9.7\n");
  std::filesystem::create_directories(dir + "/phone/meta");
  WriteInPlace(dir + "/phone/Accelerometer.csv", "\"Time (s)\",\"X (m/s^2)\",\"Y (m/s^2)\",\"Z (m/s^2)\"\n"
                                                 "0,0,0,9.8\n0.5,0,0.1,9.8\n1,0,0,9.7\n");
  WriteInPlace(dir + "/phone/meta/time.csv", "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
                                             "\"START\",0.0,1700000000.0,\"x\"\n");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const std::string d = reckon::fuzz::ScratchFolder() + "/deployment";
    std::filesystem::create_directories(d);
    WriteRecordings(d);
    return d;
  }();
  const std::string path = dir + "/deployment.toml";
  reckon::fuzz::WriteAndRead(path, data, size, [](const std::string& p) { reckon::ReadDeployment(p); });
  return 0;
}
