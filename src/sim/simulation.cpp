#include "formsim/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>


namespace formsim {

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kDiverged: return "diverged";
  }
  return "unknown";
}

FormationTeam MakeTeam(const Scenario& scenario) {
  Graph graph = scenario.MakeGraph();
  Formation formation(graph, scenario.displacements_ne_m);
  FormationTeam team(
      ConsensusController(std::move(graph), std::move(formation), scenario.team.controller),
      scenario.team);
  if (scenario.network) {
    team.SetNetwork(Network(team.controller().graph(), *scenario.network, scenario.dt_s));
  }
  if (scenario.motion) team.SetMotion(*scenario.motion, scenario.dt_s);
  return team;
}

namespace {
// A time or a value in a message, to 10 significant digits ("126.1", not 126.10000000000001).
std::string Short(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}
}  // namespace

std::optional<Divergence> CheckVehicleHealth(int vehicle, long step, double t_s,
                                             const Vector2d& p_ne_m, const Vector2d& v_ref_ne_mps,
                                             const Vector2d& bias_estimate_ne_mps,
                                             double covariance_trace) {
  using B = HealthBounds;
  // !(x <= bound) also catches NaN; squared norms spare the square roots of healthy steps.
  const auto beyond = [](double norm2, double bound) { return !(norm2 <= bound * bound); };
  std::optional<Divergence> d;
  const auto broke = [&](const char* quantity, double value, double bound) {
    d = Divergence{step, t_s, vehicle, quantity, value, bound};
  };
  if (beyond(p_ne_m.squaredNorm(), B::kPosition_m)) {
    broke("position", std::hypot(p_ne_m.x(), p_ne_m.y()), B::kPosition_m);
  } else if (beyond(v_ref_ne_mps.squaredNorm(), B::kSpeed_mps)) {
    broke("velocity command", std::hypot(v_ref_ne_mps.x(), v_ref_ne_mps.y()), B::kSpeed_mps);
  } else if (beyond(bias_estimate_ne_mps.squaredNorm(), B::kBiasEstimate_mps)) {
    broke("bias estimate", std::hypot(bias_estimate_ne_mps.x(), bias_estimate_ne_mps.y()),
          B::kBiasEstimate_mps);
  } else if (!(covariance_trace <= B::kCovariance)) {
    broke("covariance", covariance_trace, B::kCovariance);
  }
  return d;
}

namespace {
const Scenario& Validated(const Scenario& s) {
  s.Validate();
  return s;
}
}  // namespace

Simulation::Simulation(const Scenario& scenario, std::unique_ptr<Plant> plant)
    : scenario_(Validated(scenario)),
      plant_(std::move(plant)),
      team_(MakeTeam(scenario_)),
      sensor_(scenario_.SensorParamsFor(plant_ ? plant_->name() : "")) {
  if (!plant_ || plant_->vehicle_count() != static_cast<int>(scenario_.vehicles.size())) {
    throw std::invalid_argument("the plant's team size differs from the scenario's");
  }
  for (const VehicleSpec& v : scenario_.vehicles) biases_.emplace_back(v.bias);
  const int n = plant_->vehicle_count();
  still_air_ = TeamMatrix::Zero(n, 2);
  if (scenario_.wind) {
    wind_.emplace(ResolveWind(*scenario_.wind, scenario_.dynamic.takeoff_altitude_m), n,
                  scenario_.dt_s);
  }
}

RunOutcome Simulation::Run(const std::atomic<bool>* stop) {
  Start();
  Advance(scenario_.step_count(), stop);
  return Finish();
}

void Simulation::Start() {
  start_time_ = std::chrono::steady_clock::now();
  const int n = plant_->vehicle_count();
  sensor_.Reset();
  for (BiasProcess& b : biases_) b.Reset();
  if (wind_) wind_->Reset();
  team_.Reset(scenario_.initial_positions_ne_m());
  true_biases_.resize(n, 2);
  measured_.resize(n, 2);
  v_ref_.resize(n, 2);
  outcome_ = RunOutcome{};
  outcome_.saturated_time_s.assign(static_cast<size_t>(n), 0.0);
  saturated_steps_.assign(static_cast<size_t>(n), 0);
  saturated_streak_steps_.assign(static_cast<size_t>(n), 0);
  any_streak_ = false;
  command_saturated_ = false;
  ended_ = false;
  k_ = 0;
  ObserveStep();
}

