// Tests of ReadDeployment: the real fixtures (phyphox folder given directly, the fur seal TOMLs), reckon's own
// layout with every stream, overrides, and each bad description with its message.
#include "core/io/deployment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::ErrorOf;
using test::Contains;

// m/s² to g and an axis swap are exact up to a few ulps.
constexpr double kToleranceUnits = 1e-12;
// A hand-held phone "flat" at the start of a walk tilts by up to ~12°: sin 12° = 0.21 g off the vertical axis,
// 1 − cos 12° = 0.022 g less on it; hand jitter averages down over 1 s.
constexpr double kToleranceFlatTilt_g = 0.21;
constexpr double kToleranceFlatVertical_g = 0.05;

const std::string kFixtures = std::string(RECKON_DATA_DIR) + "/fixtures";

std::string Tmp(const std::string& name) { return std::string(RECKON_TEST_TMP) + "/deployment_" + name; }

std::string WriteTmp(const std::string& name, const std::string& text) {
  return test::WriteTestFile(Tmp(name), text);
}

TEST(DeploymentTest, PhyphoxFolderDirectlyWithAxesOverride) {
  ReadOverrides o;
  o.accel_axes = "+y,+x,-z";
  const Deployment d = ReadDeployment(kFixtures + "/phyphox-walk-toulouse", o);
  EXPECT_EQ(d.id, "phyphox-walk-toulouse");
  EXPECT_EQ(d.individual, d.id);
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kDeployment);
  EXPECT_EQ(d.settings.epoch_s, 2.0);
  EXPECT_EQ(d.gps.size(), 35u);
  ASSERT_EQ(d.accel_g.size(), 10577u);
  ASSERT_EQ(d.mag.size(), 10575u);
  // First rows of the files: accel (-0.4806504822, 1.707798615, 9.449848938) m/s², mag (18.39072609, 3.549049377,
  // -35.46667480) µT. Collar = (+y, +x, −z) of the phone, the magnetometer following the accelerometer's axes.
  EXPECT_NEAR(d.accel_g.x[0], 1.707798615 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_NEAR(d.accel_g.y[0], -0.4806504822 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_NEAR(d.accel_g.z[0], -9.449848938 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_EQ(d.mag.x[0], 3.549049377);
  EXPECT_EQ(d.mag.y[0], 18.39072609);
  EXPECT_EQ(d.mag.z[0], 35.46667480);
  // The phone lies nearly flat at the start: the mean over the first second is close to (0, 0, −1) g.
  double sx = 0, sy = 0, sz = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < d.accel_g.size() && d.accel_g.t_s[i] < d.accel_g.t_s[0] + 1.0; ++i, ++n) {
    sx += d.accel_g.x[i];
    sy += d.accel_g.y[i];
    sz += d.accel_g.z[i];
  }
  ASSERT_GT(n, 50u);
  EXPECT_NEAR(sx / n, 0.0, kToleranceFlatTilt_g);
  EXPECT_NEAR(sy / n, 0.0, kToleranceFlatTilt_g);
  EXPECT_NEAR(sz / n, -1.0, kToleranceFlatVertical_g);
}

TEST(DeploymentTest, PhyphoxFolderDefaultsAndBadOverrides) {
  const std::string folder = kFixtures + "/phyphox-walk-toulouse/";  // A trailing slash still gives the name.
  const Deployment d = ReadDeployment(folder);
  EXPECT_EQ(d.id, "phyphox-walk-toulouse");
  EXPECT_EQ(d.accel_g.z[0], 9.449848938 / kStandardGravity_mps2);  // Identity axes by default.
  ReadOverrides bad_axes;
  bad_axes.accel_axes = "+y,+y,-z";
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(folder, bad_axes); }), "--accel-axes"));
  ReadOverrides bad_epoch;
  bad_epoch.epoch_s = 0.0;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(folder, bad_epoch); }), "epoch_s: value 0 is outside the valid range [0.01, 3600] s"));
  ReadOverrides bad_units;
  bad_units.accel_units = "g";
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(folder, bad_units); }), "m/s²"));
}

