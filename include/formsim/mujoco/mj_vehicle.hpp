#pragma once
/// @file
/// A rotorcraft read from a compiled MuJoCo model: its free body, mass properties, actuation and
/// mixer, and whether it can hover.
///
/// Frames (formsim/model/frames.hpp): the MuJoCo world W is ENU (z up, gravity along -z); the
/// vehicle frame B is the free body's own frame, FLU (x forward, y left, z up). Every vector and
/// tensor here is expressed in B, with positions measured from B's origin (the free joint's
/// anchor), unless its name says otherwise.
///
/// The vehicle's control is the model's ctrl vector u (one entry per recognised actuator, in the
/// order of `actuator_ids`). For a MuJoCo motor (gain g, no bias, no activation dynamics) the
/// actuator force is g u, applied as the 6-vector gear (force, moment) in the frame of the
/// actuator's site S. Its wrench on the vehicle, about the centre of mass c, in B, is
///   F_B = g R_BS gear[0:3] u,   M_B = (r_S - c) x F_B + g R_BS gear[3:6] u,
/// with r_S and R_BS the site's position and orientation in B. Stacking the thrust F_B,z and M_B
/// of every actuator gives the allocation matrix A (4 x n): [T, M_x, M_y, M_z]^T = A u.

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "formsim/flight/mixer.hpp"

namespace formsim {

/// How the vehicle's actuators make its wrench.
enum class MjActuation {
  /// n >= 3 motors on sites, each a force along body z with a yaw torque proportional to it
  /// (gear = 0 0 1 0 0 c in the site frame): one actuator per rotor.
  kPerRotor,
  /// One motor with a force along body z (the collective thrust) and three with pure moments
  /// (gear 0 0 0 1 0 0, 0 0 0 0 1 0, 0 0 0 0 0 1, any scale or sign), all on one site.
  kWrench,
};

/// "per_rotor" or "wrench".
const char* MjActuationName(MjActuation actuation);

/// One rotor of a per-rotor vehicle.
struct MjRotor {
  std::string actuator_name;
  int actuator_id = -1;
  /// Position of the rotor's site in B, m (from B's origin, not from the centre of mass).
  Eigen::Vector3d position_B_m = Eigen::Vector3d::Zero();
  /// Rotor thrust per unit of ctrl, N: the motor gain times the gear's force along the site's z.
  double thrust_per_ctrl_n = 1.0;
  /// Yaw moment per newton of thrust, m (gear[5] / gear[2]); its sign is the rotor's turning sense
  /// (positive: a moment about +z_B, the reaction of a rotor turning clockwise seen from above).
  double yaw_moment_per_thrust_m = 0.0;
  double min_thrust_n = 0.0;  ///< thrust at the low end of ctrlrange, N
  double max_thrust_n = 0.0;  ///< thrust at the high end of ctrlrange, N
};

/// The vehicle of a compiled model (ReadMjVehicle). Fixed once read.
struct MjVehicle {
  std::string body_name;  ///< the free body
  int body_id = -1;

  /// Mass of the free body's subtree (mjModel::body_subtreemass), kg.
  double mass_kg = 0.0;
  /// Centre of mass of the subtree in B, m.
  Eigen::Vector3d com_B_m = Eigen::Vector3d::Zero();
  /// Inertia tensor of the subtree about its centre of mass, in B's axes, kg m^2:
  ///   J = sum_b [ R_b diag(I_b) R_b^T + m_b (|d_b|^2 1 - d_b d_b^T) ],  d_b = p_b - c,
  /// over the subtree's bodies b, with p_b, R_b their inertial frames in B (the model's
  /// qpos0 configuration) and I_b their principal moments.
  Eigen::Matrix3d inertia_B_kg_m2 = Eigen::Matrix3d::Zero();
  /// True if J is diagonal in B: every off-diagonal entry at most 1e-9 of its largest diagonal
  /// entry (MuJoCo stores principal moments and a quaternion, so a diagonal tensor comes back
  /// with off-diagonal rounding, not zeros).
  bool inertia_is_diagonal = true;
  /// Gravitational acceleration's magnitude |mjOption::gravity|, m/s^2.
  double gravity_m_s2 = 0.0;

