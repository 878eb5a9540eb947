// Cost of the dynamic plant (issue 3): bare mj_step of the compiled team, the plant's Step with the
// inner loops, and a whole run of the report's scenario on the dynamic plant.
//
//   build/bench/dynamic_bench --benchmark_min_time=2
//
// Counters: "physics_steps/s" for (a) and (b), so they compare directly; "realtime_factor" is
// simulated seconds per wall-clock second. The overhead of the controller over bare physics is
// (b)'s time per physics step over (a)'s, minus one.
#include <benchmark/benchmark.h>

#include <cstring>
#include <memory>

#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {
namespace {

const std::string kModelsDir = std::string(FORMSIM_SOURCE_DIR) + "/models";

// The report's team in the air (after 20 s of the tuned loop), drifting with its bias, as during
// most of a run.
std::unique_ptr<DynamicPlant> FlyingTeam(const std::string& inner_loop) {
  Scenario s = ReportScenario();
  s.dynamic.inner_loop = inner_loop;
  auto plant = std::make_unique<DynamicPlant>(DynamicPlantConfigFor(s, kModelsDir),
                                              s.initial_positions_ne_m());
  const TeamMatrix v_ref = TeamMatrix::Constant(3, 2, 0.1);
  for (int k = 0; k < 2000; ++k) plant->Step(v_ref, s.dt_s);
  return plant;
}

// (a) mj_step alone on the same compiled model and state (rotor commands held, drag not applied).
void BM_BareMjStep(benchmark::State& state) {
  const auto plant = FlyingTeam("tuned");
  const mjModel& m = plant->shard(0).model();
  MjDataPtr d = MakeMjData(m);
  mj_copyData(d.get(), &m, &plant->shard(0).data());
  long steps = 0;
  for (auto _ : state) {
    mj_step(&m, d.get());
    ++steps;
  }
  state.counters["physics_steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(steps) * m.opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareMjStep);

// (b) DynamicPlant::Step over one scenario dt (5 physics steps): inner loops, drag, health checks.
void BM_PlantStep(benchmark::State& state) {
  const auto plant = FlyingTeam("tuned");
  const TeamMatrix v_ref = TeamMatrix::Constant(3, 2, 0.1);
  const double dt = 0.01;
  const long substeps = std::lround(dt / plant->config().physics_timestep_s);
  long steps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant->Step(v_ref, dt));
    steps += substeps;
  }
  state.counters["physics_steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(steps) * plant->config().physics_timestep_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantStep);

// (c) The report's scenario (400 s) on the dynamic plant: take-off, filters, engagement, consensus.
// No observers: what a run costs without its recorders.
void BM_ReportScenarioRun(benchmark::State& state, const char* inner_loop) {
  Scenario s = ReportScenario();
  s.dynamic.inner_loop = inner_loop;
  double simulated_s = 0.0;
  for (auto _ : state) {
    Simulation sim(s, MakeDynamicPlant(s, kModelsDir));
    const RunOutcome out = sim.Run();
    if (out.status != RunStatus::kCompleted) state.SkipWithError(out.message.c_str());
    simulated_s += out.sim_time_s;
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ReportScenarioRun, report, "report")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_ReportScenarioRun, tuned, "tuned")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
