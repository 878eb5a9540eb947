#include "formsim/model/scene_xml.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "formsim/model/frames.hpp"

namespace formsim {
namespace {

// Shortest text that reads back as the same double, so the model holds the airframe's exact values.
std::string Num(double x) {
  if (x == 0.0) return "0";  // also turns -0 into 0
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), result.ptr);
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Rgba(const Eigen::Vector3d& rgb, double alpha) {
  return Num(rgb.x()) + " " + Num(rgb.y()) + " " + Num(rgb.z()) + " " + Num(alpha);
}

// Dimensions of the primitive geoms, as fractions of the arm length L.
struct Geometry {
  double hull_half_xy_m;
  double hull_half_z_m;
  double arm_radius_m;
  double rotor_half_height_m;
  double rotor_z_m;  // disc centre above the centre of mass
};

Geometry GeometryOf(const Airframe& a) {
  const double L = a.arm_length_m;
  Geometry g;
  g.hull_half_xy_m = 0.25 * L;
  g.hull_half_z_m = 0.08 * L;
  g.arm_radius_m = 0.04 * L;
  g.rotor_half_height_m = 0.01 * L;
  g.rotor_z_m = g.hull_half_z_m + g.rotor_half_height_m;
  return g;
}

// A camera frame in MJCF's xyaxes form looking from `eye` at `target` with +z up in the image.
std::string LookAtXyAxes(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  return Vec(right) + " " + Vec(up);
}

struct VehicleStyle {
  std::string hull_rgba;
  std::string rotor_rgba;
  bool collision_geoms = false;        // free bodies: the two collision primitives
  bool vehicle_collisions = false;     // the envelopes collide with each other
};

// The envelope: an upright cylinder about the body z axis through the centre of mass, of the
// airframe's span (rotor tip to rotor tip) and from the hull's bottom to the discs' top, so that it
// holds every visual geom. Returned as (radius, half height, centre z).
Eigen::Vector3d EnvelopeOf(const Airframe& a, const Geometry& g) {
  const double bottom_z = -g.hull_half_z_m;
  const double top_z = g.rotor_z_m + g.rotor_half_height_m;
  return Eigen::Vector3d(0.5 * a.span_m(), 0.5 * (top_z - bottom_z), 0.5 * (top_z + bottom_z));
}

void WriteVehicleBody(std::ostringstream& x, const Airframe& a, const Geometry& g,
                      const std::string& name, const Eigen::Vector3d& p_W, bool mocap,
                      const VehicleStyle& style, bool with_joint) {
  const std::string visual = " group=\"" + std::to_string(kVisualGeomGroup) +
                             "\" contype=\"0\" conaffinity=\"0\" mass=\"0\"";
  x << "    <body name=\"" << name << "\" pos=\"" << Vec(p_W) << "\""
    << (mocap ? " mocap=\"true\"" : "") << ">\n";
  if (with_joint) x << "      <freejoint name=\"" << name << "_joint\"/>\n";
  x << "      <inertial pos=\"0 0 0\" mass=\"" << Num(a.mass_kg) << "\" diaginertia=\""
    << Vec(a.inertia_diag_kg_m2) << "\"/>\n";
  x << "      <geom name=\"" << name << "_hull\" type=\"box\" size=\"" << Num(g.hull_half_xy_m)
    << " " << Num(g.hull_half_xy_m) << " " << Num(g.hull_half_z_m) << "\" rgba=\""
    << style.hull_rgba << "\"" << visual << "/>\n";
  const auto rotors = a.rotor_positions_B_m();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& r = rotors[static_cast<size_t>(k)];
    const Eigen::Vector3d disc = r + Eigen::Vector3d(0.0, 0.0, g.rotor_z_m);
    const std::string kk = std::to_string(k + 1);
    x << "      <geom name=\"" << name << "_arm_" << kk << "\" type=\"capsule\" fromto=\"0 0 0 "
      << Vec(r) << "\" size=\"" << Num(g.arm_radius_m) << "\" rgba=\"" << style.hull_rgba << "\""
      << visual << "/>\n";
    x << "      <geom name=\"" << name << "_prop_" << kk << "\" type=\"cylinder\" pos=\""
      << Vec(disc) << "\" size=\"" << Num(a.rotor_radius_m) << " " << Num(g.rotor_half_height_m)
      << "\" rgba=\"" << style.rotor_rgba << "\"" << visual << "/>\n";
    x << "      <site name=\"" << name << "_rotor_" << kk << "\" pos=\"" << Vec(disc)
      << "\" size=\"" << Num(g.arm_radius_m) << "\"/>\n";
  }
  if (style.collision_geoms) {
    // Massless (the <inertial> above holds the airframe's mass and inertia), translucent, in a
    // group that renderers hide by default.
    const std::string collision = " group=\"" + std::to_string(kCollisionGeomGroup) +
                                  "\" mass=\"0\" rgba=\"0.9 0.3 0.3 0.3\"";
    // Ground contact: the hull's box (arms and discs sit above the hull's bottom).
    x << "      <geom name=\"" << name << kGroundContactGeomSuffix << "\" type=\"box\" size=\""
      << Num(g.hull_half_xy_m) << " " << Num(g.hull_half_xy_m) << " " << Num(g.hull_half_z_m)
      << "\" contype=\"" << kVehicleGroundContype << "\" conaffinity=\"" << kGroundContype
      << "\"" << collision << "/>\n";
    const Eigen::Vector3d e = EnvelopeOf(a, g);
    const int envelope_bits = style.vehicle_collisions ? kVehicleEnvelopeContype : 0;
    x << "      <geom name=\"" << name << kEnvelopeGeomSuffix << "\" type=\"cylinder\" pos=\"0 0 "
      << Num(e.z()) << "\" size=\"" << Num(e.x()) << " " << Num(e.y()) << "\" contype=\""
      << envelope_bits << "\" conaffinity=\"" << envelope_bits << "\"" << collision << "/>\n";
  }
  x << "    </body>\n";
}

