#include "formsim/app/track.hpp"

#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/app/video_recorder.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {
namespace {

class TrackObserver final : public StepObserver {
 public:
  TrackObserver(double interval_s, double dt_s) : schedule_(interval_s, dt_s) {}
  void OnStep(const StepView& view) override {
    const TeamMatrix& p = view.plant.positions_ne_m();
    const Vector2d lo = p.colwise().minCoeff().transpose();
    const Vector2d hi = p.colwise().maxCoeff().transpose();
    lo_ = seen_ ? lo_.cwiseMin(lo) : lo;
    hi_ = seen_ ? hi_.cwiseMax(hi) : hi;
    seen_ = true;
    for (int k = schedule_.Due(view.t_s); k > 0; --k) track.frames_ne_m.push_back(p);
  }
  void OnFinish(const StepView&, const RunOutcome&) override {
    track.box.center_ne_m = 0.5 * (lo_ + hi_);
    track.box.half_size_ne_m = 0.5 * (hi_ - lo_);
  }
  KinematicTrack track;

 private:
  FrameSchedule schedule_;
  Vector2d lo_ = Vector2d::Zero(), hi_ = Vector2d::Zero();
  bool seen_ = false;
};

}  // namespace

KinematicTrack RecordKinematicTrack(const Scenario& scenario, double interval_s) {
  return RecordTrack(scenario, std::make_unique<KinematicPlant>(scenario.initial_positions_ne_m()), interval_s);
}

KinematicTrack RecordTrack(const Scenario& scenario, std::unique_ptr<Plant> plant, double interval_s) {
  Simulation simulation(scenario, std::move(plant));
  TrackObserver observer(interval_s, scenario.dt_s);
  simulation.AddObserver(&observer);
  simulation.Run();
  return observer.track;
}

}  // namespace formsim
