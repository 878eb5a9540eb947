#pragma once
/// @file
/// A scenario flown on a cheap plant (kinematic, lagged) and sampled at a video's frame times:
/// the positions the renderer draws as ghosts and the box the top view is framed around. The
/// VideoRecorder (app/video_recorder.hpp) hands them to the renderer as plain data.

#include <memory>
#include <vector>

#include "formsim/core/types.hpp"
#include "formsim/render/cameras.hpp"
#include "formsim/sim/plant.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

/// A run sampled at the frame times: positions for ghost vehicles, and the box every vehicle
/// stays in (for the top view's framing).
struct KinematicTrack {
  std::vector<TeamMatrix> frames_ne_m;  ///< one N x 2 per frame (FrameSchedule's frames)
  GroundBox box;                        ///< all positions of the run (no margin)
};

/// Runs @p scenario on a KinematicPlant (a few tens of ms for the report's scenario), sampled
/// every @p interval_s simulated seconds.
KinematicTrack RecordKinematicTrack(const Scenario& scenario, double interval_s);

/// The same for any (cheap) plant, e.g. the lagged one, whose box approximates a dynamic run's.
KinematicTrack RecordTrack(const Scenario& scenario, std::unique_ptr<Plant> plant, double interval_s);

}  // namespace formsim
