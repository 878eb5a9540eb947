#include "formsim/sim/scenario.hpp"

#include <cmath>
#include <string>

#include "formsim/core/format.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/core/law_stage.hpp"

namespace formsim {
namespace {

void Require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw ScenarioError(key, message);
}

// Runs a core constructor or Validate() and re-throws its message against a scenario key. The
// core's parameter checks start their messages with the parameter's scenario key
// ("estimator.input_covariance_diag is not positive definite ..."); when that key lies under
// @p key it is the more precise one, and is moved out of the message.
template <typename F>
void Rethrow(const std::string& key, F&& f) {
  try {
    f();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const size_t space = message.find(' ');
    const std::string first = message.substr(0, space);
    const bool under_key =
        first == key || (first.size() > key.size() && first.compare(0, key.size(), key) == 0 &&
                         first[key.size()] == '.');
    if (under_key && space != std::string::npos) {
      throw ScenarioError(first, message.substr(space + 1));
    }
    throw ScenarioError(key, message);
  }
}

std::string Text(double value) { return FormatNumber(value); }

// The row @p key of @p table against its value in @p owner, reported as @p scenario_key.
template <class Owner>
void RequireRow(const ParamTable<Owner>& table, const char* key, const Owner& owner,
                const std::string& scenario_key) {
  if (const auto issue = ParamProblem(ParamRow(table, key), owner)) {
    throw ScenarioError(scenario_key + issue->entry, issue->problem);
  }
}

template <class Owner, class Preset>
void RequireParams(const ParamTable<Owner, Preset>& table, const Owner& owner, const std::string& prefix) {
  if (const auto bad = FirstInvalidParam(table, owner, prefix)) throw ScenarioError(bad->first, bad->second);
}

}  // namespace

const ParamTable<OutputParams>& OutputParamTable() {
  using O = OutputParams;
  static const ParamTable<O> table = {
      {"log_every", &O::log_every, "steps", ParamRange::Integers(1, 1e9), "one timeseries row every this many steps"},
  };
  return table;
}

const ParamTable<VehicleSpec>& VehicleParamTable() {
  using V = VehicleSpec;
  // clang-format off
  static const ParamTable<V> table = {
    {"id", &V::id, "", ParamRange::Integers(1, RunLimits::kMaxVehicles), "1..N in order"},
    // 1000 km: far beyond any radio link; positions stay exact to 1e-10 m in a double.
    {"initial_position_ne_m", &V::initial_position_ne_m, "m", ParamRange::Closed(-1e6, 1e6), "p(0), [north, east]"},
    // The take-off altitude's range.
    {"altitude_m", &V::altitude_m, "m", ParamRow(DynamicParamTable(), "takeoff_altitude_m").range, "altitude set-point on the dynamic plant (ignored by the planar kinematic and lagged plants)"},
  };
  // clang-format on
  return table;
}

const ParamTable<GeneratorKeys>& GeneratorParamTable() {
  using G = GeneratorKeys;
  const ParamRange position = ParamRow(VehicleParamTable(), "initial_position_ne_m").range;
  const ParamRange bias = ParamRow(BiasProfileParamTable(), "initial_ne_mps").range;
  // clang-format off
  static const ParamTable<G> table = {
    // 1e4 m: a 100 x 100 grid then spans the positions' range.
    {"vehicles.initial_positions.grid_spacing_m", &G::grid_spacing_m, "m", ParamRange::LeftOpen(0.0, 1e4), "spacing of the square grid"},
    {"vehicles.initial_positions.random_box_ne_m", &G::random_box_corner_ne_m, "m", position, "each corner of the box, [[s, w], [n, e]]"},
    {"vehicles.biases.random_uniform_ne_mps, constant_ne_mps", &G::bias_ne_mps, "m/s", bias, "[low, high] of the uniform draw; the constant bias"},
    {"formation.side_m", &G::side_m, "m", ParamRange::LeftOpen(0.0, 1e6), "side of the regular polygon"},
    {"formation.rotation_deg", &G::rotation_deg, "deg", ParamRange::Closed(-360.0, 360.0), "rotation of the regular polygon"},
    // Twice the positions' range: the difference of two positions.
    {"formation.displacements_ne_m, positions_ne_m", &G::displacement_ne_m, "m", ParamRange::Closed(-2e6, 2e6), "each entry of the formation's displacements or positions"},
  };
  // clang-format on
  return table;
}

