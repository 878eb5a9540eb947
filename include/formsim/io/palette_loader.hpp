#pragma once
/// @file
/// Reads the vehicle palette (model/palette.hpp): <models_dir>/palette.json, a JSON list of
/// "#rrggbb" strings.

#include <string>

#include "formsim/model/palette.hpp"

namespace formsim {

/// Parses the palette file's text (JSON is read as YAML 1.2, of which it is a subset).
/// @throws std::invalid_argument "ORIGIN: problem" if it is not a non-empty list of colours.
Palette ParsePalette(const std::string& json_text, const std::string& origin);

/// Loads <models_dir>/palette.json. @throws std::invalid_argument if missing or malformed.
Palette LoadPalette(const std::string& models_dir);

}  // namespace formsim
