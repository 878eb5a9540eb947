// Cost of the dynamic plant: bare mj_step of the compiled team, the plant's Step with the
// inner loops, and a whole run of the report's scenario on the dynamic plant; and the
// cost per vehicle-step of teams of 3 to 3000 vehicles, in shards or as one model.
//
//   build/bench/dynamic_bench --benchmark_min_time=2
//   build/bench/dynamic_bench --benchmark_filter='Ring|Shard' --benchmark_min_time=1
//   build/bench/dynamic_bench --benchmark_filter=RunShare      (about 20 s of CPU)
//   build/bench/dynamic_bench --benchmark_filter=WindRunShare  (the same in wind and gusts)
//
// Counters: "physics_steps/s" for (a) and (b), so they compare directly; "realtime_factor" is
// simulated seconds per wall-clock second. The overhead of the controller over bare physics is
// (b)'s time per physics step over (a)'s, minus one. (d) and (e): "per_vehicle_step" is the time
// of one Plant::Step of 0.01 s (five physics steps) divided by the team size.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <tuple>

#include "formsim/app/run.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/wind_params.hpp"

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

// (f) The whole `formsim run --plant dynamic --no-plots` of the report's scenario
// (RunScenario, as the CLI calls it: the plant, the outer layer, timeseries.csv, summary.json and
// scenario.resolved.yaml written to a temp folder) against a bare mj_step loop over the same
// simulated time of its exported model (export-model's XML) with contacts disabled: the physics
// floor. One iteration runs one block of each, in alternating order, so that a drift of the
// machine's speed moves both alike. run_over_bare is the ratio of the summed CPU times
// (run_over_bare_wall: of the wall-clock times).
//
// The floor flies: it starts from the report's team after 20 s in the air (FlyingTeam), rotor
// commands held. Vehicles exactly level and at rest would make mj_step some 15% cheaper than in
// any flight (MuJoCo's Jacobian products skip exact zeros: mju_mulMatTVec), a floor no run can
// reach; run_over_bare_at_rest is the ratio to that floor, from a third block, for comparison.
void RunShare(benchmark::State& state, const Scenario& s) {
  const DynamicPlantConfig config = DynamicPlantConfigFor(s, kModelsDir);
  const MjModelPtr model = CompileMjcf(BuildSceneXml(config.airframe, SceneOptionsFor(s, config)));
  model->opt.disableflags |= mjDSBL_CONTACT;
  MjDataPtr d = MakeMjData(*model);
  const long steps = std::lround(s.duration_s / model->opt.timestep);
  const auto flying = FlyingTeam("tuned");
  const mjData& flying_data = flying->shard(0).data();
  auto bare_block = [&] {
    mj_copyData(d.get(), model.get(), &flying_data);
    for (long k = 0; k < steps; ++k) mj_step(model.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[2]);
  };
  const double hover_thrust_n = config.airframe.mass_kg * -model->opt.gravity[2] / 4.0;
  auto at_rest_block = [&] {
    mj_resetData(model.get(), d.get());
    for (int u = 0; u < model->nu; ++u) d->ctrl[u] = d->act[u] = hover_thrust_n;
    for (long k = 0; k < steps; ++k) mj_step(model.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[2]);
  };
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "formsim_dynamic_bench_run";
  RunRequest request;
  request.plant = "dynamic";
  request.out_dir = dir.string();
  request.force = true;
  request.plots = false;
  auto run_block = [&] {
    const RunResult r = RunScenario(s, request);
    if (r.outcome.status != RunStatus::kCompleted) state.SkipWithError(r.outcome.message.c_str());
  };
  // Wall-clock and process CPU time of each block: on a shared machine the CPU time is what the
  // run itself costs (both blocks run on one thread; the run starts no other).
  using Clock = std::chrono::steady_clock;
  struct Cost {
    double wall_s = 0.0, cpu_s = 0.0;
  };
  auto measure = [](const std::function<void()>& f, Cost& cost) {
    const Clock::time_point t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    f();
    cost.cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    cost.wall_s += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  Cost bare, run, at_rest;
  bool bare_first = true;
  for (auto _ : state) {
    if (bare_first) {
      measure(bare_block, bare);
      measure(run_block, run);
    } else {
      measure(run_block, run);
      measure(bare_block, bare);
    }
    measure(at_rest_block, at_rest);
    bare_first = !bare_first;
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.counters["bare_cpu_s"] = bare.cpu_s / n;
  state.counters["run_cpu_s"] = run.cpu_s / n;
  state.counters["run_over_bare"] = run.cpu_s / bare.cpu_s;  // CPU time
  state.counters["run_over_bare_wall"] = run.wall_s / bare.wall_s;
  state.counters["run_over_bare_at_rest"] = run.cpu_s / at_rest.cpu_s;
}
void BM_RunShare(benchmark::State& state) { RunShare(state, ReportScenario()); }
BENCHMARK(BM_RunShare)->Unit(benchmark::kMillisecond)->Iterations(4);

// (g) (f) in the air (docs/air.md): the report's scenario in a 0.1 m/s wind with light
// independent Dryden gusts, the inner loop referenced to the air, against the same bare
// contact-free mj_step floor. The budget the air must keep: run_over_bare within 1.2.
//
//   build/bench/dynamic_bench --benchmark_filter=WindRunShare      (about 20 s of CPU)
void BM_WindRunShare(benchmark::State& state) {
  Scenario s = ReportScenario();
  s.wind = WindKeys{};
  s.wind->mean_ne_mps = Vector2d(0.1, 0.1);
  s.wind->gusts = WindGustKeys{};
  s.dynamic.velocity_reference = VelocityReference::kAir;
  RunShare(state, s);
}
BENCHMARK(BM_WindRunShare)->Unit(benchmark::kMillisecond)->Iterations(4);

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
