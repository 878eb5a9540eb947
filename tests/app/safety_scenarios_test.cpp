// The safety filter in closed loop: the scenario library's safe files and
// the report's scenario with safety on, flown as `formsim run` flies them (ScenarioForPlant), on
// the kinematic, lagged and MuJoCo plants. Every run's closest pass is taken at every outer step
// from the true positions (RunStatistics, the summary's min_separation_m and airframe_contacts).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "formsim/app/data_dir.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

const fs::path kLibraryDir = fs::path(FORMSIM_SOURCE_DIR) / "scenarios";

struct SafeRun {
  RunOutcome outcome;
  TeamSafetyParams safety;
  double min_separation_m = 0.0;
  size_t airframe_contacts = 0;
  size_t plant_contacts = 0;  ///< MuJoCo's own vehicle-to-vehicle contacts (0 on other plants)
  double largest_edge_error_m = 0.0;
};

// Flies @p s on @p plant with the safety stage resolved for it, or with @p override_safety.
SafeRun Fly(const Scenario& given, const std::string& plant,
            const std::optional<TeamSafetyParams>& override_safety = std::nullopt) {
  ModelFiles models(DataDir() + "/models", given.dynamic.airframe);
  Scenario s = ScenarioForPlant(given, plant, models);
  if (override_safety) s.team.safety = override_safety;
  Simulation sim(s, MakePlant(s, plant, models));
  RunStatistics stats(models.airframe().span_m());
  sim.AddObserver(&stats);
  SafeRun r;
  r.outcome = sim.Run();
  r.safety = *s.team.safety;
  r.min_separation_m = stats.min_separation()->distance_m;
  r.airframe_contacts = stats.airframe_contacts().size();
  if (const auto c = stats.plant_contacts()) r.plant_contacts = c->size();
  r.largest_edge_error_m =
      sim.team().controller().EdgeErrors(sim.plant().positions_ne_m()).rowwise().norm().maxCoeff();
  return r;
}

Scenario Library(const std::string& stem, const std::vector<std::string>& overrides = {}) {
  return LoadScenarioFile((kLibraryDir / (stem + ".yaml")).string(), overrides);
}

// `formsim run --set safety.enabled=true --set safety.radius_m=0.7` on the report's scenario
// (kinematic): the closest pass stays above the radius and the triangle still forms. Without
// the filter a pair passes 0.054 m apart (at 21.4 s). Observed: 0.70099 m at 49.5 s, edge errors
// 8.3 mm at 400 s (4.6 mm unfiltered).
TEST(SafetyScenarioTest, ReportScenarioKeepsItsClosestPassAboveTheRadius) {
  const Scenario s = LoadBuiltInScenario({"safety.enabled=true", "safety.radius_m=0.7"});
  const SafeRun r = Fly(s, "kinematic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted);
  EXPECT_DOUBLE_EQ(r.safety.radius_m, 0.7);
  EXPECT_GT(r.min_separation_m, 0.7);
  EXPECT_LT(r.largest_edge_error_m, 0.05);  // the library's "converged"
}

// swap-8 on the kinematic plant: every pair at least the radius apart to 2.5%, and the swap
// completes (edge errors < 5 cm). Observed: 0.7612 m for 0.76 m, edge errors 2e-9 m at 130 s.
TEST(SafetyScenarioTest, SwapOfEightKeepsTheRadiusAndConvergesOnTheKinematicPlant) {
  const SafeRun r = Fly(Library("swap-8"), "kinematic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted);
  EXPECT_DOUBLE_EQ(r.safety.lag_margin_m, 0.0);  // no lag, no margin
  EXPECT_GE(r.min_separation_m, 0.975 * r.safety.radius_m);
  EXPECT_LT(r.largest_edge_error_m, 0.05);
}

// The lagged plant (an exact first-order lag, tau = 1 s here): the lead points q = p + tau v obey
// dq/dt = command, so the barrier on them with the lag margin keeps the true positions the radius
// apart. The same filter blind to the lag (barrier on p, no margin) lets the lagging vehicles
// overshoot into the radius: what the lag-aware stage is for. Observed: 1.4361 m aware (radius
// 0.76, lead-point radius 1.46), and 0.5937 m blind.
TEST(SafetyScenarioTest, OnALaggedPlantTheLeadPointsKeepTheRadiusAndABlindBarrierDoesNot) {
  const Scenario s = Library("swap-8", {"lagged.velocity_time_constant_s=1"});
  const SafeRun aware = Fly(s, "lagged");
  ASSERT_EQ(aware.outcome.status, RunStatus::kCompleted);
  EXPECT_DOUBLE_EQ(aware.safety.lag_time_constant_s, 1.0);
  // 2 tau (max_speed_mps + max_disturbance_mps) = 2 x 1 x (0.3 + 0.05).
  EXPECT_NEAR(aware.safety.lag_margin_m, 0.7, 1e-12);
  EXPECT_GE(aware.min_separation_m, aware.safety.radius_m);
  EXPECT_LT(aware.largest_edge_error_m, 0.05);

  TeamSafetyParams blind = aware.safety;
  blind.lag_time_constant_s = 0.0;
  blind.lag_margin_m = 0.0;
  blind.filter.radius_m = blind.radius_m;
  const SafeRun r = Fly(s, "lagged", blind);
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted);
  EXPECT_LT(r.min_separation_m, blind.radius_m);
  std::printf("lagged swap-8: closest %.4f m with the lead points, %.4f m blind\n", aware.min_separation_m, r.min_separation_m);
}

// swap-8 on MuJoCo with the tuned inner loop and colliding airframes: at least 95% of the radius,
// no airframe contact (neither the span test nor MuJoCo's own contacts), converged within 10 cm.
// Observed: 1.4405 m (the lag margin keeps the lead points 1.46 m apart), edge errors 0.6 mm at
// 130 s; about 3 s of CPU.
TEST(SafetyScenarioTest, SwapOfEightFliesTheTunedMujocoPlantWithoutContact) {
  const Scenario s = Library("swap-8");
  ASSERT_TRUE(s.dynamic.vehicle_collisions);
  ASSERT_EQ(s.dynamic.inner_loop, "tuned");
  const SafeRun r = Fly(s, "dynamic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_GE(r.min_separation_m, 0.95 * r.safety.radius_m);
  EXPECT_EQ(r.airframe_contacts, 0u);
  EXPECT_EQ(r.plant_contacts, 0u);
  EXPECT_LT(r.largest_edge_error_m, 0.10);
}

// report-triangle-safe.yaml on MuJoCo (the report's 10 s lag, colliding airframes): zero contacts,
// never closer than the radius, and the triangle forms. Observed: closest 0.8246 m (the start:
// the filter pushes the pair apart at once), edge errors 3.3 cm at 400 s; about 3 s of CPU.
TEST(SafetyScenarioTest, ReportTriangleSafeFliesTheDynamicPlantWithoutContact) {
  const Scenario s = Library("report-triangle-safe");
  ASSERT_TRUE(s.dynamic.vehicle_collisions);
  const SafeRun r = Fly(s, "dynamic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_DOUBLE_EQ(r.safety.lag_time_constant_s, 10.0);
  EXPECT_GE(r.min_separation_m, r.safety.radius_m);
  EXPECT_EQ(r.airframe_contacts, 0u);
  EXPECT_EQ(r.plant_contacts, 0u);
  EXPECT_LT(r.largest_edge_error_m, 0.05);
}

}  // namespace
}  // namespace formsim