const ParamTable<Scenario>& ScenarioParamTable() {
  using S = Scenario;
  // clang-format off
  static const ParamTable<S> table = {
    {"name", &S::name, "", ParamRange::Any(), "the run's name (the default output folder runs/<name>)"},
    {"description", &S::description, "", ParamRange::Any(), "free text: what the scenario shows"},
    // 1e10 s (317 years) and 10 s: beyond them no run of this simulator means anything; the step
    // count is bounded again by RunLimits::kMaxSteps.
    {"duration_s", &S::duration_s, "s", ParamRange::LeftOpen(0.0, 1e10), "simulated time (>= dt_s)"},
    {"dt_s", &S::dt_s, "s", ParamRange::LeftOpen(0.0, 10.0), "the outer loop's step"},
  };
  // clang-format on
  return table;
}

long Scenario::step_count() const { return std::lround(duration_s / dt_s); }

TeamMatrix Scenario::initial_positions_ne_m() const {
  TeamMatrix p(static_cast<int>(vehicles.size()), 2);
  for (size_t i = 0; i < vehicles.size(); ++i) {
    p.row(static_cast<int>(i)) = vehicles[i].initial_position_ne_m.transpose();
  }
  return p;
}

Graph Scenario::MakeGraph() const {
  std::vector<Edge> e;
  e.reserve(edges.size());
  for (const auto& [tail, head] : edges) e.push_back({tail - 1, head - 1});
  return Graph(static_cast<int>(vehicles.size()), std::move(e));
}

