#pragma once
/// @file
/// One run: the scenario's team (outer layer) in closed loop with a plant.

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formsim/core/bias_profile.hpp"
#include "formsim/core/position_sensor.hpp"
#include "formsim/core/team.hpp"
#include "formsim/core/wind.hpp"
#include "formsim/sim/plant.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

/// How a run ended.
enum class RunStatus { kCompleted, kInterrupted, kDiverged };
const char* ToString(RunStatus status);

/// What made a run diverge: at which step and instant, which vehicle (when one is to blame),
/// which quantity ("position", "velocity command", "bias estimate", "covariance", "saturation",
/// or the plant's own, e.g. "MuJoCo warning"), its value and the bound it broke (NaN when the
/// quantity has none, e.g. a MuJoCo warning).
struct Divergence {
  long step = 0;
  double t_s = 0.0;
  std::optional<int> vehicle;  ///< 0-based
  std::string quantity;
  double value = 0.0;
  double bound = 0.0;
};

/// The first bound of HealthBounds that vehicle @p vehicle breaks, checked in the order
/// position, velocity command, bias estimate, covariance (@p covariance_trace: the trace of its
/// filter's P, BiasFilter::covariance_trace()); nullopt when it breaks none. @p step and @p t_s
/// are copied into the result.
std::optional<Divergence> CheckVehicleHealth(int vehicle, long step, double t_s,
                                             const Vector2d& p_ne_m, const Vector2d& v_ref_ne_mps,
                                             const Vector2d& bias_estimate_ne_mps,
                                             double covariance_trace);

struct RunOutcome {
  RunStatus status = RunStatus::kCompleted;
  long steps = 0;             ///< plant steps taken
  double sim_time_s = 0.0;    ///< simulated time reached
  double wall_time_s = 0.0;   ///< wall-clock time of the simulation loop
  std::string message;        ///< why a run diverged or was interrupted
  std::optional<int> vehicle; ///< 0-based, the vehicle blamed for a divergence
  std::optional<Divergence> divergence;  ///< set when status is kDiverged
  /// Per vehicle, the time its command or plant was saturated (HealthBounds), s.
  std::vector<double> saturated_time_s;
};

/// Everything an observer may look at after one outer step (state at time t, commands that will
/// act over [t, t + dt]).
struct StepView {
  long step = 0;
  double t_s = 0.0;
  const Plant& plant;
  const FormationTeam& team;
  const TeamMatrix& measured_positions_ne_m;
  const TeamMatrix& true_biases_ne_mps;
  const TeamMatrix& v_ref_ne_mps;  ///< u_sent + b: what each actuator receives
  /// w(t_k): the air's velocity at each vehicle (N x 2, m/s), which the plant holds over
  /// [t, t + dt]; zeros without a wind block.
  const TeamMatrix& wind_ne_mps;
  /// The wind field sampled at t_k (its steady part, its axes); null without a wind block.
  const WindField* wind = nullptr;
};

/// Watches a run: recorders, statistics, renderers. Called from the simulation loop's thread.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void OnStep(const StepView& view) = 0;
  /// Once, after the last step (also after an interruption or divergence).
  virtual void OnFinish(const StepView& /*last*/, const RunOutcome& /*outcome*/) {}
};

/// Runs a scenario on a plant. The loop, for k = 0 .. K (K = step_count()):
///   true biases b(t_k); wind w(t_k); y = sensor(plant positions); u_sent = team.Command(k, t_k, y);
///   v_ref = u_sent + b; observers see step k; if k < K: team.Predict(dt),
///   plant.SetAirVelocities(w) (with a wind block only), plant.Step(v_ref, dt).
/// The wind is one series for the scenario (ResolveWind, sim/wind_params.hpp), sampled at the
/// outer steps whatever the plant, so the same seed gives the same gusts on every plant.
/// So observers see K + 1 instants, t = 0 .. duration, and the plant takes K steps.
///
/// Run() flies the whole loop. The same loop in pieces, for callers that step it themselves (the
/// Python API): Start() (step 0), Advance(n) (n plant steps, each followed by its observed step),
/// Finish() (OnFinish, the outcome). Run() is exactly Start(); Advance(all, stop); Finish().
class Simulation {
 public:
  /// @throws ScenarioError if the scenario is invalid; std::invalid_argument if the plant's team
  ///         size differs from the scenario's.
  Simulation(const Scenario& scenario, std::unique_ptr<Plant> plant);

