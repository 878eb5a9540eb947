#include "formsim/app/track.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "formsim/plants/lagged_plant.hpp"

namespace formsim {
namespace {

// Every frame's positions lie in the run's box (the box is built from every step, frames are a
// subset of the steps; 1e-12 m covers the rounding of centre +- half size).
void ExpectFramesInBox(const KinematicTrack& track) {
  for (const TeamMatrix& p : track.frames_ne_m) {
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      for (int a = 0; a < 2; ++a) {
        EXPECT_LE(std::abs(p(i, a) - track.box.center_ne_m[a]), track.box.half_size_ne_m[a] + 1e-12);
      }
    }
  }
}

TEST(KinematicTrackTest, RecordsOneRowSetPerFrameAndTheRunsBox) {
  Scenario s = ReportScenario();
  s.duration_s = 20.0;
  const KinematicTrack track = RecordKinematicTrack(s, 0.5);
  // FrameSchedule: floor((D + dt/2) / interval) + 1 frames for a run of duration D.
  EXPECT_EQ(track.frames_ne_m.size(),
            static_cast<size_t>(std::floor((s.duration_s + 0.5 * s.dt_s) / 0.5)) + 1);
  EXPECT_EQ(track.frames_ne_m.front(), s.initial_positions_ne_m());
  ExpectFramesInBox(track);
}

TEST(KinematicTrackTest, AnyPlantGivesTheSameFrameTimes) {
  Scenario s = ReportScenario();
  s.duration_s = 10.0;
  const KinematicTrack kinematic = RecordKinematicTrack(s, 1.0);
  const KinematicTrack lagged =
      RecordTrack(s, std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), s.lagged), 1.0);
  ASSERT_EQ(lagged.frames_ne_m.size(), kinematic.frames_ne_m.size());
  EXPECT_EQ(lagged.frames_ne_m.front(), kinematic.frames_ne_m.front());  // both start at p0
  ExpectFramesInBox(lagged);
}

}  // namespace
}  // namespace formsim
