// Cost of WriteShortest (core/format.hpp) against libstdc++'s std::to_chars, over the numbers of
// the report's kinematic run: the run is flown in process with the timeseries recorder writing a
// temporary file (4001 rows, 172,040 numbers), which is read back, and each iteration converts
// all of them with both, alternating, so that the machine's drifting speed treats both alike.
//
//   build/bench/format_bench --benchmark_min_time=2
//
// Counters: ns_write_shortest and ns_to_chars (CPU time per number) and their ratio. Both texts
// are compared once; a difference stops the benchmark with an error.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "formsim/core/format.hpp"
#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {
namespace {

// The numbers of the report run's timeseries.csv, in file order (empty cells skipped).
std::vector<double> ReportRunNumbers() {
  const Scenario s = ReportScenario();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "formsim-format-bench.csv";
  {
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    TimeseriesRecorder timeseries(path.string(), s, sim.plant());
    sim.AddObserver(&timeseries);
    sim.Run();
    timeseries.Commit();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // the header
  std::vector<double> numbers;
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    while (*p != '\0') {
      char* end = nullptr;
      if (*p != ',') numbers.push_back(std::strtod(p, &end));
      p = end != nullptr && end != p ? end : p;
      while (*p != '\0' && *p != ',') ++p;
      if (*p == ',') ++p;
    }
  }
  std::filesystem::remove(path);
  return numbers;
}

double CpuSeconds(const std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

void BM_WriteShortestAgainstToChars(benchmark::State& state) {
  static const std::vector<double> numbers = ReportRunNumbers();
  std::vector<char> text(numbers.size() * (kShortestMaxChars + 1));
  std::vector<char> standard(numbers.size() * 33);
  {  // the same texts, or the timing means nothing
    char a[kShortestMaxChars], b[32];
    for (double x : numbers) {
      const char* ea = WriteShortest(a, x);
      const char* eb = std::to_chars(b, b + sizeof(b), x).ptr;
      if (ea - a != eb - b || std::memcmp(a, b, static_cast<size_t>(ea - a)) != 0) {
        state.SkipWithError("WriteShortest and std::to_chars disagree");
        return;
      }
    }
  }
  double fast_s = 0.0, standard_s = 0.0;
  for (auto _ : state) {
    std::clock_t start = std::clock();
    char* p = text.data();
    for (double x : numbers) {
      p = WriteShortest(p, x);
      *p++ = ',';
    }
    fast_s += CpuSeconds(start);
    benchmark::DoNotOptimize(p);
    start = std::clock();
    char* q = standard.data();
    for (double x : numbers) {
      q = std::to_chars(q, q + 32, x).ptr;
      *q++ = ',';
    }
    standard_s += CpuSeconds(start);
    benchmark::DoNotOptimize(q);
  }
  const double conversions = static_cast<double>(numbers.size()) * state.iterations();
  state.counters["numbers"] = static_cast<double>(numbers.size());
  state.counters["ns_write_shortest"] = 1e9 * fast_s / conversions;
  state.counters["ns_to_chars"] = 1e9 * standard_s / conversions;
  state.counters["to_chars_over_write_shortest"] = standard_s / fast_s;
}
BENCHMARK(BM_WriteShortestAgainstToChars)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
