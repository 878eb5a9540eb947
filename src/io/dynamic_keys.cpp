#include "formsim/io/dynamic_keys.hpp"

#include <initializer_list>
#include <utility>
#include <vector>

#include "formsim/core/format.hpp"

namespace formsim {
namespace {

// The optional numeric keys of DynamicParams, by key name.
std::vector<std::pair<const char*, std::optional<double>*>> OptionalNumbers(DynamicParams& p) {
  return {{"velocity_time_constant_s", &p.velocity_time_constant_s},
          {"altitude_gain_per_s2", &p.altitude_gain_per_s2},
          {"vertical_damping_per_s", &p.vertical_damping_per_s},
          {"max_tilt_deg", &p.max_tilt_deg},
          {"roll_pitch_gain_per_s2", &p.roll_pitch_gain_per_s2},
          {"roll_pitch_rate_gain_per_s", &p.roll_pitch_rate_gain_per_s},
          {"yaw_gain_per_s2", &p.yaw_gain_per_s2},
          {"yaw_rate_gain_per_s", &p.yaw_rate_gain_per_s},
          {"takeoff_clearance_m", &p.takeoff_clearance_m},
          {"measurement_noise_std_m", &p.measurement_noise_std_m}};
}

}  // namespace

void ReadDynamicKeys(YamlReader& r, const YAML::Node& node, const std::string& key,
                     DynamicParams& p) {
  r.ExpectMap(node, key,
              {"airframe", "inner_loop", "physics_timestep_s", "takeoff_altitude_m",
               "vehicle_collisions", "velocity_time_constant_s", "altitude_gain_per_s2",
               "vertical_damping_per_s", "max_tilt_deg", "roll_pitch_gain_per_s2",
               "roll_pitch_rate_gain_per_s", "yaw_gain_per_s2", "yaw_rate_gain_per_s",
               "takeoff_clearance_m", "measurement_noise_std_m", "seed", "start_airborne",
               "ideal_motors", "ideal_attitude", "aerodynamic_drag", "gravity_estimate"});
  for (auto& [name, field] : std::initializer_list<std::pair<const char*, bool*>>{
           {"start_airborne", &p.start_airborne},
           {"ideal_motors", &p.ideal_motors},
           {"ideal_attitude", &p.ideal_attitude},
           {"aerodynamic_drag", &p.aerodynamic_drag}}) {
    if (const YAML::Node n = node[name]) *field = r.Bool(n, JoinKey(key, name));
  }
  if (const YAML::Node n = node["gravity_estimate"]) {
    p.gravity_estimate = r.Bool(n, JoinKey(key, "gravity_estimate"));
  }
  if (const YAML::Node n = node["airframe"]) p.airframe = r.String(n, JoinKey(key, "airframe"));
  if (const YAML::Node n = node["inner_loop"]) p.inner_loop = r.String(n, JoinKey(key, "inner_loop"));
  if (const YAML::Node n = node["physics_timestep_s"]) {
    p.physics_timestep_s = r.Double(n, JoinKey(key, "physics_timestep_s"));
  }
  if (const YAML::Node n = node["takeoff_altitude_m"]) {
    p.takeoff_altitude_m = r.Double(n, JoinKey(key, "takeoff_altitude_m"));
  }
  if (const YAML::Node n = node["vehicle_collisions"]) {
    p.vehicle_collisions = r.Bool(n, JoinKey(key, "vehicle_collisions"));
  }
  // Optional numbers: inner-loop gain overrides and the dynamic run's position sensor.
  for (auto& [name, field] : OptionalNumbers(p)) {
    if (const YAML::Node n = node[name]) *field = r.Double(n, JoinKey(key, name));
  }
  if (const YAML::Node n = node["seed"]) {
    const long seed = r.Int(n, JoinKey(key, "seed"));
    if (seed < 0) r.Fail(n, JoinKey(key, "seed"), "must be an integer >= 0");
    p.seed = static_cast<std::uint64_t>(seed);
  }
}

void WriteDynamicKeys(YAML::Emitter& out, const DynamicParams& p) {
  out << YAML::Key << "airframe" << YAML::Value << p.airframe;
  out << YAML::Key << "inner_loop" << YAML::Value << p.inner_loop;
  out << YAML::Key << "physics_timestep_s" << YAML::Value << FormatNumber(p.physics_timestep_s);
  out << YAML::Key << "takeoff_altitude_m" << YAML::Value << FormatNumber(p.takeoff_altitude_m);
  out << YAML::Key << "vehicle_collisions" << YAML::Value << p.vehicle_collisions;
  // Overrides only when given, so that the resolved scenario keeps following its preset.
  DynamicParams copy = p;
  for (auto& [name, field] : OptionalNumbers(copy)) {
    if (*field) out << YAML::Key << name << YAML::Value << FormatNumber(**field);
  }
  if (p.seed) out << YAML::Key << "seed" << YAML::Value << *p.seed;
  out << YAML::Key << "start_airborne" << YAML::Value << p.start_airborne;
  out << YAML::Key << "ideal_motors" << YAML::Value << p.ideal_motors;
  out << YAML::Key << "ideal_attitude" << YAML::Value << p.ideal_attitude;
  out << YAML::Key << "aerodynamic_drag" << YAML::Value << p.aerodynamic_drag;
  if (p.gravity_estimate) out << YAML::Key << "gravity_estimate" << YAML::Value << *p.gravity_estimate;
}

}  // namespace formsim
