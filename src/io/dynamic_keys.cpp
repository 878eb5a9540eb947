#include "formsim/io/dynamic_keys.hpp"

#include "formsim/io/param_yaml.hpp"

#include <string>

namespace formsim {

void ReadDynamicKeys(YamlReader& r, const YAML::Node& node, const std::string& key,
                     DynamicParams& p) {
  ReadParams(r, node, key, DynamicParamTable(), p);
}

void WriteDynamicKeys(YAML::Emitter& out, const DynamicParams& p) {
  // The air effects' switches are written only when on, as an optional block is only when given:
  // a scenario without them resolves to a copy that names none of them.
  for (const auto& row : DynamicParamTable()) {
    const std::string key = row.key;
    const bool air_effect = key == "ground_effect" || key == "downwash";
    if (air_effect && !(key == "ground_effect" ? p.ground_effect : p.downwash)) continue;
    WriteParamRow(out, row, p);
  }
}

}  // namespace formsim
