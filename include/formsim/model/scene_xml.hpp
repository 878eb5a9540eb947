#pragma once
/// @file
/// Generates the MJCF scene of a team of quadrotors from an airframe (MuJoCo 2.2.2 has neither
/// `replicate` nor a model-editing API, so the XML is written here).
///
/// The scene: a ground plane (1 m checker), lights, a top-down camera `top` that frames the
/// formation area with North up (frames.hpp), a perspective camera `chase`, and one body per
/// vehicle named quad_<i> (i = 1..N), built from primitives.
///
/// Geoms, kept apart as in MuJoCo's own model collection:
///  - visual (group kVisualGeomGroup, contype = conaffinity = 0: never collide): a box hull, four
///    capsule arms, four rotor discs (cylinders); a site per rotor (quad_<i>_rotor_<k>, k = 1..4, at
///    the disc centre);
///  - collision (free bodies only; group kCollisionGeomGroup, which renderers and mujoco-simulate
///    hide by default), at most two per airframe:
///      quad_<i>_ground_contact, a box equal to the hull: the one geom that touches the ground (the
///        arms and discs of a level airframe sit above the hull's bottom);
///      quad_<i>_envelope, an upright cylinder of the airframe's span (rotor tip to rotor tip), from
///        the hull's bottom to the discs' top: it encloses every visual geom, and touches other
///        vehicles' envelopes only with vehicle_collisions (without, its bits are 0 and it is drawn
///        only, in its group).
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
/// Collisions (contype/conaffinity bits; two geoms collide if either's contype meets the other's
/// conaffinity): the ground is (1, 1); a ground-contact box is (2, 1): it touches the ground, never
/// another box; an envelope is (4, 4) with vehicle_collisions: it touches other envelopes only, else
/// (0, 0). Mocap vehicles and ghosts carry visual geoms only: they never collide.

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

/// The scene of @p o without vehicles, ghosts, contacts or actuators: the ground, lights, cameras,
/// options (timestep, gravity, Euler, collision="predefined" for free bodies) and sizes
/// (nconmax = @p nconmax, njmax = 4 nconmax), exactly as BuildSceneXml() writes them; the
/// header comment names @p airframe_name. An imported airframe's team scene (mujoco/mjcf_import.hpp)
/// starts from it. @throws std::invalid_argument if the options are invalid.
std::string BuildEnvironmentXml(const SceneOptions& o, const std::string& airframe_name,
                                int nconmax);

/// Height of the centre of mass of a vehicle resting level on the ground (its hull's half height).
double RestingHeightM(const Airframe& airframe);

/// Names in the scene, for vehicle index i (0-based) and rotor index k (0-based).
std::string VehicleBodyName(int i);           ///< "quad_<i+1>"
std::string GhostBodyName(int i);             ///< "ghost_<i+1>"
std::string VehicleJointName(int i);          ///< "quad_<i+1>_joint"
std::string RotorSiteName(int i, int k);      ///< "quad_<i+1>_rotor_<k+1>"
std::string MotorActuatorName(int i, int k);  ///< "quad_<i+1>_motor_<k+1>"
inline constexpr const char* kGroundGeomName = "ground";
inline constexpr const char* kGroundContactGeomSuffix = "_ground_contact";  ///< quad_<i> + suffix
inline constexpr const char* kEnvelopeGeomSuffix = "_envelope";             ///< quad_<i> + suffix
inline constexpr int kVisualGeomGroup = 2;     ///< drawn by default (mjvOption groups 0-2)
inline constexpr int kCollisionGeomGroup = 3;  ///< hidden by default
inline constexpr int kGroundContype = 1;           ///< the ground's contype and conaffinity
inline constexpr int kVehicleGroundContype = 2;    ///< ground-contact boxes (conaffinity 1)
inline constexpr int kVehicleEnvelopeContype = 4;  ///< envelopes (also their conaffinity)
inline constexpr const char* kTopCameraName = "top";
inline constexpr const char* kChaseCameraName = "chase";

}  // namespace formsim