// The scene without its vehicles: header, options, sizes, visual settings, the ground's and the
// sky's assets, and the world up to its cameras (the <worldbody> left open).
void WriteEnvironment(std::ostringstream& x, const SceneOptions& o, const std::string& airframe_name,
                      int nconmax) {
  const bool free_bodies = o.vehicle_kind == VehicleBodyKind::kFree;
  const Eigen::Vector3d centre_W = EnuFromNe(o.framing.center_ne_m, 0.0);
  const double extent = o.framing.half_extent_m;
  const double fovy_deg = 45.0;
  const double top_height_m = 1.1 * extent / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  x << "<mujoco model=\"" << o.model_name << "\">\n";
  x << "  <!-- Generated by formsim from airframe \"" << airframe_name
    << "\". World frame ENU: x East, y North, z Up. -->\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n";
  x << "  <option timestep=\"" << Num(o.timestep_s) << "\" gravity=\"0 0 " << Num(-o.gravity_mps2)
    << "\" integrator=\"Euler\"";
  // A mocap scene is only drawn: no collision detection, whose broad phase would need stack
  // room growing with the square of the bodies (3000 vehicles overflowed MuJoCo's default).
  // Free bodies: only the predefined pairs below are tested (collision="predefined"), not every
  // pair of bodies: MuJoCo's broad phase over all bodies would cost most of a contact-free step,
  // for pairs that the bitmasks then reject anyway.
  if (free_bodies) {
    x << " collision=\"predefined\"/>\n";
  } else {
    x << ">\n    <flag contact=\"disable\"/>\n  </option>\n";
  }
  x << "  <size nconmax=\"" << nconmax << "\" njmax=\"" << 4 * nconmax << "\"/>\n";
  x << "  <statistic center=\"" << Vec(centre_W + Eigen::Vector3d(0, 0, 1)) << "\" extent=\""
    << Num(2.0 * extent) << "\"/>\n";
  x << "  <visual>\n"
       "    <global offwidth=\"1920\" offheight=\"1080\"/>\n"
       "    <quality shadowsize=\"4096\"/>\n"
       "    <headlight ambient=\"0.3 0.3 0.3\" diffuse=\"0.5 0.5 0.5\" specular=\"0.1 0.1 0.1\"/>\n"
       "  </visual>\n";
  x << "  <asset>\n"
       "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.9\" "
       "rgb2=\"0.9 0.93 0.97\" width=\"256\" height=\"256\"/>\n"
       "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.32 0.35 0.38\" "
       "rgb2=\"0.38 0.41 0.44\" width=\"512\" height=\"512\" mark=\"edge\" markrgb=\"0.5 0.5 "
       "0.5\"/>\n"
       "    <material name=\"grid\" texture=\"grid\" texrepeat=\"1 1\" texuniform=\"true\" "
       "reflectance=\"0.05\"/>\n"
       "  </asset>\n";
  x << "  <worldbody>\n";
  x << "    <light name=\"sun\" directional=\"true\" castshadow=\"true\" pos=\""
    << Vec(centre_W + Eigen::Vector3d(0, 0, 20))
    << "\" dir=\"0.3 0.4 -1\" diffuse=\"0.6 0.6 0.6\"/>\n";
  x << "    <geom name=\"" << kGroundGeomName << "\" type=\"plane\" pos=\"" << Vec(centre_W)
    << "\" size=\"" << Num(4.0 * extent) << " " << Num(4.0 * extent)
    << " 0.5\" material=\"grid\" contype=\"" << kGroundContype << "\" conaffinity=\""
    << kGroundContype << "\"/>\n";
  // Top camera: the world's axes (looking along -z): North up, East right in the image.
  x << "    <camera name=\"" << kTopCameraName << "\" pos=\""
    << Vec(centre_W + Eigen::Vector3d(0, 0, top_height_m)) << "\" xyaxes=\"1 0 0 0 1 0\" fovy=\""
    << Num(fovy_deg) << "\"/>\n";
  const Eigen::Vector3d chase_target = centre_W + Eigen::Vector3d(0, 0, 1.0);
  const Eigen::Vector3d chase_eye =
      centre_W + Eigen::Vector3d(-0.8 * extent, -1.6 * extent, 1.2 * extent);
  x << "    <camera name=\"" << kChaseCameraName << "\" pos=\"" << Vec(chase_eye) << "\" xyaxes=\""
    << LookAtXyAxes(chase_eye, chase_target) << "\" fovy=\"" << Num(fovy_deg) << "\"/>\n";
}

}  // namespace

