#pragma once
/// @file
/// Scenario files (YAML) to Scenario structs, and back.
///
/// A file, the built-in report scenario with `--set` overrides (turned into YAML and read back)
/// and the overrides all go through the same reader and validation. The built-in scenario
/// without overrides is taken as built, after the same checks: it equals its YAML read back.

#include <optional>
#include <functional>
#include <string>
#include <vector>

#include "formsim/io/yaml_reader.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

/// Name used in messages for the built-in scenario.
inline constexpr const char* kBuiltInScenarioSource = "<built-in report scenario>";

/// What the loader checks beyond the text itself, so that these errors too point at the line:
/// the airframes installed (io does not read the models folder; app lists it) and the plants the
/// scenario is about to run on. The default checks neither.
struct ScenarioContext {
  /// Airframe presets available (stems of models/airframes/*.yaml). When not empty,
  /// dynamic.airframe must be one of them.
  std::vector<std::string> airframes;
  /// Inner-loop presets (InnerLoopPresetNames()). When not empty, dynamic.inner_loop must be one.
  std::vector<std::string> inner_loops;
  /// The plants the scenario will run on: their rules (Scenario::ValidateForPlant) are checked.
  std::vector<std::string> plants;
  /// Checks an MJCF airframe file (dynamic.airframe ending in .xml, by then an absolute path):
  /// throws std::invalid_argument with the reason if it cannot be flown, which the loader
  /// reports at dynamic.airframe's line. Empty: the file is only hashed.
  std::function<void(const std::string& path)> check_airframe_file;
};

/// Reads and validates a scenario file, after applying `KEY=VALUE` overrides (dotted keys, list
/// entries as `vehicles[0].bias_ne_mps` or `vehicles.0.bias_ne_mps`, values in YAML syntax).
/// @throws ScenarioLoadError with a one-line "file:line:col: key: problem" message.
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {},
                          const ScenarioContext& context = {});

/// The same for YAML text; @p source names it in messages.
Scenario LoadScenarioText(const std::string& text, const std::string& source,
                          const std::vector<std::string>& overrides = {},
                          const ScenarioContext& context = {});

/// The report's scenario (the default of `formsim run`), with overrides.
Scenario LoadBuiltInScenario(const std::vector<std::string>& overrides = {},
                             const ScenarioContext& context = {});

/// The scenario as YAML with every key explicit: reading it back gives the same scenario.
std::string ScenarioToYaml(const Scenario& scenario);

/// When network.delay_s is not a whole number of steps of dt_s: one line saying the value flown
/// (`formsim validate` prints it on stderr; the resolved copy holds the value flown). Else empty.
std::optional<std::string> DelayRoundingNote(const Scenario& scenario);

}  // namespace formsim
