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
#include "formsim/sim/dynamic_plant_options.hpp"

namespace formsim {

struct InnerLoopParams;  // flight/inner_loop.hpp: the preset the gain keys override

/// The `dynamic:` block. Defaults are the in-class initialisers; ranges are in the table.
/// The plant's physics options (physics_timestep_s, takeoff_altitude_m, vehicle_collisions,
/// ideal_motors, ideal_attitude, aerodynamic_drag) are the DynamicPlantOptions base, shared with
/// the MuJoCo plant's config.
struct DynamicParams : DynamicPlantOptions {
  /// A preset of models/airframes, or an MJCF file (a name ending in .xml): the loader makes its
  /// path absolute (from the scenario file's folder) and records its content hash.
  std::string airframe = "report-quad";
  /// Fnv1a64() of the MJCF airframe file (flight/airframe.hpp), which the loader records; given,
  /// the file must still have it. Not checked for a preset.
  std::optional<std::uint64_t> airframe_fnv1a64;
  std::string inner_loop = "report";

  // A further cause of the inertia effect, removable on its own (formsim compare --ablate).
  bool start_airborne = false;    ///< start hovering at takeoff_altitude_m instead of on the ground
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
