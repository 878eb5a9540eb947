#pragma once
/// @file
/// Turns a scenario into the plant a run asked for: the one place where a Scenario and the model
/// files become the plants' configs (DynamicPlantConfig); plants never see the scenario.

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/flight/airframe.hpp"
#include "formsim/mujoco/mjcf_import.hpp"
#include "formsim/flight/inner_loop.hpp"
#include "formsim/model/palette.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/sim/dynamic_params.hpp"
#include "formsim/sim/plant.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

/// The model files a run uses (the airframe that dynamic.airframe names, and the vehicle palette),
/// each read the first time a part of the run asks for it and handed out from then on: the plant
/// and the video of one run share one reading, and a run that needs neither reads nothing.
class ModelFiles {
 public:
  /// @param models_dir the folder holding airframes/ and palette.json (DataDir() + "/models").
  ModelFiles(std::string models_dir, std::string airframe_name);
  ModelFiles(const ModelFiles&) = delete;
  ModelFiles& operator=(const ModelFiles&) = delete;

  /// <models_dir>/airframes/<airframe_name>.yaml, or for an MJCF file (a name ending in .xml)
  /// mjcf()->Summary().
  /// @throws std::invalid_argument for an unknown name (listing the presets) or a bad file.
  const Airframe& airframe();
  /// The MJCF airframe the name gives (ImportMjcfAirframe), or null for a preset.
  /// @throws std::invalid_argument for a bad file.
  std::shared_ptr<const MjcfAirframe> mjcf();
  /// <models_dir>/palette.json. @throws std::invalid_argument if missing or malformed.
  const Palette& palette();

 private:
  std::string models_dir_;
  std::string airframe_name_;
  std::optional<Airframe> airframe_;
  std::shared_ptr<const MjcfAirframe> mjcf_;
  std::optional<Palette> palette_;
};

/// Names accepted by --plant, in the order the CLI lists them.
std::vector<std::string> PlantNames();

/// The plant called @p name ("kinematic", "lagged", "dynamic") for @p scenario, at its initial
/// positions; the dynamic plant takes its airframe and palette from @p models.
/// @throws std::invalid_argument for an unknown name, a scenario that breaks the
/// plant's rules (Scenario::ValidateForPlant) or a plant that cannot be built.
std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name,
                                 ModelFiles& models);

/// The same, reading the model files from <DataDir()>/models.
std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name);

/// What the scenario loader should check for a run on @p plants (none: `formsim validate`): the
/// airframes installed in <DataDir()>/models/airframes, and those plants' rules.
ScenarioContext ScenarioContextFor(const std::vector<std::string>& plants);

/// The inner-loop gains of a scenario: the preset dynamic.inner_loop with every given override.
/// @throws std::invalid_argument for an unknown preset (listing them) or a gain out of range.
InnerLoopParams InnerLoopParamsFor(const DynamicParams& dynamic);

/// The lagged plant's time constant for this scenario: lagged.velocity_time_constant_s when given,
/// else the horizontal time constant of the dynamic inner-loop preset.
double LaggedTimeConstant(const Scenario& scenario);

/// tau of the plant's horizontal velocity response to its command, as the safety stage models it
/// (the lead points q = p + tau v, docs/safety.md): 0 on the kinematic plant, the lagged
/// plant's time constant, and on the dynamic plant the inner loop's velocity time constant (the
/// cascade's measured mean delay is within 1.5% of it: tests/mujoco/safety_lag_test.cpp).
double SafetyLagTimeConstant(const Scenario& scenario, const std::string& plant_name);

/// The scenario as flown on @p plant_name: team.safety resolved from the safety block
/// (ResolveSafety) with the airframe's span of @p models and SafetyLagTimeConstant(); the scenario
/// unchanged when the block is disabled.
/// @throws ScenarioError naming the safety key when the resolved radii are inconsistent.
Scenario ScenarioForPlant(const Scenario& scenario, const std::string& plant_name, ModelFiles& models);

/// What the dynamic plant's top camera frames for a scenario: the box of the initial positions,
/// widened by the formation's size and 2 m (the bias moves the team before engagement; a renderer
/// that knows the trajectories can do better).
SceneFraming FramingFor(const Scenario& scenario);

/// A scenario's dynamic plant configuration: its `dynamic:` section (InnerLoopParamsFor() for the
/// gains), the airframe and palette of @p models, and FramingFor().
/// @throws std::invalid_argument naming the dynamic.* key for an unknown airframe or preset.
DynamicPlantConfig DynamicPlantConfigFor(const Scenario& scenario, ModelFiles& models);

/// The same, reading the model files from @p models_dir.
DynamicPlantConfig DynamicPlantConfigFor(const Scenario& scenario, const std::string& models_dir);

/// The scene options of a scenario's team (free bodies), for export or for a renderer to modify.
SceneOptions SceneOptionsFor(const Scenario& scenario, const DynamicPlantConfig& config);

/// The dynamic plant of a scenario, at its initial positions, resting on the ground.
/// @throws std::invalid_argument naming dynamic.vehicle_collisions for a team above
///         kMaxDynamicVehiclesWithCollisions with vehicle collisions, before any file is read.
std::unique_ptr<Plant> MakeDynamicPlant(const Scenario& scenario, ModelFiles& models);

/// The same, reading the model files from @p models_dir.
std::unique_ptr<Plant> MakeDynamicPlant(const Scenario& scenario, const std::string& models_dir);

}  // namespace formsim