// The N x 2 matrices are handled on their column-major storage (North column, then East): for a
// small team, Eigen's dynamic-size expressions cost more than the arithmetic.
void Simulation::ObserveStep() {
  const long k = k_;
  const double dt = scenario_.dt_s;
  const int n = plant_->vehicle_count();
  const double t = static_cast<double>(k) * dt;
  double* b = true_biases_.data();
  for (int i = 0; i < n; ++i) {
    BiasProcess& process = biases_[static_cast<size_t>(i)];
    if (k > 0 && process.varies()) process.Advance(t, dt);
    b[i] = process.value_ne_mps()(0);
    b[i + n] = process.value_ne_mps()(1);
  }
  if (wind_ && k > 0) wind_->Step();  // w(t_k)
  sensor_.Measure(plant_->positions_ne_m(), measured_);
  // v_ref = u + b.
  const double* u = team_.Command(k, t, measured_).data();
  double* v = v_ref_.data();
  for (int c = 0; c < 2 * n; ++c) v[c] = u[c] + b[c];
  const StepView view_now = view();
  for (StepObserver* o : observers_) o->OnStep(view_now);
  outcome_.steps = k;
  outcome_.sim_time_s = t;
  // A non-finite or runaway command (an overflowing gain, say) must never reach a plant, nor a
  // run go on from a runaway position, estimate or covariance. Observers have seen the step, so
  // the outputs end with the row that shows it. One pass of comparisons, without branches, over
  // the team (a comparison with NaN is false: non-finite values fail it); CheckVehicleHealth
  // finds the vehicle and the quantity only when something failed.
  using B = HealthBounds;
  constexpr double kP2 = B::kPosition_m * B::kPosition_m;
  constexpr double kV2 = B::kSpeed_mps * B::kSpeed_mps;
  constexpr double kB2 = B::kBiasEstimate_mps * B::kBiasEstimate_mps;
  constexpr double kSat2 = B::kSaturationSpeed_mps * B::kSaturationSpeed_mps;
  const double* p = plant_->positions_ne_m().data();
  const double* bhat = team_.bias_estimates_ne_mps().data();
  // Sums of squares over the team: each bounds every vehicle's own, so when the sums are within
  // the bounds every vehicle is (and a NaN or inf makes its sum fail); only when one is not does
  // CheckVehicleHealth look at each vehicle.
  double p2 = 0.0, v2 = 0.0, b2 = 0.0;
  for (int c = 0; c < 2 * n; ++c) {
    p2 += p[c] * p[c];
    v2 += v[c] * v[c];
    b2 += bhat[c] * bhat[c];
  }
  // The filters that share the lead's P (usually all) have its bits: one check covers them.
  const BiasFilterBank& filters = team_.filters();
  double trace = filters[0].covariance_trace();
  for (int i = 1; i < n; ++i) {
    if (!filters.shares_lead(static_cast<size_t>(i))) {
      trace = std::max(trace, filters[static_cast<size_t>(i)].covariance_trace());
    }
  }
  const bool healthy = (p2 <= kP2) & (v2 <= kV2) & (b2 <= kB2) & (trace <= B::kCovariance);
  // Some |v_ref_i| may exceed the saturation speed: CountSaturation looks at each.
  const bool command_saturated = !(v2 <= kSat2);
  command_saturated_ = command_saturated;
  if (healthy) return;
  for (int i = 0; i < n; ++i) {
    std::optional<Divergence> d = CheckVehicleHealth(
        i, k, t, Vector2d(p[i], p[i + n]), Vector2d(v[i], v[i + n]),
        Vector2d(bhat[i], bhat[i + n]), team_.filter(i).covariance_trace());
    if (!d) continue;
    const bool non_finite_command = d->quantity == "velocity command" && !std::isfinite(d->value);
    Diverge(std::move(*d), non_finite_command
                               ? "non-finite velocity command at t = " + Short(t) +
                                     " s (vehicle " + std::to_string(i + 1) + ", step " +
                                     std::to_string(k) + ")"
                               : std::string());
    return;
  }
}

void Simulation::Diverge(Divergence d, std::string message) {
  if (message.empty()) {
    message = (d.vehicle ? "vehicle " + std::to_string(*d.vehicle + 1) + ": " : std::string()) +
              d.quantity;
    if (std::isfinite(d.bound)) {
      message += (std::isfinite(d.value) ? " " + Short(d.value) : std::string(" non-finite")) +
                 " beyond the bound " + Short(d.bound);
    }
    message += " at t = " + Short(d.t_s) + " s (step " + std::to_string(d.step) + ")";
  }
  outcome_.status = RunStatus::kDiverged;
  outcome_.message = std::move(message);
  outcome_.vehicle = d.vehicle;
  outcome_.divergence = std::move(d);
  ended_ = true;
}

