// soak_run: `formsim run`'s kinematic and lagged path, linked from the sim and io libraries only,
// so that scripts/soak.py can fly its random scenarios through them in the sanitizer build, which
// does not build the formsim program (scripts/ci-extra.sh).
//
//   soak_run run SCENARIO.yaml --plant kinematic|lagged --out DIR --no-plots
//
// It writes what `formsim run --no-plots` writes (scenario.resolved.yaml, timeseries.csv,
// summary.json, each under a "*.partial" name until complete, the summary last) with the same
// exit statuses: 0 completed, 3 diverged, 2 bad input, 1 anything else. The scenario's safety
// block is resolved as the program resolves it (plant_factory.cpp: ScenarioForPlant, the
// airframe's span from MODELS/airframes). The models folder is FORMSIM_MODELS_DIR, compiled in.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "formsim/flight/inner_loop.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/summary.hpp"
#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/plants/lagged_plant.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/safety_params.hpp"
#include "formsim/sim/simulation.hpp"

namespace {

int Usage() {
  std::fprintf(stderr,
               "usage: soak_run run SCENARIO.yaml --plant kinematic|lagged --out DIR --no-plots\n");
  return 2;
}

// The lagged plant's time constant as `formsim run` takes it (plant_factory.cpp).
double LaggedTimeConstant(const formsim::Scenario& s) {
  if (!s.lagged_time_constant_from_preset) return s.lagged.velocity_time_constant_s;
  if (s.dynamic.velocity_time_constant_s) return *s.dynamic.velocity_time_constant_s;
  return formsim::InnerLoopPresetVelocityTimeConstant(s.dynamic.inner_loop);
}

int Run(const std::string& path, const std::string& plant_name, const std::string& out_dir) {
  const std::string models = FORMSIM_MODELS_DIR;
  formsim::ScenarioContext context;
  context.airframes = formsim::AirframeNames(models);
  context.inner_loops = formsim::InnerLoopPresetNames();
  context.plants = {plant_name};
  formsim::Scenario scenario = formsim::LoadScenarioFile(path, {}, context);
  const double span_m = formsim::LoadAirframe(models, scenario.dynamic.airframe).span_m();
  const double lag_s = plant_name == "lagged" ? LaggedTimeConstant(scenario) : 0.0;
  if (scenario.safety.enabled) {
    try {
      scenario.team.safety = formsim::ResolveSafety(scenario.safety, span_m, lag_s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "soak_run: %s (on the %s plant)\n", e.what(), plant_name.c_str());
      return 2;
    }
  }
  const formsim::TeamMatrix p0 = scenario.initial_positions_ne_m();
  std::unique_ptr<formsim::Plant> plant;
  if (plant_name == "kinematic") {
    plant = std::make_unique<formsim::KinematicPlant>(p0);
  } else {
    formsim::LaggedParams params = scenario.lagged;
    params.velocity_time_constant_s = lag_s;
    plant = std::make_unique<formsim::LaggedPlant>(p0, params);
  }
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);
  formsim::WriteFileAtomically((dir / "scenario.resolved.yaml").string(),
                               formsim::ScenarioToYaml(scenario));
  formsim::Simulation simulation(scenario, std::move(plant));
  formsim::RunStatistics statistics(span_m, scenario.output.log_every);
  formsim::TimeseriesRecorder timeseries((dir / "timeseries.csv").string(), scenario,
                                         simulation.plant());
  simulation.AddObserver(&statistics);
  simulation.AddObserver(&timeseries);
  const formsim::RunOutcome outcome = simulation.Run();
  timeseries.Commit();
  nlohmann::json summary = formsim::MakeSummary(simulation, outcome, statistics);
  summary["files"] = {"scenario.resolved.yaml", "timeseries.csv", "summary.json"};
  formsim::WriteFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  return outcome.status == formsim::RunStatus::kCompleted ? 0
         : outcome.status == formsim::RunStatus::kDiverged ? 3
                                                           : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8 || std::string(argv[1]) != "run" || std::string(argv[3]) != "--plant" ||
      std::string(argv[5]) != "--out" || std::string(argv[7]) != "--no-plots") {
    return Usage();
  }
  const std::string plant = argv[4];
  if (plant != "kinematic" && plant != "lagged") return Usage();
  try {
    return Run(argv[2], plant, argv[6]);
  } catch (const formsim::ScenarioLoadError& e) {
    std::fprintf(stderr, "soak_run: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soak_run: %s\n", e.what());
    return 1;
  }
}
