#include "formsim/flight/inner_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "formsim/core/format.hpp"

namespace formsim {
namespace {

// The reference program's attitude gains (N m per rad, N m per rad/s) and inertia (kg m^2), for
// the "report" preset's normalised gains.
constexpr double kReferenceKr_n_m = 5e-3;
constexpr double kReferenceKw_n_m_s = 1e-2;
constexpr double kReferenceJxx = 7.5e-3;
constexpr double kReferenceJzz = 1.3e-2;

InnerLoopParams ReportPreset() {
  InnerLoopParams p;
  p.velocity_time_constant_s = 10.0;  // k_v = 0.1 1/s
  p.altitude_gain_per_s2 = 0.01;
  p.vertical_damping_per_s = 1.0;
  p.max_tilt_deg = 20.0;
  p.attitude.roll_pitch_gain_per_s2 = kReferenceKr_n_m / kReferenceJxx;
  p.attitude.roll_pitch_rate_gain_per_s = kReferenceKw_n_m_s / kReferenceJxx;
  p.attitude.yaw_gain_per_s2 = kReferenceKr_n_m / kReferenceJzz;
  p.attitude.yaw_rate_gain_per_s = kReferenceKw_n_m_s / kReferenceJzz;
  // No take-off gate: the report's program ran its horizontal loop from t = 0, the vehicle held
  // on the ground until its thrust exceeded its weight (reference-implementation.md).
  p.takeoff_clearance_m = 0.0;
  p.control_period_s = 0.01;  // its program stepped the controller with the rest, every 0.01 s
  p.drag_compensation = true;
  p.gravity_estimate = InnerLoopParams::GravityEstimate{};  // 9.8 m/s^2, 0.1, 5e-3
  return p;
}

InnerLoopParams TunedPreset() {
  InnerLoopParams p;
  p.velocity_time_constant_s = 1.0;
  p.altitude_gain_per_s2 = 4.0;  // natural frequency 2 rad/s, critically damped
  p.vertical_damping_per_s = 4.0;
  p.max_tilt_deg = 35.0;
  p.attitude.roll_pitch_gain_per_s2 = 25.0;  // natural frequency 5 rad/s, damping 0.8
  p.attitude.roll_pitch_rate_gain_per_s = 8.0;
  p.attitude.yaw_gain_per_s2 = 4.0;
  p.attitude.yaw_rate_gain_per_s = 4.0;
  p.takeoff_clearance_m = 0.05;
  p.drag_compensation = true;
  p.gravity_estimate.enabled = false;  // a tuned vehicle knows g
  p.control_period_s = 0.0;            // at every physics step (500 Hz by default)
  return p;
}

}  // namespace

const std::vector<InnerLoopField>& InnerLoopFieldTable() {
  using P = InnerLoopParams;
  using A = AttitudeGains;
  const ParamRange non_negative = ParamRange::Closed(0.0, 1e4);
  // Upper bounds: gains a thousand times the tuned preset's are no longer a controller a motor
  // could follow; 100 s of velocity lag is no longer a rotorcraft.
  // clang-format off
  static const std::vector<InnerLoopField> table = {
    {"velocity_time_constant_s", &FieldOf<&P::velocity_time_constant_s>, "s", ParamRange::LeftOpen(0.0, 100.0)},
    {"altitude_gain_per_s2", &FieldOf<&P::altitude_gain_per_s2>, "1/s^2", ParamRange::LeftOpen(0.0, 1e4)},
    {"vertical_damping_per_s", &FieldOf<&P::vertical_damping_per_s>, "1/s", ParamRange::LeftOpen(0.0, 1e3)},
    {"max_tilt_deg", &FieldOf<&P::max_tilt_deg>, "deg", ParamRange::LeftOpen(0.0, 80.0)},
    {"roll_pitch_gain_per_s2", &FieldOf<&P::attitude, &A::roll_pitch_gain_per_s2>, "1/s^2", ParamRange::LeftOpen(0.0, 1e5)},
    {"roll_pitch_rate_gain_per_s", &FieldOf<&P::attitude, &A::roll_pitch_rate_gain_per_s>, "1/s", ParamRange::LeftOpen(0.0, 1e4)},
    {"yaw_gain_per_s2", &FieldOf<&P::attitude, &A::yaw_gain_per_s2>, "1/s^2", ParamRange::LeftOpen(0.0, 1e5)},
    {"yaw_rate_gain_per_s", &FieldOf<&P::attitude, &A::yaw_rate_gain_per_s>, "1/s", ParamRange::LeftOpen(0.0, 1e4)},
    {"takeoff_clearance_m", &FieldOf<&P::takeoff_clearance_m>, "m", non_negative},
    {"control_period_s", &FieldOf<&P::control_period_s>, "s", ParamRange::Closed(0.0, 1.0)},
  };
  // clang-format on
  return table;
}

const InnerLoopField& InnerLoopFieldNamed(const std::string& name) {
  for (const InnerLoopField& f : InnerLoopFieldTable()) {
    if (name == f.name) return f;
  }
  throw std::out_of_range("no inner-loop field '" + name + "'");
}

void InnerLoopParams::Validate() const {
  InnerLoopParams copy = *this;  // the rows reach a field through a non-const reference
  for (const InnerLoopField& f : InnerLoopFieldTable()) {
    const double v = f.field(copy);
    if (!f.range.Contains(v)) {
      throw std::invalid_argument(std::string("inner loop ") + f.name + ": " + f.range.Rule() +
                                  ", got " + FormatNumber(v));
    }
  }
}

std::vector<std::string> InnerLoopPresetNames() { return {"report", "tuned"}; }

InnerLoopParams InnerLoopPreset(const std::string& name) {
  if (name == "report") return ReportPreset();
  if (name == "tuned") return TunedPreset();
  std::string list;
  for (const std::string& n : InnerLoopPresetNames()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("dynamic.inner_loop: unknown preset \"" + name +
                              "\" (available: " + list + ")");
}

double InnerLoopPresetVelocityTimeConstant(const std::string& preset) {
  return InnerLoopPreset(preset).velocity_time_constant_s;
}

InnerLoop::InnerLoop(const Airframe& airframe, const InnerLoopParams& params, double gravity_mps2)
    : airframe_(airframe),
      params_(params),
      gravity_mps2_(gravity_mps2),
      tan_max_tilt_(std::tan(params.max_tilt_deg * M_PI / 180.0)),
      attitude_(airframe.inertia_kg_m2(), params.attitude),
      mixer_(std::in_place, airframe) {
  params_.Validate();
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) {
    throw std::invalid_argument("gravity must be a finite number > 0");
  }
  Reset(0.0);
}

InnerLoop::InnerLoop(const Airframe& airframe, const Eigen::Matrix3d& inertia_B_kg_m2,
                     const ActuatorAllocation& allocation, const InnerLoopParams& params,
                     double gravity_mps2)
    : airframe_(airframe),
      params_(params),
      gravity_mps2_(gravity_mps2),
      tan_max_tilt_(std::tan(params.max_tilt_deg * M_PI / 180.0)),
      attitude_(inertia_B_kg_m2, params.attitude),
      allocation_mixer_(std::in_place, allocation) {
  params_.Validate();
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) {
    throw std::invalid_argument("gravity must be a finite number > 0");
  }
  if (!(std::isfinite(airframe.mass_kg) && airframe.mass_kg > 0.0)) {
    throw std::invalid_argument("mass_kg: must be a finite number > 0");
  }
  Reset(0.0);
}

