#include "formsim/sim/dynamic_params.hpp"

// The gain keys take their fields and ranges from the inner loop's own table (flight knows no
// scenario key; sim, above it, composes).
#include "formsim/flight/inner_loop.hpp"

namespace formsim {

const ParamTable<DynamicParams, InnerLoopParams>& DynamicParamTable() {
  using D = DynamicParams;
  using P = InnerLoopParams;
  // A key that overrides an inner-loop field: that field's unit, range and place.
  const auto gain = [](const char* key, std::optional<double> D::*member, const char* doc) {
    const InnerLoopField& f = InnerLoopFieldNamed(key);
    return Param<D, P>{key, member, f.unit, f.range, doc, f.field};
  };
  const ParamRange non_negative = ParamRange::Closed(0.0, 1e4);
  // The member sits in the DynamicPlantOptions base: EnumOf would make a row of the base.
  const ParamEnum<D> velocity_reference = {
      [](const D& d) { return static_cast<int>(d.velocity_reference); },
      [](D& d, int v) { d.velocity_reference = static_cast<VelocityReference>(v); }};
  // clang-format off
  static const ParamTable<D, P> table = {
    {"airframe", &D::airframe, "", ParamRange::Any(), "preset file models/airframes/<name>.yaml, or an MJCF file <path>.xml (docs/airframes.md)"},
    {"airframe_fnv1a64", &D::airframe_fnv1a64, "", ParamRange::Any(), "FNV-1a 64 hash of an MJCF airframe file (recorded in the resolved copy; given, the file must match; not checked for a preset)"},
    {"inner_loop", &D::inner_loop, "", ParamRange::Any(), "inner-loop gain preset (report, tuned)"},
    {"physics_timestep_s", &D::physics_timestep_s, "s", ParamRange::LeftOpen(0.0, 1.0), "MuJoCo timestep; divides dt_s when flown"},
    {"takeoff_altitude_m", &D::takeoff_altitude_m, "m", ParamRange::LeftOpen(0.0, 1e4), "altitude set-point"},
    {"vehicle_collisions", &D::vehicle_collisions, "", {}, "whether airframes collide with each other"},
    gain("velocity_time_constant_s", &D::velocity_time_constant_s, "tau_v of the horizontal loop"),
    gain("altitude_gain_per_s2", &D::altitude_gain_per_s2, "k_alt"),
    gain("vertical_damping_per_s", &D::vertical_damping_per_s, "k_vz"),
    gain("max_tilt_deg", &D::max_tilt_deg, "tilt limit from vertical"),
    gain("roll_pitch_gain_per_s2", &D::roll_pitch_gain_per_s2, "attitude K_R roll/pitch"),
    gain("roll_pitch_rate_gain_per_s", &D::roll_pitch_rate_gain_per_s, "attitude K_w roll/pitch"),
    gain("yaw_gain_per_s2", &D::yaw_gain_per_s2, "attitude K_R yaw"),
    gain("yaw_rate_gain_per_s", &D::yaw_rate_gain_per_s, "attitude K_w yaw"),
    gain("takeoff_clearance_m", &D::takeoff_clearance_m, "climb before the horizontal loop starts"),
    gain("control_period_s", &D::control_period_s, "how often the inner loop runs (0: every physics step)"),
    {"measurement_noise_std_m", &D::measurement_noise_std_m, "m", non_negative, "replaces measurement.noise_std_m on the dynamic plant"},
    {"seed", &D::seed, "", ParamRange::Any(), "replaces measurement.seed on the dynamic plant"},
    // Causes of the inertia effect, each removable on its own (formsim compare --ablate).
    {"start_airborne", &D::start_airborne, "", {}, "start hovering at takeoff_altitude_m, not on the ground"},
    {"ideal_motors", &D::ideal_motors, "", {}, "rotors give the commanded thrust at once (no motor lag)"},
    {"ideal_attitude", &D::ideal_attitude, "", {}, "the commanded attitude is reached at once"},
    {"motor_time_constant_s", &D::motor_time_constant_s, "s", ParamRange::LeftOpen(0.0, 10.0), "first-order lag of the actuators (empty: an MJCF file's act at once, a preset keeps its file's)"},
    {"aerodynamic_drag", &D::aerodynamic_drag, "", {}, "quadratic drag on the airframe (and its compensation)"},
    {"gravity_estimate", &D::gravity_estimate, "", {}, "the report program's online gravity estimate, where the preset has one"},
    {"velocity_reference", velocity_reference, "", ParamRange::OneOf({"ground", "air"}), "the inner loop's velocity feedback: ground (v) or air (v - wind; docs/air.md)"},
    // Air effects (docs/air.md); written to the resolved scenario only when on.
    {"ground_effect", &D::ground_effect, "", {}, "rotor thrust grows near the ground: T / T_inf = 1 / (1 - (R / 4z)^2), held below z = R / 2"},
    {"downwash", &D::downwash, "", {}, "a vehicle below another is pushed down by its rotor wake"},
  };
  // clang-format on
  return table;
}

}  // namespace formsim
