// Run records: SHA-256 against known digests, and the written record's fields.
#include "core/io/run_record.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/test_support.h"

namespace reckon {
namespace {

const std::string kTmp = std::string(RECKON_TEST_TMP) + "/run_record_test";

TEST(RunRecordTest, Sha256MatchesPublishedDigests) {
  // FIPS 180-2 examples: "abc" and the empty message.
  EXPECT_EQ(Sha256OfFile(test::WriteTestFile(kTmp + "/abc", "abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256OfFile(test::WriteTestFile(kTmp + "/empty", "")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_TRUE(test::Contains(test::ErrorOf([] { Sha256OfFile(kTmp + "/none"); }), "/none"));
}

TEST(RunRecordTest, RecordCarriesVersionSeedOptionsAndInputChecksums) {
  RunRecord r;
  r.command = "compare";
  r.seed = 42;
  r.options = {{"fixes_per_hour", {12}}};
  r.inputs = {test::WriteTestFile(kTmp + "/in/abc", "abc")};
  const std::string path = kTmp + "/run.json";
  WriteRunRecord(r, path);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["command"], "compare");
  EXPECT_EQ(j["seed"], 42);
  EXPECT_EQ(j["options"]["fixes_per_hour"][0], 12);
  EXPECT_EQ(j["inputs"][0]["sha256"], "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(j.contains("reckon_version"));
  EXPECT_GE(j["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(FilesUnder(kTmp + "/in").size(), 1u);
}

}  // namespace
}  // namespace reckon
