#include "formsim/io/dynamic_keys.hpp"

#include "formsim/io/param_yaml.hpp"

namespace formsim {

void ReadDynamicKeys(YamlReader& r, const YAML::Node& node, const std::string& key,
                     DynamicParams& p) {
  ReadParams(r, node, key, DynamicParamTable(), p);
}

void WriteDynamicKeys(YAML::Emitter& out, const DynamicParams& p) {
  WriteParams(out, DynamicParamTable(), p);
}

}  // namespace formsim
