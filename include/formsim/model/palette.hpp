#pragma once
/// @file
/// The vehicle colours shared by the 3-D scene and the plots: a list of RGB colours in [0, 1];
/// vehicle i (0-based) takes entry i modulo the list's length. io/palette_loader.hpp reads it
/// from <models_dir>/palette.json.

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace formsim {

/// The vehicle colours, RGB in [0, 1].
using Palette = std::vector<Eigen::Vector3d>;

/// "#rrggbb" to RGB in [0, 1]. @throws std::invalid_argument for anything else.
Eigen::Vector3d ParseHexColour(const std::string& hex);

}  // namespace formsim
