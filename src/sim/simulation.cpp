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
  const auto start = std::chrono::steady_clock::now();
  const long K = scenario_.step_count();
  const double dt = scenario_.dt_s;
  const int n = plant_->vehicle_count();

  sensor_.Reset();
  for (BiasProcess& b : biases_) b.Reset();
  team_.Reset(scenario_.initial_positions_ne_m());

  TeamMatrix true_biases(n, 2);
  TeamMatrix measured(n, 2);
  TeamMatrix v_ref(n, 2);
  RunOutcome outcome;
  auto view_at = [&](long k) {
    return StepView{k, static_cast<double>(k) * dt, *plant_, team_, measured, true_biases, v_ref};
  };

  long k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (int i = 0; i < n; ++i) {
      if (k > 0) biases_[static_cast<size_t>(i)].Advance(t, dt);
      true_biases.row(i) = biases_[static_cast<size_t>(i)].value_ne_mps().transpose();
    }
    measured = sensor_.Measure(plant_->positions_ne_m());
    v_ref = team_.Command(k, t, measured) + true_biases;
    const StepView view = view_at(k);
    for (StepObserver* o : observers_) o->OnStep(view);
    outcome.steps = k;
    outcome.sim_time_s = t;
    // A non-finite command (an overflowing gain, say) must never reach a plant. Observers have
    // seen it, so the outputs end with the row that shows it.
    if (!v_ref.allFinite()) {
      int bad = 0;
      while (bad + 1 < n && v_ref.row(bad).allFinite()) ++bad;
      outcome.status = RunStatus::kDiverged;
      outcome.message = "non-finite velocity command at t = " + std::to_string(t) + " s";
      outcome.vehicle = bad;
      break;
    }
    if (k == K) break;
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      outcome.status = RunStatus::kInterrupted;
      outcome.message = "interrupted at t = " + std::to_string(t) + " s";
      break;
    }
    team_.Predict(dt);
    if (std::optional<PlantFault> fault = plant_->Step(v_ref, dt)) {
      outcome.status = RunStatus::kDiverged;
      outcome.message = fault->message;
      outcome.vehicle = fault->vehicle;
      // The plant is now at t + dt: the last instant observers see (OnFinish) is that one.
      ++k;
      outcome.steps = k;
      outcome.sim_time_s = static_cast<double>(k) * dt;
      break;
    }
  }
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StepView last = view_at(k);
  for (StepObserver* o : observers_) o->OnFinish(last, outcome);
  return outcome;
}

}  // namespace formsim
