#pragma once
/// @file
/// Scenario keys under `dynamic:` (the MuJoCo quadrotor plant, --plant dynamic), and their table.
///
/// `airframe` picks models/airframes/<name>.yaml; `inner_loop` picks a gain preset ("report" or
/// "tuned", flight/inner_loop.hpp); each gain key, when present, overrides that preset's value.
/// Every key is one row of DynamicParamTable(): its member, unit, range and doc. A gain key takes
/// its unit, range and field from the inner loop's own table (InnerLoopFieldTable(),
/// flight/inner_loop.hpp), so that Scenario::Validate and InnerLoopParams::Validate check the same
/// ranges. The table drives reading and writing the block (io/dynamic_keys.hpp), Scenario::Validate
/// and applying the overrides (InnerLoopParamsFor). The airframe and preset names are checked against the files and presets found (by the
/// scenario loader, with the line, when it is given their names: ScenarioContext).

#include <cstdint>
#include <optional>
#include <string>

#include "formsim/core/param_table.hpp"

namespace formsim {

struct InnerLoopParams;  // flight/inner_loop.hpp: the preset the gain keys override

/// The `dynamic:` block. Defaults are the in-class initialisers; ranges are in the table.
struct DynamicParams {
  std::string airframe = "report-quad";
  std::string inner_loop = "report";
  double physics_timestep_s = 0.002;
  double takeoff_altitude_m = 4.0;
  bool vehicle_collisions = false;

  // Physical causes of the inertia effect, each removable on its own (formsim compare --ablate).
  bool start_airborne = false;    ///< start hovering at takeoff_altitude_m instead of on the ground
  bool ideal_motors = false;      ///< rotors give the commanded thrust at once (no motor lag)
  bool ideal_attitude = false;    ///< the commanded attitude is reached at once
  bool aerodynamic_drag = true;   ///< quadratic drag on the airframe (and its compensation)
  /// The report program's online gravity estimate in the altitude loop, where the preset has one
  /// (report: yes, tuned: no); false: the loop knows g.
  bool gravity_estimate = true;

  // Inner-loop gain overrides (empty: the preset's value).
  std::optional<double> velocity_time_constant_s;
  std::optional<double> altitude_gain_per_s2;
  std::optional<double> vertical_damping_per_s;
  std::optional<double> max_tilt_deg;
  std::optional<double> roll_pitch_gain_per_s2;
  std::optional<double> roll_pitch_rate_gain_per_s;
  std::optional<double> yaw_gain_per_s2;
  std::optional<double> yaw_rate_gain_per_s;
  std::optional<double> control_period_s;            ///< inner-loop period, s (>= 0; 0: every physics step)
  std::optional<double> takeoff_clearance_m;

  /// Position sensor for dynamic runs: when set, they replace measurement.noise_std_m and
  /// measurement.seed. The plant itself is noise-free; the outer layer's sensor adds the noise.
  std::optional<double> measurement_noise_std_m;
  std::optional<std::uint64_t> seed;
};

/// The keys of the `dynamic:` block, in the order the resolved scenario writes them.
const ParamTable<DynamicParams, InnerLoopParams>& DynamicParamTable();

}  // namespace formsim
