#include "formsim/io/dynamic_keys.hpp"

#include <string>

#include "formsim/io/param_yaml.hpp"

namespace formsim {

void ReadDynamicKeys(YamlReader& r, const YAML::Node& node, const std::string& key,
                     DynamicParams& p) {
  ReadParams(r, node, key, DynamicParamTable(), p);
}

void WriteDynamicKeys(YAML::Emitter& out, const DynamicParams& p) {
  // Keys written only away from their defaults, as an optional block is only when given: a
  // scenario without them resolves to a copy that names none of them. The air effects' switches
  // only when on; velocity_reference only when air.
  for (const auto& row : DynamicParamTable()) {
    const std::string key = row.key;
    if (key == "ground_effect" && !p.ground_effect) continue;
    if (key == "downwash" && !p.downwash) continue;
    if (key == "velocity_reference" && p.velocity_reference == VelocityReference::kGround) continue;
    WriteParamRow(out, row, p);
  }
}

}  // namespace formsim
