#pragma once
/// @file
/// Generates the MJCF scene of a team of quadrotors from an airframe (MuJoCo 2.2.2 has neither
/// `replicate` nor a model-editing API, so the XML is written here).
///
/// The scene: a ground plane (1 m checker), lights, a top-down camera `top` that frames the
/// formation area with North up (frames.hpp), a perspective camera `chase`, and one body per
/// vehicle named quad_<i> (i = 1..N), built from primitives: a box hull, four capsule arms, four
/// rotor discs (cylinders) and a site per rotor (quad_<i>_rotor_<k>, k = 1..4, at the disc centre).
/// The body's mass and inertia are the airframe's (an explicit <inertial>; the geoms carry none).
///
/// Free-body vehicles get a free joint quad_<i>_joint and four actuators quad_<i>_motor_<k>:
///   <general site=... gear="0 0 1 0 0 s_k c" dyntype="filter" dynprm="tau_m"
///            ctrllimited="true" ctrlrange="f_min f_max"/>
/// The control is rotor k's thrust command (N); the activation a (N) follows da/dt = (u - a)/tau_m,
/// the motor lag; the site transmission applies a along the rotor axis and the yaw reaction
/// s_k c a about it (c = km/kt, s_k = +1, -1, +1, -1). The reference program lags the rotor
/// *speed* (thrust = kt w^2 of a lagged w); lagging the thrust itself is the usual approximation:
/// the same time constant for small changes around an operating point (d f = 2 kt w d w), while a
/// large step from rest rises faster here than the squared lagged speed would.
///
/// Collisions (contype/conaffinity bits): the ground is (1, 1); vehicle geoms are (2, 1), which
/// collide with the ground but not with each other, or (2, 3) with vehicle_collisions, which also
/// collide with each other. Mocap vehicles and ghosts are (0, 0): they never collide.

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "formsim/core/types.hpp"
#include "formsim/flight/airframe.hpp"

namespace formsim {

/// What the top camera must show: a square of side 2 half_extent_m around a North/East centre.
struct SceneFraming {
  Vector2d center_ne_m = Vector2d::Zero();
  double half_extent_m = 6.0;  ///< > 0, m
};

/// How vehicle bodies are made.
enum class VehicleBodyKind {
  kFree,   ///< free joint and rotor actuators: the physics plant
  kMocap,  ///< mocap bodies without actuators or collisions: to draw positions set from outside
};

struct SceneOptions {
  /// Vehicle i's initial horizontal position, one row per vehicle (N x 2, m); N >= 1.
  TeamMatrix initial_positions_ne_m = TeamMatrix::Zero(1, 2);
  /// Height of the centre of mass above the ground at the start; empty: resting on the ground
  /// (RestingHeightM()).
  std::optional<double> initial_altitude_m;
  VehicleBodyKind vehicle_kind = VehicleBodyKind::kFree;
  /// Extra translucent mocap vehicles ghost_<i> (i = 1..ghost_count) that never collide, e.g. to
  /// draw a kinematic run beside the dynamic one. They start at the vehicles' initial positions.
  int ghost_count = 0;
  double ghost_alpha = 0.3;         ///< their opacity, in (0, 1]
  bool vehicle_collisions = false;  ///< vehicle-vehicle contacts (free bodies only)
  double timestep_s = 0.002;        ///< MuJoCo timestep, s (> 0)
  double gravity_mps2 = 9.81;       ///< along -z, m/s^2 (> 0)
  /// Vehicle i is drawn in palette[i % size] (RGB in [0, 1]); empty: all grey.
  std::vector<Eigen::Vector3d> palette;
  SceneFraming framing;
  std::string model_name = "formsim";

  /// @throws std::invalid_argument naming the bad field.
  void Validate() const;
};

/// The MJCF text. @throws std::invalid_argument if the airframe or the options are invalid.
std::string BuildSceneXml(const Airframe& airframe, const SceneOptions& options);

/// Height of the centre of mass of a vehicle resting level on the ground (its hull's half height).
double RestingHeightM(const Airframe& airframe);

/// Names in the scene, for vehicle index i (0-based) and rotor index k (0-based).
std::string VehicleBodyName(int i);           ///< "quad_<i+1>"
std::string GhostBodyName(int i);             ///< "ghost_<i+1>"
std::string VehicleJointName(int i);          ///< "quad_<i+1>_joint"
std::string RotorSiteName(int i, int k);      ///< "quad_<i+1>_rotor_<k+1>"
std::string MotorActuatorName(int i, int k);  ///< "quad_<i+1>_motor_<k+1>"
inline constexpr const char* kGroundGeomName = "ground";
inline constexpr const char* kTopCameraName = "top";
inline constexpr const char* kChaseCameraName = "chase";

}  // namespace formsim
