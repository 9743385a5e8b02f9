#include "abt/support/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace {

using namespace abt::support;

TEST(SupportProgress, LineShowsRunsAndTimeLeft) {
  EXPECT_EQ(progress_line(0, 4, 0.0, 8), "[........]  0/4 runs  0.0 s elapsed");
  EXPECT_EQ(progress_line(1, 4, 2.0, 8), "[##......]  1/4 runs  2.0 s elapsed  about 6.0 s left");
  EXPECT_EQ(progress_line(4, 4, 8.0, 8), "[########]  4/4 runs  8.0 s elapsed");
  // More done than planned is shown as all done, not as an overflowing bar.
  EXPECT_EQ(progress_line(5, 4, 8.0, 8), "[########]  4/4 runs  8.0 s elapsed");
}

TEST(SupportProgress, ADisabledBarDrawsNothing) {
  std::ostringstream out;
  {
    ProgressBar bar(out, 3, false);
    bar.update(1);
    bar.update(3);
  }
  EXPECT_EQ(out.str(), "");
}

TEST(SupportProgress, AnEnabledBarRedrawsInPlaceAndErasesItself) {
  std::ostringstream out;
  {
    ProgressBar bar(out, 2, true);
    bar.update(2);
  }
  const std::string text = out.str();
  // Each drawing returns to the line's start and clears what a longer one left.
  EXPECT_EQ(text.rfind("\r[", 0), 0u) << text;
  EXPECT_NE(text.find("2/2 runs"), std::string::npos) << text;
  EXPECT_EQ(text.substr(text.size() - 4), "\r\033[K") << text;
}

}  // namespace