TEST(DeploymentTest, FurSealToml) {
  const Deployment d = ReadDeployment(kFixtures + "/furseal-trackreconstruction/deployment.toml");
  EXPECT_EQ(d.id, "furseal-2009-07-22");
  EXPECT_EQ(d.individual, "furseal");
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kDeployment);
  ASSERT_EQ(d.accel_g.size(), 133100u);
  ASSERT_EQ(d.mag.size(), 133100u);
  ASSERT_EQ(d.gps.size(), 276u);
  EXPECT_EQ(d.gps.front().t_s, 1248168600.0);  // 21-Jul-2009 09:30:00 (readers_test.cc, by hand).
  EXPECT_EQ(d.accel_g.t_s.front(), 1248225535.0);
  EXPECT_EQ(d.accel_g.t_s[8], 1248225535.5);  // 16 Hz: row 8 of a full second is half-way.
  // First row: AccSurge −0.428, AccSway −0.34, AccHeave 9.095 m/s²; MagSurge 14.72, MagSway −16.12, MagHeave 63.6.
  EXPECT_NEAR(d.accel_g.x[0], -0.428 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_NEAR(d.accel_g.y[0], 0.34 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_NEAR(d.accel_g.z[0], -9.095 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_EQ(d.mag.x[0], 14.72);
  EXPECT_EQ(d.mag.y[0], 16.12);
  EXPECT_EQ(d.mag.z[0], -63.6);
  // Mean AccHeave over the file is +4.210025845 m/s² (Python's statistics.mean): collar z mean −0.42930 g.
  double sum_z = 0.0;
  for (double z : d.accel_g.z) sum_z += z;
  constexpr double kToleranceMean_g = 1e-9;
  EXPECT_NEAR(sum_z / d.accel_g.size(), -4.210025845229151 / kStandardGravity_mps2, kToleranceMean_g);
}

TEST(DeploymentTest, FurSealGapToml) {
  const Deployment d = ReadDeployment(kFixtures + "/furseal-trackreconstruction/deployment-gap.toml");
  EXPECT_EQ(d.accel_g.size(), 13737u);  // 13,738 rows less the skipped corrupt one.
  EXPECT_EQ(d.mag.size(), 13737u);
  EXPECT_EQ(d.report.gaps, 2u);  // One in each stream.
  constexpr double kToleranceGap_s = 1e-6;
  EXPECT_NEAR(d.report.longest_gap_s, 37.5, kToleranceGap_s);
  bool noted = false;
  for (const std::string& note : d.report.notes) noted = noted || Contains(note, "skip_lines");
  EXPECT_TRUE(noted);
}

// A complete deployment in reckon's layout, written into the scratch folder.
std::string WriteReckonDeployment(const std::string& dir, const std::string& toml) {
  WriteTmp(dir + "/gps.csv", "time,lat_deg,lon_deg,h_acc_m\n1700000000,43.5,1.39,3\n1700000010,43.5001,1.39,4\n");
  WriteTmp(dir + "/accel.csv", "time,x,y,z\n1700000000.00,0.1,0.2,1.0\n1700000000.02,0.1,0.2,1.0\n");
  WriteTmp(dir + "/mag.csv", "time,x,y,z\n1700000000.00,20,5,-40\n1700000000.02,20,5,-40\n");
  WriteTmp(dir + "/mag_cal.csv", "time,x,y,z\n1699999000,1,2,3\n1699999001,4,5,6\n");
  WriteTmp(dir + "/epochs.csv", "time,vedba_g,acc_x_g,acc_y_g,acc_z_g,mag_x,mag_y,mag_z\n1700000000,0.1,0,0,-1,20,0,-40\n");
  WriteTmp(dir + "/truth.csv", "time,lat_deg,lon_deg,east_m,north_m,speed_mps\n");
  return WriteTmp(dir + "/deployment.toml", toml);
}

const char* kFullToml = R"(id = "dog3-t2"
individual = "dog3"
trial = "t2"
epoch_s = 2
max_h_acc_m = 8.5
gap_s = 6.0

[files]
gps = "gps.csv"
accel = "accel.csv"
mag = "mag.csv"
epochs = "epochs.csv"
mag_calibration = "mag_cal.csv"
truth = "truth.csv"

[accel]
units = "g"
axes = ["+x", "+y", "-z"]

[mag]
axes = "-y,+x,+z"
)";

TEST(DeploymentTest, ReckonLayoutWithEveryStream) {
  const std::string path = WriteReckonDeployment("full", kFullToml);
  const Deployment d = ReadDeployment(path);
  EXPECT_EQ(d.id, "dog3-t2");
  EXPECT_EQ(d.individual, "dog3");
  EXPECT_EQ(d.trial, "t2");
  EXPECT_EQ(d.settings.epoch_s, 2.0);  // An integer in TOML is accepted as a number.
  EXPECT_EQ(d.settings.max_h_acc_m, 8.5);
  EXPECT_EQ(d.settings.gap_s, 6.0);
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kSeparateRecording);  // A recording is named.
  ASSERT_EQ(d.gps.size(), 2u);
  EXPECT_EQ(d.gps[1].h_acc_m, 4.0);
  ASSERT_EQ(d.accel_g.size(), 2u);
  EXPECT_EQ(d.accel_g.z[0], -1.0);  // Sensor z up mapped to collar z down.
  EXPECT_EQ(d.accel_g.y[0], 0.2);
  ASSERT_EQ(d.mag.size(), 2u);
  EXPECT_EQ(d.mag.x[0], -5.0);  // Collar x = −sensor y.
  EXPECT_EQ(d.mag.y[0], 20.0);
  ASSERT_EQ(d.mag_calibration.size(), 2u);
  EXPECT_EQ(d.mag_calibration.x[1], -5.0);  // The calibration recording is mapped with the magnetometer's axes.
  EXPECT_EQ(d.mag_calibration.y[1], 4.0);
  ASSERT_EQ(d.collar_epochs.size(), 1u);
  EXPECT_EQ(d.collar_epochs[0].mean_mag.z, -40.0);  // Epochs are already in the collar frame: not mapped.
  EXPECT_EQ(d.truth_file, (std::filesystem::path(Tmp("full")) / "truth.csv").lexically_normal().string());
}

