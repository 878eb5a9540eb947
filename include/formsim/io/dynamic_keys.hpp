#pragma once
/// @file
/// The `dynamic:` section of a scenario (MuJoCo quadrotor plant): its table
/// (DynamicParamTable(), sim/dynamic_params.hpp) read and written by io/param_yaml.hpp.

#include <yaml-cpp/yaml.h>

#include "formsim/io/yaml_reader.hpp"
#include "formsim/sim/dynamic_params.hpp"

namespace formsim {

/// Reads the mapping at @p node (key @p key) into @p params; keys absent keep their values. Only
/// the table's keys are allowed; ranges are checked by Scenario::Validate.
void ReadDynamicKeys(YamlReader& reader, const YAML::Node& node, const std::string& key,
                     DynamicParams& params);

/// Writes every dynamic key (as a mapping's entries) for the resolved scenario; an override only
/// when it is given, an air effect's switch (ground_effect, downwash) only when it is on,
/// velocity_reference only when it is air.
void WriteDynamicKeys(YAML::Emitter& out, const DynamicParams& params);

}  // namespace formsim
