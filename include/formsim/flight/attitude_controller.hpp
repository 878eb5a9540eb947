#pragma once
/// @file
/// Geometric attitude control on SO(3) (T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking
/// control of a quadrotor UAV on SE(3)", IEEE CDC 2010), in its set-point form.

#include <Eigen/Dense>

namespace formsim {

/// Gains normalised by the inertia (angular-acceleration units), so that one set of gains means
/// the same closed-loop dynamics on airframes of very different size: the applied gain matrices
/// are J K_R and J K_w. Roll and pitch share a gain; yaw has its own.
/// The defaults are the "report" preset's (inner_loop.hpp): the reference program's k_R = 5e-3 N m
/// and k_w = 1e-2 N m s divided by its inertia, J_xx = J_yy = 7.5e-3 and J_zz = 1.3e-2 kg m^2.
struct AttitudeGains {
  double roll_pitch_gain_per_s2 = 5e-3 / 7.5e-3;      ///< K_R roll/pitch, 1/s^2 (> 0), 0.6667
  double roll_pitch_rate_gain_per_s = 1e-2 / 7.5e-3;  ///< K_w roll/pitch, 1/s (> 0), 1.3333
  double yaw_gain_per_s2 = 5e-3 / 1.3e-2;             ///< K_R yaw, 1/s^2 (> 0), 0.3846
  double yaw_rate_gain_per_s = 1e-2 / 1.3e-2;         ///< K_w yaw, 1/s (> 0), 0.7692
};

/// With R = R_WB, R_d = R_WD (desired), w = w_B:
///   e_R = 1/2 vee(R_d^T R - R^T R_d),   e_w = w   (the desired body rate is zero),
///   M_B = J (-K_R e_R - K_w e_w) + w x J w.
/// Lee et al. add -J (w^ R^T R_d w_d - R^T R_d w_d_dot), which vanishes for w_d = 0; the
/// set-points here (tilt from a velocity loop, constant yaw) change slowly against the attitude
/// loop, so the set-point form is the standard simplification. Almost-global: exponentially stable
/// for attitude errors below 90 deg, and stable for all but the error of exactly 180 deg.
class GeometricAttitudeController {
 public:
  /// @param inertia_B_kg_m2 J about the centre of mass in body axes.
  GeometricAttitudeController(const Eigen::Matrix3d& inertia_B_kg_m2, const AttitudeGains& gains);

  /// Body moment M_B (N m) that turns R_WB towards R_WD.
  Eigen::Vector3d Moment(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& w_B_radps,
                         const Eigen::Matrix3d& R_WD) const;

  /// e_R = 1/2 vee(R_d^T R - R^T R_d); |e_R| = sin(angle) for a rotation about one axis.
  static Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_WB, const Eigen::Matrix3d& R_WD);

 private:
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d k_R_;
  Eigen::Vector3d k_w_;
};

}  // namespace formsim
