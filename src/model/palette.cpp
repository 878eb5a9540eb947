#include "formsim/model/palette.hpp"

#include <cctype>
#include <stdexcept>

namespace formsim {

Eigen::Vector3d ParseHexColour(const std::string& hex) {
  bool ok = hex.size() == 7 && hex[0] == '#';
  for (size_t i = 1; ok && i < hex.size(); ++i) {
    ok = std::isxdigit(static_cast<unsigned char>(hex[i])) != 0;
  }
  if (!ok) throw std::invalid_argument("\"" + hex + "\" is not a colour \"#rrggbb\"");
  Eigen::Vector3d rgb;
  for (int c = 0; c < 3; ++c) {
    rgb[c] = std::stoi(hex.substr(1 + 2 * static_cast<size_t>(c), 2), nullptr, 16) / 255.0;
  }
  return rgb;
}

}  // namespace formsim
