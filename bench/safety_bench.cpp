// Cost of the safety filter per vehicle-step, against the consensus command it filters,
// for 30, 300 and 3000 vehicles laid out as scenarios/ring-3000.yaml starts its team: a square
// grid of 2 m spacing (GridPositions) with up to 0.25 m of offset per vehicle, so a vehicle senses
// about 20 neighbours within the default sensing radius of 5 m.
//
//   build/bench/safety_bench --benchmark_min_time=1
//
// BM_SafetyFilter: one SafetyFilter::Apply per iteration (grid build, neighbours, rows, QP, the
// right-hand rule) with the keys (radius 0.76 m, gain 1 /s, sensing 5 m, max speed
// 0.5 m/s), disturbance bounds of 0.1 m/s, and nominal velocities drawn once per team in the
// 0.5 m/s disc, so that many rows are active. Positions move a little every iteration (a
// rotation of the offsets) so the solver sees new instances.
// BM_ConsensusCommand: the consensus command u = -k B e of the cycle graph towards the regular
// polygon of side 2 m at the same N (the command the filter sits behind).
// Counter "ns_per_vehicle_step": process CPU time (std::clock) of the timed calls divided by
// vehicles x iterations, so that other load on the machine does not count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <random>
#include <vector>

#include "formsim/core/consensus.hpp"
#include "formsim/core/generators.hpp"
#include "formsim/core/safety_filter.hpp"

namespace formsim {
namespace {

TeamMatrix Team(int n, std::uint64_t seed) {
  TeamMatrix p = GridPositions(n, 2.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-0.25, 0.25);
  for (int i = 0; i < n; ++i) {
    const double dn = offset(rng);
    p.row(i) += Eigen::RowVector2d(dn, offset(rng));
  }
  return p;
}

void Report(benchmark::State& state, int n, double cpu_s) {
  state.counters["ns_per_vehicle_step"] =
      1e9 * cpu_s / (static_cast<double>(n) * static_cast<double>(state.iterations()));
  state.counters["vehicles"] = n;
}

void BM_SafetyFilter(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TeamMatrix base = Team(n, static_cast<std::uint64_t>(n));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  TeamMatrix v_nom(n, 2);
  for (int i = 0; i < n; ++i) {
    do {
      v_nom.row(i) << u(rng), u(rng);
    } while (v_nom.row(i).norm() > 0.5);
  }
  SafetyParams params;
  params.enabled = true;
  params.radius_m = 0.76;
  params.max_speed_mps = 0.5;
  SafetyFilter filter(params, n);
  const std::vector<double> bounds(static_cast<size_t>(n), 0.1);
  TeamMatrix p = base, v(n, 2);
  double cpu_s = 0.0, active = 0.0, neighbours = 0.0;
  long step = 0;
  for (auto _ : state) {
    // Offsets turn by 0.01 rad per step: the team shifts by up to a few cm, not a whole cell.
    const double c = std::cos(0.01 * step), s = std::sin(0.01 * step);
    state.PauseTiming();
    p.col(0) = base.col(0) + 0.05 * (c - 1.0) * Eigen::VectorXd::Ones(n);
    p.col(1) = base.col(1) + 0.05 * s * Eigen::VectorXd::Ones(n);
    state.ResumeTiming();
    const std::clock_t start = std::clock();
    filter.Apply(p, v_nom, &bounds, &v);
    cpu_s += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(v.data());
    for (unsigned char a : filter.active()) active += a;
    ++step;
  }
  for (int i = 0; i < n; i += std::max(1, n / 30)) neighbours += filter.Neighbours(p, i).size();
  Report(state, n, cpu_s);
  state.counters["active_fraction"] = active / (static_cast<double>(n) * state.iterations());
  state.counters["neighbours_mean"] = neighbours / ((n + std::max(1, n / 30) - 1) / std::max(1, n / 30));
  state.counters["infeasible"] = filter.infeasible_count();
}
BENCHMARK(BM_SafetyFilter)->Arg(30)->Arg(300)->Arg(3000)->Unit(benchmark::kMicrosecond);

void BM_ConsensusCommand(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TeamMatrix p = Team(n, static_cast<std::uint64_t>(n));
  const Graph graph = Graph::Cycle(n);
  const ConsensusController controller(graph, Formation::RegularPolygon(graph, 2.0),
                                       ConsensusParams{0.015});
  double cpu_s = 0.0;
  for (auto _ : state) {
    const std::clock_t start = std::clock();
    TeamMatrix u = controller.Command(p);
    cpu_s += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(u.data());
  }
  Report(state, n, cpu_s);
}
BENCHMARK(BM_ConsensusCommand)->Arg(30)->Arg(300)->Arg(3000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