TEST(DeploymentTest, OverridesWinOverTheDescription) {
  const std::string path = WriteReckonDeployment("override", kFullToml);
  ReadOverrides o;
  o.epoch_s = 1.0;
  o.max_h_acc_m = 20.0;
  o.mag_calibration = MagCalibrationSource::kNone;
  o.mag_axes = "+x,+y,+z";
  const Deployment d = ReadDeployment(path, o);
  EXPECT_EQ(d.settings.epoch_s, 1.0);
  EXPECT_EQ(d.settings.max_h_acc_m, 20.0);
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kNone);
  EXPECT_EQ(d.mag.x[0], 20.0);
  o.accel_units = "m/s2";  // The data are in g: the wrong-units guard names the option.
  const std::string message = ErrorOf([&] { ReadDeployment(path, o); });
  EXPECT_TRUE(Contains(message, "looks like g")) << message;
  EXPECT_TRUE(Contains(message, "--accel-units")) << message;
}

TEST(DeploymentTest, NoGpsIsAcceptedAndNoted) {
  const std::string path = WriteReckonDeployment("nogps", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n");
  const Deployment d = ReadDeployment(path);
  EXPECT_TRUE(d.gps.empty());
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kDeployment);  // No recording named.
  bool noted = false;
  for (const std::string& note : d.report.notes) noted = noted || Contains(note, "no GPS");
  EXPECT_TRUE(noted);
}

