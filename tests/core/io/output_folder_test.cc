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

// A run record of command "test" whose outputs are `file` (none where empty), on one line.
std::string RecordListing(const std::string& file) {
  const std::string outputs = file.empty() ? "[]" : "[{\"file\": \"" + file + "\"}]";
  return "{\"reckon_version\": \"0\", \"command\": \"test\", \"results\": {\"outputs\": " + outputs + "}}";
}

TEST(OutputFolderTest, CommitReplacesThePreviousSetAsAWhole) {
  const std::string out = Fresh("replace") + "/out";
  WriteTestFile(out + "/run.json", RecordListing("tracks/old/track.csv"));
  WriteTestFile(out + "/tracks/old/track.csv", "stale");
  std::ostringstream log;
  {
    OutputFolder folder(out, "test", {}, log);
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
  const std::string previous = RecordListing("");
  WriteTestFile(out + "/run.json", previous);
  std::ostringstream log;
  std::string staging;
  {
    OutputFolder folder(out, "test", {}, log);
    staging = folder.path();
    WriteFileAtomically(staging + "/run.json", "half of a new set");
  }
  EXPECT_FALSE(fs::exists(staging));
  std::ifstream in(out + "/run.json");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, previous);
}

TEST(OutputFolderTest, ASecondOwnerIsRefusedWhileTheFirstHoldsTheLock) {
  const std::string out = Fresh("lock") + "/out";
  std::ostringstream log;
  OutputFolder first(out, "test", {}, log);
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder second(out, "test", {}, log); }), "another reckon run"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputLock lock(out); }), "another reckon run"));
}

TEST(OutputFolderTest, RefusesFoldersOfOtherFilesAndFoldersHoldingInputs) {
  const std::string dir = Fresh("refuse");
  WriteTestFile(dir + "/thesis/chapter1.tex", "years of work");
  std::ostringstream log;
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/thesis", "test", {}, log); }), "did not write"));
  WriteTestFile(dir + "/study/d1/deployment.toml", "id = \"x\"");
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/study", "test", {dir + "/study/d1/deployment.toml"}, log); }),
                       "an input of this run"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/study", "test", {dir + "/study"}, log); }), "an input"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(".", "test", {}, log); }), "a name of its own"));
  EXPECT_TRUE(fs::exists(dir + "/thesis/chapter1.tex"));
}

// A folder of an earlier run is replaced only when it holds that run's outputs alone, and the run was of the same
// command: a file of the user's beside them, another command's folder (a study `simulate` wrote) or a run.json that
// is not a record keeps the folder as it is.
TEST(OutputFolderTest, ReplacesOnlyAnEarlierRunsOwnOutputs) {
  const std::string dir = Fresh("earlier");
  std::ostringstream log;
  WriteTestFile(dir + "/a/run.json", RecordListing("track.csv"));
  WriteTestFile(dir + "/a/track.csv", "the earlier run's");
  EXPECT_EQ(WhyFolderIsNotReplaceable(dir + "/a", "test"), "");
  WriteTestFile(dir + "/a/notes/thesis.docx", "the user's");
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/a", "test", {}, log); }),
                       "holds notes/thesis.docx, which its run.json does not list"));
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/a", "run", {}, log); }),
                       "holds a run.json that records a `reckon test`"));
  WriteTestFile(dir + "/b/run.json", "{}");
  WriteTestFile(dir + "/b/track.csv", "x");
  EXPECT_TRUE(Contains(ErrorOf([&] { OutputFolder f(dir + "/b", "test", {}, log); }), "not a reckon run record"));
  // A record that lists no outputs (written before records listed them) replaces nothing but itself.
  WriteTestFile(dir + "/c/run.json", "{\"reckon_version\": \"0\", \"command\": \"test\", \"results\": {}}");
  EXPECT_EQ(WhyFolderIsNotReplaceable(dir + "/c", "test"), "");
  WriteTestFile(dir + "/c/track.csv", "x");
  EXPECT_TRUE(Contains(WhyFolderIsNotReplaceable(dir + "/c", "test"), "holds track.csv"));
  EXPECT_TRUE(fs::exists(dir + "/a/notes/thesis.docx"));
  EXPECT_TRUE(fs::exists(dir + "/b/track.csv"));
}

TEST(OutputFolderTest, AKilledRunsTemporariesAreRemovedAndListed) {
  const std::string dir = Fresh("killed");
  WriteTestFile(dir + "/out.tmp.999999/table1.md", "half");
  WriteTestFile(dir + "/out.csv.tmp.123", "another output's temporary: left alone");
  WriteTestFile(dir + "/outx.tmp.5", "another name: left alone");
  std::ostringstream log;
  OutputFolder folder(dir + "/out", "test", {}, log);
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
