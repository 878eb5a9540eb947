#include "formsim/mujoco/mjcf_import.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "formsim/model/frames.hpp"
#include "formsim/mujoco/mj_model.hpp"

namespace formsim {
namespace {

namespace fs = std::filesystem;

// Elements a vehicle file may not have: each would tie the vehicle to something formsim does not
// copy (another file, constraints, tendons, plugins).
const std::set<std::string> kRefusedElements = {"include", "equality", "tendon", "extension",
                                                "deformable", "plugin"};
// Elements the team scene brings its own of, or has no use for.
const std::set<std::string> kDroppedElements = {"size",   "visual",   "statistic", "contact",
                                                "sensor", "keyframe", "custom"};
const std::set<std::string> kKeptElements = {"compiler", "option", "default",
                                             "asset",    "worldbody", "actuator"};
// Attributes that orient a body.
constexpr std::array<const char*, 5> kOrientationAttributes = {"quat", "euler", "axisangle",
                                                               "xyaxes", "zaxis"};
// Actuator attributes that name an element of the vehicle.
constexpr std::array<const char*, 8> kActuatorReferences = {
    "site", "joint", "jointinparent", "body", "tendon", "cranksite", "slidersite", "refsite"};

std::string Num(double x) {
  if (x == 0.0) return "0";
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), result.ptr);
}

class Refusal {
 public:
  explicit Refusal(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void operator()(const std::string& message) const {
    throw std::invalid_argument(file_ + ": " + message);
  }

 private:
  std::string file_;
};

bool IsFreeJoint(const pugi::xml_node& n) {
  return std::string(n.name()) == "freejoint" ||
         (std::string(n.name()) == "joint" && std::string(n.attribute("type").value()) == "free");
}

bool HasFreeJoint(const pugi::xml_node& body) {
  for (const pugi::xml_node& c : body.children()) {
    if (IsFreeJoint(c)) return true;
  }
  return false;
}

std::string ToString(const pugi::xml_document& doc) {
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default | pugi::format_no_declaration);
  return out.str();
}