void InnerLoop::Reset(double start_altitude_m, bool airborne) {
  start_altitude_m_ = start_altitude_m;
  airborne_ = airborne;
  lifted_off_ = airborne;
  // A vehicle that starts in the air starts in the hover its climb would end in (g_hat = g).
  g_hat_mps2_ = params_.gravity_estimate.enabled && !airborne
                    ? params_.gravity_estimate.initial_mps2
                    : gravity_mps2_;
}

InnerLoopOutput InnerLoop::Update(const VehicleState& s, const InnerLoopSetpoint& sp,
                                  double dt_s) {
  InnerLoopOutput out;
  const double m = airframe_.mass_kg;
  const double climbed_m = s.p_W_m.z() - start_altitude_m_;
  if (!airborne_ && climbed_m >= params_.takeoff_clearance_m) airborne_ = true;
  if (!lifted_off_ && climbed_m >= kLiftOffHeight_m) lifted_off_ = true;
  const double altitude_error_m = sp.altitude_m - s.p_W_m.z();

  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (airborne_) {
    a.head<2>() = (sp.v_ref_W_xy_mps - s.v_W_mps.head<2>()) / params_.velocity_time_constant_s;
  }
  a.z() = (g_hat_mps2_ - gravity_mps2_) + params_.altitude_gain_per_s2 * altitude_error_m -
          params_.vertical_damping_per_s * s.v_W_mps.z();
  if (params_.gravity_estimate.enabled) {
    g_hat_mps2_ += dt_s * (params_.gravity_estimate.altitude_gain_per_s3 * altitude_error_m -
                           params_.gravity_estimate.climb_rate_gain_per_s2 * s.v_W_mps.z());
  }
  if (params_.drag_compensation) {
    Eigen::Vector3d drag_accel = (airframe_.linear_drag_coefficient_n_s2_per_m2 / m) *
                                 s.v_W_mps.cwiseProduct(s.v_W_mps.cwiseAbs());
    if (!airborne_) drag_accel.head<2>().setZero();
    a += drag_accel;
  }

  // Thrust vector, vertical part first, then the tilt limit on the horizontal part.
  Eigen::Vector3d F = m * (a + Eigen::Vector3d(0.0, 0.0, gravity_mps2_));
  F.z() = std::max(F.z(), 0.1 * m * gravity_mps2_);
  const double horizontal = F.head<2>().norm();
  const double horizontal_max = F.z() * tan_max_tilt_;
  if (horizontal > horizontal_max) F.head<2>() *= horizontal_max / horizontal;
  out.a_des_W_mps2 = F / m - Eigen::Vector3d(0.0, 0.0, gravity_mps2_);

  // Desired attitude: b3 along F, b1 as close to the heading as b3 allows.
  const Eigen::Vector3d b3 = F.normalized();
  const Eigen::Vector3d heading(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0.0);
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  out.R_WD.col(0) = b2.cross(b3);
  out.R_WD.col(1) = b2;
  out.R_WD.col(2) = b3;

  out.thrust_n = std::max(0.0, F.dot(s.R_WB.col(2)));
  out.moment_B_n_m = attitude_.Moment(s.R_WB, s.w_B_radps, out.R_WD);
  if (params_.drag_compensation) {
    out.moment_B_n_m += airframe_.angular_drag_coefficient_n_m_s2 *
                        s.w_B_radps.cwiseProduct(s.w_B_radps.cwiseAbs());
  }
  if (mixer_) {
    out.mix = mixer_->Mix(out.thrust_n, out.moment_B_n_m);
    out.rotor_thrusts_n = out.mix.rotor_thrusts_n;
  } else {
    AllocationMixerOutput mixed = allocation_mixer_->Mix(out.thrust_n, out.moment_B_n_m);
    out.mix.saturated = mixed.saturated;
    out.mix.roll_pitch_scale = mixed.roll_pitch_scale;
    out.mix.yaw_scale = mixed.yaw_scale;
    out.controls = std::move(mixed.controls);
  }
  return out;
}

}  // namespace formsim
