#pragma once
/// @file
/// A quadrotor's inner loop: horizontal velocity and altitude set-points to rotor thrusts.
/// Pure (Eigen and the standard library): the MuJoCo plant feeds it states and applies its output.
///
/// Frames: the world frame W is z-up (the plant uses ENU: x East, y North, z Up); the body frame B
/// is FLU (see airframe.hpp). The loop, every physics step:
///  1. take-off latch: the horizontal loop acts once the vehicle has climbed takeoff_clearance_m
///     above its start (0: from the start, as the report's program did);
///  2. desired acceleration a_W:
///       horizontal (once latched)   a_xy = (v_ref - v_xy) / tau_v     (first-order response,
///                                                                      tau_v)
///       vertical                    a_z  = (g_hat - g) + k_alt (z_ref - z) - k_vz v_z
///     where g_hat is the online gravity estimate of the report's program when
///     gravity_estimate.enabled (d g_hat/dt = -k_gv v_z + k_ge (z_ref - z), integrated with the
///     physics step; in effect an integral term on the altitude error), else g_hat = g;
///     plus, if drag_compensation, the airframe's known drag (CDl / m) v |v| per axis;
///  3. thrust vector F_W = m (a_W + g e_z); its vertical part kept >= 0.1 m g and its tilt limited
///     to max_tilt_deg by shrinking the horizontal part (altitude before horizontal motion);
///  4. desired attitude R_WD: b3 = F_W / |F_W|, heading yaw_rad; collective T = F_W . (R_WB e_z);
///  5. body moment from the geometric attitude controller (attitude_controller.hpp), plus the drag
///     moment CDr w |w| if drag_compensation;
///  6. rotor thrusts from the mixer (mixer.hpp), which keeps thrust and roll/pitch before yaw; for a
///     vehicle of any actuation, its controls from the AllocationMixer, with the same priority.
///
/// The gains are per unit mass and inertia (accelerations per error), so that one preset gives
/// the same closed loop to any vehicle: the force is m a_W, the moment J (-K_R e_R - K_w e_w) +
/// w x J w. With the inner loops' attitude lag short, the closed-loop responses of the "tuned"
/// preset are: horizontal velocity first order with tau_v = 1 s; altitude second order with
/// natural frequency sqrt(k_alt) = 2 rad/s and damping k_vz / (2 sqrt(k_alt)) = 1; roll and pitch
/// second order with natural frequency sqrt(K_R) = 5 rad/s and damping K_w / (2 sqrt(K_R)) = 0.8;
/// yaw 2 rad/s with damping 1. Mass and inertia leave them unchanged while the actuators do not
/// saturate.

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "formsim/core/param_table.hpp"
#include "formsim/flight/airframe.hpp"
#include "formsim/flight/attitude_controller.hpp"
#include "formsim/flight/mixer.hpp"

