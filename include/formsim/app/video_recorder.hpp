#pragma once
/// @file
/// The observer that turns a run into frames: every `interval_s = speed / fps` simulated seconds
/// it builds a TeamFrame from the step (poses from Plant::poses_W(), or planar positions at the
/// nominal altitude, level), renders it and pushes it to a FramePipeline.
///
/// Frame j shows simulated time t_j = j interval_s; it is rendered at the first step with
/// t >= t_j - dt/2 (the nearest step), so a run of duration D gives floor((D + dt/2) / interval) + 1
/// frames. When a run ends early (interrupted, diverged) its last state is added as a final
/// frame if it is newer than the last one.
///
/// This is where a simulation's steps become the plain TeamFrames the renderer draws
/// (render/team_renderer.hpp); the renderer knows no simulation.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/render/frame_sinks.hpp"
#include "formsim/render/team_renderer.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// Which frames fall on which steps.
class FrameSchedule {
 public:
  /// @throws std::invalid_argument unless interval_s and dt_s are > 0.
  FrameSchedule(double interval_s, double dt_s);
  /// How many frames are due at a step at time @p t_s (0 or more), advancing past them.
  int Due(double t_s);
  long next_frame() const { return next_; }
  double interval_s() const { return interval_s_; }
  /// Frames of a run that completes at @p duration_s.
  long FramesFor(double duration_s) const;

 private:
  double interval_s_;
  double half_dt_s_;
  long next_ = 0;
};

/// The phase of vehicle @p i at a step (take-off, estimating, in formation).
VehiclePhase PhaseOf(const StepView& view, int i);

/// The frame the renderer draws for a step (everything but the ghosts, which stay as they were):
/// poses (Plant::poses_W(), or level at config.nominal_altitude_m), estimates, true biases, edge
/// errors, phases, the pairs below the airframe's span (found by @p contact_sweep) and, with
/// config.wind, the air's velocity at each vehicle and the steady wind (StepView::wind).
void FillTeamFrame(const StepView& view, const TeamRendererConfig& config,
                   SeparationTracker& contact_sweep, TeamFrame& frame);

class VideoRecorder final : public StepObserver {
 public:
  /// @param ghosts positions for the renderer's ghosts, one N x 2 per frame of @p schedule (the
  ///        last one stands for any later frame; empty: none). The caller flies the ghost run
  ///        (app/track.hpp); the recorder only draws it.
  VideoRecorder(std::unique_ptr<TeamRenderer> renderer, std::unique_ptr<FramePipeline> pipeline,
                FrameSchedule schedule, std::vector<TeamMatrix> ghosts);
  ~VideoRecorder() override;

  void OnStep(const StepView& view) override;
  /// Adds the final frame if due, then finishes the pipeline (the MP4 is closed and renamed).
  void OnFinish(const StepView& last, const RunOutcome& outcome) override;

  /// Problems (rendering, writing); empty if all outputs were written.
  std::vector<std::string> errors() const;
  long frames() const { return pipeline_->frames_pushed(); }
  double render_s() const { return render_s_; }
  double blocked_s() const { return pipeline_->blocked_s(); }

 private:
  void RenderAndPush(const StepView& view, int copies);

  std::unique_ptr<TeamRenderer> renderer_;
  std::unique_ptr<FramePipeline> pipeline_;
  FrameSchedule schedule_;
  std::vector<TeamMatrix> ghosts_;
  double nominal_altitude_m_;
  double last_rendered_t_s_ = -1.0;
  std::optional<std::string> render_error_;
  double render_s_ = 0.0;
  TeamFrame frame_;
  SeparationTracker contact_sweep_;  ///< finds the pairs below the span for TeamFrame::contacts
};

}  // namespace formsim
