#include "formsim/io/airframe_loader.hpp"

#include "formsim/io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace formsim {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string>& AllowedKeys() {
  static const std::vector<std::string> keys = {"source",
                                                "mass_kg",
                                                "arm_length_m",
                                                "layout",
                                                "inertia_diag_kg_m2",
                                                "thrust_coefficient_n_s2",
                                                "torque_coefficient_n_m_s2",
                                                "rotor_speed_min_rad_s",
                                                "rotor_speed_max_rad_s",
                                                "motor_time_constant_s",
                                                "rotor_radius_m",
                                                "linear_drag_coefficient_n_s2_per_m2",
                                                "angular_drag_coefficient_n_m_s2"};
  return keys;
}

[[noreturn]] void Fail(const std::string& origin, const YAML::Node* node, const std::string& key,
                       const std::string& problem) {
  std::ostringstream s;
  s << origin;
  if (node != nullptr && !node->Mark().is_null()) {
    s << ":" << node->Mark().line + 1 << ":" << node->Mark().column + 1;
  }
  s << ": " << key << ": " << problem;
  throw std::invalid_argument(s.str());
}

const YAML::Node Required(const YAML::Node& root, const std::string& key,
                          const std::string& origin) {
  const YAML::Node n = root[key];
  if (!n) Fail(origin, &root, key, "missing (every airframe key is required)");
  return n;
}

double Number(const YAML::Node& n, const std::string& key, const std::string& origin) {
  if (!n.IsScalar()) Fail(origin, &n, key, "must be a number");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(origin, &n, key, "must be a number, got \"" + n.Scalar() + "\"");
  }
}

}  // namespace

std::vector<std::string> AirframeNames(const std::string& models_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(models_dir) / "airframes", ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

Airframe ParseAirframeTree(const YAML::Node& root, const std::string& name,
                           const std::string& origin) {
  if (!root.IsMap()) Fail(origin, &root, "(top level)", "must be a mapping of airframe keys");
  const std::set<std::string> allowed(AllowedKeys().begin(), AllowedKeys().end());
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) Fail(origin, &kv.first, key, "unknown airframe key");
  }

  Airframe a;
  a.name = name;
  a.source = Required(root, "source", origin).as<std::string>();
  a.mass_kg = Number(Required(root, "mass_kg", origin), "mass_kg", origin);
  a.arm_length_m = Number(Required(root, "arm_length_m", origin), "arm_length_m", origin);
  const YAML::Node layout = Required(root, "layout", origin);
  try {
    a.layout = ParseRotorLayout(layout.as<std::string>());
  } catch (const std::invalid_argument&) {
    Fail(origin, &layout, "layout", "must be \"plus\" or \"x\"");
  }
  const YAML::Node inertia = Required(root, "inertia_diag_kg_m2", origin);
  if (!inertia.IsSequence() || inertia.size() != 3) {
    Fail(origin, &inertia, "inertia_diag_kg_m2", "must be a list [Jxx, Jyy, Jzz]");
  }
  for (int i = 0; i < 3; ++i) {
    a.inertia_diag_kg_m2[i] = Number(inertia[static_cast<size_t>(i)],
                                     "inertia_diag_kg_m2[" + std::to_string(i) + "]", origin);
  }
  auto number = [&](const char* key) { return Number(Required(root, key, origin), key, origin); };
  a.thrust_coefficient_n_s2 = number("thrust_coefficient_n_s2");
  a.torque_coefficient_n_m_s2 = number("torque_coefficient_n_m_s2");
  a.rotor_speed_min_rad_s = number("rotor_speed_min_rad_s");
  a.rotor_speed_max_rad_s = number("rotor_speed_max_rad_s");
  a.motor_time_constant_s = number("motor_time_constant_s");
  a.rotor_radius_m = number("rotor_radius_m");
  a.linear_drag_coefficient_n_s2_per_m2 = number("linear_drag_coefficient_n_s2_per_m2");
  a.angular_drag_coefficient_n_m_s2 = number("angular_drag_coefficient_n_m_s2");
  try {
    a.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
  return a;
}

}  // namespace

Airframe ParseAirframe(const std::string& yaml_text, const std::string& name,
                       const std::string& origin) {
  // One line whatever the file holds (a key or a byte yaml-cpp quotes may be a newline), and a
  // value of the wrong YAML kind (a list as `source`, a mapping as a key) is a located error too,
  // not a yaml-cpp exception.
  try {
    YAML::Node root;
    try {
      root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    try {
      return ParseAirframeTree(root, name, origin);
    } catch (const YAML::Exception& e) {
      std::string where = origin;
      if (!e.mark.is_null()) {
        where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
      }
      throw std::invalid_argument(where + ": " + e.msg);
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(ScenarioLoadError::OneLine(e.what()));
  }
}

Airframe LoadAirframe(const std::string& models_dir, const std::string& name) {
  const std::vector<std::string> names = AirframeNames(models_dir);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        "dynamic.airframe: unknown airframe \"" + name + "\" (available: " +
        (list.empty() ? "none found in " + models_dir + "/airframes" : list) + ")");
  }
  const fs::path path = fs::path(models_dir) / "airframes" / (name + ".yaml");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseAirframe(text.str(), name, path.string());
}

}  // namespace formsim
