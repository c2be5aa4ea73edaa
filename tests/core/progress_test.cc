// The progress line is for people at a terminal: piped or redirected output (CI, logs, other programs) gets none.
#include "core/progress.h"

#include <gtest/gtest.h>
#include <string>

namespace reckon {
namespace {

TEST(ProgressTest, SilentWhenStandardErrorIsNotATerminal) {
  testing::internal::CaptureStderr();  // Standard error becomes a file, as when piped.
  ASSERT_FALSE(Progress::Enabled());
  {
    Progress progress("reading", 3);
    progress.Advance("one");
    progress.Advance("two");
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressTest, ZeroTotalAndRepeatedFinishAreSafe) {
  // total = 0 hides the display; Advance and a second Finish must still be harmless.
  testing::internal::CaptureStderr();
  {
    Progress progress("nothing", 0);
    progress.Advance();
    progress.Finish();
    progress.Finish();  // Idempotent.
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace reckon
