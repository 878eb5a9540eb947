#pragma once
/// @file
/// Airframe presets: one YAML file per airframe in <models_dir>/airframes/<name>.yaml.
///
/// A file is a mapping with exactly the keys of Airframe (airframe.hpp) except `name`, which is the
/// file stem: source, mass_kg, arm_length_m, layout (plus | x), inertia_diag_kg_m2 ([x, y, z]),
/// thrust_coefficient_n_s2, torque_coefficient_n_m_s2, rotor_speed_min_rad_s,
/// rotor_speed_max_rad_s, motor_time_constant_s, rotor_radius_m,
/// linear_drag_coefficient_n_s2_per_m2, angular_drag_coefficient_n_m_s2. All are required, so a
/// preset always says every number it uses.

#include <string>
#include <vector>

#include "formsim/flight/airframe.hpp"

namespace formsim {

/// Stems of the *.yaml files in <models_dir>/airframes, sorted.
std::vector<std::string> AirframeNames(const std::string& models_dir);

/// Parses one airframe file's text; @p origin names it in messages.
/// @throws std::invalid_argument "ORIGIN: KEY: problem" for a missing, unknown or bad key.
Airframe ParseAirframe(const std::string& yaml_text, const std::string& name,
                       const std::string& origin);

/// Loads <models_dir>/airframes/<name>.yaml.
/// @throws std::invalid_argument for an unknown name (listing the available presets) or a bad file.
Airframe LoadAirframe(const std::string& models_dir, const std::string& name);

}  // namespace formsim
