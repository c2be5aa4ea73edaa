// netCDF tables: what is written reads back (values, missing values, flags, attributes, blocks across chunks), a
// failed write leaves no file, and the on-collar epoch reader checks and counts as the CSV reader does.
#include "core/io/netcdf_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/io/netcdf_tables.h"
#include "core/local_frame.h"

namespace reckon {
namespace {

std::string TmpPath(const std::string& name) {
  const std::string dir = std::string(RECKON_TEST_TMP) + "/netcdf_io_test";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

std::vector<double> ReadAll(const NetcdfReader& nc, const std::string& name) {
  std::vector<double> v;
  nc.Doubles(name, 0, nc.Length(name), &v);
  return v;
}

TEST(NetcdfIoTest, ValuesMissingValuesAndFlagsReadBackAcrossChunks) {
  NetcdfTable t;
  t.rows = 1000;
  t.attributes = {{"title", "a test"}};
  t.columns.push_back({"x", false, {{"units", "m"}}, [](std::size_t i) { return i % 7 == 3 ? kNaN : 0.25 * i; }});
  t.columns.push_back({"flag", true, {}, [](std::size_t i) { return i % 3 == 0 ? 1.0 : 0.0; }});
  NetcdfWriteOptions o;
  o.chunk_rows = 64;  // Many blocks and a partial last one.
  const std::string path = TmpPath("values.nc");
  WriteNetcdf(path, t, o);
  const NetcdfReader nc(path);
  ASSERT_EQ(nc.Length("x"), 1000u);
  const std::vector<double> x = ReadAll(nc, "x");
  const std::vector<double> flag = ReadAll(nc, "flag");
  for (std::size_t i = 0; i < 1000; ++i) {
    if (i % 7 == 3) {
      EXPECT_TRUE(std::isnan(x[i])) << i;
    } else {
      EXPECT_EQ(x[i], 0.25 * i) << i;
    }
    EXPECT_EQ(flag[i], i % 3 == 0 ? 1.0 : 0.0) << i;
  }
  EXPECT_EQ(nc.TextAttribute("x", "units"), "m");
  EXPECT_EQ(nc.TextAttribute("", "title"), "a test");
  EXPECT_EQ(nc.TextAttribute("x", "long_name"), "");
  std::vector<double> part;
  nc.Doubles("x", 501, 3, &part);  // 501..503: none is a multiple of 7 plus 3.
  EXPECT_EQ(part, (std::vector<double>{125.25, 125.5, 125.75}));
}

TEST(NetcdfIoTest, AnEmptyTableIsAFileOfNoRows) {
  NetcdfTable t;
  t.columns.push_back({"x", false, {}, [](std::size_t) { return 1.0; }});
  const std::string path = TmpPath("empty.nc");
  WriteNetcdf(path, t);
  EXPECT_EQ(NetcdfReader(path).Length("x"), 0u);
}

TEST(NetcdfIoTest, AFailedWriteLeavesNoFile) {
  NetcdfTable t;
  t.rows = 10;
  t.columns.push_back({"x", false, {}, [](std::size_t i) {
                         if (i == 5) throw InputError("stop");
                         return 1.0;
                       }});
  const std::string path = TmpPath("failed.nc");
  std::filesystem::remove(path);
  EXPECT_THROW(WriteNetcdf(path, t), InputError);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_EQ(e.path().string().find("failed.nc"), std::string::npos) << e.path();
  }
  try {
    WriteNetcdf(TmpPath("no-such-dir/x.nc"), t);
    FAIL() << "writing into a missing folder must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-dir/x.nc"), std::string::npos) << e.what();
  }
}

TEST(NetcdfIoTest, AMissingVariableIsNamedWithThoseFound) {
  NetcdfTable t;
  t.rows = 2;
  t.columns.push_back({"present", false, {}, [](std::size_t) { return 1.0; }});
  const std::string path = TmpPath("missing.nc");
  WriteNetcdf(path, t);
  try {
    NetcdfReader(path).Length("absent");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'absent'"), std::string::npos) << what;
    EXPECT_NE(what.find("'present'"), std::string::npos) << what;
  }
  EXPECT_THROW(NetcdfReader(TmpPath("nothing-here.nc")), InputError);
}

