#include "formsim/sim/simulation.hpp"

#include <chrono>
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
  return team;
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
  team_.Reset(scenario_.initial_positions_ne_m());
  true_biases_.resize(n, 2);
  measured_.resize(n, 2);
  v_ref_.resize(n, 2);
  outcome_ = RunOutcome{};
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
  sensor_.Measure(plant_->positions_ne_m(), measured_);
  // v_ref = u + b, and whether every entry is finite in the same pass (x - x is 0 for a finite
  // x, NaN for inf and NaN).
  const double* u = team_.Command(k, t, measured_).data();
  double* v = v_ref_.data();
  double finite = 0.0;
  for (int c = 0; c < 2 * n; ++c) {
    v[c] = u[c] + b[c];
    finite += v[c] - v[c];
  }
  const StepView view_now = view();
  for (StepObserver* o : observers_) o->OnStep(view_now);
  outcome_.steps = k;
  outcome_.sim_time_s = t;
  // A non-finite command (an overflowing gain, say) must never reach a plant. Observers have
  // seen it, so the outputs end with the row that shows it.
  if (finite != 0.0) {
    int bad = 0;
    while (bad + 1 < n && v_ref_.row(bad).allFinite()) ++bad;
    outcome_.status = RunStatus::kDiverged;
    outcome_.message = "non-finite velocity command at t = " + std::to_string(t) + " s";
    outcome_.vehicle = bad;
    ended_ = true;
  }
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
    if (std::optional<PlantFault> fault = plant_->Step(v_ref_, dt)) {
      outcome_.status = RunStatus::kDiverged;
      outcome_.message = fault->message;
      outcome_.vehicle = fault->vehicle;
      // The plant is now at t + dt: the last instant observers see (OnFinish) is that one.
      ++k_;
      outcome_.steps = k_;
      outcome_.sim_time_s = static_cast<double>(k_) * dt;
      ended_ = true;
      break;
    }
    ++k_;
    ObserveStep();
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
