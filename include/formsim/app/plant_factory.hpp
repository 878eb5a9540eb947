#pragma once
/// @file
/// Builds the plant a run asked for.

#include <memory>
#include <string>
#include <vector>

#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/plant.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

/// Names accepted by --plant, in the order the CLI lists them.
std::vector<std::string> PlantNames();

/// The plant called @p name ("kinematic", "lagged", "dynamic") for @p scenario, at its initial
/// positions. @throws std::invalid_argument for an unknown name, a scenario that breaks the
/// plant's rules (Scenario::ValidateForPlant) or a plant that cannot be built.
std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name);

/// What the scenario loader should check for a run on @p plants (none: `formsim validate`): the
/// airframes installed in <DataDir()>/models/airframes, and those plants' rules.
ScenarioContext ScenarioContextFor(const std::vector<std::string>& plants);

/// Rotor tip to rotor tip (m) of the scenario's dynamic.airframe, whichever plant flies: the
/// distance below which airframes of that type would touch (summary.json's airframe_contacts).
/// @throws std::invalid_argument if the airframe file cannot be loaded.
double AirframeSpan(const Scenario& scenario);

/// The lagged plant's time constant for this scenario: lagged.velocity_time_constant_s when given,
/// else the horizontal time constant of the dynamic inner-loop preset.
double LaggedTimeConstant(const Scenario& scenario);

}  // namespace formsim