namespace formsim {

/// Gains of the inner loop. Every number is also a scenario key `dynamic.<field>` that overrides the
/// preset chosen by `dynamic.inner_loop`; its unit and range are that key's row of
/// DynamicParamTable() (sim/dynamic_params.hpp), which Validate() applies. The defaults are the
/// "report" preset, field by field (a test checks it).
struct InnerLoopParams {
  /// tau_v of the horizontal velocity response, s (> 0). The report's vehicle: k_v = 0.1 1/s.
  double velocity_time_constant_s = 10.0;
  /// k_alt: vertical acceleration per metre of altitude error, 1/s^2 (> 0).
  double altitude_gain_per_s2 = 0.01;
  /// k_vz: vertical acceleration per m/s of climb rate, 1/s (> 0). The reference program wrote
  /// thrust = m (g + k_alt e_alt + k_vz v_z); read as damping, the v_z term must oppose the climb
  /// rate, which is the sign used here.
  double vertical_damping_per_s = 1.0;
  double max_tilt_deg = 20.0;  ///< largest commanded tilt from vertical, deg (in (0, 80])
  AttitudeGains attitude;      ///< keys dynamic.roll_pitch_gain_per_s2 etc.
  /// The horizontal loop waits until the vehicle is this far above its start, m (>= 0; 0: it
  /// acts from the start, as in the report's program).
  double takeoff_clearance_m = 0.0;
  /// How often the loop runs, s (>= 0; 0: at every physics step). The plant holds its rotor
  /// commands in between. The report's program stepped everything, its controller included, at
  /// 0.01 s (reference-implementation.md, "Vehicle").
  double control_period_s = 0.01;
  /// Feed the airframe's modelled drag forward (the reference program compensated drag online).
  bool drag_compensation = true;
  /// The report program's online gravity estimate (reference-implementation.md, "Inner loop"):
  /// its thrust is m (g_hat + k_alt e - k_vz v_z) with g_hat starting at 9.8 m/s^2 (true: 9.81)
  /// and d g_hat/dt = -k_gv v_z + k_ge e (z up, e = z_ref - z). Disabled: g_hat = g, exactly.
  struct GravityEstimate {
    bool enabled = true;
    double initial_mps2 = 9.8;            ///< g_hat(0), m/s^2 (> 0)
    double climb_rate_gain_per_s2 = 0.1;  ///< k_gv, 1/s^2 (>= 0)
    double altitude_gain_per_s3 = 5e-3;   ///< k_ge, 1/s^3 (>= 0)
  } gravity_estimate;

  /// Checks every tunable field against its range (InnerLoopFieldTable()).
  /// @throws std::invalid_argument whose message starts with "inner loop " and the field's name
  ///         ("inner loop velocity_time_constant_s: must be in (0, 100], got 0").
  void Validate() const;
};

/// One tunable number of InnerLoopParams: its name, where it lives, its unit and its range. The
/// scenario's dynamic.* keys that override a field take its range and its place from this row.
struct InnerLoopField {
  const char* name;                     ///< "max_tilt_deg"
  double& (*field)(InnerLoopParams&);   ///< FieldOf<&InnerLoopParams::max_tilt_deg>
  const char* unit;                     ///< "deg"
  ParamRange range;
};

/// Every tunable number of InnerLoopParams, with its range.
const std::vector<InnerLoopField>& InnerLoopFieldTable();

/// The row of InnerLoopFieldTable() named @p name. @throws std::out_of_range if none is.
const InnerLoopField& InnerLoopFieldNamed(const std::string& name);

/// Preset names, in the order listed in messages: "report", "tuned".
std::vector<std::string> InnerLoopPresetNames();

/// The named preset:
/// - "report": behaves like the vehicle of the report's program (reference-implementation.md):
///   tau_v = 10 s, k_alt = 0.01 1/s^2, k_vz = 1 1/s (so the climb to 4 m takes minutes: about 0.35
///   m at t = 10 s, 98% after 400 s), attitude gains k_R = 5e-3 N m, k_w = 1e-2 N m s of that
///   program divided by its inertia.
/// - "tuned": a well-tuned real quadrotor: tau_v = 1 s, a critically damped altitude loop with a
///   natural frequency of 2 rad/s (take-off to 4 m in about 4 s), and an attitude loop of 5 rad/s
///   (damping 0.8), still stable and well damped with the report airframe's slow 0.18 s motors.
///   With tau_v = 0.8 s the attitude loop's lag (about 2 zeta / omega = 0.3 s) made the velocity
///   response of the Crazyflie 11% slower than first order; at 1 s both airframes stay within 6%.
/// @throws std::invalid_argument for an unknown name, listing the presets.
InnerLoopParams InnerLoopPreset(const std::string& name);

/// tau_v of the named preset, s (what the lagged plant mimics). @throws like InnerLoopPreset.
double InnerLoopPresetVelocityTimeConstant(const std::string& preset);

/// A vehicle's rigid-body state.
struct VehicleState {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();      ///< centre of mass in W
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();    ///< velocity in W
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();   ///< body axes in W
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();  ///< angular velocity in B
};

/// What the inner loop is asked to hold.
struct InnerLoopSetpoint {
  Eigen::Vector2d v_ref_W_xy_mps = Eigen::Vector2d::Zero();  ///< horizontal velocity (W x, y)
  double altitude_m = 0.0;                                   ///< z of the centre of mass in W
  double yaw_rad = 0.0;  ///< heading of the body x axis from W x, counter-clockwise
};

/// One update's result and the intermediate quantities, for logging and tests.
struct InnerLoopOutput {
  Eigen::Vector4d rotor_thrusts_n = Eigen::Vector4d::Zero();  ///< commands f_1..f_4, N
  Eigen::Vector3d a_des_W_mps2 = Eigen::Vector3d::Zero();     ///< after the tilt limit
  Eigen::Matrix3d R_WD = Eigen::Matrix3d::Identity();         ///< desired attitude
  double thrust_n = 0.0;                                      ///< collective T asked of the mixer
  Eigen::Vector3d moment_B_n_m = Eigen::Vector3d::Zero();     ///< moment asked of the mixer
  /// The four-rotor mixer's output; with an actuator allocation, only its saturated,
  /// roll_pitch_scale and yaw_scale are set (those of the AllocationMixer).
  MixerOutput mix;
  /// With an actuator allocation: the controls u (one per actuator); else empty.
  Eigen::VectorXd controls;
};

/// The inner loop of one vehicle. Model (airframe, gains) fixed at construction; the take-off
/// latch is its only state.
class InnerLoop {
 public:
  /// @throws std::invalid_argument if the airframe or the gains fail Validate(), or gravity <= 0.
  InnerLoop(const Airframe& airframe, const InnerLoopParams& params, double gravity_mps2 = 9.81);
  /// A vehicle of any actuation (an MJCF airframe, mujoco/mj_vehicle.hpp): @p airframe gives the
  /// mass and the drag to compensate, @p inertia_B_kg_m2 the full inertia tensor the attitude
  /// controller uses, and @p allocation the AllocationMixer that turns thrust and moment into
  /// controls (InnerLoopOutput::controls; rotor_thrusts_n stays zero).
  /// @throws std::invalid_argument if the gains fail Validate(), the allocation is refused, or
  ///         gravity <= 0.
  InnerLoop(const Airframe& airframe, const Eigen::Matrix3d& inertia_B_kg_m2,
            const ActuatorAllocation& allocation, const InnerLoopParams& params,
            double gravity_mps2 = 9.81);

