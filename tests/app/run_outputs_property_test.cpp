// A property of every run's outputs, over generated teams rather than the scenario library: every
// row of timeseries.csv has the header's field count, one row per step (output.log_every 1), and
// summary.json agrees with the last row (its time and every vehicle's final position, to the bit:
// both are written as shortest round-trip texts of the same doubles).
//
// The teams: 1 to 12 vehicles on a grid, each graph family (path, cycle, complete, star), a
// regular polygon, constant or seeded random biases, with and without a network block and a
// safety block, on the kinematic, lagged and dynamic plants (the `tuned` inner loop), 1 s each.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/run.hpp"
#include "formsim/io/scenario_loader.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

struct Team {
  int vehicles = 1;
  std::string graph;
  std::string plant;
  bool network = false;
  bool safety = false;
  bool random_biases = false;

  std::string Name() const {
    return std::to_string(vehicles) + " vehicles, " + graph + ", " + plant +
           (network ? ", network" : "") + (safety ? ", safety" : "") +
           (random_biases ? ", random biases" : ", constant biases");
  }
  std::vector<std::string> Overrides() const {
    const std::string biases = random_biases
                                   ? "random_uniform_ne_mps: [-0.1, 0.1], seed: " +
                                         std::to_string(vehicles)
                                   : "constant_ne_mps: [0.1, 0.1]";
    std::vector<std::string> o = {
        "vehicles={count: " + std::to_string(vehicles) +
            ", initial_positions: {grid_spacing_m: 2}, biases: {" + biases + "}}",
        "graph={type: " + graph + "}",
        "formation={shape: regular_polygon, side_m: 2}",
        "duration_s=1",
        "dynamic.inner_loop=tuned",
        "output.log_every=1"};
    if (network) o.push_back("network={delay_s: 0.05, loss_probability: 0.2, range_m: 6, seed: 3}");
    if (safety) o.push_back("safety={enabled: true}");
    return o;
  }
};

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // an empty last cell
  return fields;
}

class RunOutputsProperty : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("formsim-rows-" + std::to_string(::getpid()));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Runs @p team and checks its outputs; @returns the number of malformed rows.
  void Check(const Team& team) {
    SCOPED_TRACE(team.Name());
    const Scenario s = LoadBuiltInScenario(team.Overrides(), ScenarioContextFor({team.plant}));
    RunRequest request;
    request.plant = team.plant;
    request.out_dir = (dir_ / "run").string();
    request.force = true;
    request.plots = false;
    const RunResult r = RunScenario(s, request);
    ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;

    std::ifstream csv(*request.out_dir + "/timeseries.csv", std::ios::binary);
    ASSERT_TRUE(csv) << "no timeseries.csv";
    std::string line;
    std::getline(csv, line);
    const std::vector<std::string> header = SplitFields(line);
    std::vector<std::string> last;
    long rows = 0;
    long bad_rows = 0;
    while (std::getline(csv, line)) {
      const std::vector<std::string> fields = SplitFields(line);
      if (fields.size() != header.size() && ++bad_rows <= 3) {
        ADD_FAILURE() << "row " << rows + 1 << " has " << fields.size() << " fields, the header "
                      << header.size() << ": " << line.substr(0, 120);
      }
      last = fields;
      ++rows;
    }
    EXPECT_EQ(bad_rows, 0);
    // log_every 1: the instants t = 0, dt, ..., duration.
    EXPECT_EQ(rows, s.step_count() + 1);
    ASSERT_EQ(last.size(), header.size());

    const nlohmann::json summary =
        nlohmann::json::parse(std::ifstream(*request.out_dir + "/summary.json"));
    EXPECT_EQ(std::stod(last[0]), summary["sim_time_s"].get<double>());
    EXPECT_EQ(summary["steps"].get<long>(), s.step_count());
    ASSERT_EQ(summary["vehicles"].size(), static_cast<size_t>(team.vehicles));
    for (int i = 0; i < team.vehicles; ++i) {
      const std::string id = std::to_string(i + 1);
      const nlohmann::json& p = summary["vehicles"][i]["final_position_ne_m"];
      for (const auto& [axis, column] : {std::pair<int, std::string>{0, "p_north_" + id},
                                         std::pair<int, std::string>{1, "p_east_" + id}}) {
        const auto at = std::find(header.begin(), header.end(), column);
        ASSERT_NE(at, header.end()) << column;
        EXPECT_EQ(std::stod(last[static_cast<size_t>(at - header.begin())]),
                  p[axis].get<double>())
            << column;
      }
    }
    for (const fs::directory_entry& e : fs::directory_iterator(*request.out_dir)) {
      EXPECT_NE(e.path().extension(), ".partial") << e.path();
    }
  }

  fs::path dir_;
};

TEST_F(RunOutputsProperty, EveryRowHasTheHeadersFieldsAndTheSummaryAgreesWithTheLastRow) {
  const std::vector<std::string> graphs = {"path", "cycle", "complete", "star"};
  int runs = 0;
  for (const std::string plant : {"kinematic", "lagged", "dynamic"}) {
    for (int n = 1; n <= 12; ++n) {
      for (const std::string& graph : graphs) {
        // Every block combination on every plant and size; the biases alternate with the graph.
        for (int blocks = 0; blocks < 4; ++blocks) {
          Team team;
          team.vehicles = n;
          team.graph = graph;
          team.plant = plant;
          team.network = (blocks & 1) != 0;
          team.safety = (blocks & 2) != 0;
          team.random_biases = ((n + blocks + static_cast<int>(graph.size())) % 2) != 0;
          Check(team);
          ++runs;
          if (HasFatalFailure()) return;
        }
      }
    }
  }
  EXPECT_EQ(runs, 3 * 12 * 4 * 4);
}

}  // namespace
}  // namespace formsim
