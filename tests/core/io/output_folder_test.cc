// OutputFolder, OutputLock and CheckOutputFilePath: a folder is replaced as a whole or not at all, a held lock
// stops a second owner, a killed run's temporaries are removed, and special files or inputs are never outputs.
#include "core/io/output_folder.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "core/io/input_file.h"
#include "core/io/output.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::ErrorOf;
using test::WriteTestFile;

std::string Fresh(const std::string& name) {
  const fs::path dir = fs::path(RECKON_TEST_TMP) / "output_folder_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TEST(OutputFolderTest, CommitReplacesThePreviousSetAsAWhole) {
  const std::string out = Fresh("replace") + "/out";
  WriteTestFile(out + "/run.json", "{}");
  WriteTestFile(out + "/tracks/old/track.csv", "stale");
  std::ostringstream log;
  {
    OutputFolder folder(out, {}, log);
    EXPECT_NE(folder.path(), out);
    WriteFileAtomically(folder.path() + "/run.json", "{\"new\": 1}");
    EXPECT_TRUE(fs::exists(out + "/tracks/old/track.csv"));  // Nothing of FINAL changes before Commit().
    folder.Commit();
  }
  EXPECT_TRUE(fs::exists(out + "/run.json"));
  EXPECT_FALSE(fs::exists(out + "/tracks"));
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_FALSE(Contains(entry.path().filename().string(), ".tmp.")) << entry.path();
  }
}

TEST(OutputFolderTest, WithoutCommitThePreviousSetStays) {
  const std::string out = Fresh("abandon") + "/out";
  WriteTestFile(out + "/run.json", "previous");
  std::ostringstream log;
  std::string staging;
  {
    OutputFolder folder(out, {}, log);
    staging = folder.path();
    WriteFileAtomically(staging + "/run.json", "half of a new set");
  }
  EXPECT_FALSE(fs::exists(staging));
  std::ifstream in(out + "/run.json");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "previous");
}

TEST(OutputFolderTest, ASecondOwnerIsRefusedWhileTheFirstHoldsTheLock) {
  const std::string out = Fresh("lock") + "/out";
  std::ostringstream log;
  OutputFolder first(out, {}, log);
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder second(out, {}, log); }), "another reckon run"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputLock lock(out); }), "another reckon run"));
}

TEST(OutputFolderTest, RefusesFoldersOfOtherFilesAndFoldersHoldingInputs) {
  const std::string dir = Fresh("refuse");
  WriteTestFile(dir + "/thesis/chapter1.tex", "years of work");
  std::ostringstream log;
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/thesis", {}, log); }), "did not write"));
  WriteTestFile(dir + "/study/d1/deployment.toml", "id = \"x\"");
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/study", {dir + "/study/d1/deployment.toml"}, log); }),
                       "an input of this run"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/study", {dir + "/study"}, log); }), "an input"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(".", {}, log); }), "a name of its own"));
  EXPECT_TRUE(fs::exists(dir + "/thesis/chapter1.tex"));
}

TEST(OutputFolderTest, AKilledRunsTemporariesAreRemovedAndListed) {
  const std::string dir = Fresh("killed");
  WriteTestFile(dir + "/out.tmp.999999/table1.md", "half");
  WriteTestFile(dir + "/out.csv.tmp.123", "another output's temporary: left alone");
  WriteTestFile(dir + "/outx.tmp.5", "another name: left alone");
  std::ostringstream log;
  OutputFolder folder(dir + "/out", {}, log);
  EXPECT_FALSE(fs::exists(dir + "/out.tmp.999999"));
  EXPECT_TRUE(Contains(log.str(), "removed " + dir + "/out.tmp.999999, left by a killed run"));
  EXPECT_TRUE(fs::exists(dir + "/outx.tmp.5"));
  EXPECT_TRUE(fs::exists(dir + "/out.csv.tmp.123"));  // out.csv's, under its own lock
}

TEST(OutputFolderTest, OldOutputsOfARunKilledBetweenItsRenamesAreRestored) {
  const std::string dir = Fresh("restore");
  WriteTestFile(dir + "/out.old.999999/run.json", "complete previous set");
  const std::vector<std::string> actions = CleanUpKilledRuns(dir + "/out");
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_TRUE(Contains(actions[0], "restored"));
  EXPECT_TRUE(fs::exists(dir + "/out/run.json"));
}

TEST(CheckOutputFilePathTest, RefusesSpecialFilesAndInputs) {
  const std::string dir = Fresh("special");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_symlink(dir + "/target", dir + "/link");
  EXPECT_TRUE(Contains(ErrorOf([&] { CheckOutputFilePath(dir + "/fifo"); }), "not a regular file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { CheckOutputFilePath(dir + "/link"); }), "not a regular file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { AtomicFile f(dir + "/link"); }), "not a regular file"));
  EXPECT_FALSE(fs::exists(dir + "/target"));
  const std::string input = WriteTestFile(dir + "/input.csv", "time,x\n");
  EXPECT_EQ(ErrorOf([&] { CheckOutputFilePath(input); }), "");  // Not read yet: an ordinary file.
  ::close(OpenInputFile(input));
  EXPECT_TRUE(Contains(ErrorOf([&] { CheckOutputFilePath(input); }), "an input of this run"));
  EXPECT_EQ(ErrorOf([&] { CheckOutputFilePath(dir + "/absent.csv"); }), "");
}

TEST(OpenInputFileTest, AFifoIsRefusedWithoutBlocking) {
  const std::string dir = Fresh("fifo-in");
  ASSERT_EQ(::mkfifo((dir + "/ff").c_str(), 0644), 0);
  EXPECT_TRUE(Contains(ErrorOf([&] { OpenInputFile(dir + "/ff"); }), "not a regular file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile("/dev/zero", 1024, "a description"); }), "not a regular file"));
  const std::string big = WriteTestFile(dir + "/big.toml", std::string(5000, '#'));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadInputFile(big, 1024, "a description"); }), "larger than 1 KiB"));
}

}  // namespace
}  // namespace reckon