TEST(DeploymentTest, UnknownKeysListTheValidOnes) {
  const std::string top = WriteReckonDeployment("typo_top", "id = \"x\"\nepoch = 2\n[files]\naccel = \"accel.csv\"\n");
  const std::string m1 = ErrorOf([&] { ReadDeployment(top); });
  EXPECT_TRUE(Contains(m1, top + ":2: unknown key 'epoch'")) << m1;
  EXPECT_TRUE(Contains(m1, "epoch_s")) << m1;
  const std::string nested =
      WriteReckonDeployment("typo_accel", "id = \"x\"\n[files]\naccel = \"accel.csv\"\n[accel]\nunit = \"g\"\n");
  const std::string m2 = ErrorOf([&] { ReadDeployment(nested); });
  EXPECT_TRUE(Contains(m2, nested + ":5: unknown key 'unit' in [accel]")) << m2;
  EXPECT_TRUE(Contains(m2, "units")) << m2;
  // A key of the columns format is not valid in the reckon format.
  const std::string other = WriteReckonDeployment("typo_format", "id = \"x\"\n[accel]\ncolumns = [\"a\",\"b\",\"c\"]\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(other); }), "(format = \"reckon\")"));
}

TEST(DeploymentTest, MissingIdWrongTypeAndSyntaxError) {
  const std::string no_id = WriteReckonDeployment("no_id", "individual = \"x\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(no_id); }), "missing key 'id'"));
  const std::string wrong = WriteReckonDeployment("wrong_type", "id = \"x\"\n\nepoch_s = \"2\"\n");
  const std::string m = ErrorOf([&] { ReadDeployment(wrong); });
  EXPECT_TRUE(Contains(m, wrong + ":3: epoch_s must be a number, not a string")) << m;
  const std::string wrong_axes = WriteReckonDeployment("wrong_axes", "id = \"x\"\n[accel]\naxes = [1, 2, 3]\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(wrong_axes); }), ":3: [accel] axes must be an array of strings"));
  const std::string syntax = WriteReckonDeployment("syntax", "id = \"x\"\nepoch_s = = 2\n");
  const std::string s = ErrorOf([&] { ReadDeployment(syntax); });
  EXPECT_TRUE(Contains(s, syntax + ":2: not valid TOML")) << s;
  const std::string absent = Tmp("absent.toml");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(absent); }), absent));
}

