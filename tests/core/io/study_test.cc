// Study loading: a manifest, a folder of deployments, a single deployment, and the errors of each.
#include "core/io/study.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;
using test::WriteTestFile;

const std::string kStudyTmp = std::string(RECKON_TEST_TMP) + "/study_test";

TEST(StudyTest, ManifestListsDeploymentsWithTheirIndividualAndTrial) {
  WriteTestFile(kStudyTmp + "/m/a/deployment.toml", "id = \"a\"\n");
  WriteTestFile(kStudyTmp + "/m/b.toml", "id = \"b\"\n");
  const std::string manifest = WriteTestFile(kStudyTmp + "/m/study.toml",
                                             "name = \"dogs\"\n[[deployment]]\npath = \"a/deployment.toml\"\n"
                                             "individual = \"d1\"\ntrial = \"t1\"\n[[deployment]]\npath = \"b.toml\"\n");
  for (const std::string& given : {manifest, kStudyTmp + "/m"}) {  // The file, or the folder that holds study.toml.
    const Study s = LoadStudy(given);
    EXPECT_EQ(s.name, "dogs");
    ASSERT_EQ(s.entries.size(), 2u);
    EXPECT_EQ(s.entries[0].individual, "d1");
    EXPECT_EQ(s.entries[0].trial, "t1");
    EXPECT_TRUE(std::filesystem::exists(s.entries[0].path));
    EXPECT_EQ(s.entries[1].individual, "");
  }
}

TEST(StudyTest, FolderOfDeploymentsAndSingleDeployments) {
  WriteTestFile(kStudyTmp + "/f/z.toml", "id = \"z\"\n");
  WriteTestFile(kStudyTmp + "/f/y/deployment.toml", "id = \"y\"\n");
  WriteTestFile(kStudyTmp + "/f/x/Accelerometer.csv", "\"Time (s)\",\"X (m/s^2)\"\n");
  const Study folder = LoadStudy(kStudyTmp + "/f");
  ASSERT_EQ(folder.entries.size(), 3u);  // Sorted by path: x (phyphox), y/deployment.toml, z.toml.
  EXPECT_TRUE(Contains(folder.entries[0].path, "/f/x"));
  EXPECT_TRUE(Contains(folder.entries[1].path, "y/deployment.toml"));
  EXPECT_TRUE(Contains(folder.entries[2].path, "z.toml"));
  EXPECT_EQ(LoadStudy(kStudyTmp + "/f/z.toml").entries.size(), 1u);
  EXPECT_EQ(LoadStudy(kStudyTmp + "/f/x").entries.size(), 1u);
  EXPECT_TRUE(IsPhyphoxFolder(kStudyTmp + "/f/x"));
}

TEST(StudyTest, BadStudiesAreErrorsNamingThePath) {
  EXPECT_TRUE(Contains(ErrorOf([] { LoadStudy(kStudyTmp + "/nothing"); }), "/nothing"));
  std::filesystem::create_directories(kStudyTmp + "/empty");
  EXPECT_TRUE(Contains(ErrorOf([] { LoadStudy(kStudyTmp + "/empty"); }), "no deployments found"));
  // A listed deployment that is gone is that deployment's problem, with the manifest's line, not the study's.
  const std::string missing = WriteTestFile(kStudyTmp + "/bad/study.toml", "[[deployment]]\npath = \"gone.toml\"\n");
  const Study with_gone = LoadStudy(missing);
  ASSERT_EQ(with_gone.entries.size(), 1u);
  EXPECT_TRUE(Contains(with_gone.entries[0].problem, "study.toml:2")) << with_gone.entries[0].problem;
  EXPECT_TRUE(Contains(with_gone.entries[0].problem, "does not exist"));
  const std::string no_path = WriteTestFile(kStudyTmp + "/bad2/study.toml", "[[deployment]]\ntrial = \"t\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadStudy(no_path); }), "without `path`"));
  const std::string broken = WriteTestFile(kStudyTmp + "/bad3/study.toml", "[[deployment]\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadStudy(broken); }), "study.toml:1"));
}

}  // namespace
}  // namespace reckon
