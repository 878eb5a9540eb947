#include "formsim/app/video_recorder.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace formsim {

FrameSchedule::FrameSchedule(double interval_s, double dt_s) : interval_s_(interval_s), half_dt_s_(0.5 * dt_s) {
  if (!(std::isfinite(interval_s) && interval_s > 0.0)) throw std::invalid_argument("frame interval: must be > 0");
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) throw std::invalid_argument("dt_s: must be > 0");
}

int FrameSchedule::Due(double t_s) {
  int due = 0;
  while (static_cast<double>(next_) * interval_s_ <= t_s + half_dt_s_) {
    ++next_;
    ++due;
  }
  return due;
}

long FrameSchedule::FramesFor(double duration_s) const {
  return static_cast<long>(std::floor((duration_s + half_dt_s_) / interval_s_)) + 1;
}

VehiclePhase PhaseOf(const StepView& view, int i) {
  if (view.team.engaged(i)) return VehiclePhase::kInFormation;
  return view.t_s < view.team.params().engagement.min_time_s ? VehiclePhase::kTakeOff
                                                             : VehiclePhase::kEstimating;
}

void FillTeamFrame(const StepView& view, const TeamRendererConfig& config,
                   SeparationTracker& contact_sweep, TeamFrame& frame) {
  const int n = view.plant.vehicle_count();
  frame.t_s = view.t_s;
  if (std::optional<std::vector<VehiclePose>> poses = view.plant.poses_W()) {
    frame.poses_W = std::move(*poses);
  } else {
    frame.poses_W = LevelPoses(view.plant.positions_ne_m(), config.nominal_altitude_m);
  }
  frame.bias_estimates_ne_mps = view.team.bias_estimates_ne_mps();
  frame.true_biases_ne_mps = view.true_biases_ne_mps;
  frame.edge_errors_ne_m = view.team.edge_errors_ne_m();
  frame.phases.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) frame.phases[static_cast<size_t>(i)] = PhaseOf(view, i);
  frame.links_down.clear();
  if (const auto& net = view.team.network()) {
    frame.links_down.resize(static_cast<size_t>(net->graph().edge_count()));
    for (int j = 0; j < net->graph().edge_count(); ++j) frame.links_down[static_cast<size_t>(j)] = !net->link_up(j);
  }
  frame.safety_active.clear();
  if (const SafetyFilter* f = view.team.safety_filter()) frame.safety_active = f->active();
  if (config.wind) {
    frame.wind_ne_mps = view.wind_ne_mps;
    frame.steady_wind_ne_mps = view.wind != nullptr ? view.wind->steady_ne_mps() : Vector2d::Zero();
  }
  frame.contacts.clear();
  if (n >= 2) contact_sweep.Sweep(view.plant.positions_ne_m(), config.airframe.span_m(), frame.contacts);
}

VideoRecorder::VideoRecorder(std::unique_ptr<TeamRenderer> renderer, std::unique_ptr<FramePipeline> pipeline,
                             FrameSchedule schedule, std::vector<TeamMatrix> ghosts)
    : renderer_(std::move(renderer)),
      pipeline_(std::move(pipeline)),
      schedule_(schedule),
      ghosts_(std::move(ghosts)),
      nominal_altitude_m_(renderer_->config().nominal_altitude_m) {}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::RenderAndPush(const StepView& view, int copies) {
  if (render_error_) return;
  const auto start = std::chrono::steady_clock::now();
  FillTeamFrame(view, renderer_->config(), contact_sweep_, frame_);
  frame_.ghost_poses_W.clear();
  if (!ghosts_.empty()) {
    const size_t j = std::min(static_cast<size_t>(std::max(0L, schedule_.next_frame() - 1)), ghosts_.size() - 1);
    frame_.ghost_poses_W = LevelPoses(ghosts_[j], nominal_altitude_m_);
  }
  try {
    RgbImage image = pipeline_->TakeBuffer();
    renderer_->Render(frame_, image);
    pipeline_->Push(std::move(image), copies);
    last_rendered_t_s_ = view.t_s;
  } catch (const std::exception& e) {
    // The run goes on and keeps its other outputs; the video stops here.
    render_error_ = std::string("rendering failed at t = ") + std::to_string(view.t_s) + " s: " + e.what();
  }
  render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void VideoRecorder::OnStep(const StepView& view) {
  if (const int due = schedule_.Due(view.t_s); due > 0) RenderAndPush(view, due);
}

void VideoRecorder::OnFinish(const StepView& last, const RunOutcome& outcome) {
  // A run that ended early shows how: its last state closes the video.
  if (outcome.status != RunStatus::kCompleted && last.t_s > last_rendered_t_s_ + 1e-9) {
    RenderAndPush(last, 1);
  }
  pipeline_->Finish();
}

std::vector<std::string> VideoRecorder::errors() const {
  std::vector<std::string> all;
  if (render_error_) all.push_back(*render_error_);
  for (const std::string& e : pipeline_->errors()) all.push_back(e);
  return all;
}

}  // namespace formsim
