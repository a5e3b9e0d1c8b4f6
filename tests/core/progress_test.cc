#include "core/progress.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace dvr::core {
namespace {

TEST(ProgressBar, SilentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  {
    ProgressBar bar("work", 10, ProgressBar::Mode::kAuto, f);
    EXPECT_FALSE(bar.enabled());
    for (int i = 0; i < 10; ++i) bar.advance();
  }
  EXPECT_EQ(std::ftell(f), 0L);
  std::fclose(f);
}

TEST(ProgressBar, LineShowsCountPercentRateAndEta) {
  ProgressBar bar("scenes", 4, ProgressBar::Mode::kNever);
  bar.advance(1);
  std::string line = bar.render_line();
  EXPECT_NE(line.find("scenes"), std::string::npos);
  EXPECT_NE(line.find("1/4"), std::string::npos) << line;
  EXPECT_NE(line.find("25.0%"), std::string::npos) << line;
  EXPECT_NE(line.find("/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA"), std::string::npos) << line;
}

TEST(ProgressBar, ForcedModeWritesToTheStream) {
  std::FILE* f = std::tmpfile();
  {
    ProgressBar bar("x", 2, ProgressBar::Mode::kAlways, f);
    bar.advance(2);
  }
  EXPECT_GT(std::ftell(f), 0L);
  std::fclose(f);
}

TEST(FormatDuration, PicksUnits) {
  EXPECT_EQ(format_duration(12.34), "12.3s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
}

}  // namespace
}  // namespace dvr::core
