#pragma once
/// @file
/// A scenario: everything a run needs, as plain data. Its defaults are the report's scenario.
/// Files are read into this struct by io/scenario_loader; generators there are expanded, so a
/// Scenario always lists its vehicles, edges and displacements explicitly.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formsim/core/bias_profile.hpp"
#include "formsim/core/position_sensor.hpp"
#include "formsim/core/reference_motion.hpp"
#include "formsim/core/team.hpp"
#include "formsim/core/network.hpp"
#include "formsim/core/param_table.hpp"
#include "formsim/sim/dynamic_params.hpp"
#include "formsim/sim/lagged_params.hpp"
#include "formsim/sim/safety_params.hpp"
#include "formsim/sim/wind_params.hpp"

namespace formsim {

/// An invalid scenario value. `key` is the dotted scenario key ("graph.edges[2]",
/// "controller.gain") so that a loader can point at the line it came from.
class ScenarioError : public std::invalid_argument {
 public:
  ScenarioError(std::string key, std::string problem)
      : std::invalid_argument(key + ": " + problem), key_(std::move(key)), problem_(std::move(problem)) {}
  const std::string& key() const { return key_; }
  /// The message without the key.
  const std::string& problem() const { return problem_; }

 private:
  std::string key_;
  std::string problem_;
};

/// One vehicle of the team. Ids are 1..N in order.
struct VehicleSpec {
  int id = 1;
  Vector2d initial_position_ne_m = Vector2d::Zero();
  /// The vehicle's altitude set-point on the dynamic plant, m; empty: dynamic.takeoff_altitude_m.
  /// The kinematic and lagged plants are planar and ignore it.
  std::optional<double> altitude_m;
  BiasProfile bias;
};

/// What a run writes.
struct OutputParams {
  int log_every = 10;  ///< one timeseries row every this many steps
};

/// The keys of the `output:` block.
const ParamTable<OutputParams>& OutputParamTable();

/// The keys of a vehicle of a `vehicles:` list that VehicleSpec holds itself (`bias_ne_mps`
/// and `bias` are BiasProfileParamTable()'s).
const ParamTable<VehicleSpec>& VehicleParamTable();

/// Upper bounds on what one run may ask for, checked before any work starts.
struct RunLimits {
  static constexpr int kMaxVehicles = 10000;
  static constexpr long kMaxSteps = 100'000'000;
  static constexpr long kMaxLogCells = 200'000'000;  ///< rows x columns of timeseries.csv
  static constexpr long kMaxDelayLineRows = 20'000'000;  ///< (delay steps + 1) x vehicles (320 MB)
};

struct Scenario {
  std::string name = "report-triangle";
  std::string description;  ///< free text: what the scenario shows
  double duration_s = 400.0;
  double dt_s = 0.01;
  std::vector<VehicleSpec> vehicles;           ///< the report's three (see ReportScenario())
  std::vector<std::pair<int, int>> edges;      ///< [tail, head] by vehicle id (1-based)
  TeamMatrix displacements_ne_m;               ///< one row per edge, head minus tail
  TeamParams team;                             ///< controller, estimator, engagement, compensate
  PositionSensorParams measurement;            ///< the absolute position sensor
  OutputParams output;
  LaggedParams lagged;
  /// True when lagged.velocity_time_constant_s was not given: it then follows the dynamic
  /// inner-loop preset's horizontal time constant.
  bool lagged_time_constant_from_preset = true;
  DynamicParams dynamic;
  /// The `safety:` block as given; the app layer resolves it into team.safety for the plant flown
  /// (ResolveSafety, sim/safety_params.hpp). The loader leaves team.safety empty.
  SafetyKeys safety;
  /// The `network:` block; empty: the perfect network, whose runs equal those without the block to the bit.
  std::optional<NetworkParams> network;
  /// The `formation.motion` block (core/reference_motion.hpp); empty: the target stays where the
  /// law puts it. The law itself is team.law (`controller.law`).
  std::optional<ReferenceMotionParams> motion;
  /// The `wind:` block (sim/wind_params.hpp, docs/air.md); empty: still air, whose runs are those
  /// without the block to the bit.
  std::optional<WindKeys> wind;

  /// Number of steps of the run, round(duration_s / dt_s).
  long step_count() const;
  /// Initial positions, N x 2.
  TeamMatrix initial_positions_ne_m() const;
  /// The position sensor of a run on @p plant_name: `measurement`, except that on the dynamic
  /// plant `dynamic.measurement_noise_std_m` and `dynamic.seed` replace its fields when given.
  PositionSensorParams SensorParamsFor(const std::string& plant_name) const;
  /// The graph with 0-based indices.
  Graph MakeGraph() const;

  /// Checks every value and cross-reference (ids, edges, connectivity, cycle consistency,
  /// covariances, limits) that must hold whatever the plant. @throws ScenarioError naming the key.
  void Validate() const;
  /// Checks the rules of one plant, after Validate(): on "dynamic", dt_s must be a whole multiple
  /// of dynamic.physics_timestep_s (the kinematic and lagged plants have no physics timestep).
  /// @throws ScenarioError naming dynamic.physics_timestep_s, with dt_s in the problem.
  void ValidateForPlant(const std::string& plant_name) const;
};

/// The numbers of the generators a scenario may give instead of lists (`vehicles: {count,
/// initial_positions, biases}`, `formation: {shape, side_m, rotation_deg}`), and of the lists
/// they stand for; the loader checks each value it reads against these rows. Defaults are unused
/// (every generator key is given when its generator is).
struct GeneratorKeys {
  double grid_spacing_m = 1.0;
  Vector2d random_box_corner_ne_m = Vector2d::Zero();
  Vector2d bias_ne_mps = Vector2d::Zero();
  double side_m = 1.0;
  double rotation_deg = 0.0;
  Vector2d displacement_ne_m = Vector2d::Zero();
};

/// The rows of GeneratorKeys: vehicles.initial_positions.grid_spacing_m, the corners of
/// random_box_ne_m, the biases' random_uniform_ne_mps and constant_ne_mps, formation.side_m,
/// formation.rotation_deg, and each entry of formation.displacements_ne_m and positions_ne_m.
const ParamTable<GeneratorKeys>& GeneratorParamTable();

/// The scenario's top-level scalar keys (name, description, duration_s, dt_s).
const ParamTable<Scenario>& ScenarioParamTable();

/// The report's scenario (section III, Table I, eqs. 14, 26, 27): the built-in default.
Scenario ReportScenario();

}  // namespace formsim
