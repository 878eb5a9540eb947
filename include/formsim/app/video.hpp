#pragma once
/// @file
/// The video of a run: checks a VideoRequest against its scenario and builds the observer that
/// renders it (app/video_recorder.hpp), before anything is written.

#include <memory>
#include <string>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/run.hpp"
#include "formsim/app/track.hpp"
#include "formsim/app/video_recorder.hpp"

namespace formsim {

/// Frames a writer thread may hold before the simulation waits for it. Measured end to end
/// (report scenario, dynamic plant, 1280x720, 901 frames, loaded 2-core machine): 45.3 and 50.3 s
/// with this queue against 46.9 and 54.3 s writing to ffmpeg on the simulation thread.
inline constexpr int kVideoQueueFrames = 3;

/// The recorder for @p request on a run of @p scenario on the plant called @p plant_name, with the
/// airframe and palette of @p models (the run's, shared with its plant).
///
/// Before returning it checks what can be checked without running: the options' ranges, the
/// camera (top, chase or one of the scene's), that ffmpeg is on PATH (for --video), that the
/// output paths can be written, and that off-screen rendering starts. It also runs the scenario
/// on the kinematic plant once (tens of ms) to frame the top view around the whole run, and for
/// `--ghost kinematic` keeps its positions at the frame times.
/// @throws UsageError naming the option.
std::unique_ptr<VideoRecorder> PrepareVideo(const Scenario& scenario, const std::string& plant_name,
                                            const VideoRequest& request, ModelFiles& models);

/// The renderer's configuration PrepareVideo uses for @p request (camera, size, the top view
/// framed around the kinematic and, off the kinematic plant, the lagged run of the scenario),
/// without ghosts; @p track_out, when given, receives the kinematic run at the frame times. Also
/// used for single frames (the Python API's Simulation.render). @throws UsageError.
TeamRendererConfig VideoRendererConfig(const Scenario& scenario, const std::string& plant_name,
                                       const VideoRequest& request, ModelFiles& models,
                                       KinematicTrack* track_out = nullptr);

/// The checks of PrepareVideo that need neither a renderer nor the run: the options' ranges, ffmpeg
/// on PATH (for --video) and that the output paths can be written. `formsim compare` makes them
/// before its first run. @throws UsageError naming the option.
void CheckVideoRequest(const Scenario& scenario, const VideoRequest& request);

/// The simulated seconds per video second the request asks for (its default: duration / 30).
double VideoSpeed(const Scenario& scenario, const VideoRequest& request);

}  // namespace formsim
