#include "formsim/app/video_recorder.hpp"

#include <gtest/gtest.h>

namespace formsim {
namespace {

TEST(FrameScheduleTest, FramesFallOnTheNearestStep) {
  FrameSchedule s(0.1, 0.01);
  EXPECT_EQ(s.FramesFor(4.0), 41);
  long frames = 0;
  for (long k = 0; k <= 400; ++k) frames += s.Due(0.01 * static_cast<double>(k));
  EXPECT_EQ(frames, 41);
  // Frames closer than a step: several fall on one step.
  FrameSchedule dense(0.004, 0.01);
  EXPECT_EQ(dense.Due(0.0), 2);   // t = 0 and 0.004
  EXPECT_EQ(dense.Due(0.01), 2);  // 0.008 and 0.012 (<= 0.015)
}

}  // namespace
}  // namespace formsim
