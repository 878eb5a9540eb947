#pragma once
/// @file
/// Rotor allocation: collective thrust and body moments to four rotor thrusts, with saturation.

#include <Eigen/Dense>
#include <vector>

#include "formsim/flight/airframe.hpp"

namespace formsim {

/// What the mixer produced.
struct MixerOutput {
  Eigen::Vector4d rotor_thrusts_n = Eigen::Vector4d::Zero();  ///< f_1..f_4, N, within limits
  double roll_pitch_scale = 1.0;  ///< fraction of the roll/pitch moment kept (1: all)
  double yaw_scale = 1.0;         ///< fraction of the yaw moment kept (1: all)
  bool saturated = false;         ///< true if anything had to give
};

/// Inverts the allocation matrix A of the airframe,
///   [T, M_x, M_y, M_z]^T = A f,  A = [1 ...; y_k ...; -x_k ...; s_k c ...]  (k = 1..4),
/// with (x_k, y_k) the rotor positions in B, s_k the yaw signs and c = km/kt, and keeps the rotor
/// thrusts within [f_min, f_max] by giving up, in this order:
///  1. nothing, if f = A^-1 [T, M] fits;
///  2. total thrust: the roll/pitch part is kept and the collective is shifted (a uniform change of
///     all four rotors, which changes no moment) just enough to fit;
///  3. roll/pitch: if their spread alone exceeds f_max - f_min, they are scaled down to fit;
///  4. yaw, first of all: the yaw part is added with the largest factor in [0, 1] that still fits.
/// So the yaw moment is sacrificed first, then total thrust, then roll/pitch authority, which keeps
/// the vehicle upright under saturation (as real flight stacks do).
class Mixer {
 public:
  /// @throws std::invalid_argument if the airframe fails Validate().
  explicit Mixer(const Airframe& airframe);

  MixerOutput Mix(double thrust_n, const Eigen::Vector3d& moment_B_n_m) const;

  /// A (4 x 4): wrench [T, M_B] from rotor thrusts.
  const Eigen::Matrix4d& allocation() const { return allocation_; }

 private:
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double f_min_n_;
  double f_max_n_;
};

/// An allocation of n actuators: [T, M_x, M_y, M_z]^T = A u, each u_j within [u_min_j, u_max_j].
/// A vehicle read from an MJCF model (mujoco/mj_vehicle.hpp) has one: n rotor thrusts, or a thrust
/// and three moments.
struct ActuatorAllocation {
  Eigen::Matrix<double, 4, Eigen::Dynamic> allocation;  ///< A (4 x n), N and N m per ctrl unit
  Eigen::VectorXd u_min;                                ///< low ends of the controls (n)
  Eigen::VectorXd u_max;                                ///< high ends (n), > u_min
};

/// What the allocation mixer produced.
struct AllocationMixerOutput {
  Eigen::VectorXd controls;       ///< u (n), within [u_min, u_max]
  double roll_pitch_scale = 1.0;  ///< fraction of the roll/pitch moment kept (1: all)
  double yaw_scale = 1.0;         ///< fraction of the yaw moment kept (1: all)
  bool saturated = false;         ///< true if anything had to give
};

/// Mixer's saturation priority for any allocation of full row rank. With P = A^+ (n x 4, the
/// Moore-Penrose pseudo-inverse) and its columns p_T, p_x, p_y, p_z, the control is
///   u = alpha p_T + s (p_x M_x + p_y M_y) + k p_z M_z,
/// where p_T is the collective direction (A p_T = e_T: it changes the thrust and no moment), and
///  1. alpha = T, s = k = 1 if that fits;
///  2. total thrust: T is first clamped to the thrusts that u = T p_T can give; alpha is then the
///     T closest to the asked one for which the roll/pitch part fits (the collective shifted just
///     enough, as Mixer shifts all four rotors);
///  3. roll/pitch: s in [0, 1] is the largest for which some alpha fits;
///  4. yaw, first of all: k in [0, 1] is the largest that still fits, alpha and s kept.
/// A per-rotor allocation gives way as Mixer does: for four rotors of one thrust range in a
/// symmetric layout p_T = (1/4, 1/4, 1/4, 1/4) and steps 2 and 3 are Mixer's, in other words.
/// A wrench allocation (a thrust actuator and three moment actuators) has p_T on the thrust
/// actuator only: its moments give way axis by axis, roll and pitch together, yaw first.
class AllocationMixer {
 public:
  /// @throws std::invalid_argument if the sizes disagree, a range is empty, A has not full row
  ///         rank, or zero thrust and moment (u = 0) lies outside the ranges' collective band.
  explicit AllocationMixer(const ActuatorAllocation& allocation);

  AllocationMixerOutput Mix(double thrust_n, const Eigen::Vector3d& moment_B_n_m) const;

  const Eigen::Matrix<double, 4, Eigen::Dynamic>& allocation() const { return allocation_; }
  /// A^+ (n x 4).
  const Eigen::Matrix<double, Eigen::Dynamic, 4>& pseudo_inverse() const { return inverse_; }
  /// The collective thrusts that u = T p_T can give, N: [min_thrust_n(), max_thrust_n()].
  double min_thrust_n() const { return thrust_min_n_; }
  double max_thrust_n() const { return thrust_max_n_; }

 private:
  /// The alphas for which f + alpha p_T fits, or an empty interval (lo > hi).
  std::pair<double, double> CollectiveInterval(const Eigen::VectorXd& f) const;

  Eigen::Matrix<double, 4, Eigen::Dynamic> allocation_;
  Eigen::Matrix<double, Eigen::Dynamic, 4> inverse_;
  Eigen::VectorXd u_min_;
  Eigen::VectorXd u_max_;
  std::vector<bool> moves_with_thrust_;  ///< p_T,j != 0 (beyond rounding)
  double thrust_min_n_ = 0.0;
  double thrust_max_n_ = 0.0;
};

}  // namespace formsim
