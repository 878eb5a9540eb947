#include "formsim/app/video.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <system_error>

#include "formsim/app/plant_factory.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/sim/wind_params.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

// A file @p path can be created: its folder exists and is writable, and it is not a folder.
void CheckWritableFile(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw UsageError(option + " " + path + ": is a folder");
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec)) {
    throw UsageError(option + " " + path + ": the folder " + parent.string() + " does not exist");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw UsageError(option + " " + path + ": the folder " + parent.string() + " is not writable");
  }
}

void CheckWritableFolder(const std::string& option, const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw UsageError(option + " " + dir + ": exists and is not a folder");
    if (::access(dir.c_str(), W_OK) != 0) throw UsageError(option + " " + dir + ": is not writable");
    return;
  }
  fs::path parent = fs::path(dir).lexically_normal().parent_path();
  while (!parent.empty() && !fs::exists(parent, ec)) parent = parent.parent_path();
  if (parent.empty()) parent = ".";
  if (::access(parent.c_str(), W_OK) != 0) {
    throw UsageError(option + " " + dir + ": cannot be created (" + parent.string() + " is not writable)");
  }
}

VideoEncoderOptions EncoderOptions(const VideoRequest& request) {
  VideoEncoderOptions video;
  video.output_path = request.video_path.value_or("");
  video.width = request.width;
  video.height = request.height;
  video.fps = request.fps;
  video.nice = request.encoder_nice;
  return video;
}

}  // namespace

double VideoSpeed(const Scenario& scenario, const VideoRequest& request) {
  return request.speed.value_or(scenario.duration_s / 30.0);
}

void CheckVideoRequest(const Scenario& scenario, const VideoRequest& request) {
  const double speed = VideoSpeed(scenario, request);
  if (!(std::isfinite(request.fps) && request.fps > 0.0 && request.fps <= 240.0)) {
    throw UsageError("--fps " + std::to_string(request.fps) + ": must be in (0, 240]");
  }
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw UsageError("--speed " + std::to_string(speed) + ": must be > 0 (simulated s per video s)");
  }
  const double interval_s = speed / request.fps;
  const long frames = FrameSchedule(interval_s, scenario.dt_s).FramesFor(scenario.duration_s);
  if (frames > 1'000'000) {
    throw UsageError("--speed/--fps: the run would make " + std::to_string(frames) +
                     " frames (at most 1000000)");
  }
  if (request.encoder_nice < 0 || request.encoder_nice > 19) {
    throw UsageError("--encoder-nice " + std::to_string(request.encoder_nice) +
                     ": must be in 0..19 (how much nicer than formsim ffmpeg runs)");
  }
  if (request.ghost && *request.ghost != "kinematic") {
    throw UsageError("--ghost " + *request.ghost + ": the only ghost is 'kinematic'");
  }
  if (request.video_path) {
    const VideoEncoderOptions video = EncoderOptions(request);
    try {
      video.Validate();
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--video: ") + e.what());
    }
    if (!FindExecutable(video.program)) {
      throw UsageError("--video: the ffmpeg program is not on PATH (install ffmpeg, or use --frames)");
    }
    CheckWritableFile("--video", *request.video_path);
  }
  if (request.frames_dir) CheckWritableFolder("--frames", *request.frames_dir);
  if (request.still_path) CheckWritableFile("--still", *request.still_path);
}

