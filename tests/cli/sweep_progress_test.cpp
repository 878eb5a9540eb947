// The sweep's progress bar: what it draws for a given count, and that it clears its line.
#include "formsim/cli/sweep_progress.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace formsim {
namespace {

TEST(SweepProgressBarTest, DrawsTheCountsAndClearsItsLine) {
  std::ostringstream err;
  SweepProgressBar bar(err);
  bar.OnStart(10);
  bar.OnRunDone(3, 1, 10);  // the first draw is never held back
  // 30 columns, 3/10 of them filled; the ETA's digits depend on the clock and are not compared.
  const std::string first = "\rformsim sweep: [" + std::string(9, '#') + std::string(21, '.') +
                            "] 3/10 done, 1 failed, ETA ";
  ASSERT_EQ(err.str().rfind(first, 0), 0u) << err.str();
  err.str("");
  bar.OnRunDone(10, 2, 10);  // the last run is always drawn; nothing is left, so the ETA is 0 s
  EXPECT_EQ(err.str(), "\rformsim sweep: [" + std::string(30, '#') + "] 10/10 done, 2 failed, ETA 0 s");
  err.str("");
  bar.OnFinish();
  EXPECT_EQ(err.str(), "\r\033[K");
}

}  // namespace
}  // namespace formsim
