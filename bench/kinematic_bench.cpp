// Cost of the kinematic plant per vehicle-step: the whole Simulation loop (sensor, bias
// processes, filters, engagement, consensus, plant) with RunStatistics observing it as a run
// does (minimum separation and the airframe contacts below report-quad's 0.66 m span, in one
// sort-and-sweep; NEES and NIS), for 3, 30, 300 and 3000 vehicles on a ring; once
// without recorders and once with the timeseries recorder (output.log_every = 10) writing a
// temporary file; and the ring in gusts against the ring in still air (BM_KinematicRingGustShare).
//
//   build/bench/kinematic_bench --benchmark_min_time=1
//
// Counter "ns_per_vehicle_step": process CPU time (std::clock) of Run() divided by vehicles x steps,
// so that other load on the machine does not count. On sparse graphs every part of a step is O(N),
// so it should stay flat across team sizes.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>

#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/wind_params.hpp"

namespace formsim {
namespace {

constexpr double kDuration_s = 10.0;  // 1000 steps of 0.01 s per Run()
constexpr double kSpan_m = 0.66;      // report-quad, the default dynamic.airframe

// N vehicles holding a ring (cycle graph, regular N-gon of side 2 m): each starts at its vertex
// plus up to 0.25 m of offset, with its own bias of up to 0.1 m/s per axis, and formation control
// is on from the first step, so every step does all of its work.
Scenario RingScenario(int n) {
  Scenario s;
  s.name = "ring-" + std::to_string(n);
  s.duration_s = kDuration_s;
  const double side_m = 2.0;
  const double radius_m = side_m / (2.0 * std::sin(M_PI / n));
  std::mt19937_64 rng(static_cast<std::uint64_t>(n));
  std::uniform_real_distribution<double> offset(-0.25, 0.25), bias(-0.1, 0.1);
  TeamMatrix vertices(n, 2);
  for (int i = 0; i < n; ++i) {
    const double bearing = 2.0 * M_PI * i / n;
    vertices.row(i) << radius_m * std::cos(bearing), radius_m * std::sin(bearing);
    VehicleSpec v;
    v.id = i + 1;
    const double dn = offset(rng);
    v.initial_position_ne_m = vertices.row(i).transpose() + Vector2d(dn, offset(rng));
    const double bn = bias(rng);
    v.bias.initial_ne_mps = Vector2d(bn, bias(rng));
    s.vehicles.push_back(v);
  }
  s.displacements_ne_m.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const int head = (i + 1) % n;
    s.edges.emplace_back(i + 1, head + 1);
    s.displacements_ne_m.row(i) = vertices.row(head) - vertices.row(i);
  }
  s.team.controller.gain_per_s = 0.1;
  s.team.engagement.min_time_s = 0.0;
  s.team.engagement.bias_rate_threshold_mps2 = 1e9;
  return s;
}

// CPU time of one call of f, s.
template <typename F>
double CpuSeconds(F&& f) {
  const std::clock_t start = std::clock();
  f();
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

void Report(benchmark::State& state, int n, long steps_per_run, double run_cpu_s) {
  const double vehicle_steps = static_cast<double>(n) * static_cast<double>(steps_per_run) *
                               static_cast<double>(state.iterations());
  state.counters["ns_per_vehicle_step"] = 1e9 * run_cpu_s / vehicle_steps;
  state.counters["vehicles"] = n;
}

void BM_KinematicRing(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Scenario s = RingScenario(n);
  double run_cpu_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    RunStatistics statistics(kSpan_m);
    sim.AddObserver(&statistics);
    state.ResumeTiming();
    RunOutcome out;
    run_cpu_s += CpuSeconds([&] { out = sim.Run(); });
    if (out.status != RunStatus::kCompleted) state.SkipWithError(out.message.c_str());
    benchmark::DoNotOptimize(statistics.min_separation());
  }
  Report(state, n, s.step_count(), run_cpu_s);
}
BENCHMARK(BM_KinematicRing)->Arg(3)->Arg(30)->Arg(300)->Arg(3000)->Unit(benchmark::kMillisecond);

void BM_KinematicRingWithTimeseries(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Scenario s = RingScenario(n);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("formsim-bench-" + std::to_string(n) + ".csv");
  double run_cpu_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    RunStatistics statistics(kSpan_m);
    TimeseriesRecorder timeseries(path.string(), s, sim.plant());
    sim.AddObserver(&statistics);
    sim.AddObserver(&timeseries);
    state.ResumeTiming();
    RunOutcome out;
    run_cpu_s += CpuSeconds([&] { out = sim.Run(); });  // OnFinish flushes the file
    if (out.status != RunStatus::kCompleted) state.SkipWithError(out.message.c_str());
    state.PauseTiming();
    timeseries.Commit();
    state.ResumeTiming();
  }
  std::filesystem::remove(path);
  Report(state, n, s.step_count(), run_cpu_s);
}
BENCHMARK(BM_KinematicRingWithTimeseries)
    ->Arg(3)
    ->Arg(30)
    ->Arg(300)
    ->Arg(3000)
    ->Unit(benchmark::kMillisecond);

// The cost of gusts: the ring in a 0.1 m/s wind with moderate independent Dryden gusts (one
// process per vehicle, three normals a vehicle-step) against the same ring in still air. One
// iteration runs one still and one gusty run, in alternating order, so that a drift of the
// machine's speed moves both alike; "gusts_over_still" is the ratio of their summed CPU times
// (the budget the air must keep: at most 1.25 on ring-3000).
//
//   build/bench/kinematic_bench --benchmark_filter=Gust --benchmark_min_time=1
void BM_KinematicRingGustShare(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Scenario still = RingScenario(n);
  Scenario gusty = still;
  gusty.wind = WindKeys{};
  gusty.wind->mean_ne_mps = Vector2d(0.1, 0.0);
  gusty.wind->gusts = WindGustKeys{};
  gusty.wind->gusts->intensity = GustIntensity::kModerate;
  auto run = [](const Scenario& s, benchmark::State& st) {
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    RunStatistics statistics(kSpan_m);
    sim.AddObserver(&statistics);
    double cpu_s = 0.0;
    RunOutcome out;
    cpu_s = CpuSeconds([&] { out = sim.Run(); });
    if (out.status != RunStatus::kCompleted) st.SkipWithError(out.message.c_str());
    benchmark::DoNotOptimize(statistics.min_separation());
    return cpu_s;
  };
  double still_cpu_s = 0.0, gusty_cpu_s = 0.0;
  bool still_first = true;
  for (auto _ : state) {
    if (still_first) {
      still_cpu_s += run(still, state);
      gusty_cpu_s += run(gusty, state);
    } else {
      gusty_cpu_s += run(gusty, state);
      still_cpu_s += run(still, state);
    }
    still_first = !still_first;
  }
  Report(state, n, still.step_count(), gusty_cpu_s);
  state.counters["gusts_over_still"] = gusty_cpu_s / still_cpu_s;
}
BENCHMARK(BM_KinematicRingGustShare)->Arg(3000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