  MjActuation actuation = MjActuation::kPerRotor;
  /// Model actuator ids, in the order of the columns of `allocation` and the entries of u.
  std::vector<int> actuator_ids;
  std::vector<std::string> actuator_names;
  std::vector<double> actuator_gains;  ///< the motors' gains g (gainprm[0]), force per ctrl unit
  Eigen::VectorXd ctrl_min;  ///< low ends of ctrlrange, one per actuator, ctrl units
  Eigen::VectorXd ctrl_max;  ///< high ends of ctrlrange
  /// Per rotor (kPerRotor only; empty for kWrench), in the order of `actuator_ids`.
  std::vector<MjRotor> rotors;

  /// A (4 x n): [T, M_x, M_y, M_z]^T = A u, with T the force along z_B (N) and M_B the moment
  /// about the centre of mass in B (N m). For kPerRotor, column k is
  ///   t_k [1, (y_k - c_y), -(x_k - c_x), s_k]^T,  t_k = thrust_per_ctrl_n, s_k = yaw coefficient,
  /// (rotor k at (x_k, y_k, z_k) in B; its height does not enter, its force being along z_B).
  Eigen::Matrix<double, 4, Eigen::Dynamic> allocation;
  /// A^+ (n x 4), the Moore-Penrose pseudo-inverse: u = A^+ [T, M]^T is the least-norm control
  /// that gives the wrench (A has full row rank: ReadMjVehicle refuses a vehicle without it).
  Eigen::Matrix<double, Eigen::Dynamic, 4> mixer;

  /// Largest total thrust along z_B within ctrlrange, N: sum over the actuators of
  /// max(A_0j ctrl_min_j, A_0j ctrl_max_j).
  double max_thrust_n = 0.0;

  /// Weight m |g|, N.
  double weight_n() const { return mass_kg * gravity_m_s2; }
  /// max_thrust_n / weight_n() (> 1 for any vehicle ReadMjVehicle returns).
  double thrust_to_weight() const { return max_thrust_n / weight_n(); }
  /// Control for a wrench: u = A^+ [thrust_n, moment_B_n_m]^T (not clamped to ctrlrange).
  Eigen::VectorXd ControlFor(double thrust_n, const Eigen::Vector3d& moment_B_n_m) const;
  /// Control that hovers: ControlFor(weight_n(), 0).
  Eigen::VectorXd HoverControl() const;
  /// A and the ctrlranges, for the inner loop's AllocationMixer.
  ActuatorAllocation Allocation() const { return {allocation, ctrl_min, ctrl_max}; }
};

/// Reads the vehicle of @p model: the one body with a free joint, its subtree's mass, centre of
/// mass and inertia, and the actuators that act on it (trntype site, on a site of the subtree),
/// recognised as MjActuation::kPerRotor or kWrench. Every actuator must be a plain motor
/// (gaintype fixed, biastype none, dyntype none) with ctrllimited and a ctrlrange, and every one
/// of the model's actuators must take part.
/// @throws std::invalid_argument with a message that says what was found and what is expected if
///   - no body, or more than one, has a free joint (the free bodies are named);
///   - an actuator is not on a site of the free body's subtree, is not a plain motor, or has no
///     ctrlrange;
///   - the actuators are neither kind (no actuator with a force along z_B, a force not along z_B,
///     fewer than three rotors, a wrench set not on one site, ...), or A has not full row rank;
///   - the vehicle cannot hover: max_thrust_n <= weight_n(), or the hover control HoverControl()
///     lies outside ctrlrange.
MjVehicle ReadMjVehicle(const mjModel& model);

}  // namespace formsim
