#pragma once
/// @file
/// An airframe from the user's own MJCF file (`dynamic.airframe: path/to/vehicle.xml`): the file
/// read with pugixml, rewritten where MuJoCo 2.2.2 would refuse it, compiled alone to read its
/// vehicle (ReadMjVehicle, mj_vehicle.hpp), and copied N times into the team scene.
///
/// What the import does with the file, element by element (every change is listed in
/// MjcfAirframe::rewrites, which `formsim run` prints and summary.json records):
///  - `<include>`, `<equality>`, `<tendon>`, `<extension>`, `<deformable>`: refused (a vehicle is
///    one free body's subtree with motors on sites);
///  - `<compiler assetdir="d">` (added to MJCF after 2.2.2, which refuses it): becomes
///    meshdir="d" and texturedir="d" where those are not given; then meshdir and texturedir are
///    made absolute from the file's folder (absent: the file's folder), so that the team scene,
///    compiled from memory, finds the same mesh and texture files;
///  - `<option>`: density and viscosity are kept (MuJoCo's fluid forces on the vehicle); timestep,
///    integrator, gravity and the rest are the scenario's (dynamic.physics_timestep_s, Euler,
///    9.81 m/s^2), as for the built-in airframes;
///  - `<default>` classes, materials, meshes and textures are kept; the file's top-level default
///    becomes the class kVehicleDefaultClass, the childclass of every vehicle copy, so that it
///    reaches the vehicle and never the ground or the cameras;
///  - `<size>`, `<visual>`, `<statistic>`, `<contact>`, `<sensor>`, `<keyframe>`, `<custom>`,
///    lights and cameras outside the vehicle, other world bodies and geoms, skybox textures: not
///    copied (the team scene has its own);
///  - the free body's orientation, if given, is dropped: every vehicle starts level;
///  - unnamed geoms of the vehicle get the names `geom_<k>` (k = 1.., in file order), so that the
///    contact pairs can name them.
///
/// Team scene (BuildMjcfSceneXml): the standard scene of model/scene_xml.hpp (BuildEnvironmentXml:
/// ground, lights, cameras), then vehicle i (0-based) is the file's free body renamed quad_<i+1>
/// with its free joint quad_<i+1>_joint (the built-in scene's names), every other named element
/// of its subtree and every actuator renamed quad_<i+1>_<name> (an unnamed actuator k becomes
/// quad_<i+1>_actuator_<k+1>), references among them renamed alike.
/// Contacts (collision="predefined", as for the built-in airframes): the pairs (ground, g) for
/// every collision geom g of every vehicle (a geom with contype or conaffinity not 0), and, with
/// vehicle_collisions, the pairs of the vehicles' envelopes: a generated cylinder
/// quad_<i+1>_envelope (kEnvelopeGeomSuffix) about the centre of mass's vertical, of radius
/// span_m / 2, from the lowest to the highest point of the vehicle's geoms (massless, in the
/// collision group, colliding with nothing without vehicle_collisions).
/// The span (MjcfAirframe::span_m), against which airframe_contacts are counted, is twice the
/// largest horizontal distance of any point of any of the vehicle's geoms from the vertical
/// through its centre of mass, at qpos0.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/flight/airframe.hpp"
#include "formsim/model/scene_xml.hpp"
#include "formsim/mujoco/mj_vehicle.hpp"

namespace formsim {

/// The class that holds an imported file's top-level defaults in the team scene.
inline constexpr const char* kVehicleDefaultClass = "formsim_vehicle";

/// An imported airframe. Fixed once read.
struct MjcfAirframe {
  std::string name;  ///< the file's <mujoco model="..."> (else the file's stem)
  std::string path;  ///< the file, absolute
  /// Fnv1a64() (flight/airframe.hpp) of the file's bytes.
  std::uint64_t fnv1a64 = 0;
  /// Every change made to the file on its way into the team scene, one sentence each.
  std::vector<std::string> rewrites;
  /// The rewritten file: one vehicle, the file's own options; compiled to read `vehicle`.
  std::string vehicle_xml;
  MjVehicle vehicle;
  /// Per model actuator id: its name in the file, or actuator_<id+1> if unnamed.
  std::vector<std::string> actuator_file_names;
  /// Names (in vehicle_xml) of the vehicle's collision geoms, which touch the ground.
  std::vector<std::string> collision_geoms;
  /// Rotor-tip to rotor-tip size: twice the largest horizontal distance of any geom point from
  /// the centre of mass's vertical, m.
  double span_m = 0.0;
  /// Height of the free body's origin above the ground when the vehicle rests level on its
  /// lowest collision geom, m.
  double resting_height_m = 0.0;
  /// Lowest and highest z of the vehicle's geoms in B, m.
  double bottom_z_m = 0.0;
  double top_z_m = 0.0;

  /// The airframe the rest of formsim reads (span, mass, inertia, names): name and source from
  /// the file, mass and the inertia's diagonal from `vehicle`, arm length and rotor radius set so
  /// that span_m() is `span_m`, no drag (the file models none besides MuJoCo's fluid forces).
  /// The rotor constants only describe the thrust range (kt = 1 N s^2, so w^2 is a thrust in N).
  Airframe Summary() const;
};

/// Reads, rewrites and compiles the file at @p path (absolute or relative to the working
/// directory) and reads its vehicle.
/// @throws std::invalid_argument with the reason: the file cannot be read; its XML is malformed
///         (with its line and column); an element it has is refused (see the file comment); MuJoCo
///         does not compile it; ReadMjVehicle refuses its vehicle; it has no collision geom.
MjcfAirframe ImportMjcfAirframe(const std::string& path);

/// The team scene of @p options (free or mocap vehicles, ghosts, collisions, palette for the
/// ghosts) with @p airframe's vehicle. With @p motor_time_constant_s, every actuator becomes a
/// <general> with that first-order lag (dyntype filter): its activation follows its control as
/// da/dt = (u - a) / tau; without, the file's motors act at once.
/// @throws std::invalid_argument for invalid options.
std::string BuildMjcfSceneXml(const MjcfAirframe& airframe, const SceneOptions& options,
                              std::optional<double> motor_time_constant_s = std::nullopt);

/// The scene name of the vehicle's actuator @p k (0-based, in the order of vehicle.actuator_ids)
/// for vehicle @p i (0-based).
std::string MjcfActuatorName(const MjcfAirframe& airframe, int i, int k);

}  // namespace formsim
