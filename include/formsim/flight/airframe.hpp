#pragma once
/// @file
/// A quadrotor airframe as plain data: mass, geometry, inertia, rotor and drag constants.
///
/// Body frame B is FLU (x forward, y left, z up), origin at the centre of mass. Rotors are numbered
/// 1..4 counter-clockwise seen from above, starting at the front (plus layout: on +x) or at the
/// front-left (X layout: at +45 deg). Rotor k's yaw reaction torque is
/// yaw_sign_k * (km / kt) * f_k about +z_B, with signs +1, -1, +1, -1: a rotor whose propeller
/// spins clockwise seen from above (+1) pushes the body counter-clockwise.

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string>

namespace formsim {

/// Where the four rotors sit around the centre.
enum class RotorLayout {
  kPlus,  ///< rotors on the body x and y axes
  kX,     ///< rotors on the diagonals (at 45, 135, 225, 315 deg)
};

/// Whether a dynamic.airframe value names an MJCF file (it ends in ".xml") rather than one of the
/// presets in models/airframes.
inline bool IsMjcfAirframeName(const std::string& airframe) {
  return airframe.size() > 4 && airframe.compare(airframe.size() - 4, 4, ".xml") == 0;
}

/// FNV-1a 64 (offset basis 14695981039346656037, prime 1099511628211) of @p bytes: the content
/// hash the resolved scenario records for an MJCF airframe file (dynamic.airframe_fnv1a64).
inline std::uint64_t Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

/// Parses "plus" / "x". @throws std::invalid_argument for anything else.
RotorLayout ParseRotorLayout(const std::string& text);
const char* ToString(RotorLayout layout);

/// Physical constants of one quadrotor. The defaults are the report's vehicle
/// (shared/reference-implementation.md); presets live in models/airframes/<name>.yaml.
struct Airframe {
  std::string name = "report-quad";  ///< preset name (file stem)
  std::string source;                ///< where the numbers come from (free text)
  double mass_kg = 0.65;             ///< total mass, kg (> 0)
  double arm_length_m = 0.23;        ///< rotor hub to centre of mass, m (> 0)
  RotorLayout layout = RotorLayout::kPlus;
  /// Principal moments of inertia about body x, y, z at the centre of mass, kg m^2 (> 0, and
  /// satisfying the triangle inequality).
  Eigen::Vector3d inertia_diag_kg_m2{7.5e-3, 7.5e-3, 1.3e-2};
  double thrust_coefficient_n_s2 = 3.13e-5;   ///< kt in f = kt w^2, N s^2/rad^2 (> 0)
  double torque_coefficient_n_m_s2 = 7.5e-7;  ///< km in tau = km w^2, N m s^2/rad^2 (>= 0)
  double rotor_speed_min_rad_s = 0.0;         ///< lowest rotor speed, rad/s (>= 0)
  double rotor_speed_max_rad_s = 500.0;       ///< highest rotor speed, rad/s (> min)
  double motor_time_constant_s = 0.18;        ///< first-order motor lag, s (> 0)
  double rotor_radius_m = 0.10;               ///< propeller radius, m (> 0)
  /// CDl of the quadratic drag force F_W = -CDl v_W |v_W| (per world axis), N s^2/m^2 (>= 0).
  double linear_drag_coefficient_n_s2_per_m2 = 9e-3;
  /// CDr of the quadratic drag moment M_B = -CDr w_B |w_B| (per body axis), N m s^2 (>= 0).
  double angular_drag_coefficient_n_m_s2 = 9e-4;

  /// @throws std::invalid_argument whose message starts with the offending key ("mass_kg: ...").
  void Validate() const;

  /// f_max = kt w_max^2, N.
  double max_thrust_per_rotor_n() const {
    return thrust_coefficient_n_s2 * rotor_speed_max_rad_s * rotor_speed_max_rad_s;
  }
  /// f_min = kt w_min^2, N.
  double min_thrust_per_rotor_n() const {
    return thrust_coefficient_n_s2 * rotor_speed_min_rad_s * rotor_speed_min_rad_s;
  }
  /// km / kt: yaw reaction torque per newton of thrust, m.
  double yaw_moment_per_thrust_m() const {
    return torque_coefficient_n_m_s2 / thrust_coefficient_n_s2;
  }
  /// Rotor-tip to rotor-tip diameter 2 (arm + rotor radius), m: closer than this, two vehicles
  /// of this airframe can touch.
  double span_m() const { return 2.0 * (arm_length_m + rotor_radius_m); }
  Eigen::Matrix3d inertia_kg_m2() const { return inertia_diag_kg_m2.asDiagonal(); }

  /// Rotor hub positions in B (z = 0), m, in rotor order.
  std::array<Eigen::Vector3d, 4> rotor_positions_B_m() const;
  /// Yaw reaction signs +1, -1, +1, -1 (see the file comment).
  static constexpr std::array<double, 4> kRotorYawSigns{1.0, -1.0, 1.0, -1.0};
};

}  // namespace formsim
