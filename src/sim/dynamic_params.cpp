#include "formsim/sim/dynamic_params.hpp"

// Only InnerLoopParams' layout is used here (the rows' FieldOf<...> are inline), no flight symbol:
// formsim_sim does not link formsim_flight; formsim_flight links formsim_sim, for Validate.
#include "formsim/flight/inner_loop.hpp"

namespace formsim {

const ParamTable<DynamicParams, InnerLoopParams>& DynamicParamTable() {
  using D = DynamicParams;
  using P = InnerLoopParams;
  using A = AttitudeGains;
  const ParamRange positive = ParamRange::Positive();
  const ParamRange non_negative = ParamRange::NonNegative();
  // clang-format off
  static const ParamTable<D, P> table = {
    {"airframe", &D::airframe, "", ParamRange::Any(), "preset file models/airframes/<name>.yaml"},
    {"inner_loop", &D::inner_loop, "", ParamRange::Any(), "inner-loop gain preset (report, tuned)"},
    {"physics_timestep_s", &D::physics_timestep_s, "s", positive, "MuJoCo timestep; divides dt_s when flown"},
    {"takeoff_altitude_m", &D::takeoff_altitude_m, "m", positive, "altitude set-point"},
    {"vehicle_collisions", &D::vehicle_collisions, "", {}, "whether airframes collide with each other"},
    {"velocity_time_constant_s", &D::velocity_time_constant_s, "s", positive, "tau_v of the horizontal loop", &FieldOf<&P::velocity_time_constant_s>},
    {"altitude_gain_per_s2", &D::altitude_gain_per_s2, "1/s^2", positive, "k_alt", &FieldOf<&P::altitude_gain_per_s2>},
    {"vertical_damping_per_s", &D::vertical_damping_per_s, "1/s", positive, "k_vz", &FieldOf<&P::vertical_damping_per_s>},
    {"max_tilt_deg", &D::max_tilt_deg, "deg", ParamRange::LeftOpen(0.0, 80.0), "tilt limit from vertical", &FieldOf<&P::max_tilt_deg>},
    {"roll_pitch_gain_per_s2", &D::roll_pitch_gain_per_s2, "1/s^2", positive, "attitude K_R roll/pitch", &FieldOf<&P::attitude, &A::roll_pitch_gain_per_s2>},
    {"roll_pitch_rate_gain_per_s", &D::roll_pitch_rate_gain_per_s, "1/s", positive, "attitude K_w roll/pitch", &FieldOf<&P::attitude, &A::roll_pitch_rate_gain_per_s>},
    {"yaw_gain_per_s2", &D::yaw_gain_per_s2, "1/s^2", positive, "attitude K_R yaw", &FieldOf<&P::attitude, &A::yaw_gain_per_s2>},
    {"yaw_rate_gain_per_s", &D::yaw_rate_gain_per_s, "1/s", positive, "attitude K_w yaw", &FieldOf<&P::attitude, &A::yaw_rate_gain_per_s>},
    {"takeoff_clearance_m", &D::takeoff_clearance_m, "m", non_negative, "climb before the horizontal loop starts", &FieldOf<&P::takeoff_clearance_m>},
    {"control_period_s", &D::control_period_s, "s", non_negative, "how often the inner loop runs (0: every physics step)", &FieldOf<&P::control_period_s>},
    {"measurement_noise_std_m", &D::measurement_noise_std_m, "m", non_negative, "replaces measurement.noise_std_m on the dynamic plant"},
    {"seed", &D::seed, "", ParamRange::Any(), "replaces measurement.seed on the dynamic plant"},
    // Causes of the inertia effect, each removable on its own (formsim compare --ablate).
    {"start_airborne", &D::start_airborne, "", {}, "start hovering at takeoff_altitude_m, not on the ground"},
    {"ideal_motors", &D::ideal_motors, "", {}, "rotors give the commanded thrust at once (no motor lag)"},
    {"ideal_attitude", &D::ideal_attitude, "", {}, "the commanded attitude is reached at once"},
    {"aerodynamic_drag", &D::aerodynamic_drag, "", {}, "quadratic drag on the airframe (and its compensation)"},
    {"gravity_estimate", &D::gravity_estimate, "", {}, "the report program's online gravity estimate, where the preset has one"},
  };
  // clang-format on
  return table;
}

}  // namespace formsim