TEST(DeploymentTest, BadValuesAreRejected) {
  const std::string axes = WriteReckonDeployment(
      "bad_axes", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n[accel]\naxes = [\"+x\", \"+x\", \"+z\"]\n");
  const std::string m = ErrorOf([&] { ReadDeployment(axes); });
  EXPECT_TRUE(Contains(m, axes + ":6: [accel] axes")) << m;
  EXPECT_TRUE(Contains(m, "twice")) << m;
  const std::string gap = WriteReckonDeployment("bad_gap", "id = \"x\"\nepoch_s = 2\ngap_s = 1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(gap); }), "shorter than epoch_s"));
  const std::string cal = WriteReckonDeployment(
      "bad_cal", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n[mag]\ncalibration = \"recording\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(cal); }), "no mag_calibration"));
  const std::string cal_word = WriteReckonDeployment(
      "bad_cal_word", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n[mag]\ncalibration = \"self\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(cal_word); }), "'self' is not one of"));
  const std::string truth =
      WriteReckonDeployment("bad_truth", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\ntruth = \"t.csv\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(truth); }), "[files] truth: no file"));
  const std::string columns = WriteReckonDeployment(
      "bad_columns", "id = \"x\"\nformat = \"columns\"\n[accel]\nfile = \"accel.csv\"\ncolumns = [\"x\", \"y\"]\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(columns); }), "needs the three value columns"));
}

TEST(DeploymentTest, MissingSensorStreamsNameTheDeploymentAndTheRemedy) {
  const std::string none = WriteReckonDeployment("no_sensors", "id = \"lonely\"\n[files]\ngps = \"gps.csv\"\n");
  const std::string m = ErrorOf([&] { ReadDeployment(none); });
  EXPECT_TRUE(Contains(m, "deployment 'lonely'")) << m;
  EXPECT_TRUE(Contains(m, "add files.accel and files.mag, or files.epochs")) << m;
  const std::string accel_only = WriteReckonDeployment("accel_only", "id = \"a\"\n[files]\naccel = \"accel.csv\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(accel_only); }), "no magnetometer"));
  const std::string epochs_only = WriteReckonDeployment("epochs_only", "id = \"e\"\n[files]\nepochs = \"epochs.csv\"\n");
  EXPECT_EQ(ReadDeployment(epochs_only).collar_epochs.size(), 1u);
}

TEST(DeploymentTest, PhyphoxFormatToml) {
  const std::string path = WriteTmp("phyphox_toml/walk.toml",
                                     "id = \"walk\"\nformat = \"phyphox\"\nepoch_s = 1.0\n[files]\nfolder = \"" +
                                         kFixtures + "/phyphox-walk-toulouse\"\n[accel]\naxes = [\"+y\", \"+x\", \"-z\"]\n"
                                                     "[mag]\ncalibration = \"none\"\n");
  const Deployment d = ReadDeployment(path);
  EXPECT_EQ(d.id, "walk");
  EXPECT_EQ(d.settings.epoch_s, 1.0);
  EXPECT_EQ(d.settings.mag_calibration, MagCalibrationSource::kNone);
  ASSERT_EQ(d.accel_g.size(), 10577u);
  EXPECT_NEAR(d.accel_g.z[0], -9.449848938 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_EQ(d.mag.x[0], 3.549049377);  // The mag follows the accel axes.
  const std::string bad = WriteTmp("phyphox_toml/bad.toml", "id = \"walk\"\nformat = \"phyphox\"\n[accel]\nunits = \"g\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(bad); }), "unknown key 'units' in [accel] (format = \"phyphox\")"));
}

TEST(DeploymentTest, AStreamFileGivenTwiceIsAnError) {
  const std::string path = WriteReckonDeployment(
      "file_twice", "id = \"x\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n[accel]\nfile = \"accel.csv\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(path); }), "both name a file"));
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

TEST(DeploymentTest, ALocalClockIsConvertedToUtc) {
  // The same instants as WriteReckonDeployment's GPS (1700000000 = 2023-11-14T22:13:20Z), logged by a clock in
  // Berlin (CET, UTC+1 in November) as calendar stamps without a zone.
  const std::string dir = "berlin";
  WriteReckonDeployment(dir, "");
  WriteTmp(dir + "/gps.csv",
            "time,lat_deg,lon_deg,h_acc_m\n2023-11-14 23:13:20,43.5,1.39,3\n2023-11-14 23:13:30,43.5001,1.39,4\n");
  WriteTmp(dir + "/accel.csv", "time,x,y,z\n2023-11-14T23:13:20.00,0.1,0.2,1.0\n2023-11-14T22:13:20.02Z,0.1,0.2,1.0\n");
  const std::string path = WriteTmp(dir + "/deployment.toml",
                                     "id = \"b\"\ntime_zone = \"Europe/Berlin\"\n[files]\ngps = \"gps.csv\"\n"
                                     "accel = \"accel.csv\"\nmag = \"mag.csv\"\n[accel]\nunits = \"g\"\n"
                                     "[mag]\ncalibration = \"none\"\n");
  WriteTmp(dir + "/mag.csv", "time,x,y,z\n2023-11-14 23:13:20.00,20,5,-40\n2023-11-14 23:13:20.02,20,5,-40\n");
  const Deployment d = ReadDeployment(path);
  ASSERT_EQ(d.gps.size(), 2u);
  EXPECT_DOUBLE_EQ(d.gps[0].t_s, 1700000000.0);
  EXPECT_DOUBLE_EQ(d.gps[1].t_s, 1700000010.0);
  ASSERT_EQ(d.accel_g.size(), 2u);
  EXPECT_NEAR(d.accel_g.t_s[1] - d.accel_g.t_s[0], 0.02, 1e-6);  // A stamp with its own zone (Z) is kept as it is.
  bool noted = false;
  for (const std::string& n : d.report.notes) noted = noted || Contains(n, "in Europe/Berlin and converted to UTC");
  EXPECT_TRUE(noted);
  const std::string bad = WriteTmp(dir + "/bad.toml", "id = \"b\"\ntime_zone = \"Europe/Atlantis\"\n[files]\n"
                                                       "gps = \"gps.csv\"\n");
  const std::string message = ErrorOf([&] { ReadDeployment(bad); });
  EXPECT_TRUE(Contains(message, "bad.toml:2")) << message;
  EXPECT_TRUE(Contains(message, "Europe/Atlantis")) << message;
  // A phyphox export is in Unix seconds: a zone would change nothing, and saying so beats ignoring it.
  const std::string phone = WriteTmp(dir + "/phone.toml", "id = \"p\"\nformat = \"phyphox\"\n"
                                                           "time_zone = \"Europe/Paris\"\n");
  const std::string refused = ErrorOf([&] { ReadDeployment(phone); });
  EXPECT_TRUE(Contains(refused, "phone.toml:3")) << refused;
  EXPECT_TRUE(Contains(refused, "remove time_zone")) << refused;
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

TEST(DeploymentTest, ItsFilesAreTheDescriptionAndWhatItNames) {
  const std::string path = WriteReckonDeployment("files", kFullToml);
  WriteTmp("files/README.md", "not an input\n");
  const std::vector<std::string> files = DeploymentFiles(path);
  std::vector<std::string> names;
  for (const std::string& f : files) names.push_back(std::filesystem::path(f).filename().string());
  std::sort(names.begin(), names.end());
  const std::vector<std::string> expected = {"accel.csv",   "deployment.toml", "epochs.csv", "gps.csv",
                                             "mag.csv",     "mag_cal.csv",     "truth.csv"};
  EXPECT_EQ(names, expected);
  // One file for two streams is listed once; a named file that does not exist is ReadDeployment's to report.
  const std::string shared = WriteTmp("files/shared.toml", "id = \"s\"\nformat = \"columns\"\n[accel]\n"
                                                            "file = \"accel.csv\"\n[mag]\nfile = \"accel.csv\"\n"
                                                            "[gps]\nfile = \"missing.csv\"\n");
  EXPECT_EQ(DeploymentFiles(shared).size(), 2u);
}

TEST(DeploymentTest, AnUnknownGpsLayoutIsRefusedWithItsLine) {
  WriteReckonDeployment("layout", "");
  const std::string path = WriteTmp("layout/deployment.toml", "id = \"l\"\n[files]\naccel = \"accel.csv\"\n"
                                                               "mag = \"mag.csv\"\n[mag]\ncalibration = \"none\"\n"
                                                               "[gps]\nfile = \"gps.csv\"\nlayout = \"vectronic\"\n");
  const std::string message = ErrorOf([&] { ReadDeployment(path); });
  EXPECT_TRUE(Contains(message, "deployment.toml:9")) << message;  // The layout line.
  EXPECT_TRUE(Contains(message, "'vectronic'")) << message;
  EXPECT_TRUE(Contains(message, "movebank")) << message;
}

TEST(DeploymentTest, DeclinationIsReadAndHeldToItsRange) {
  const std::string files = "[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n";
  const std::string dec = WriteReckonDeployment("declination", "id = \"x\"\ndeclination_deg = -12.5\n" + files);
  EXPECT_EQ(ReadDeployment(dec).settings.declination_deg, -12.5);
  const std::string none = WriteReckonDeployment("no_declination", "id = \"x\"\n" + files);
  EXPECT_EQ(ReadDeployment(none).settings.declination_deg, 0.0);
  const std::string bad = WriteReckonDeployment("bad_declination", "id = \"x\"\ndeclination_deg = 190\n");
  const std::string m = ErrorOf([&] { ReadDeployment(bad); });
  EXPECT_TRUE(Contains(m, bad + ":2: declination_deg")) << m;
  EXPECT_TRUE(Contains(m, "[-180, 180]")) << m;
}

TEST(DeploymentTest, AVendorCsvWithSemicolonsDecimalCommasAndTabsIsRead) {
  // Excel in a German locale: ';' between fields, '1,5' for one and a half, date and time in their own columns;
  // the GPS from a logger that writes tabs.
  WriteTmp("vendor/sensors.csv",
            "Datum;Zeit;AccX;AccY;AccZ;MagX;MagY;MagZ\n"
            "22.07.2009;01:18:55;0,125;-0,25;-1,0;20,5;5;-40\n"
            "22.07.2009;01:18:55;0,5;-0,25;-1,0;21,5;5;-40\n"
            "22.07.2009;01:18:56;0,125;0,25;-1,0;22;5,5;-40,25\n");
  WriteTmp("vendor/gps.txt", "Date\tTime\tLat\tLon\n22.07.2009\t01:18:55\t53.93\t-168.03\n");
  const std::string stream = "time_columns = [\"Datum\", \"Zeit\"]\ntime_format = \"%d.%m.%Y %H:%M:%S\"\n"
                             "file = \"sensors.csv\"\ndelimiter = \";\"\ndecimal = \",\"\nrate_hz = 2\n";
  const std::string toml = WriteTmp(
      "vendor/deployment.toml",
      "id = \"vendor\"\nformat = \"columns\"\n[accel]\ncolumns = [\"AccX\", \"AccY\", \"AccZ\"]\n" + stream +
          "[mag]\ncolumns = [\"MagX\", \"MagY\", \"MagZ\"]\ncalibration = \"none\"\n" + stream +
          "[gps]\nfile = \"gps.txt\"\ndelimiter = \"tab\"\ntime_columns = [\"Date\", \"Time\"]\n"
          "time_format = \"%d.%m.%Y %H:%M:%S\"\nlat_column = \"Lat\"\nlon_column = \"Lon\"\n");
  const Deployment d = ReadDeployment(toml);
  ASSERT_EQ(d.accel_g.size(), 3u);
  EXPECT_DOUBLE_EQ(d.accel_g.x[1], 0.5);
  EXPECT_DOUBLE_EQ(d.accel_g.y[0], -0.25);
  EXPECT_DOUBLE_EQ(d.accel_g.t_s[1] - d.accel_g.t_s[0], 0.5);  // Two rows share 01:18:55 at 2 Hz.
  EXPECT_DOUBLE_EQ(d.accel_g.t_s[2], 1248225536.0);            // 2009-07-22 01:18:56 UTC
  ASSERT_EQ(d.mag.size(), 3u);
  EXPECT_DOUBLE_EQ(d.mag.x[1], 21.5);
  EXPECT_DOUBLE_EQ(d.mag.z[2], -40.25);
  ASSERT_EQ(d.gps.size(), 1u);
  EXPECT_DOUBLE_EQ(d.gps[0].lat_deg, 53.93);
  EXPECT_DOUBLE_EQ(d.gps[0].lon_deg, -168.03);
  EXPECT_DOUBLE_EQ(d.gps[0].t_s, 1248225535.0);

  // The same file without its delimiter: the message says which one it is and which key to set.
  const std::string undeclared = WriteTmp(
      "vendor/undeclared.toml",
      "id = \"vendor\"\nformat = \"columns\"\n[accel]\nfile = \"sensors.csv\"\ncolumns = [\"AccX\", \"AccY\", "
      "\"AccZ\"]\n[mag]\nfile = \"sensors.csv\"\ncolumns = [\"MagX\", \"MagY\", \"MagZ\"]\n");
  const std::string m = ErrorOf([&] { ReadDeployment(undeclared); });
  EXPECT_TRUE(Contains(m, "separated by ';'")) << m;
  EXPECT_TRUE(Contains(m, "delimiter = \";\"")) << m;
  // A decimal comma with comma-separated fields cannot be read: refused at its line.
  const std::string clash = WriteTmp("vendor/clash.toml",
                                      "id = \"vendor\"\nformat = \"columns\"\n[accel]\nfile = \"sensors.csv\"\n"
                                      "columns = [\"AccX\", \"AccY\", \"AccZ\"]\ndecimal = \",\"\n");
  const std::string c = ErrorOf([&] { ReadDeployment(clash); });
  EXPECT_TRUE(Contains(c, clash + ":6: [accel] decimal")) << c;
  const std::string pipe = WriteTmp("vendor/pipe.toml",
                                     "id = \"vendor\"\nformat = \"columns\"\n[accel]\nfile = \"sensors.csv\"\n"
                                     "columns = [\"AccX\", \"AccY\", \"AccZ\"]\ndelimiter = \"|\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(pipe); }), pipe + ":6: [accel] delimiter"));
}

TEST(DeploymentTest, AnHdopColumnBecomesMetresWithTheStatedRangeError) {
  WriteTmp("hdop/accel.csv", "time,x,y,z\n1700000000.00,0.1,0.2,1.0\n1700000000.02,0.1,0.2,1.0\n");
  WriteTmp("hdop/gps.csv", "time,lat,lon,hdop,acc\n1700000000,43.5,1.39,0.9,\n1700000010,43.5001,1.39,2.5,\n"
                            "1700000020,43.5002,1.39,1.2,7.5\n");
  const std::string stream = "[accel]\nfile = \"accel.csv\"\ncolumns = [\"x\", \"y\", \"z\"]\n"
                             "[mag]\nfile = \"accel.csv\"\ncolumns = [\"x\", \"y\", \"z\"]\n"
                             "[gps]\nfile = \"gps.csv\"\nlat_column = \"lat\"\nlon_column = \"lon\"\n"
                             "h_acc_column = \"acc\"\nhdop_column = \"hdop\"\n";
  const std::string toml =
      WriteTmp("hdop/deployment.toml", "id = \"h\"\nformat = \"columns\"\n" + stream + "uere_m = 4.0\n");
  const Deployment d = ReadDeployment(toml);
  ASSERT_EQ(d.gps.size(), 3u);
  EXPECT_DOUBLE_EQ(d.gps[0].h_acc_m, 0.9 * 4.0);  // HDOP x UERE where the fix has no accuracy of its own
  EXPECT_DOUBLE_EQ(d.gps[1].h_acc_m, 2.5 * 4.0);
  EXPECT_DOUBLE_EQ(d.gps[2].h_acc_m, 7.5);        // the receiver's own estimate wins
  // HDOP without the range error that makes it metres is refused at its line, and so is an impossible UERE.
  const std::string alone = WriteTmp("hdop/alone.toml", "id = \"h\"\nformat = \"columns\"\n" + stream);
  const std::string m = ErrorOf([&] { ReadDeployment(alone); });
  EXPECT_TRUE(Contains(m, alone + ":14: [gps] hdop_column")) << m;
  EXPECT_TRUE(Contains(m, "uere_m")) << m;
  const std::string zero =
      WriteTmp("hdop/zero.toml", "id = \"h\"\nformat = \"columns\"\n" + stream + "uere_m = 0\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(zero); }), zero + ":15: [gps] uere_m"));
}

TEST(DeploymentTest, ADecimalCommaFileMayWriteFractionsOfASecondWithAComma) {
  // A vendor's 50 Hz stream in a German locale: 01:18:55,02 as 1,5.
  WriteTmp("comma_time/sensors.csv", "Datum;Zeit;AccX;AccY;AccZ\n22.07.2009;01:18:55,00;0,125;-0,25;-1,0\n"
                                     "22.07.2009;01:18:55,02;0,5;-0,25;-1,0\n22.07.2009;01:18:55,04;0,5;0;-1\n");
  const std::string stream = "file = \"sensors.csv\"\ndelimiter = \";\"\ndecimal = \",\"\n"
                             "time_columns = [\"Datum\", \"Zeit\"]\ntime_format = \"%d.%m.%Y %H:%M:%S\"\n";
  const std::string toml = WriteTmp(
      "comma_time/deployment.toml", "id = \"c\"\nformat = \"columns\"\n[accel]\ncolumns = [\"AccX\", \"AccY\", "
                                    "\"AccZ\"]\n" + stream + "[mag]\ncolumns = [\"AccX\", \"AccY\", \"AccZ\"]\n" +
                                    stream + "calibration = \"none\"\n");
  const Deployment d = ReadDeployment(toml);
  ASSERT_EQ(d.accel_g.size(), 3u);
  EXPECT_DOUBLE_EQ(d.accel_g.t_s[0], 1248225535.0);  // 2009-07-22 01:18:55 UTC
  EXPECT_NEAR(d.accel_g.t_s[1] - d.accel_g.t_s[0], 0.02, 1e-6);
  EXPECT_NEAR(d.accel_g.t_s[2] - d.accel_g.t_s[0], 0.04, 1e-6);
}

}  // namespace
}  // namespace reckon