void Scenario::Validate() const {
  Require(!name.empty(), "name", "must not be empty");
  RequireRow(ScenarioParamTable(), "dt_s", *this, "dt_s");
  Require(std::isfinite(duration_s) && duration_s >= dt_s, "duration_s",
          "must be a finite number >= dt_s (" + Text(dt_s) + "), got " + Text(duration_s));
  RequireRow(ScenarioParamTable(), "duration_s", *this, "duration_s");
  Require(duration_s / dt_s <= static_cast<double>(RunLimits::kMaxSteps), "duration_s",
          "duration_s / dt_s = " + Text(duration_s) + " / " + Text(dt_s) + " asks for " +
              Text(duration_s / dt_s) + " steps; the limit (RunLimits::kMaxSteps) is " +
              std::to_string(RunLimits::kMaxSteps) + " steps per run");
  Require(!vehicles.empty(), "vehicles", "the team needs at least one vehicle");
  Require(vehicles.size() <= static_cast<size_t>(RunLimits::kMaxVehicles), "vehicles",
          std::to_string(vehicles.size()) + " vehicles exceed the limit of " +
              std::to_string(RunLimits::kMaxVehicles) + " vehicles per run (RunLimits::kMaxVehicles)");
  for (size_t i = 0; i < vehicles.size(); ++i) {
    const std::string key = "vehicles[" + std::to_string(i) + "]";
    const VehicleSpec& v = vehicles[i];
    Require(v.id == static_cast<int>(i) + 1, key + ".id",
            "ids must be 1..N in order; expected " + std::to_string(i + 1) + ", got " +
                std::to_string(v.id));
    RequireParams(VehicleParamTable(), v, key);
    // A constant bias is written bias_ne_mps; the other profiles are a `bias:` mapping. Both
    // follow the bias profile's table.
    if (v.bias.kind == BiasProfile::Kind::kConstant) {
      RequireRow(BiasProfileParamTable(), "initial_ne_mps", v.bias, key + ".bias_ne_mps");
    } else {
      RequireParams(BiasProfileParamTable(), v.bias, key + ".bias");
    }
    Rethrow(key + ".bias", [&] { v.bias.Validate(); });
  }
  const int n = static_cast<int>(vehicles.size());
  for (size_t j = 0; j < edges.size(); ++j) {
    const std::string key = "graph.edges[" + std::to_string(j) + "]";
    const auto [tail, head] = edges[j];
    Require(tail >= 1 && tail <= n && head >= 1 && head <= n, key,
            "edge [" + std::to_string(tail) + ", " + std::to_string(head) +
                "] names a vehicle that does not exist (ids are 1.." + std::to_string(n) + ")");
    Require(tail != head, key, "edge [" + std::to_string(tail) + ", " + std::to_string(head) +
                                   "] is a self-loop");
  }
  Graph graph(1, {});
  Rethrow("graph.edges", [&] { graph = MakeGraph(); });
  Require(graph.IsConnected(), "graph.edges",
          "the graph is not connected (every vehicle must be reachable from vehicle 1)");
  Require(displacements_ne_m.rows() == static_cast<int>(edges.size()),
          "formation.displacements_ne_m",
          "has " + std::to_string(displacements_ne_m.rows()) + " displacements but graph.edges has " +
              std::to_string(edges.size()) + " edges");
  Rethrow("formation.displacements_ne_m", [&] { Formation(graph, displacements_ne_m); });
  Rethrow("controller", [&] { team.controller.Validate(); });
  // The law's needs (rigidity at the target, edges with a length) and the motion's (its values,
  // a spanning tree from the leaders, the estimator's step): the stage's own checks, whose
  // messages start with the key they concern.
  if (team.law != FormationLawKind::kDisplacement || motion) {
    try {
      FormationLawStage(ConsensusController(graph, Formation(graph, displacements_ne_m), team.controller),
                        team.law, motion, dt_s);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const size_t space = message.find(' ');
      const std::string first = message.substr(0, space);
      const bool keyed = first == "controller.law" || first == "formation.displacements_ne_m" ||
                         first.rfind("formation.motion.", 0) == 0;
      if (keyed && space != std::string::npos) throw ScenarioError(first, message.substr(space + 1));
      throw ScenarioError(motion ? "formation.motion" : "controller.law", message);
    }
  }
  Rethrow("estimator", [&] { team.estimator.Validate(); });
  Rethrow("engagement", [&] { team.engagement.Validate(); });
  Rethrow("measurement", [&] { measurement.Validate(); });
  Rethrow("lagged", [&] { lagged.Validate(); });
  RequireParams(OutputParamTable(), output, "output");
  // Timeseries size (timeseries_recorder.hpp): t_s, 7 columns per vehicle, V, the logged pairs,
  // 5 more per vehicle, and per edge for teams of up to 10 (plants may add a few per vehicle).
  const long m = static_cast<long>(edges.size());
  const long pairs = n <= 10 ? static_cast<long>(n) * (n - 1) / 2 : m;
  const long columns = 2 + 12L * n + pairs + (n <= 10 ? m : 0) + (safety.enabled ? n : 0) +
                      (network ? 2 + (n <= 10 ? m : 0) : 0) +  // links_up, lambda2, link_up_j
                      (team.law != FormationLawKind::kDisplacement || motion ? 6 : 0) +  // law errors
                      (wind ? 2L * n : 0);  // wind_north_i, wind_east_i
  const long rows = step_count() / output.log_every + 1;
  Require(static_cast<double>(rows) * static_cast<double>(columns) <=
              static_cast<double>(RunLimits::kMaxLogCells),
          "output.log_every",
          "the timeseries would hold " + std::to_string(rows) + " rows x " +
              std::to_string(columns) + " columns; the limit (RunLimits::kMaxLogCells) is " +
              std::to_string(RunLimits::kMaxLogCells) + " cells (raise output.log_every)");
  // Every dynamic key against its table row (the timestep's relation to dt_s matters on the
  // dynamic plant only: ValidateForPlant).
  RequireParams(DynamicParamTable(), dynamic, "dynamic");
  RequireParams(SafetyParamTable(), safety, "safety");
  // The default radius follows the airframe (known to the app layer, which checks it again with
  // the lag margin: ResolveSafety); a given one is checked here, with its line.
  if (safety.radius_m) {
    SafetyParams filter;
    filter.sensing_radius_m = safety.sensing_radius_m;
    if (const auto problem = filter.SensingRadiusProblem(
            *safety.radius_m, "safety.radius_m (" + Text(*safety.radius_m) + ")")) {
      throw ScenarioError("safety.sensing_radius_m", *problem);
    }
  }
  if (network) {
    RequireParams(NetworkParamTable(), *network, "network");
    if (const auto problem = network->RangeHysteresisProblem()) {
      throw ScenarioError("network.range_hysteresis_m", *problem);
    }
    // The delay line holds (d + 1) snapshots of the team (16 bytes a vehicle each).
    const double snapshots = (std::round(network->delay_s / dt_s) + 1.0) * n;
    Require(snapshots <= static_cast<double>(RunLimits::kMaxDelayLineRows), "network.delay_s",
            "delay_s / dt_s x vehicles = " + Text(snapshots) +
                " positions in the delay line; the limit (RunLimits::kMaxDelayLineRows) is " +
                std::to_string(RunLimits::kMaxDelayLineRows));
  }
  if (wind) {
    if (const auto bad = FirstInvalidWindKey(*wind)) throw ScenarioError(bad->first, bad->second);
  }
}