// A collar epochs file: time and the seven values, with row `nan_row` missing a value.
std::string WriteCollar(const std::string& name, const std::vector<double>& times, const std::string& units,
                        std::size_t nan_row) {
  NetcdfTable t;
  t.rows = times.size();
  t.columns.push_back({"time", false, {{"units", units}}, [times](std::size_t i) { return times[i]; }});
  int k = 0;
  for (const char* v : {"vedba_g", "acc_x_g", "acc_y_g", "acc_z_g", "mag_x", "mag_y", "mag_z"}) {
    ++k;
    t.columns.push_back({v, false, {}, [k, nan_row](std::size_t i) { return i == nan_row ? kNaN : k + 0.5 * i; }});
  }
  const std::string path = TmpPath(name);
  WriteNetcdf(path, t);
  return path;
}

TEST(NetcdfIoTest, CollarEpochsReadWithDroppedRowsAndGapsCounted) {
  const std::string path =
      WriteCollar("collar.nc", {100, 102, 104, 120, 122}, "seconds since 1970-01-01 00:00:00", 1);
  ReadReport report;
  const std::vector<CollarEpoch> e = ReadCollarEpochsNetcdf(path, &report, 5.0);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].t_s, 100.0);
  EXPECT_EQ(e[1].t_s, 104.0);
  EXPECT_EQ(e[1].vedba_g, 1 + 0.5 * 2);
  EXPECT_EQ(e[1].mean_acc_g.z, 4 + 0.5 * 2);
  EXPECT_EQ(e[1].mean_mag.z, 7 + 0.5 * 2);
  EXPECT_EQ(report.rows_read, 5u);
  EXPECT_EQ(report.nan_rows_dropped, 1u);
  EXPECT_EQ(report.gaps, 1u);
  EXPECT_EQ(report.longest_gap_s, 16.0);
  EXPECT_EQ(report.notes.size(), 2u);
}

TEST(NetcdfIoTest, CollarEpochsOutOfOrderOrInOtherUnitsAreRefused) {
  ReadReport report;
  const std::string unsorted = WriteCollar("unsorted.nc", {100, 102, 101}, "seconds since 1970-01-01", 99);
  try {
    ReadCollarEpochsNetcdf(unsorted, &report);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time[2]"), std::string::npos) << e.what();
  }
  const std::string days = WriteCollar("days.nc", {1, 2}, "days since 1970-01-01", 99);
  try {
    ReadCollarEpochsNetcdf(days, &report);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("days since"), std::string::npos) << e.what();
  }
}

// The ranges of docs/formats.md "Valid ranges", as epochs.csv's columns: one value outside them stops the read
// naming the file, the epoch's index and the variable; a value on a bound is read; NaN is missing (dropped).
TEST(NetcdfIoTest, CollarEpochsOutsideTheValidRangesAreRefused) {
  const std::vector<CollarEpoch> good = {{1.7e9, 0.1, {0.0, 0.0, -1.0}, {30.0, 0.0, 40.0}},
                                         {1.7e9 + 2, 0.2, {0.0, 0.1, -1.0}, {30.0, 1.0, 40.0}},
                                         {1.7e9 + 4, 0.3, {0.1, 0.0, -1.0}, {31.0, 0.0, 40.0}}};
  struct Case {
    const char* variable;
    void (*spoil)(CollarEpoch*);
  };
  const Case cases[] = {
      {"vedba_g", [](CollarEpoch* e) { e->vedba_g = 1.2e29; }},
      {"vedba_g", [](CollarEpoch* e) { e->vedba_g = -0.01; }},
      {"vedba_g", [](CollarEpoch* e) { e->vedba_g = std::numeric_limits<double>::infinity(); }},
      {"acc_y_g", [](CollarEpoch* e) { e->mean_acc_g.y = 501.0; }},
      {"mag_z", [](CollarEpoch* e) { e->mean_mag.z = -1e8; }},
      {"time", [](CollarEpoch* e) { e->t_s = 4102444800.0; }},  // 2100-01-01: after the last valid stamp.
  };
  for (const Case& c : cases) {
    std::vector<CollarEpoch> epochs = good;
    c.spoil(&epochs.back());
    // One file per case: a file once read is an input of this process, which no writer may overwrite.
    const std::string path = TmpPath("range_" + std::to_string(&c - cases) + ".nc");
    WriteNetcdf(path, CollarEpochsTable(epochs, "dog-3"));
    ReadReport report;
    try {
      ReadCollarEpochsNetcdf(path, &report);
      ADD_FAILURE() << c.variable << ": read";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find("epoch 2 "), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("variable '") + c.variable + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("outside the valid range"), std::string::npos) << what;
    }
  }
  std::vector<CollarEpoch> edges = good;
  edges[0].vedba_g = 500.0;           // The bounds themselves are valid.
  edges[1].mean_acc_g.x = -500.0;
  edges[2].vedba_g = std::nan("");   // Missing: dropped and counted, not refused.
  const std::string path = TmpPath("range_edges.nc");
  WriteNetcdf(path, CollarEpochsTable(edges, "dog-3"));
  ReadReport report;
  const std::vector<CollarEpoch> back = ReadCollarEpochsNetcdf(path, &report);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].vedba_g, 500.0);
  EXPECT_EQ(back[1].mean_acc_g.x, -500.0);
  EXPECT_EQ(report.nan_rows_dropped, 1u);
}

