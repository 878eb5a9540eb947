#include "formsim/app/plant_factory.hpp"

#include <stdexcept>

#include "formsim/app/data_dir.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/flight/inner_loop.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/io/palette_loader.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/plants/lagged_plant.hpp"
#include "formsim/sim/dynamic_params.hpp"

namespace formsim {

ModelFiles::ModelFiles(std::string models_dir, std::string airframe_name)
    : models_dir_(std::move(models_dir)), airframe_name_(std::move(airframe_name)) {}

const Airframe& ModelFiles::airframe() {
  if (!airframe_) {
    airframe_ = IsMjcfAirframeName(airframe_name_) ? mjcf()->Summary()
                                                   : LoadAirframe(models_dir_, airframe_name_);
  }
  return *airframe_;
}

std::shared_ptr<const MjcfAirframe> ModelFiles::mjcf() {
  if (!mjcf_ && IsMjcfAirframeName(airframe_name_)) {
    mjcf_ = std::make_shared<const MjcfAirframe>(ImportMjcfAirframe(airframe_name_));
  }
  return mjcf_;
}

const Palette& ModelFiles::palette() {
  if (!palette_) palette_ = LoadPalette(models_dir_);
  return *palette_;
}

std::vector<std::string> PlantNames() { return {"kinematic", "lagged", "dynamic"}; }

InnerLoopParams InnerLoopParamsFor(const DynamicParams& d) {
  InnerLoopParams p = InnerLoopPreset(d.inner_loop);
  ApplyParamOverrides(DynamicParamTable(), d, p);  // each given dynamic.<gain> replaces its field
  // dynamic.gravity_estimate can only remove an estimate the preset has (tuned has none).
  p.gravity_estimate.enabled = p.gravity_estimate.enabled && d.gravity_estimate;
  p.Validate();
  return p;
}

double LaggedTimeConstant(const Scenario& scenario) {
  if (!scenario.lagged_time_constant_from_preset) return scenario.lagged.velocity_time_constant_s;
  // The dynamic plant's horizontal loop is a first-order velocity response with this time constant
  // (the "report" preset: 10 s, shared/reference-implementation.md: k_v = 0.1 1/s).
  if (scenario.dynamic.velocity_time_constant_s) return *scenario.dynamic.velocity_time_constant_s;
  return InnerLoopPresetVelocityTimeConstant(scenario.dynamic.inner_loop);
}

double SafetyLagTimeConstant(const Scenario& scenario, const std::string& plant_name) {
  if (plant_name == "lagged") return LaggedTimeConstant(scenario);
  if (plant_name != "dynamic") return 0.0;
  return scenario.dynamic.velocity_time_constant_s
             ? *scenario.dynamic.velocity_time_constant_s
             : InnerLoopPresetVelocityTimeConstant(scenario.dynamic.inner_loop);
}

Scenario ScenarioForPlant(const Scenario& scenario, const std::string& plant_name, ModelFiles& models) {
  if (!scenario.safety.enabled) return scenario;
  Scenario flown = scenario;
  flown.team.safety = ResolveSafety(scenario.safety, models.airframe().span_m(),
                                    SafetyLagTimeConstant(scenario, plant_name));
  return flown;
}

std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name,
                                 ModelFiles& models) {
  const TeamMatrix p0 = scenario.initial_positions_ne_m();
  if (name == "kinematic") return std::make_unique<KinematicPlant>(p0);
  if (name == "lagged") {
    LaggedParams params = scenario.lagged;
    params.velocity_time_constant_s = LaggedTimeConstant(scenario);
    return std::make_unique<LaggedPlant>(p0, params);
  }
  if (name == "dynamic") {
    scenario.ValidateForPlant(name);  // the loader checks it too when told the plant, with a line
    return MakeDynamicPlant(scenario, models);
  }
  throw std::invalid_argument("unknown plant '" + name + "' (choose kinematic, lagged or dynamic)");
}

std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const std::string& name) {
  ModelFiles models(DataDir() + "/models", scenario.dynamic.airframe);
  return MakePlant(scenario, name, models);
}

ScenarioContext ScenarioContextFor(const std::vector<std::string>& plants) {
  ScenarioContext context;
  context.airframes = AirframeNames(DataDir() + "/models");
  context.inner_loops = InnerLoopPresetNames();
  context.check_airframe_file = [](const std::string& path) { ImportMjcfAirframe(path); };
  context.plants = plants;
  return context;
}

SceneFraming FramingFor(const Scenario& scenario) {
  const TeamMatrix p0 = scenario.initial_positions_ne_m();
  const Vector2d lo = p0.colwise().minCoeff().transpose();
  const Vector2d hi = p0.colwise().maxCoeff().transpose();
  double formation_size_m = 0.0;
  if (!scenario.edges.empty()) {
    const Formation formation(scenario.MakeGraph(), scenario.displacements_ne_m);
    const TeamMatrix& ref = formation.reference_positions_ne_m();
    formation_size_m = (ref.colwise().maxCoeff() - ref.colwise().minCoeff()).maxCoeff();
  }
  SceneFraming f;
  f.center_ne_m = 0.5 * (lo + hi);
  f.half_extent_m = 0.5 * (hi - lo).maxCoeff() + formation_size_m + 2.0;
  return f;
}

DynamicPlantConfig DynamicPlantConfigFor(const Scenario& scenario, ModelFiles& models) {
  const DynamicParams& d = scenario.dynamic;
  DynamicPlantConfig c;
  c.airframe = models.airframe();
  c.mjcf = models.mjcf();
  c.airframe_source = c.mjcf ? c.mjcf->path : "models/airframes/" + d.airframe + ".yaml";
  // A preset's own motor lag, unless the scenario gives one.
  if (!c.mjcf && d.motor_time_constant_s) c.airframe.motor_time_constant_s = *d.motor_time_constant_s;
  c.inner_loop = InnerLoopParamsFor(d);
  static_cast<DynamicPlantOptions&>(c) = d;  // the physics options, as the scenario gives them
  if (d.start_airborne) c.initial_altitude_m = d.takeoff_altitude_m;
  // Per-vehicle altitudes (vehicles[i].altitude_m) only when some vehicle gives one.
  for (const VehicleSpec& v : scenario.vehicles) {
    if (v.altitude_m) {
      for (const VehicleSpec& u : scenario.vehicles)
        c.altitudes_m.push_back(u.altitude_m.value_or(d.takeoff_altitude_m));
      break;
    }
  }
  c.palette = models.palette();
  c.framing = FramingFor(scenario);
  return c;
}

DynamicPlantConfig DynamicPlantConfigFor(const Scenario& scenario, const std::string& models_dir) {
  ModelFiles models(models_dir, scenario.dynamic.airframe);
  return DynamicPlantConfigFor(scenario, models);
}

SceneOptions SceneOptionsFor(const Scenario& scenario, const DynamicPlantConfig& config) {
  return SceneOptionsOf(config, scenario.initial_positions_ne_m());
}

std::unique_ptr<Plant> MakeDynamicPlant(const Scenario& scenario, ModelFiles& models) {
  CheckDynamicTeamSize(static_cast<int>(scenario.vehicles.size()),
                       scenario.dynamic.vehicle_collisions);
  return std::make_unique<DynamicPlant>(DynamicPlantConfigFor(scenario, models),
                                        scenario.initial_positions_ne_m());
}

std::unique_ptr<Plant> MakeDynamicPlant(const Scenario& scenario, const std::string& models_dir) {
  ModelFiles models(models_dir, scenario.dynamic.airframe);
  return MakeDynamicPlant(scenario, models);
}

}  // namespace formsim