void Scenario::ValidateForPlant(const std::string& plant_name) const {
  if (plant_name != "dynamic") return;
  // One outer step is a whole number (>= 1) of MuJoCo steps.
  const double ratio = dt_s / dynamic.physics_timestep_s;
  Require(ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-9 * ratio,
          "dynamic.physics_timestep_s",
          "dt_s (" + Text(dt_s) + ") must be a whole multiple of it (" +
              Text(dynamic.physics_timestep_s) + ") on the dynamic plant");
  // An MJCF airframe has no drag model (docs/airframes.md), so moving air could act on it only
  // through a loop that flies through the air; under the ground reference it would not act at all.
  const std::string& airframe = dynamic.airframe;
  const bool mjcf = airframe.size() >= 4 && airframe.compare(airframe.size() - 4, 4, ".xml") == 0;
  Require(!(wind && mjcf && dynamic.velocity_reference == VelocityReference::kGround), "wind",
          "an MJCF airframe (dynamic.airframe) has no drag for the wind to act on; fly it with "
          "dynamic.velocity_reference: air, whose loop holds its velocity through the air");
}

PositionSensorParams Scenario::SensorParamsFor(const std::string& plant_name) const {
  PositionSensorParams p = measurement;
  if (plant_name == "dynamic") {
    if (dynamic.measurement_noise_std_m) p.noise_std_m = *dynamic.measurement_noise_std_m;
    if (dynamic.seed) p.seed = *dynamic.seed;
  }
  return p;
}

Scenario ReportScenario() {
  Scenario s;
  const double p_n[3] = {1.0, 1.2, -1.1};  // eq. 27
  const double p_e[3] = {1.2, 2.0, 2.6};
  for (int i = 0; i < 3; ++i) {
    VehicleSpec v;
    v.id = i + 1;
    v.initial_position_ne_m = Vector2d(p_n[i], p_e[i]);
    v.bias.initial_ne_mps = Vector2d(0.1, 0.1);  // Table I
    s.vehicles.push_back(v);
  }
  s.edges = {{1, 3}, {3, 2}};  // eq. 14
  s.displacements_ne_m.resize(2, 2);
  s.displacements_ne_m << 3.464, 2.0, -3.464, 2.0;  // eq. 26
  return s;
}

}  // namespace formsim