TEST(NetcdfTablesTest, CollarEpochsTableIsWhatTheReaderReads) {
  std::vector<CollarEpoch> epochs;
  for (int i = 0; i < 100; ++i) {
    epochs.push_back({1.7e9 + 2.0 * i, static_cast<float>(0.01 * i), StoredVec3(0.1 * i, -0.2 * i, -1.0 + 0.001 * i),
                      StoredVec3(300.0 - i, 20.0 + i, -1.0 * i)});
  }
  const std::string path = TmpPath("collar_table.nc");
  WriteNetcdf(path, CollarEpochsTable(epochs, "dog-2"));
  ReadReport report;
  const std::vector<CollarEpoch> back = ReadCollarEpochsNetcdf(path, &report);
  ASSERT_EQ(back.size(), epochs.size());
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    EXPECT_EQ(back[i].t_s, epochs[i].t_s);
    EXPECT_EQ(back[i].vedba_g, epochs[i].vedba_g);
    EXPECT_EQ(back[i].mean_acc_g.y, epochs[i].mean_acc_g.y);
    EXPECT_EQ(back[i].mean_acc_g.z, epochs[i].mean_acc_g.z);
    EXPECT_EQ(back[i].mean_mag.x, epochs[i].mean_mag.x);
    EXPECT_EQ(back[i].mean_mag.z, epochs[i].mean_mag.z);
  }
  EXPECT_TRUE(report.notes.empty());
}

TEST(NetcdfTablesTest, TrackLatLonAreTheFramesReverse) {
  const LocalFrame frame(51.5, -0.25);
  Track track;
  track.method = "dcdr";
  for (int i = 0; i < 70000; ++i) track.points.push_back({1.7e9 + i, 0.5 * i, -0.25 * i, 2.0});
  const std::string path = TmpPath("track.nc");
  WriteNetcdf(path, TrackTable(track, frame, "dog-1"));
  const NetcdfReader nc(path);
  const std::vector<double> lat = ReadAll(nc, "lat"), lon = ReadAll(nc, "lon"), east = ReadAll(nc, "east_m");
  ASSERT_EQ(lat.size(), track.points.size());
  for (std::size_t i : {std::size_t{0}, std::size_t{65535}, std::size_t{65536}, std::size_t{69999}}) {
    double want_lat, want_lon;
    frame.Reverse(track.points[i].east_m, track.points[i].north_m, &want_lat, &want_lon);
    EXPECT_EQ(lat[i], want_lat) << i;
    EXPECT_EQ(lon[i], want_lon) << i;
    EXPECT_EQ(east[i], track.points[i].east_m) << i;
  }
  EXPECT_EQ(nc.TextAttribute("", "featureType"), "trajectory");
  EXPECT_EQ(nc.TextAttribute("lat", "units"), "degrees_north");
  // DCDR has no ellipse: its variables are there, all missing.
  EXPECT_TRUE(std::isnan(ReadAll(nc, "sigma_major_m")[0]));
  EXPECT_EQ(nc.TextAttribute("ellipse_azimuth_deg", "units"), "degree");
}

TEST(NetcdfTablesTest, TrackHoldsTheEllipseWhereTheMethodHasOne) {
  const LocalFrame frame(51.5, -0.25);
  Track track;
  track.method = "smoother";
  track.points = {{1.7e9, 0.0, 0.0, 5.0}, {1.7e9 + 2, 1.0, 0.0, 5.0}};
  track.ellipses = {{3.0f, 45.0f}, {}};
  const std::string path = TmpPath("ellipse.nc");
  WriteNetcdf(path, TrackTable(track, frame, "dog-1"));
  const NetcdfReader nc(path);
  EXPECT_EQ(ReadAll(nc, "sigma_major_m")[0], 4.0);  // sqrt(5² − 3²).
  EXPECT_EQ(ReadAll(nc, "sigma_minor_m")[0], 3.0);
  EXPECT_EQ(ReadAll(nc, "ellipse_azimuth_deg")[0], 45.0);
  EXPECT_TRUE(std::isnan(ReadAll(nc, "sigma_minor_m")[1]));
  EXPECT_EQ(nc.TextAttribute("sigma_major_m", "units"), "m");
}

}  // namespace
}  // namespace reckon
