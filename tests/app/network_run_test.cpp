// The network block through the whole run: scenarios/delayed-ring.yaml on the three
// plants, the summary and timeseries outputs, and the no-network path left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>
#include <vector>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/run.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

const std::string kDelayedRing = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/delayed-ring.yaml";

/// The 6-cycle with k = 0.2 1/s: lambda_max(L) = 4, margin pi / (2 k lambda_max) = 1.963 s.
constexpr double kMargin_s = 3.14159265358979323846 / (2.0 * 0.2 * 4.0);

/// Largest edge-error norm at engagement (t = 10 s) and at the end, from the true positions.
struct Errors {
  RunOutcome outcome;
  double at_engagement_m = 0.0;
  double final_m = 0.0;
  std::vector<std::optional<double>> engage_times_s;
  std::optional<Network> network;
};

class ErrorProbe final : public StepObserver {
 public:
  void OnStep(const StepView& v) override {
    if (std::abs(v.t_s - 10.0) < 1e-9) {
      at_engagement_m = v.team.controller().EdgeErrors(v.plant.positions_ne_m()).rowwise().norm().maxCoeff();
    }
  }
  double at_engagement_m = 0.0;
};

Errors Fly(const std::vector<std::string>& overrides, const std::string& plant) {
  const Scenario s = LoadScenarioFile(kDelayedRing, overrides);
  Simulation sim(s, MakePlant(s, plant));
  ErrorProbe probe;
  sim.AddObserver(&probe);
  Errors e;
  e.outcome = sim.Run();
  e.at_engagement_m = probe.at_engagement_m;
  e.final_m = sim.team().controller().EdgeErrors(sim.plant().positions_ne_m()).rowwise().norm().maxCoeff();
  for (int i = 0; i < sim.team().vehicle_count(); ++i) e.engage_times_s.push_back(sim.team().engage_time_s(i));
  e.network = sim.team().network();
  return e;
}

std::string Delay(double factor) { return "network.delay_s=" + std::to_string(factor * kMargin_s); }

// On the 6-cycle with k = 0.2, 0.8 x margin converges, 1.25 x does not,
// on the kinematic plant through the whole loop (bias filter, engagement at 10 s, compensation).
// The slowest rates (roots of z^d (z - 1) + k dt lambda = 0) are -0.099 and +0.065 1/s, so over
// the 190 s after engagement: a factor e^-18.8 and e^+12.4 on the start's projection onto those
// modes (the unstable one, lambda_max's alternating mode, holds about 1% of the hexagon's start:
// over 140 s the error grew 58 times); thresholds 1e-2 and, above the margin, 10 at the step the
// run diverged.
TEST(NetworkRunTest, SixCycleConvergesBelowTheMarginAndGrowsAbove) {
  const Errors below = Fly({Delay(0.8), "duration_s=200"}, "kinematic");
  const Errors above = Fly({Delay(1.25), "duration_s=200"}, "kinematic");
  ASSERT_EQ(below.outcome.status, RunStatus::kCompleted);
  EXPECT_LT(below.final_m, 1e-2 * below.at_engagement_m);
  // Above the margin the errors grow until a command leaves its bounds (HealthBounds: beyond
  // 1000 m/s, or beyond 50 m/s for longer than 10 s): the run ends diverged, by then with errors
  // far beyond those at engagement (82 times here; the threshold 10 leaves room).
  ASSERT_EQ(above.outcome.status, RunStatus::kDiverged) << above.outcome.message;
  ASSERT_TRUE(above.outcome.divergence);
  EXPECT_TRUE(above.outcome.divergence->quantity == "velocity command" ||
              above.outcome.divergence->quantity == "saturation")
      << above.outcome.divergence->quantity;
  EXPECT_GT(above.final_m, 10.0 * above.at_engagement_m);
}

// The engagement rule sees only the vehicle's own position and command, and a vehicle that has
// not engaged gets no formation command, so a delay leaves every engagement where it was, on
// every plant (kinematic: exactly 10 s; lagged and dynamic: later, set by the filters). Afterwards
// the delay acts: the formations differ. The runs last 40 s (the dynamic plant's `tuned` loop
// engages after 20 s; real MuJoCo physics, about a second a run).
TEST(NetworkRunTest, DelayLeavesTheEngagementAloneOnEveryPlant) {
  for (const std::string plant : {"kinematic", "lagged", "dynamic"}) {
    SCOPED_TRACE(plant);
    const std::vector<std::string> common = {"duration_s=40"};
    std::vector<std::string> perfect = common;
    perfect.push_back("network=null");
    std::vector<std::string> lossy = common;
    lossy.push_back("network.loss_probability=0.1");
    lossy.push_back("network.range_m=50");
    const Errors a = Fly(perfect, plant);
    const Errors b = Fly(lossy, plant);
    ASSERT_EQ(a.outcome.status, RunStatus::kCompleted) << a.outcome.message;
    ASSERT_EQ(b.outcome.status, RunStatus::kCompleted) << b.outcome.message;
    ASSERT_FALSE(a.network);
    ASSERT_TRUE(b.network);
    EXPECT_EQ(b.network->delay_steps(), 180);
    EXPECT_GT(b.network->messages_lost(), 0);
    for (size_t i = 0; i < a.engage_times_s.size(); ++i) {
      ASSERT_TRUE(a.engage_times_s[i]) << i;
      EXPECT_EQ(a.engage_times_s[i], b.engage_times_s[i]) << "vehicle " << i + 1;
    }
    EXPECT_NE(a.final_m, b.final_m);
    EXPECT_TRUE(std::isfinite(b.final_m));
  }
}

// Outputs: with a network block, summary.json's `network` and timeseries.csv's links_up, lambda2
// and link_up_j; without one, none of them (the byte-identical no-network outputs are checked
// against the main branch's binary once, by hand: docs/network.md).
TEST(NetworkRunTest, OutputsCarryTheNetworkOnlyWhenThereIsOne) {
  const fs::path dir = fs::temp_directory_path() / ("formsim-network-" + std::to_string(::getpid()));
  for (const bool with : {true, false}) {
    std::vector<std::string> overrides = {"duration_s=30", "network.range_m=5.5"};
    if (!with) overrides = {"duration_s=30", "network=null"};
    const Scenario s = LoadScenarioFile(kDelayedRing, overrides);
    RunRequest request;
    request.out_dir = (dir / (with ? "with" : "without")).string();
    request.force = true;
    request.plots = false;
    const RunResult r = RunScenario(s, request);
    std::ifstream csv(*request.out_dir + "/timeseries.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(r.summary.contains("network"), with);
    EXPECT_EQ(header.find(",links_up,lambda2,link_up_1,") != std::string::npos, with) << header;
    if (!with) continue;
    const auto& net = r.summary["network"];
    EXPECT_EQ(net["delay_s"].get<double>(), 1.8);
    EXPECT_EQ(net["delay_steps"].get<int>(), 180);
    EXPECT_EQ(net["messages_lost"].get<long>(), 0);
    // Range 5.5 m on a hexagon of side 4 m drawn from a bunched start: every link is within range
    // at the start and at the end, so lambda_2 starts at the 6-cycle's 1 and never exceeds it.
    ASSERT_TRUE(net["min_algebraic_connectivity"].is_number());
    EXPECT_LE(net["min_algebraic_connectivity"].get<double>(), 1.0 + 1e-12);
    EXPECT_GE(net["time_disconnected_s"].get<double>(), 0.0);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace formsim