  void AddObserver(StepObserver* observer) { observers_.push_back(observer); }

  /// Replaces the team's consensus command by @p law (FormationTeam::SetFormationLaw).
  void SetFormationLaw(FormationLaw law) { team_.SetFormationLaw(std::move(law)); }

  /// Runs to the end, until *stop becomes true (checked at every step boundary: kInterrupted), or
  /// until a vehicle breaks a bound of HealthBounds (a non-finite or runaway position, command,
  /// bias estimate or covariance; a saturation held too long), or the plant reports a fault such
  /// as a non-finite state or a MuJoCo warning (kDiverged, with RunOutcome::divergence). OnFinish sees the instant the run reached, RunOutcome::sim_time_s: after a
  /// plant fault that is the faulty state at t + dt.
  RunOutcome Run(const std::atomic<bool>* stop = nullptr);

  /// Resets the sensor, biases, team (and the wall clock) and takes step 0: observers see t = 0.
  void Start();
  /// Takes up to @p max_steps plant steps (each: Predict, plant step, the next observed step).
  /// Returns early when the run ends (the last step reached: kCompleted; a non-finite command or
  /// a plant fault: kDiverged) or when *stop is true at a step boundary; the latter leaves the run
  /// open (Interrupt() ends it). @returns the plant steps taken. Call after Start().
  long Advance(long max_steps, const std::atomic<bool>* stop = nullptr);
  /// Ends an open run at its current step as kInterrupted, with @p message (default
  /// "interrupted at t = ... s"). Does nothing once the run has ended.
  void Interrupt(const std::string& message = "");
  /// Observers' OnFinish at the instant the run reached; @returns the outcome. An open run
  /// (neither completed nor diverged) is first Interrupt()ed. Call once, after Start().
  RunOutcome Finish();

  /// True once the run has ended (completed, diverged or interrupted).
  bool ended() const { return ended_; }
  /// The step the run is at (observers have seen it), and its time k dt.
  long step() const { return k_; }
  double t_s() const { return static_cast<double>(k_) * scenario_.dt_s; }
  /// What observers saw at the current step (valid after Start()).
  StepView view() const {
    return StepView{k_,     t_s(),  *plant_,     team_, measured_, true_biases_,
                    v_ref_, wind_ ? wind_->air_velocity_ne_mps() : still_air_,
                    wind_ ? &*wind_ : nullptr};
  }
  const RunOutcome& outcome() const { return outcome_; }

  const Scenario& scenario() const { return scenario_; }
  const Plant& plant() const { return *plant_; }
  const FormationTeam& team() const { return team_; }
  /// The wind field (at the current step); null without a wind block.
  const WindField* wind() const { return wind_ ? &*wind_ : nullptr; }

 private:
  /// The first half of step k_: biases, measurement, command, observers, the health checks.
  void ObserveStep();
  /// Ends the run as diverged with @p d (its message too).
  void Diverge(Divergence d, std::string message);
  /// Saturation over the plant step just taken (to k_) counts; @returns the divergence (and its
  /// message) of the first vehicle saturated for longer than HealthBounds::kMaxSaturatedTime_s.
  std::optional<std::pair<Divergence, std::string>> CountSaturation(double dt_s);

  Scenario scenario_;
  std::unique_ptr<Plant> plant_;
  FormationTeam team_;
  PositionSensor sensor_;
  std::vector<BiasProcess> biases_;
  std::optional<WindField> wind_;  ///< with a wind block only
  TeamMatrix still_air_;           ///< N x 2 zeros: StepView::wind_ne_mps without one
  std::vector<StepObserver*> observers_;
  // The loop's state between Start() and Finish().
  long k_ = 0;
  bool ended_ = false;
  TeamMatrix true_biases_;
  TeamMatrix measured_;
  TeamMatrix v_ref_;
  RunOutcome outcome_;
  std::vector<long> saturated_steps_;         ///< per vehicle, steps saturated in all
  std::vector<long> saturated_streak_steps_;  ///< per vehicle, the saturation going on now
  bool any_streak_ = false;         ///< some saturated_streak_steps_ entry is not 0
  /// Some |v_ref_i| may exceed kSaturationSpeed_mps (the team's sum of squares does), for the
  /// next step.
  bool command_saturated_ = false;
  std::chrono::steady_clock::time_point start_time_{};
};

/// The scenario's team, ready to Reset().
FormationTeam MakeTeam(const Scenario& scenario);

}  // namespace formsim
