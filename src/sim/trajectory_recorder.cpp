#include "formsim/sim/trajectory_recorder.hpp"

namespace formsim {

void TrajectoryRecorder::Record(const StepView& v) {
  run_.plant = v.plant.name();
  run_.t_s.push_back(v.t_s);
  run_.positions_ne_m.push_back(v.plant.positions_ne_m());
  // Against d = b + w, as RunStatistics.
  if (v.wind != nullptr) {
    run_.bias_errors_ne_mps.push_back(v.team.bias_estimates_ne_mps() - v.true_biases_ne_mps -
                                      v.wind_ne_mps);
  } else {
    run_.bias_errors_ne_mps.push_back(v.team.bias_estimates_ne_mps() - v.true_biases_ne_mps);
  }
  const TeamMatrix e = v.team.controller().EdgeErrors(v.plant.positions_ne_m());
  run_.edge_error_norms_m.push_back(e.rowwise().norm());
  last_step_ = v.step;
}

void TrajectoryRecorder::OnStep(const StepView& view) {
  if (view.step % every_ == 0) Record(view);
}

void TrajectoryRecorder::OnFinish(const StepView& last, const RunOutcome&) {
  if (last.step != last_step_) Record(last);
  run_.engage_time_s.clear();
  for (int i = 0; i < last.team.vehicle_count(); ++i) {
    run_.engage_time_s.push_back(last.team.engage_time_s(i));
  }
}

}  // namespace formsim