// Line and column (1-based) of byte @p offset of @p text.
std::string LineColumn(const std::string& text, std::ptrdiff_t offset) {
  int line = 1;
  int column = 1;
  for (std::ptrdiff_t k = 0; k < offset && k < static_cast<std::ptrdiff_t>(text.size()); ++k) {
    if (text[static_cast<size_t>(k)] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::string Absolute(const fs::path& folder, const std::string& dir) {
  const fs::path p(dir);
  std::string out = (p.is_absolute() ? p : folder / p).lexically_normal().string();
  if (out.empty() || out.back() != '/') out += '/';
  return out;
}

// Names every unnamed geom of the subtree geom_<k> (k counts the subtree's geoms in file
// order), skipping names already taken.
void NameGeoms(pugi::xml_node body, std::set<std::string>& taken, int& k) {
  for (pugi::xml_node c : body.children()) {
    const std::string tag = c.name();
    if (tag == "geom") {
      ++k;
      if (c.attribute("name").empty() || std::string(c.attribute("name").value()).empty()) {
        std::string name = "geom_" + std::to_string(k);
        while (taken.count(name) != 0) name += "_";
        taken.insert(name);
        c.remove_attribute("name");
        c.append_attribute("name") = name.c_str();
      }
    } else if (tag == "body") {
      NameGeoms(c, taken, k);
    }
  }
}

void CollectNames(const pugi::xml_node& n, std::set<std::string>& names) {
  if (!n.attribute("name").empty()) names.insert(n.attribute("name").value());
  for (const pugi::xml_node& c : n.children()) CollectNames(c, names);
}

// The support function of geom g in direction d (both in B): max over the geom's points of p . d.
double Support(const mjModel& m, int g, const Eigen::Vector3d& p_B, const Eigen::Matrix3d& R_BG,
               const Eigen::Vector3d& d_B) {
  const Eigen::Vector3d u = R_BG.transpose() * d_B;
  const mjtNum* s = m.geom_size + 3 * g;
  double h = 0.0;
  switch (m.geom_type[g]) {
    case mjGEOM_SPHERE:
      h = s[0];
      break;
    case mjGEOM_CAPSULE:
      h = s[1] * std::abs(u.z()) + s[0];
      break;
    case mjGEOM_CYLINDER:
      h = s[1] * std::abs(u.z()) + s[0] * std::sqrt(std::max(0.0, 1.0 - u.z() * u.z()));
      break;
    case mjGEOM_BOX:
      h = s[0] * std::abs(u.x()) + s[1] * std::abs(u.y()) + s[2] * std::abs(u.z());
      break;
    case mjGEOM_ELLIPSOID:
      h = Eigen::Vector3d(s[0] * u.x(), s[1] * u.y(), s[2] * u.z()).norm();
      break;
    case mjGEOM_MESH: {
      const int mesh = m.geom_dataid[g];
      const float* v = m.mesh_vert + 3 * m.mesh_vertadr[mesh];
      h = -1e300;
      for (int k = 0; k < m.mesh_vertnum[mesh]; ++k) {
        h = std::max(h, v[3 * k] * u.x() + v[3 * k + 1] * u.y() + v[3 * k + 2] * u.z());
      }
      break;
    }
    default:  // planes and height fields: no finite extent of their own
      return -1e300;
  }
  return p_B.dot(d_B) + h;
}

struct GeomPose {
  int id;
  Eigen::Vector3d p_B;
  Eigen::Matrix3d R_BG;
};

// Renames the subtree of a vehicle copy: the body @p prefix, its free joint <prefix>_joint,
// every other name <prefix>_<name>, and the targets of cameras and lights alike.
void RenameSubtree(pugi::xml_node n, const std::string& prefix, bool top) {
  const std::string tag = n.name();
  pugi::xml_attribute name = n.attribute("name");
  if (top && tag == "body") {
    if (name.empty()) name = n.append_attribute("name");
    name.set_value(prefix.c_str());
  } else if (IsFreeJoint(n)) {
    if (name.empty()) name = n.append_attribute("name");
    name.set_value((prefix + "_joint").c_str());
  } else if (!name.empty()) {
    name.set_value((prefix + "_" + name.value()).c_str());
  }
  if (tag == "camera" || tag == "light") {
    pugi::xml_attribute target = n.attribute("target");
    if (!target.empty()) target.set_value((prefix + "_" + target.value()).c_str());
  }
  for (pugi::xml_node c : n.children()) {
    if (c.type() == pugi::node_element) RenameSubtree(c, prefix, false);
  }
}

void SetAttribute(pugi::xml_node n, const char* key, const std::string& value) {
  pugi::xml_attribute a = n.attribute(key);
  if (a.empty()) a = n.append_attribute(key);
  a.set_value(value.c_str());
}

// Every geom of the subtree, for ghosts: no material, one colour.
void Recolour(pugi::xml_node n, const std::string& rgba) {
  for (pugi::xml_node c : n.children()) {
    const std::string tag = c.name();
    if (tag == "geom") {
      c.remove_attribute("material");
      SetAttribute(c, "rgba", rgba);
      SetAttribute(c, "contype", "0");
      SetAttribute(c, "conaffinity", "0");
    } else if (tag == "body") {
      Recolour(c, rgba);
    }
  }
}

void RemoveLights(pugi::xml_node n) {
  std::vector<pugi::xml_node> lights;
  for (pugi::xml_node c : n.children()) {
    if (std::string(c.name()) == "light") lights.push_back(c);
    if (std::string(c.name()) == "body") RemoveLights(c);
  }
  for (pugi::xml_node l : lights) n.remove_child(l);
}

bool HasLights(const pugi::xml_node& n) {
  for (const pugi::xml_node& c : n.children()) {
    if (std::string(c.name()) == "light") return true;
    if (std::string(c.name()) == "body" && HasLights(c)) return true;
  }
  return false;
}

}  // namespace

Airframe MjcfAirframe::Summary() const {
  Airframe a;
  a.name = name;
  a.source = path;
  a.mass_kg = vehicle.mass_kg;
  a.inertia_diag_kg_m2 = vehicle.inertia_B_kg_m2.diagonal();
  const double half = 0.5 * span_m;
  double arm = 0.5 * half;
  if (vehicle.actuation == MjActuation::kPerRotor) {
    double farthest = 0.0;
    for (const MjRotor& r : vehicle.rotors) {
      farthest = std::max(farthest, (r.position_B_m - vehicle.com_B_m).head<2>().norm());
    }
    arm = std::clamp(farthest, 0.1 * half, 0.9 * half);
  }
  a.arm_length_m = arm;
  a.rotor_radius_m = half - arm;
  a.layout = RotorLayout::kX;
  const double rotors = vehicle.actuation == MjActuation::kPerRotor
                            ? static_cast<double>(vehicle.rotors.size())
                            : 4.0;
  a.thrust_coefficient_n_s2 = 1.0;
  a.torque_coefficient_n_m_s2 = 0.0;
  a.rotor_speed_min_rad_s = 0.0;
  a.rotor_speed_max_rad_s = std::sqrt(vehicle.max_thrust_n / rotors);
  a.linear_drag_coefficient_n_s2_per_m2 = 0.0;
  a.angular_drag_coefficient_n_m_s2 = 0.0;
  return a;
}

MjcfAirframe ImportMjcfAirframe(const std::string& path_text) {
  const fs::path path = fs::absolute(fs::path(path_text)).lexically_normal();
  const Refusal refuse(path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse("cannot read the airframe file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  MjcfAirframe a;
  a.path = path.string();
  a.fnv1a64 = Fnv1a64(text);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    refuse(LineColumn(text, parsed.offset) + ": malformed XML: " + parsed.description());
  }
  pugi::xml_node root = doc.child("mujoco");
  if (!root) refuse("no <mujoco> element; expected an MJCF model");
  a.name = root.attribute("model").empty() ? path.stem().string() : root.attribute("model").value();
  const fs::path folder = path.parent_path();

  // Top-level elements: refuse, drop or keep.
  std::vector<pugi::xml_node> dropped;
  for (pugi::xml_node c : root.children()) {
    if (c.type() != pugi::node_element) continue;
    const std::string tag = c.name();
    if (kRefusedElements.count(tag) != 0) {
      refuse("<" + tag + "> is not supported in an airframe file" +
             (tag == "include" ? " (merge the included file into this one)" : "") +
             "; expected one free body with its motors, defaults and assets");
    }
    if (kDroppedElements.count(tag) != 0) {
      a.rewrites.push_back("<" + tag + "> not copied (the team scene has its own)");
      dropped.push_back(c);
    } else if (kKeptElements.count(tag) == 0) {
      refuse("unknown element <" + tag + ">");
    }
  }
  for (pugi::xml_node c : dropped) root.remove_child(c);

  // Compiler: assetdir, then absolute asset folders.
  if (!root.child("compiler")) root.prepend_child("compiler");
  for (pugi::xml_node compiler : root.children("compiler")) {
    const pugi::xml_attribute assetdir = compiler.attribute("assetdir");
    if (!assetdir.empty()) {
      const std::string dir = assetdir.value();
      std::string became;
      for (const char* key : {"meshdir", "texturedir"}) {
        if (compiler.attribute(key).empty()) {
          compiler.append_attribute(key) = dir.c_str();
          became += std::string(became.empty() ? "" : " and ") + key + "=\"" + dir + "\"";
        }
      }
      a.rewrites.push_back("<compiler assetdir=\"" + dir +
                           "\"> (unknown to MuJoCo 2.2.2) became " +
                           (became.empty() ? "nothing (meshdir and texturedir are given)" : became));
      compiler.remove_attribute("assetdir");
    }
  }
  pugi::xml_node compiler = root.child("compiler");
  for (const char* key : {"meshdir", "texturedir"}) {
    for (pugi::xml_node c : root.children("compiler")) {
      if (!c.attribute(key).empty()) compiler = c;
    }
    const std::string given = compiler.attribute(key).empty() ? "" : compiler.attribute(key).value();
    const std::string absolute = Absolute(folder, given);
    SetAttribute(compiler, key, absolute);
    a.rewrites.push_back(std::string("<compiler ") + key + "> made absolute: \"" + absolute + "\"");
  }

  // Options: the scenario's gravity in the vehicle's own model too (its hover check).
  for (pugi::xml_node option : root.children("option")) {
    for (pugi::xml_attribute attr : option.attributes()) {
      const std::string key = attr.name();
      if (key == "density" || key == "viscosity") continue;
      a.rewrites.push_back("<option " + key + "=\"" + attr.value() + "\"> replaced by the " +
                           (key == "timestep"     ? "scenario's dynamic.physics_timestep_s"
                            : key == "integrator" ? "scenario's integrator (Euler)"
                                                  : "team scene's"));
    }
    if (option.child("flag")) a.rewrites.push_back("<option><flag> replaced by the team scene's");
    option.remove_attribute("gravity");
  }

  // Assets: no skybox (the scene has its own); no names the scene uses.
  for (pugi::xml_node asset : root.children("asset")) {
    std::vector<pugi::xml_node> skies;
    for (pugi::xml_node t : asset.children("texture")) {
      if (std::string(t.attribute("type").value()) == "skybox") skies.push_back(t);
      const std::string name = t.attribute("name").value();
      if (name == "sky" || name == "grid") {
        refuse("texture name \"" + name + "\" is the team scene's; rename it");
      }
    }
    for (pugi::xml_node m : asset.children("material")) {
      if (std::string(m.attribute("name").value()) == "grid") {
        refuse("material name \"grid\" is the team scene's; rename it");
      }
    }
    for (pugi::xml_node t : skies) {
      a.rewrites.push_back("skybox texture not copied (the team scene has its own)");
      asset.remove_child(t);
    }
  }

  // World: the free bodies only.
  pugi::xml_node world = root.child("worldbody");
  if (!world) refuse("no <worldbody>; expected one free body, the vehicle");
  std::vector<pugi::xml_node> free_bodies;
  std::vector<pugi::xml_node> others;
  for (pugi::xml_node c : world.children()) {
    if (c.type() != pugi::node_element) continue;
    if (std::string(c.name()) == "body" && HasFreeJoint(c)) {
      free_bodies.push_back(c);
    } else {
      others.push_back(c);
    }
  }
  // Several or none: the world stays as it is, for ReadMjVehicle to name what it finds.
  if (free_bodies.size() != 1) others.clear();
  for (pugi::xml_node c : others) {
    a.rewrites.push_back(std::string("world <") + c.name() +
                         (c.attribute("name").empty() ? "" : std::string(" name=\"") +
                                                                 c.attribute("name").value() + "\"") +
                         "> not copied (only the free body is the vehicle)");
    world.remove_child(c);
  }
  std::set<std::string> names;
  CollectNames(root, names);
  for (pugi::xml_node body : free_bodies) {
    for (const char* key : kOrientationAttributes) {
      if (!body.attribute(key).empty()) {
        a.rewrites.push_back(std::string("free body's ") + key + "=\"" + body.attribute(key).value() +
                             "\" dropped (every vehicle starts level)");
        body.remove_attribute(key);
      }
    }
    if (HasLights(body)) {
      a.rewrites.push_back("lights inside the vehicle not copied (the team scene has its own)");
      RemoveLights(body);
    }
    int k = 0;
    NameGeoms(body, names, k);
  }
  for (pugi::xml_node section : root.children("actuator")) {
    for (pugi::xml_node act : section.children()) {
      if (act.type() != pugi::node_element) continue;
      const int id = static_cast<int>(a.actuator_file_names.size());
      if (act.attribute("name").empty()) {
        a.actuator_file_names.push_back("actuator_" + std::to_string(id + 1));
      } else {
        a.actuator_file_names.push_back(act.attribute("name").value());
      }
    }
  }

  a.vehicle_xml = ToString(doc);
  MjModelPtr model;
  try {
    model = CompileMjcf(a.vehicle_xml);
  } catch (const std::runtime_error& e) {
    std::string message = e.what();  // MuJoCo's own has line breaks: one line here
    for (size_t at; (at = message.find('\n')) != std::string::npos;) message.replace(at, 1, "; ");
    refuse(message);
  }
  const mjModel& m = *model;
  try {
    a.vehicle = ReadMjVehicle(m);
  } catch (const std::invalid_argument& e) {
    refuse(e.what());
  }
  if (static_cast<int>(a.actuator_file_names.size()) != m.nu) {
    refuse("the actuators of the file and of its compiled model differ in number");
  }

  // Geometry at qpos0, in B.
  MjDataPtr data = MakeMjData(m);
  mj_kinematics(&m, data.get());
  const int b0 = a.vehicle.body_id;
  const Eigen::Vector3d p_WB(data->xpos + 3 * b0);
  const Eigen::Matrix3d R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      data->xmat + 9 * b0);
  std::vector<bool> in_subtree(static_cast<size_t>(m.nbody), false);
  in_subtree[static_cast<size_t>(b0)] = true;
  for (int b = b0 + 1; b < m.nbody; ++b) {
    in_subtree[static_cast<size_t>(b)] = in_subtree[static_cast<size_t>(m.body_parentid[b])];
  }
  std::vector<GeomPose> geoms;
  std::vector<GeomPose> collision;
  for (int g = 0; g < m.ngeom; ++g) {
    if (!in_subtree[static_cast<size_t>(m.geom_bodyid[g])]) continue;
    const Eigen::Matrix3d R_WG = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        data->geom_xmat + 9 * g);
    GeomPose pose{g, R_WB.transpose() * (Eigen::Vector3d(data->geom_xpos + 3 * g) - p_WB),
                  R_WB.transpose() * R_WG};
    geoms.push_back(pose);
    if (m.geom_contype[g] != 0 || m.geom_conaffinity[g] != 0) {
      collision.push_back(pose);
      a.collision_geoms.push_back(mj_id2name(&m, mjOBJ_GEOM, g));
    }
  }
  if (collision.empty()) {
    refuse("the vehicle has no collision geom (every geom has contype = conaffinity = 0); "
           "expected at least one geom that can rest on the ground");
  }
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double depth = -1e300;
  for (const GeomPose& g : collision) depth = std::max(depth, Support(m, g.id, g.p_B, g.R_BG, -up));
  a.resting_height_m = depth;
  double top = -1e300;
  double bottom = -1e300;
  double radius = 0.0;
  constexpr int kDirections = 360;  // every degree: the span within 1 - cos(0.5 deg) = 4e-5
  for (const GeomPose& g : geoms) {
    top = std::max(top, Support(m, g.id, g.p_B, g.R_BG, up));
    bottom = std::max(bottom, Support(m, g.id, g.p_B, g.R_BG, -up));
    for (int k = 0; k < kDirections; ++k) {
      const double angle = 2.0 * M_PI * k / kDirections;
      const Eigen::Vector3d d(std::cos(angle), std::sin(angle), 0.0);
      radius = std::max(radius, Support(m, g.id, g.p_B, g.R_BG, d) - a.vehicle.com_B_m.dot(d));
    }
  }
  a.top_z_m = top;
  a.bottom_z_m = -bottom;
  a.span_m = 2.0 * radius;
  return a;
}

std::string MjcfActuatorName(const MjcfAirframe& a, int i, int k) {
  const int id = a.vehicle.actuator_ids[static_cast<size_t>(k)];
  return VehicleBodyName(i) + "_" + a.actuator_file_names[static_cast<size_t>(id)];
}

std::string BuildMjcfSceneXml(const MjcfAirframe& a, const SceneOptions& o,
                              std::optional<double> motor_time_constant_s) {
  o.Validate();
  const int n = static_cast<int>(o.initial_positions_ne_m.rows());
  const bool free_bodies = o.vehicle_kind == VehicleBodyKind::kFree;
  // Room for contacts: as the built-in scene (scene_xml.cpp), plus four per ground pair.
  const int pairs = static_cast<int>(a.collision_geoms.size());
  const int nconmax = free_bodies ? 20 + n * (8 + 4 * pairs) : 20;
  pugi::xml_document scene;
  const std::string environment = BuildEnvironmentXml(o, a.name, nconmax);
  scene.load_buffer(environment.data(), environment.size());
  pugi::xml_document file;
  file.load_buffer(a.vehicle_xml.data(), a.vehicle_xml.size());
  pugi::xml_node root = scene.child("mujoco");
  const pugi::xml_node from = file.child("mujoco");

  // The file's compiler settings (angles, inertia from geoms, limits, asset folders).
  pugi::xml_node compiler = root.child("compiler");
  while (compiler.first_attribute()) compiler.remove_attribute(compiler.first_attribute());
  for (const pugi::xml_node c : from.children("compiler")) {
    for (const pugi::xml_attribute attr : c.attributes()) SetAttribute(compiler, attr.name(), attr.value());
  }
  pugi::xml_node option = root.child("option");
  for (const pugi::xml_node c : from.children("option")) {
    for (const char* key : {"density", "viscosity"}) {
      if (!c.attribute(key).empty()) SetAttribute(option, key, c.attribute(key).value());
    }
  }

  pugi::xml_node asset = root.child("asset");
  pugi::xml_node vehicle_default = root.insert_child_before("default", asset).append_child("default");
  vehicle_default.append_attribute("class") = kVehicleDefaultClass;
  for (const pugi::xml_node d : from.children("default")) {
    for (const pugi::xml_node c : d.children()) vehicle_default.append_copy(c);
  }
  for (const pugi::xml_node section : from.children("asset")) {
    for (const pugi::xml_node c : section.children()) {
      pugi::xml_node copy = asset.append_copy(c);
      const std::string tag = c.name();
      if ((tag == "mesh" || tag == "material") && copy.attribute("class").empty()) {
        copy.append_attribute("class") = kVehicleDefaultClass;
      }
    }
  }

  pugi::xml_node body;
  for (const pugi::xml_node c : from.child("worldbody").children("body")) {
    if (HasFreeJoint(c)) body = c;
  }
  pugi::xml_node world = root.child("worldbody");
  const double z0 = o.initial_altitude_m.value_or(a.resting_height_m);
  const auto position = [&](int i) {
    const Vector2d p_ne = o.initial_positions_ne_m.row(i % n).transpose();
    const Eigen::Vector3d p = EnuFromNe(p_ne, z0);
    return Num(p.x()) + " " + Num(p.y()) + " " + Num(p.z());
  };
  const auto place = [&](pugi::xml_node copy, const std::string& prefix, int i, bool mocap) {
    RenameSubtree(copy, prefix, true);
    SetAttribute(copy, "pos", position(i));
    if (copy.attribute("childclass").empty()) {
      copy.append_attribute("childclass") = kVehicleDefaultClass;
    }
    if (mocap) {
      std::vector<pugi::xml_node> joints;
      for (pugi::xml_node c : copy.children()) {
        const std::string tag = c.name();
        if (tag == "freejoint" || tag == "joint") joints.push_back(c);
      }
      for (pugi::xml_node j : joints) copy.remove_child(j);
      SetAttribute(copy, "mocap", "true");
    }
  };
  const Eigen::Vector3d grey(0.6, 0.6, 0.6);
  auto colour = [&](int i) {
    return o.palette.empty() ? grey : o.palette[static_cast<size_t>(i) % o.palette.size()];
  };
  for (int i = 0; i < n; ++i) {
    pugi::xml_node copy = world.append_copy(body);
    place(copy, VehicleBodyName(i), i, !free_bodies);
    if (!free_bodies) continue;
    // The envelope: about the centre of mass's vertical, of the span, over the geoms' heights.
    pugi::xml_node e = copy.append_child("geom");
    const int bits = o.vehicle_collisions ? kVehicleEnvelopeContype : 0;
    e.append_attribute("name") = (VehicleBodyName(i) + kEnvelopeGeomSuffix).c_str();
    e.append_attribute("type") = "cylinder";
    const Eigen::Vector3d& c = a.vehicle.com_B_m;
    e.append_attribute("pos") =
        (Num(c.x()) + " " + Num(c.y()) + " " + Num(0.5 * (a.top_z_m + a.bottom_z_m))).c_str();
    e.append_attribute("size") =
        (Num(0.5 * a.span_m) + " " + Num(0.5 * (a.top_z_m - a.bottom_z_m))).c_str();
    e.append_attribute("contype") = std::to_string(bits).c_str();
    e.append_attribute("conaffinity") = std::to_string(bits).c_str();
    e.append_attribute("group") = std::to_string(kCollisionGeomGroup).c_str();
    e.append_attribute("mass") = "0";
    e.append_attribute("rgba") = "0.9 0.3 0.3 0.3";
  }
  for (int i = 0; i < o.ghost_count; ++i) {
    pugi::xml_node copy = world.append_copy(body);
    place(copy, GhostBodyName(i), i, true);
    const Eigen::Vector3d rgb = colour(i);
    Recolour(copy, Num(rgb.x()) + " " + Num(rgb.y()) + " " + Num(rgb.z()) + " " + Num(o.ghost_alpha));
  }

  if (free_bodies) {
    pugi::xml_node contact = root.append_child("contact");
    for (int i = 0; i < n; ++i) {
      for (const std::string& g : a.collision_geoms) {
        pugi::xml_node p = contact.append_child("pair");
        p.append_attribute("geom1") = kGroundGeomName;
        p.append_attribute("geom2") = (VehicleBodyName(i) + "_" + g).c_str();
      }
    }
    if (o.vehicle_collisions) {
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          pugi::xml_node p = contact.append_child("pair");
          p.append_attribute("geom1") = (VehicleBodyName(i) + kEnvelopeGeomSuffix).c_str();
          p.append_attribute("geom2") = (VehicleBodyName(j) + kEnvelopeGeomSuffix).c_str();
        }
      }
    }
    pugi::xml_node actuators = root.append_child("actuator");
    for (int i = 0; i < n; ++i) {
      const std::string prefix = VehicleBodyName(i) + "_";
      int id = 0;
      for (const pugi::xml_node section : from.children("actuator")) {
        for (const pugi::xml_node act : section.children()) {
          if (act.type() != pugi::node_element) continue;
          pugi::xml_node copy = actuators.append_copy(act);
          SetAttribute(copy, "name", prefix + a.actuator_file_names[static_cast<size_t>(id)]);
          for (const char* key : kActuatorReferences) {
            pugi::xml_attribute ref = copy.attribute(key);
            if (!ref.empty()) ref.set_value((prefix + ref.value()).c_str());
          }
          if (copy.attribute("class").empty()) {
            copy.append_attribute("class") = kVehicleDefaultClass;
          }
          if (motor_time_constant_s) {
            // The same motor (fixed gain, no bias), its force lagged: a <general> with a filter.
            const auto& ids = a.vehicle.actuator_ids;
            const auto k = std::find(ids.begin(), ids.end(), id) - ids.begin();
            const double gain = a.vehicle.actuator_gains[static_cast<size_t>(k)];
            copy.set_name("general");
            SetAttribute(copy, "gaintype", "fixed");
            SetAttribute(copy, "gainprm", Num(gain));
            SetAttribute(copy, "biastype", "none");
            SetAttribute(copy, "dyntype", "filter");
            SetAttribute(copy, "dynprm", Num(*motor_time_constant_s));
          }
          ++id;
        }
      }
    }
  }
  std::ostringstream out;
  scene.save(out, "  ", pugi::format_default | pugi::format_no_declaration);
  return out.str();
}

}  // namespace formsim
