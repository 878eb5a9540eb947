#include "formsim/app/plant_factory.hpp"

#include <stdexcept>

#include "formsim/app/data_dir.hpp"
#include "formsim/flight/inner_loop.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/plants/kinematic_plant.hpp"

namespace formsim {

std::vector<std::string> PlantNames() { return {"kinematic", "lagged", "dynamic"}; }

double LaggedTimeConstant(const Scenario& scenario) {
  if (!scenario.lagged_time_constant_from_preset) return scenario.lagged.velocity_time_constant_s;
  // The dynamic plant's horizontal loop is a first-order velocity response with this time constant
  // (the "report" preset: 10 s, shared/reference-implementation.md: k_v = 0.1 1/s).
  if (scenario.dynamic.velocity_time_constant_s) return *scenario.dynamic.velocity_time_constant_s;
  return InnerLoopPresetVelocityTimeConstant(scenario.dynamic.inner_loop);
}

std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name) {
  const TeamMatrix p0 = scenario.initial_positions_ne_m();
  if (name == "kinematic") return std::make_unique<KinematicPlant>(p0);
  if (name == "lagged") {
    LaggedParams params = scenario.lagged;
    params.velocity_time_constant_s = LaggedTimeConstant(scenario);
    return std::make_unique<LaggedPlant>(p0, params);
  }
  if (name == "dynamic") {
    scenario.ValidateForPlant(name);  // the loader checks it too when told the plant, with a line
    return MakeDynamicPlant(scenario, DataDir() + "/models");
  }
  throw std::invalid_argument("unknown plant '" + name + "' (choose kinematic, lagged or dynamic)");
}

ScenarioContext ScenarioContextFor(const std::vector<std::string>& plants) {
  ScenarioContext context;
  context.airframes = AirframeNames(DataDir() + "/models");
  context.inner_loops = InnerLoopPresetNames();
  context.plants = plants;
  return context;
}

}  // namespace formsim
