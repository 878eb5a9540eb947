// Cost of the dynamic plant (issue 3): bare mj_step of the compiled team, the plant's Step with the
// inner loops, and a whole run of the report's scenario on the dynamic plant; and (issue 7) the
// cost per vehicle-step of teams of 3 to 3000 vehicles, in shards or as one model.
//
//   build/bench/dynamic_bench --benchmark_min_time=2
//   build/bench/dynamic_bench --benchmark_filter='Ring|Shard' --benchmark_min_time=1
//
// Counters: "physics_steps/s" for (a) and (b), so they compare directly; "realtime_factor" is
// simulated seconds per wall-clock second. The overhead of the controller over bare physics is
// (b)'s time per physics step over (a)'s, minus one. (d) and (e): "per_vehicle_step" is the time
// of one Plant::Step of 0.01 s (five physics steps) divided by the team size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <tuple>

#include "formsim/app/plant_factory.hpp"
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

// A team of n on a ring 2 m apart, in the air (initial_altitude_m: no ground contacts), tuned loop,
// shards of vehicles_per_shard (0: the default) stepped on `threads` threads. Built once per
// setting and kept: a 3000-vehicle plant takes seconds to build, and the benchmark library calls
// a benchmark several times.
DynamicPlant& RingPlant(int n, int vehicles_per_shard, int threads) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<DynamicPlant>> plants;
  std::unique_ptr<DynamicPlant>& plant = plants[{n, vehicles_per_shard, threads}];
  if (!plant) {
    Scenario s = ReportScenario();
    s.dynamic.inner_loop = "tuned";
    DynamicPlantConfig c = DynamicPlantConfigFor(s, kModelsDir);
    c.initial_altitude_m = c.takeoff_altitude_m;
    if (vehicles_per_shard > 0) c.vehicles_per_shard = vehicles_per_shard;
    c.threads = threads;
    TeamMatrix p0(n, 2);
    const double radius_m = 1.0 / std::sin(M_PI / std::max(n, 3));
    for (int i = 0; i < n; ++i) {
      p0.row(i) << radius_m * std::cos(2.0 * M_PI * i / n), radius_m * std::sin(2.0 * M_PI * i / n);
    }
    plant = std::make_unique<DynamicPlant>(c, p0);
  }
  return *plant;
}

// Plant::Step(v_ref, 0.01) of a ring team; reports the time per vehicle-step.
void StepRing(benchmark::State& state, int n, int vehicles_per_shard, int threads) {
  DynamicPlant& plant = RingPlant(n, vehicles_per_shard, threads);
  const TeamMatrix v_ref = TeamMatrix::Constant(n, 2, 0.1);
  for (auto _ : state) {
    if (plant.Step(v_ref, 0.01)) state.SkipWithError("the plant faulted");
  }
  state.counters["shards"] = plant.shard_count();
  state.counters["threads"] = plant.thread_count();
  state.counters["per_vehicle_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate |
                                                       benchmark::Counter::kInvert);
}

// (d) Teams of 3 to 3000 in the default shards (3: one model), on one thread and on two; and
// 12 and 100 vehicles as one model (vehicles_per_shard = n), the only way before shards.
void BM_RingPlantStep(benchmark::State& state) {
  StepRing(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
           static_cast<int>(state.range(2)));
}
BENCHMARK(BM_RingPlantStep)
    ->ArgNames({"vehicles", "per_shard", "threads"})
    ->Args({3, 0, 1})
    ->Args({30, 0, 1})
    ->Args({300, 0, 1})
    ->Args({3000, 0, 1})
    ->Args({30, 0, 2})
    ->Args({300, 0, 2})
    ->Args({3000, 0, 2})
    ->Args({12, 0, 1})
    ->Args({12, 12, 1})
    ->Args({100, 0, 1})
    ->Args({100, 100, 1})
    ->UseRealTime()  // two threads: the caller's CPU time would show half the cost
    ->Unit(benchmark::kMicrosecond);

// (e) The shard size, on 384 vehicles and one thread (kDefaultVehiclesPerShard was chosen here;
// memory per vehicle: tests/mujoco/sharded_plant_test.cpp prints it for the default).
void BM_ShardSize(benchmark::State& state) {
  StepRing(state, 384, static_cast<int>(state.range(0)), 1);
}
BENCHMARK(BM_ShardSize)
    ->ArgName("per_shard")
    ->RangeMultiplier(2)
    ->Range(1, 64)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