TeamRendererConfig VideoRendererConfig(const Scenario& scenario, const std::string& plant_name,
                                       const VideoRequest& request, ModelFiles& models,
                                       KinematicTrack* track_out) {
  const double interval_s = VideoSpeed(scenario, request) / request.fps;
  TeamRendererConfig config;
  try {
    config.airframe = models.airframe();  // read once a run: a dynamic plant has read them already
    config.mjcf = models.mjcf();
    config.palette = models.palette();
  } catch (const std::exception& e) {
    throw UsageError(std::string("video: ") + e.what());
  }
  const Graph graph = scenario.MakeGraph();
  config.initial_positions_ne_m = scenario.initial_positions_ne_m();
  config.edges = graph.edges();
  config.reference_positions_ne_m = scenario.edges.empty()
                                        ? TeamMatrix(TeamMatrix::Zero(graph.vehicle_count(), 2))
                                        : Formation(graph, scenario.displacements_ne_m).reference_positions_ne_m();
  config.nominal_altitude_m = scenario.dynamic.takeoff_altitude_m;
  config.duration_s = scenario.duration_s;
  config.camera = CameraChoice::Parse(request.camera);
  config.width = request.width;
  config.height = request.height;
  config.trail_window_s = std::max(0.25 * scenario.duration_s, 10.0 * interval_s);
  config.caption = scenario.name + "   " + plant_name + " plant";

  // Frame the top view around the whole run: the kinematic run's box, its final formation, and
  // the start, plus a margin for the airframes and a dynamic plant's overshoot.
  const KinematicTrack track = RecordKinematicTrack(ScenarioForPlant(scenario, "kinematic", models), interval_s);
  GroundBox box = track.box.United(GroundBox::Around(config.initial_positions_ne_m, 0.0));
  if (plant_name != "kinematic") {
    // Inertia lets a real team drift further before it engages: the lagged plant (as cheap as
    // the kinematic one, with the inner loop's time constant) shows about how far.
    const Scenario lagged = ScenarioForPlant(scenario, "lagged", models);
    box = box.United(RecordTrack(lagged, MakePlant(lagged, "lagged", models), interval_s).box);
  }
  const double size_m = 2.0 * box.half_size_ne_m.maxCoeff();
  box.half_size_ne_m.array() += std::max(1.0, 0.12 * size_m) + config.airframe.span_m();
  // Room above for the text overlay's rows (about a fifth of the view's height).
  box.center_ne_m.x() += 0.12 * box.half_size_ne_m.x();
  box.half_size_ne_m.x() *= 1.25;
  config.framing = box;

  // The air (docs/rendering.md): the steady wind's arrow is at most a fifth of the view's smaller
  // half size long (at |mean| + |A|, the most the steady wind reaches), a gust of two sigma is
  // about twice the airframe's span or a twentieth of the view, whichever is longer.
  if (scenario.wind) {
    const WindParams wind = ResolveWind(*scenario.wind, scenario.dynamic.takeoff_altitude_m);
    const double steady_max_mps = wind.mean_ne_mps.norm() + wind.sinusoid_amplitude_ne_mps.norm();
    const double sigma_mps = wind.gusts ? wind.gusts->sigma_mps : 0.0;
    const double half_m = box.half_size_ne_m.minCoeff();
    config.wind = true;
    config.wind_arrow_m_per_mps = 0.2 * half_m / std::max(steady_max_mps, 1e-3);
    config.gust_arrow_m_per_mps =
        std::max(2.0 * config.airframe.span_m(), 0.1 * half_m) / std::max(2.0 * sigma_mps, 1e-3);
  }

  if (track_out != nullptr) *track_out = track;
  return config;
}

std::unique_ptr<VideoRecorder> PrepareVideo(const Scenario& scenario, const std::string& plant_name,
                                            const VideoRequest& request, ModelFiles& models) {
  CheckVideoRequest(scenario, request);
  const double interval_s = VideoSpeed(scenario, request) / request.fps;
  std::vector<std::unique_ptr<FrameSink>> sinks;
  if (request.video_path) sinks.push_back(std::make_unique<VideoSink>(EncoderOptions(request)));
  if (request.frames_dir) sinks.push_back(std::make_unique<PngSequenceSink>(*request.frames_dir));
  if (request.still_path) sinks.push_back(std::make_unique<StillSink>(*request.still_path));

  KinematicTrack track;
  TeamRendererConfig config = VideoRendererConfig(scenario, plant_name, request, models, &track);

  std::vector<TeamMatrix> ghosts;
  if (request.ghost) {
    config.ghost_count = static_cast<int>(scenario.vehicles.size());
    config.ghost_label = "kinematic run";
    ghosts = track.frames_ne_m;
  }

  std::unique_ptr<TeamRenderer> renderer;
  try {
    renderer = std::make_unique<TeamRenderer>(config);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--camera " + request.camera + ": " + e.what());
  } catch (const RenderError& e) {
    throw UsageError(std::string("video: ") + e.what());
  }
  return std::make_unique<VideoRecorder>(std::move(renderer),
                                         std::make_unique<FramePipeline>(std::move(sinks), kVideoQueueFrames),
                                         FrameSchedule(interval_s, scenario.dt_s), std::move(ghosts));
}

}  // namespace formsim