std::optional<std::pair<Divergence, std::string>> Simulation::CountSaturation(double dt_s) {
  // command_saturated_ is that of the command the plant step just flew. Most steps of most runs
  // saturate nothing: then only the streaks, if any, end.
  if (!command_saturated_ && !plant_->any_saturated()) {
    if (any_streak_) {
      std::fill(saturated_streak_steps_.begin(), saturated_streak_steps_.end(), 0L);
      any_streak_ = false;
    }
    return std::nullopt;
  }
  const int n = plant_->vehicle_count();
  constexpr double kSpeed2 = HealthBounds::kSaturationSpeed_mps * HealthBounds::kSaturationSpeed_mps;
  std::optional<std::pair<Divergence, std::string>> too_long;
  for (int i = 0; i < n; ++i) {
    const double speed2 = v_ref_.row(i).squaredNorm();
    const bool saturated = speed2 > kSpeed2 || plant_->saturated(i);
    long& streak_steps = saturated_streak_steps_[static_cast<size_t>(i)];
    if (!saturated) {
      streak_steps = 0;
      continue;
    }
    any_streak_ = true;
    ++streak_steps;
    const long total = ++saturated_steps_[static_cast<size_t>(i)];
    outcome_.saturated_time_s[static_cast<size_t>(i)] = static_cast<double>(total) * dt_s;
    const double streak = static_cast<double>(streak_steps) * dt_s;
    if (streak > HealthBounds::kMaxSaturatedTime_s && !too_long) {
      const double t = static_cast<double>(k_) * dt_s;
      Divergence d{k_, t, i, "saturation", streak, HealthBounds::kMaxSaturatedTime_s};
      too_long.emplace(d, "vehicle " + std::to_string(i + 1) + ": saturated (" +
                     (speed2 > kSpeed2 ? "command beyond " +
                                             Short(HealthBounds::kSaturationSpeed_mps) +
                                             " m/s"
                                       : std::string("at the plant's limits")) +
                     ") for " + Short(streak) + " s, beyond the bound " +
                     Short(HealthBounds::kMaxSaturatedTime_s) + " s, at t = " +
                     Short(t) + " s (step " + std::to_string(k_) + ")");
    }
  }
  return too_long;
}

long Simulation::Advance(long max_steps, const std::atomic<bool>* stop) {
  const long K = scenario_.step_count();
  const double dt = scenario_.dt_s;
  long taken = 0;
  while (!ended_ && taken < max_steps) {
    if (k_ == K) {
      ended_ = true;  // completed
      break;
    }
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    team_.Predict(dt);
    ++taken;
    if (wind_) plant_->SetAirVelocities(wind_->air_velocity_ne_mps());  // w(t_k), held over dt
    if (std::optional<PlantFault> fault = plant_->Step(v_ref_, dt)) {
      // The plant is now at t + dt: the last instant observers see (OnFinish) is that one.
      ++k_;
      outcome_.steps = k_;
      outcome_.sim_time_s = static_cast<double>(k_) * dt;
      Diverge(Divergence{k_, outcome_.sim_time_s, fault->vehicle, fault->quantity, fault->value,
                         fault->bound},
              fault->message);
      break;
    }
    ++k_;
    // Over the step just flown (v_ref_ is still its command); the run ends once observers have
    // seen the step it reached.
    // Most steps of most runs saturate nothing and end no saturation: then nothing to count.
    if (command_saturated_ || any_streak_ || plant_->any_saturated()) {
      std::optional<std::pair<Divergence, std::string>> saturated = CountSaturation(dt);
      ObserveStep();
      if (saturated && !ended_) Diverge(std::move(saturated->first), std::move(saturated->second));
    } else {
      ObserveStep();
    }
  }
  // The last step reached is the end of the run, whether or not another Advance() asks for more.
  if (!ended_ && k_ == K) ended_ = true;
  return taken;
}

void Simulation::Interrupt(const std::string& message) {
  if (ended_) return;
  outcome_.status = RunStatus::kInterrupted;
  outcome_.message =
      message.empty() ? "interrupted at t = " + std::to_string(t_s()) + " s" : message;
  ended_ = true;
}

RunOutcome Simulation::Finish() {
  Interrupt();
  outcome_.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  const StepView last = view();
  for (StepObserver* o : observers_) o->OnFinish(last, outcome_);
  return outcome_;
}

}  // namespace formsim
