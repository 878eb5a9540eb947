#include "formsim/io/palette_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace formsim {

Palette ParsePalette(const std::string& json_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(json_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(origin + ": " + e.msg);
  }
  if (!root.IsSequence() || root.size() == 0) {
    throw std::invalid_argument(origin + ": must be a non-empty list of \"#rrggbb\" colours");
  }
  Palette colours;
  for (size_t i = 0; i < root.size(); ++i) {
    try {
      colours.push_back(ParseHexColour(root[i].as<std::string>()));
    } catch (const std::exception& e) {
      throw std::invalid_argument(origin + ": entry " + std::to_string(i) + ": " + e.what());
    }
  }
  return colours;
}

Palette LoadPalette(const std::string& models_dir) {
  const std::string path = models_dir + "/palette.json";
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePalette(text.str(), path);
}

}  // namespace formsim
