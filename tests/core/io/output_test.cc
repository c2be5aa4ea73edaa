// AtomicFile and CsvWriter: committed files appear whole, abandoned ones leave nothing, errors name the path, and
// fixed-decimal formatting agrees with the C library's printf.
#include "core/io/output.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/error.h"

namespace reckon {
namespace {

std::string OutputTmpPath(const std::string& name) {
  const std::string dir = std::string(RECKON_TEST_TMP) + "/output_test";
  ::mkdir(dir.c_str(), 0755);
  return dir + "/" + name;
}

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFileTest, CommitWritesTheWholeFileUnderItsName) {
  const std::string path = OutputTmpPath("commit.txt");
  std::remove(path.c_str());
  {
    AtomicFile file(path);
    file.Write("hello ");
    EXPECT_FALSE(Exists(path)) << "the final name must not appear before Commit()";
    EXPECT_TRUE(Exists(file.temp_path()));
    file.Write("world\n");
    file.Commit();
    EXPECT_FALSE(Exists(file.temp_path()));
  }
  EXPECT_EQ(Slurp(path), "hello world\n");
}

TEST(AtomicFileTest, AbandonedWriteLeavesNoFile) {
  const std::string path = OutputTmpPath("abandoned.txt");
  std::remove(path.c_str());
  std::string temp;
  try {
    AtomicFile file(path);
    temp = file.temp_path();
    file.Write("half a file");
    throw std::runtime_error("stage failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(Exists(path));
  EXPECT_FALSE(Exists(temp));
}

TEST(AtomicFileTest, AbandonedRewriteKeepsTheOldFile) {
  const std::string path = OutputTmpPath("keep.txt");
  WriteFileAtomically(path, "old\n");
  { AtomicFile file(path); file.Write("new but unfinished"); }
  EXPECT_EQ(Slurp(path), "old\n");
}

TEST(AtomicFileTest, UnwritableDirectoryIsAnInputErrorNamingThePath) {
  const std::string path = OutputTmpPath("no_such_dir/out.csv");
  try {
    AtomicFile file(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

TEST(FormatFixedTest, AgreesWithPrintf) {
  // Oracle: the C library's correctly rounded %.*f. Random values are never exact ties, where the two roundings
  // could legitimately differ.
  std::mt19937_64 engine(7);
  char ours[kMaxFixedChars];
  char theirs[512];
  for (int i = 0; i < 20000; ++i) {
    const int decimals = static_cast<int>(engine() % 10);
    const double magnitude = std::pow(10.0, static_cast<double>(engine() % 12) - 4.0);
    const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53 * 2.0 - 1.0;
    const double v = u * magnitude;
    const std::size_t n = FormatFixed(v, decimals, ours);
    std::snprintf(theirs, sizeof(theirs), "%.*f", decimals, v);
    std::string expected(theirs);
    if (expected.find_first_not_of("-0.") == std::string::npos && expected[0] == '-') expected.erase(0, 1);
    ASSERT_EQ(std::string(ours, n), expected) << "value " << v << " decimals " << decimals;
  }
}

TEST(FormatFixedTest, EveryDigitCountAndTiesHalfAwayFromZero) {
  // Oracle: printf again, at each power of ten and its neighbours (where the digit count changes) for every
  // decimal count whose scaled value stays on the integer path; none of these is a tie.
  char ours[kMaxFixedChars];
  char theirs[512];
  for (int decimals = 0; decimals <= 9; ++decimals) {
    for (int k = -decimals; k + decimals <= 15; ++k) {
      const double power = std::pow(10.0, k);
      for (const double v : {power, std::nextafter(power, 0.0), std::nextafter(power, 2.0 * power), 0.999 * power,
                             -power, -0.999 * power}) {
        std::snprintf(theirs, sizeof(theirs), "%.*f", decimals, v);
        std::string expected(theirs);
        if (expected.find_first_not_of("-0.") == std::string::npos && expected[0] == '-') expected.erase(0, 1);
        ASSERT_EQ(std::string(ours, FormatFixed(v, decimals, ours)), expected)
            << "value " << v << " decimals " << decimals;
      }
    }
  }
  // Exact ties (binary fractions) go away from zero, where printf rounds them to even.
  EXPECT_EQ(std::string(ours, FormatFixed(0.125, 2, ours)), "0.13");
  EXPECT_EQ(std::string(ours, FormatFixed(-0.125, 2, ours)), "-0.13");
  EXPECT_EQ(std::string(ours, FormatFixed(2.5, 0, ours)), "3");
  EXPECT_EQ(std::string(ours, FormatFixed(-2.5, 0, ours)), "-3");
  EXPECT_EQ(std::string(ours, FormatFixed(0.5, 0, ours)), "1");
  EXPECT_EQ(std::string(ours, FormatFixed(1700038800.0, 3, ours)), "1700038800.000");
  EXPECT_EQ(std::string(ours, FormatFixed(8.5e15, 0, ours)), "8500000000000000");
}

TEST(FormatFixedTest, HugeValuesUseTheGeneralPathAndNanIsEmpty) {
  char ours[kMaxFixedChars];
  char theirs[512];
  const double big = 1.5e300;
  std::snprintf(theirs, sizeof(theirs), "%.3f", big);
  EXPECT_EQ(std::string(ours, FormatFixed(big, 3, ours)), theirs);
  EXPECT_EQ(FormatFixed(std::nan(""), 3, ours), 0u);
  EXPECT_EQ(std::string(ours, FormatFixed(-0.0, 2, ours)), "0.00");
  EXPECT_EQ(std::string(ours, FormatFixed(-0.004, 2, ours)), "0.00");
}

TEST(FormatFixedTest, FixedTextIsThePrintfDegreesOfTheExports) {
  // The exports' coordinates (GeoJSON, GPX, KML, Movebank, the netCDF origin) were printf's %.8f; FixedText must
  // give the same characters over the whole range of latitudes and longitudes.
  std::mt19937_64 engine(11);
  char theirs[64];
  for (int i = 0; i < 20000; ++i) {
    const double v = (static_cast<double>(engine() >> 11) * 0x1.0p-53 * 2.0 - 1.0) * 180.0;
    std::snprintf(theirs, sizeof(theirs), "%.8f", v);
    ASSERT_EQ(FixedText(v, 8), theirs) << "value " << v;
  }
  EXPECT_EQ(FixedText(std::nan(""), 8), "");
  EXPECT_EQ(FixedText(12.3456, 3), "12.346");
}

TEST(CsvWriterTest, RowsSurviveManyBufferFlushes) {
  const std::string path = OutputTmpPath("rows.csv");
  const int kRows = 5000;
  {
    AtomicFile file(path);
    CsvWriter csv(&file, 1024);  // tiny buffer: many flushes
    csv.Comment("test file");
    csv.Header({"time", "x", "gait"});
    for (int i = 0; i < kRows; ++i) csv.Fixed(1700000000.0 + i * 0.02, 2).Fixed(-i * 0.5, 1).Text("walk").EndRow();
    csv.Flush();
    EXPECT_EQ(csv.rows(), static_cast<std::uint64_t>(kRows));
    file.Commit();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# test file");
  std::getline(in, line);
  EXPECT_EQ(line, "time,x,gait");
  int n = 0;
  while (std::getline(in, line)) {
    char expected[128];
    std::snprintf(expected, sizeof(expected), "%.2f,%.1f,walk", 1700000000.0 + n * 0.02, -n * 0.5);
    std::string e(expected);
    if (n == 0) e = "1700000000.00,0.0,walk";  // printf writes -0.0 for -0*0.5; CsvWriter drops the sign of zero
    ASSERT_EQ(line, e) << "row " << n;
    ++n;
  }
  EXPECT_EQ(n, kRows);
}

// The parallel writer's oracle is the plain loop: for row counts below, at and across the block (32,768 rows) and
// batch (2 blocks per thread, one batch written while the next is formatted) boundaries, 1 to 3 threads must give
// the loop's bytes, and rows of very different lengths (a long text field now and then, which takes the writer's
// unbuffered path) must stay in order.
TEST(CsvWriterTest, RowsFormattedInParallelAreTheBytesOfOneLoop) {
  auto row = [](std::size_t i, CsvWriter& csv) {
    csv.Int(static_cast<std::int64_t>(i)).Fixed(std::sin(0.001 * static_cast<double>(i)) * 1e4, 6);
    if (i % 50000 == 7) csv.Text(std::string(70000, 'x'));  // Longer than a block writer's 64 KiB buffer.
    csv.EndRow();
  };
  for (std::size_t n : {std::size_t{0}, std::size_t{65535}, std::size_t{65536}, std::size_t{4 * 32768 + 1},
                        std::size_t{8 * 32768 + 5}, std::size_t{12 * 32768 + 17}}) {
    const std::string loop_path = OutputTmpPath("loop.csv");
    {
      AtomicFile file(loop_path);
      CsvWriter csv(&file);
      csv.Header({"i", "x"});
      for (std::size_t i = 0; i < n; ++i) row(i, csv);
      csv.Flush();
      file.Commit();
    }
    const std::string expected = Slurp(loop_path);
    for (unsigned threads : {1u, 2u, 3u}) {
      const std::string path = OutputTmpPath("parallel.csv");
      {
        AtomicFile file(path);
        CsvWriter csv(&file);
        csv.Header({"i", "x"});
        WriteRowsInParallel(&csv, &file, n, threads, row);
        file.Commit();
      }
      const std::string got = Slurp(path);
      ASSERT_EQ(got.size(), expected.size()) << n << " rows, " << threads << " threads";
      EXPECT_TRUE(got == expected) << n << " rows, " << threads << " threads";
    }
  }
}

// A row that throws while the batch before it is still being written: the error reaches the caller once that write
// has ended (no thread is left writing into a freed block), and the abandoned file leaves nothing behind.
TEST(CsvWriterTest, ARowThatThrowsWhileABatchIsWrittenLeavesNoFile) {
  constexpr std::size_t kThrowAt = 5 * 32768 + 3;  // In the second batch of 2 threads (blocks 4–7).
  auto row = [](std::size_t i, CsvWriter& csv) {
    if (i == kThrowAt) throw InputError("row " + std::to_string(i) + " cannot be written");
    csv.Int(static_cast<std::int64_t>(i)).EndRow();
  };
  const std::string path = OutputTmpPath("throws.csv");
  std::filesystem::remove(path);
  try {
    AtomicFile file(path);
    CsvWriter csv(&file);
    csv.Header({"i"});
    WriteRowsInParallel(&csv, &file, 10 * 32768, 2, row);
    file.Commit();
    ADD_FAILURE() << "the row's error was lost";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 163843 cannot be written"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace reckon
