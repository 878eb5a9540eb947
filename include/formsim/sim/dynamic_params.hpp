#pragma once
/// @file
/// Scenario keys under `dynamic:` (the MuJoCo quadrotor plant, --plant dynamic).
///
/// `airframe` picks models/airframes/<name>.yaml; `inner_loop` picks a gain preset ("report" or
/// "tuned", flight/inner_loop.hpp); each gain key below, when present, overrides that preset's
/// value. Ranges are checked where the plant is built (InnerLoopParams::Validate, which names the
/// key) and the airframe name against the files found (also by the scenario loader, with the
/// line, when it is given their names: ScenarioContext).

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace formsim {

struct DynamicParams {
  std::string airframe = "report-quad";  ///< preset file models/airframes/<name>.yaml
  std::string inner_loop = "report";     ///< inner-loop preset: "report" or "tuned"
  double physics_timestep_s = 0.002;     ///< MuJoCo timestep, s (> 0; divides dt_s when flown)
  double takeoff_altitude_m = 4.0;       ///< altitude set-point, m (> 0)
  bool vehicle_collisions = false;       ///< whether airframes collide with each other

  // Physical causes of the inertia effect, each removable on its own (formsim compare --ablate).
  bool start_airborne = false;    ///< start hovering at takeoff_altitude_m instead of on the ground
  bool ideal_motors = false;      ///< rotors give the commanded thrust at once (no motor lag)
  bool ideal_attitude = false;    ///< the commanded attitude is reached at once
  bool aerodynamic_drag = true;   ///< quadratic drag on the airframe (and its compensation)
  /// The report program's online gravity estimate in the altitude loop (empty: the preset's).
  std::optional<bool> gravity_estimate;

  // Inner-loop gain overrides (empty: the preset's value).
  std::optional<double> velocity_time_constant_s;    ///< tau_v of the horizontal loop, s (> 0)
  std::optional<double> altitude_gain_per_s2;        ///< k_alt, 1/s^2 (> 0)
  std::optional<double> vertical_damping_per_s;      ///< k_vz, 1/s (> 0)
  std::optional<double> max_tilt_deg;                ///< tilt limit, deg (in (0, 80])
  std::optional<double> roll_pitch_gain_per_s2;      ///< attitude K_R roll/pitch, 1/s^2 (> 0)
  std::optional<double> roll_pitch_rate_gain_per_s;  ///< attitude K_w roll/pitch, 1/s (> 0)
  std::optional<double> yaw_gain_per_s2;             ///< attitude K_R yaw, 1/s^2 (> 0)
  std::optional<double> yaw_rate_gain_per_s;         ///< attitude K_w yaw, 1/s (> 0)
  std::optional<double> takeoff_clearance_m;         ///< climb before the horizontal loop, m (>= 0)

  /// Position sensor for dynamic runs (issue 3): when set, they replace measurement.noise_std_m and
  /// measurement.seed. The plant itself is noise-free; the outer layer's sensor adds the noise.
  std::optional<double> measurement_noise_std_m;  ///< m (>= 0)
  std::optional<std::uint64_t> seed;

  /// The first override out of range, as (scenario key, problem), for Scenario::Validate to throw
  /// as a ScenarioError; empty when all are fine. (The merged gains are checked again, with the
  /// same rules, by InnerLoopParams::Validate where the plant is built.)
  std::optional<std::pair<std::string, std::string>> FirstInvalidKey() const {
    const auto positive = [](const std::optional<double>& v) {
      return !v || (std::isfinite(*v) && *v > 0.0);
    };
    const auto non_negative = [](const std::optional<double>& v) {
      return !v || (std::isfinite(*v) && *v >= 0.0);
    };
    const std::pair<const char*, const std::optional<double>*> gains[] = {
        {"velocity_time_constant_s", &velocity_time_constant_s},
        {"altitude_gain_per_s2", &altitude_gain_per_s2},
        {"vertical_damping_per_s", &vertical_damping_per_s},
        {"roll_pitch_gain_per_s2", &roll_pitch_gain_per_s2},
        {"roll_pitch_rate_gain_per_s", &roll_pitch_rate_gain_per_s},
        {"yaw_gain_per_s2", &yaw_gain_per_s2},
        {"yaw_rate_gain_per_s", &yaw_rate_gain_per_s}};
    for (const auto& [name, value] : gains) {
      if (!positive(*value))
        return {{std::string("dynamic.") + name, "must be a finite number > 0"}};
    }
    if (max_tilt_deg &&
        !(std::isfinite(*max_tilt_deg) && *max_tilt_deg > 0.0 && *max_tilt_deg <= 80.0)) {
      return {{"dynamic.max_tilt_deg", "must be in (0, 80]"}};
    }
    if (!non_negative(takeoff_clearance_m)) {
      return {{"dynamic.takeoff_clearance_m", "must be a finite number >= 0"}};
    }
    if (!non_negative(measurement_noise_std_m)) {
      return {{"dynamic.measurement_noise_std_m", "must be a finite number >= 0"}};
    }
    return std::nullopt;
  }
};

}  // namespace formsim