std::string VehicleBodyName(int i) { return "quad_" + std::to_string(i + 1); }
std::string GhostBodyName(int i) { return "ghost_" + std::to_string(i + 1); }
std::string VehicleJointName(int i) { return VehicleBodyName(i) + "_joint"; }
std::string RotorSiteName(int i, int k) {
  return VehicleBodyName(i) + "_rotor_" + std::to_string(k + 1);
}
std::string MotorActuatorName(int i, int k) {
  return VehicleBodyName(i) + "_motor_" + std::to_string(k + 1);
}

double RestingHeightM(const Airframe& airframe) { return GeometryOf(airframe).hull_half_z_m; }

std::string BuildEnvironmentXml(const SceneOptions& o, const std::string& airframe_name,
                                int nconmax) {
  o.Validate();
  std::ostringstream x;
  WriteEnvironment(x, o, airframe_name, nconmax);
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

void SceneOptions::Validate() const {
  if (initial_positions_ne_m.rows() < 1) {
    throw std::invalid_argument("initial_positions_ne_m: needs at least one vehicle");
  }
  if (!initial_positions_ne_m.allFinite()) {
    throw std::invalid_argument("initial_positions_ne_m: must be finite");
  }
  if (initial_altitude_m && !(std::isfinite(*initial_altitude_m) && *initial_altitude_m > 0.0)) {
    throw std::invalid_argument("initial_altitude_m: must be a finite number > 0");
  }
  if (ghost_count < 0) throw std::invalid_argument("ghost_count: must be >= 0");
  if (!(ghost_alpha > 0.0 && ghost_alpha <= 1.0)) {
    throw std::invalid_argument("ghost_alpha: must be in (0, 1]");
  }
  if (!(std::isfinite(timestep_s) && timestep_s > 0.0)) {
    throw std::invalid_argument("timestep_s: must be a finite number > 0");
  }
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) {
    throw std::invalid_argument("gravity_mps2: must be a finite number > 0");
  }
  if (!framing.center_ne_m.allFinite() ||
      !(std::isfinite(framing.half_extent_m) && framing.half_extent_m > 0.0)) {
    throw std::invalid_argument("framing: centre must be finite and half_extent_m > 0");
  }
}

