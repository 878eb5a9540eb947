// The formation-law scenarios of the library on the kinematic plant, flown as `formsim run`
// flies them (the files, their biases, filter and engagement), against the numbers the formation
// laws promise: distance errors < 1e-3 m (hexagon-distance), bearing errors < 1e-3 rad
// (hexagon-bearing), a triangle moving at 0.2 m/s North with centroid velocity within 1e-3 and
// edge errors < 1e-3 m (and < 5 cm on the dynamic plant), a flipped realisation named in the
// summary, the square path's centroid back on the path, and the leader-follower line's centroid
// lag against its closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "formsim/app/data_dir.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/core/formation_laws.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/summary.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

struct Result {
  RunOutcome outcome;
  nlohmann::json summary;
  TeamMatrix positions_ne_m;
  Vector2d centroid_velocity_ne_mps = Vector2d::Zero();
  LawErrors errors;  ///< of the true final positions against delta(s)
  double shape_error_m = 0.0;
  Vector2d centroid_error_ne_m = Vector2d::Zero();  ///< true centroid minus r(s) at the end
};

Result Fly(const std::string& stem, const std::vector<std::string>& overrides = {},
           const std::string& plant = "kinematic") {
  const Scenario given =
      LoadScenarioFile((fs::path(FORMSIM_SOURCE_DIR) / "scenarios" / (stem + ".yaml")).string(), overrides);
  ModelFiles models(DataDir() + "/models", given.dynamic.airframe);
  const Scenario s = ScenarioForPlant(given, plant, models);
  Simulation sim(s, MakePlant(s, plant, models));
  RunStatistics stats;
  sim.AddObserver(&stats);
  Result r;
  r.outcome = sim.Run();
  r.summary = MakeSummary(sim, r.outcome, stats);
  const FormationLawStage* stage = sim.team().law_stage();
  if (stage == nullptr) throw std::logic_error(stem + " flies no formation-law stage");
  r.positions_ne_m = sim.plant().positions_ne_m();
  r.centroid_velocity_ne_mps = sim.plant().velocities_ne_mps().colwise().mean().transpose();
  ComputeLawErrors(sim.team().controller().graph(), stage->current_displacements_ne_m(),
                   r.positions_ne_m, r.errors);
  r.shape_error_m =
      ShapeErrorM(r.positions_ne_m, sim.team().controller().formation().reference_positions_ne_m());
  r.centroid_error_ne_m =
      r.positions_ne_m.colwise().mean().transpose() - stage->reference_position_ne_m();
  return r;
}

double MaxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Observed at the end: 5.5e-6 m (distance), 6.7e-5 rad (bearing, whose rate scales with k / |z|
// on the small hexagon it keeps).
TEST(FormationLawScenariosTest, HexagonFormsUnderTheDistanceLaw) {
  const Result r = Fly("hexagon-distance");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(MaxOf(r.errors.distance_m), 1e-3);
  EXPECT_LT(r.shape_error_m, 1e-3);  // congruent: not a flipped realisation
  EXPECT_GT(MaxOf(r.errors.displacement_m), 0.1);  // turned: the law leaves rotation free
  EXPECT_EQ(r.summary["formation_law"]["flipped"], false);
  EXPECT_EQ(r.summary["formation_law"]["law"], "distance");
}

// Vehicle 2 is held only by vehicles 1 and 3 (edges 1-2, 2-3; the chord 1-3): started near the
// mirror image of its place across that chord, it ends there, every edge at its length and the
// hexagon not congruent to the target (its distance to vehicle 5, say, is off by 4 m). The
// summary says so.
TEST(FormationLawScenariosTest, AFlippedRealisationIsReportedInTheSummary) {
  const Result r = Fly("hexagon-distance", {"vehicles[1].initial_position_ne_m=[0.2, 0.6]"});
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(MaxOf(r.errors.distance_m), 1e-3);
  EXPECT_GT(r.shape_error_m, 1.0);
  EXPECT_EQ(r.summary["formation_law"]["flipped"], true);
  EXPECT_DOUBLE_EQ(r.summary["formation_law"]["shape_error_final_m"].get<double>(), r.shape_error_m);
}

TEST(FormationLawScenariosTest, HexagonReachesTheBearingsUnderTheBearingLaw) {
  const Result r = Fly("hexagon-bearing");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(MaxOf(r.errors.bearing_rad), 1e-3);
  EXPECT_GT(MaxOf(r.errors.distance_m), 0.5);  // its own scale: the law leaves scale free
}

// The report's triangle with its three edges, moving at 0.2 m/s North: the kinematic plant flies
// u_sent + b, so the centroid moves at v + mean(b - b_hat) (the laws' terms sum to zero); the
// bias estimates have converged to 1e-8 m/s (the library test), the edge errors to 1.5e-7 m
// (observed).
TEST(FormationLawScenariosTest, TriangleMovingAtPointTwoKeepsItsShape) {
  const Result r = Fly("report-triangle-cycle", {"formation.motion.velocity_ne_mps=[0.2, 0]"});
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_TRUE(MatricesNear(Vector2d(0.2, 0.0), r.centroid_velocity_ne_mps, 1e-3));
  EXPECT_LT(MaxOf(r.errors.displacement_m), 1e-3);
  EXPECT_LT(r.centroid_error_ne_m.norm(), 1e-3);  // starts at the centroid at t0, feed-forward
}

// The same on MuJoCo's quadrotors with the `tuned` inner loop (1 s velocity lag): the edge
// errors must end below 5 cm; observed 1.8e-6 m, centroid velocity within 1.8e-4 m/s of 0.2.
TEST(FormationLawScenariosTest, TriangleMovingAtPointTwoKeepsItsShapeOnTheDynamicPlant) {
  const Result r = Fly("report-triangle-cycle",
                       {"formation.motion.velocity_ne_mps=[0.2, 0]", "dynamic.inner_loop=tuned"},
                       "dynamic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(MaxOf(r.errors.displacement_m), 0.05);
  EXPECT_TRUE(MatricesNear(Vector2d(0.2, 0.0), r.centroid_velocity_ne_mps, 1e-3));
}

// Why the centroid trails the reference on a plant that lags. A first-order velocity lag tau fed
// the reference velocity v from t0 on (the laws' terms sum to zero, so the centroid's velocity is
// the lag's response to v) ends tau v behind: c - r -> -tau v (1 - e^(-(t - t0)/tau)). Without
// biases and without compensation nothing else moves the centroid; e^(-390) is nothing, and the
// lagged plant's step is exact, so the residual is rounding (observed 3.5e-13 m).
TEST(FormationLawScenariosTest, AVelocityLagLeavesTheCentroidTauVBehindTheReference) {
  for (const double tau : {1.0, 2.5}) {
    const Result r = Fly("report-triangle-cycle",
                         {"formation.motion.velocity_ne_mps=[0.2, 0]", "vehicles[0].bias_ne_mps=[0, 0]",
                          "vehicles[1].bias_ne_mps=[0, 0]", "vehicles[2].bias_ne_mps=[0, 0]",
                          "estimator.compensate=false",
                          "lagged.velocity_time_constant_s=" + std::to_string(tau)},
                         "lagged");
    ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
    EXPECT_TRUE(MatricesNear(Vector2d(-tau * 0.2, 0.0), r.centroid_error_ne_m, 1e-9)) << tau;
    EXPECT_TRUE(MatricesNear(Vector2d(0.2, 0.0), r.centroid_velocity_ne_mps, 1e-9)) << tau;
  }
}

// The path gain k_r closes the loop on the position: dc/dt = lag(v + k_r (r - c)) has no
// steady-state error for a constant v, so the tau v lag goes (observed 1.4e-14 m; the slowest
// mode decays at about k_r, e^(-0.2 x 390)).
TEST(FormationLawScenariosTest, ThePathGainRemovesTheLag) {
  const Result r = Fly("report-triangle-cycle",
                       {"formation.motion.velocity_ne_mps=[0.2, 0]", "vehicles[0].bias_ne_mps=[0, 0]",
                        "vehicles[1].bias_ne_mps=[0, 0]", "vehicles[2].bias_ne_mps=[0, 0]",
                        "estimator.compensate=false", "lagged.velocity_time_constant_s=1",
                        "formation.motion.path_gain_per_s=0.2"},
                       "lagged");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(r.centroid_error_ne_m.norm(), 1e-9);
}

// On MuJoCo's quadrotors (`tuned`, about 1 s of lag) with the report's biases: feed-forward only,
// the centroid ends 0.19 m off the reference, East, not behind it (docs/formation-laws.md: the
// filter takes the 0.2 m lag for bias and, with one bias for both axes, drifts the team by it on
// both). With k_r = 0.2 1/s the offset left is the bias estimate's residual over k_r: the
// centroid obeys dc/dt = v + k_r (r - c) + mean(b - b_hat), so c - r -> mean(b - b_hat) / k_r,
// 1.8e-4 / 0.2 = 0.9 mm per axis at the end (observed 0.9 mm each, 1.3 mm in all); 1 cm bounds
// it with the bias residual ten times larger.
TEST(FormationLawScenariosTest, ThePathGainHoldsTheDynamicPlantOnTheReference) {
  const Result r = Fly("report-triangle-cycle",
                       {"formation.motion.velocity_ne_mps=[0.2, 0]", "dynamic.inner_loop=tuned",
                        "formation.motion.path_gain_per_s=0.2"},
                       "dynamic");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(r.centroid_error_ne_m.norm(), 0.01);
  EXPECT_LT(MaxOf(r.errors.displacement_m), 0.05);
  const Result without = Fly("report-triangle-cycle",
                             {"formation.motion.velocity_ne_mps=[0.2, 0]", "dynamic.inner_loop=tuned"},
                             "dynamic");
  EXPECT_GT(without.centroid_error_ne_m.norm(), 0.1);  // the 0.19 m the path gain takes out
}

// The square path: the path gain 0.2 1/s takes the centroid's 0.05 m offset from the first
// waypoint out (e^(-0.2 x 250) ~ 1e-22), and the run ends held at the last waypoint.
TEST(FormationLawScenariosTest, TriangleFliesTheSquareAndEndsOnItsLastWaypoint) {
  const Result r = Fly("triangle-square-path");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_LT(r.centroid_error_ne_m.norm(), 1e-3);
  EXPECT_TRUE(MatricesNear(Vector2d(0.4, 1.9), Vector2d(r.positions_ne_m.colwise().mean().transpose()), 1e-3));
  EXPECT_LT(MaxOf(r.errors.displacement_m), 1e-3);
}

// The leader-follower line: the followers' estimates converge to v, so the centroid ends at v,
// behind the reference by (v / (gamma N)) 1^T L_FF^-1 1 (reference_motion.hpp: each follower's
// estimate error integrates to (gamma L_FF)^-1 1 v), L_FF the followers' block of the Laplacian.
// Computed here from the graph; observed within 3e-7 m of it.
TEST(FormationLawScenariosTest, LeaderFollowerLineLagsByTheEstimatorsClosedForm) {
  const Result r = Fly("leader-follower-line");
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  EXPECT_TRUE(MatricesNear(Vector2d(0.2, 0.0), r.centroid_velocity_ne_mps, 1e-3));
  EXPECT_LT(MaxOf(r.errors.displacement_m), 1e-3);
  const Eigen::MatrixXd L = Graph::Path(4).Laplacian();
  const Eigen::MatrixXd L_ff = L.bottomRightCorner(3, 3);  // vehicle 1 leads
  const double gamma = 0.5, n = 4.0;
  const double lag = 0.2 * L_ff.ldlt().solve(Eigen::VectorXd::Ones(3)).sum() / (gamma * n);
  EXPECT_NEAR(lag, 1.4, 1e-12);  // 1^T L_FF^-1 1 = 3 + 5 + 6
  EXPECT_TRUE(MatricesNear(Vector2d(-lag, 0.0), r.centroid_error_ne_m, 1e-3));
}

}  // namespace
}  // namespace formsim