  /// Starts a flight from rest at @p start_altitude_m (z of the centre of mass); @p airborne skips
  /// the take-off latch (a vehicle that starts in the air). The gravity estimate restarts at its
  /// initial value.
  void Reset(double start_altitude_m, bool airborne = false);

  /// One update for the present @p state; @p dt_s (> 0) is how long its output will be held (the
  /// physics step), over which the gravity estimate is integrated (explicit Euler, as the report's
  /// program did).
  InnerLoopOutput Update(const VehicleState& state, const InnerLoopSetpoint& setpoint, double dt_s);

  /// True once the horizontal loop acts (the take-off latch of step 1).
  bool airborne() const { return airborne_; }
  /// True once the vehicle has climbed kLiftOffHeight_m above its start: from then on, touching
  /// the ground is a crash. Independent of takeoff_clearance_m, so that no setting of the latch
  /// can make a vehicle still sitting on the ground count as crashed.
  bool lifted_off() const { return lifted_off_; }
  static constexpr double kLiftOffHeight_m = 0.05;
  /// The gravity estimate g_hat, m/s^2 (g itself when the estimate is disabled).
  double gravity_estimate_mps2() const { return g_hat_mps2_; }
  const InnerLoopParams& params() const { return params_; }
  const Airframe& airframe() const { return airframe_; }

 private:
  Airframe airframe_;
  InnerLoopParams params_;
  double gravity_mps2_;
  double tan_max_tilt_;
  GeometricAttitudeController attitude_;
  std::optional<Mixer> mixer_;                        ///< four rotors (Airframe)
  std::optional<AllocationMixer> allocation_mixer_;   ///< any actuation
  double start_altitude_m_ = 0.0;
  bool airborne_ = false;
  bool lifted_off_ = false;
  double g_hat_mps2_ = 0.0;
};

}  // namespace formsim