std::string BuildSceneXml(const Airframe& airframe, const SceneOptions& o) {
  airframe.Validate();
  o.Validate();
  const Geometry g = GeometryOf(airframe);
  const int n = static_cast<int>(o.initial_positions_ne_m.rows());
  const bool free_bodies = o.vehicle_kind == VehicleBodyKind::kFree;
  const double z0 = o.initial_altitude_m.value_or(RestingHeightM(airframe));
  // Contacts: a resting hull touches the plane at up to 4 points (arms and discs sit above it);
  // leave as much again for vehicle-vehicle contacts. Each contact (condim 3, pyramidal cone)
  // takes 4 constraint rows. MuJoCo 2.2 allocates dense njmax x njmax matrices in mjData, so the
  // sizes must stay proportionate: DynamicPlant splits a large team into models of a few vehicles
  // each, and limits the team size when vehicles collide with each other. Mocap bodies (the
  // renderer's scene) are welded to the world and never collide: they need no room at all, and
  // a 3000-vehicle scene could not allocate it.
  const int nconmax = free_bodies ? 20 + 8 * n : 20;

  std::ostringstream x;
  WriteEnvironment(x, o, airframe.name, nconmax);
  const Eigen::Vector3d grey(0.6, 0.6, 0.6);
  auto colour = [&](int i) {
    return o.palette.empty() ? grey : o.palette[static_cast<size_t>(i) % o.palette.size()];
  };
  for (int i = 0; i < n; ++i) {
    VehicleStyle style;
    style.hull_rgba = Rgba(colour(i), 1.0);
    style.rotor_rgba = Rgba(0.5 * colour(i) + 0.5 * Eigen::Vector3d::Ones(), 0.8);
    style.collision_geoms = free_bodies;
    style.vehicle_collisions = o.vehicle_collisions;
    const Vector2d p_ne = o.initial_positions_ne_m.row(i).transpose();
    WriteVehicleBody(x, airframe, g, VehicleBodyName(i), EnuFromNe(p_ne, z0), !free_bodies, style,
                     free_bodies);
  }
  for (int i = 0; i < o.ghost_count; ++i) {
    VehicleStyle style;
    style.hull_rgba = Rgba(colour(i), o.ghost_alpha);
    style.rotor_rgba = Rgba(0.5 * colour(i) + 0.5 * Eigen::Vector3d::Ones(), o.ghost_alpha);
    const Vector2d p_ne = o.initial_positions_ne_m.row(i % n).transpose();
    WriteVehicleBody(x, airframe, g, GhostBodyName(i), EnuFromNe(p_ne, z0), true, style, false);
  }
  x << "  </worldbody>\n";

  if (free_bodies) {
    // The pairs the contype/conaffinity bits allow, and no others: each ground-contact box with
    // the ground, and with vehicle_collisions each pair of envelopes. The pairs take MuJoCo's
    // default contact parameters, which are those of the geoms' defaults mixed.
    x << "  <contact>\n";
    for (int i = 0; i < n; ++i) {
      x << "    <pair geom1=\"" << kGroundGeomName << "\" geom2=\"" << VehicleBodyName(i)
        << kGroundContactGeomSuffix << "\"/>\n";
    }
    if (o.vehicle_collisions) {
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          x << "    <pair geom1=\"" << VehicleBodyName(i) << kEnvelopeGeomSuffix << "\" geom2=\""
            << VehicleBodyName(j) << kEnvelopeGeomSuffix << "\"/>\n";
        }
      }
    }
    x << "  </contact>\n";
  }

  if (free_bodies) {
    const double c = airframe.yaw_moment_per_thrust_m();
    x << "  <actuator>\n";
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 4; ++k) {
        x << "    <general name=\"" << MotorActuatorName(i, k) << "\" site=\""
          << RotorSiteName(i, k) << "\" gear=\"0 0 1 0 0 "
          << Num(Airframe::kRotorYawSigns[static_cast<size_t>(k)] * c)
          << "\" dyntype=\"filter\" dynprm=\"" << Num(airframe.motor_time_constant_s)
          << "\" gainprm=\"1\" biastype=\"none\" ctrllimited=\"true\" ctrlrange=\""
          << Num(airframe.min_thrust_per_rotor_n()) << " " << Num(airframe.max_thrust_per_rotor_n())
          << "\"/>\n";
      }
    }
    x << "  </actuator>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace formsim
