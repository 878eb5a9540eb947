// The scenario library, scenarios/*.yaml. Every file in the folder is found by
// listing it, so a new file is covered without touching this test: it must start with a comment
// block, load, validate and complete on the kinematic plant. The files listed in Expectations()
// must also do what their comments promise: converge (true edge errors below 5 cm at the end, bias
// estimates within a stated tolerance of the true biases), or, without compensation, drift and
// distort exactly as the closed form says. The triangle, the hexagon and the ring converge on the
// dynamic plant too (real MuJoCo physics, about 20 s of CPU together), and the 3000-vehicle ring
// builds and lifts off there. A file with the safety filter on must also keep every
// pair at least 97.5% of its radius apart, at every step, on the kinematic plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "formsim/app/data_dir.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/core/separation.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"
#include "support/linalg_reference.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

const fs::path kLibraryDir = fs::path(FORMSIM_SOURCE_DIR) / "scenarios";

/// Edge errors must end below this on every plant where a file converges (5 cm).
constexpr double kConvergedEdgeError_m = 0.05;

/// What a file of the library must show.
struct Expectation {
  enum class Kind {
    kConverges,      ///< edge errors < kConvergedEdgeError_m, |b_hat - b| < bias_tolerance
    kUncompensated,  ///< centroid at the mean bias, edges at (1/k) B^T L^+ b
    kRuns,           ///< completes (the benchmark team)
  };
  Kind kind = Kind::kRuns;
  /// Largest |b_hat - b| per component at the end on the kinematic plant, m/s: about 10x the
  /// residual observed when the file was written (noted per file below).
  double bias_tolerance_mps = 0.0;
  /// Applied to the kinematic run only (the benchmark team runs shorter).
  std::vector<std::string> overrides = {};
};

const std::map<std::string, Expectation>& Expectations() {
  using K = Expectation::Kind;
  static const std::map<std::string, Expectation> table = {
      // Noise-free runs: observed bias residuals 1.3e-10 .. 6.2e-10 m/s.
      {"report-triangle", {K::kConverges, 1e-8}},
      {"report-triangle-cycle", {K::kConverges, 1e-8}},
      {"hexagon-cycle", {K::kConverges, 1e-8}},
      {"ring-12", {K::kConverges, 1e-8}},
      {"per-axis-biases", {K::kConverges, 1e-8}},
      {"delayed-ring", {K::kConverges, 1e-8}},
      // 1 cm position noise: observed 4.8e-6 m/s.
      {"noisy-positions", {K::kConverges, 5e-5}},
      // Ramps followed with a bias process noise, and 1 cm noise: observed 1.5e-3 m/s.
      {"drifting-bias", {K::kConverges, 1.5e-2}},
      {"report-triangle-uncompensated", {K::kUncompensated}},
      // 12 s: past the engagement at 10 s, so the consensus of all 3000 vehicles runs too.
      {"ring-3000", {K::kRuns, 0.0, {"duration_s=12", "output.log_every=1000"}}},
      // Safety filter on. Noise-free, per-axis biases: observed 4.0e-10 m/s.
      {"swap-8", {K::kConverges, 1e-8}},
      // Observed 1.3e-10 m/s (the kinematic plant: no lag, no margin).
      {"report-triangle-safe", {K::kConverges, 1e-8}},
      // Two vehicles stacked (the kinematic plant ignores the altitudes): observed 4.4e-10 m/s.
      {"stacked-pair", {K::kConverges, 1e-8}},
      // No bias, a steady wind of 0.1 m/s: the estimates converge to the wind (the kinematic
      // run is report-triangle's to the bit: observed 1.3e-10 m/s).
      {"report-triangle-wind", {K::kConverges, 1e-8}},
      // Moderate Dryden gusts (sigma 3 m/s): the formation never settles, the engagement rule
      // never fires (docs/air.md's study); the file must run.
      {"gusty-hexagon", {K::kRuns}},
      // 2 s of 3000 filtered vehicles (the file's 20 s are for timing, docs/safety.md).
      {"ring-3000-safe", {K::kRuns, 0.0, {"duration_s=2", "output.log_every=1000"}}},
  };
  return table;
}

std::vector<std::string> LibraryFiles() {
  std::vector<std::string> stems;
  for (const fs::directory_entry& e : fs::directory_iterator(kLibraryDir)) {
    if (e.path().extension() == ".yaml") stems.push_back(e.path().stem().string());
  }
  std::sort(stems.begin(), stems.end());
  return stems;
}

std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
  return name;
}

/// The centroid of the true positions at one instant, the true biases at the end, and the
/// closest pass over every step.
class Probe final : public StepObserver {
 public:
  Probe(double centroid_time_s, bool track_separation)
      : centroid_time_s_(centroid_time_s), track_separation_(track_separation) {}
  void OnStep(const StepView& v) override {
    if (track_separation_ && v.plant.vehicle_count() >= 2) {
      min_separation_m_ = std::min(min_separation_m_, tracker_.Closest(v.plant.positions_ne_m()).distance_m);
    }
    if (!centroid_at_ && v.t_s >= centroid_time_s_ - 1e-9) {
      centroid_at_ = v.t_s;
      centroid_ = v.plant.positions_ne_m().colwise().mean().transpose();
    }
  }
  // What the filters estimate: the bias plus the wind (docs/air.md; the bias alone in still air).
  void OnFinish(const StepView& last, const RunOutcome&) override {
    final_true_biases_ = last.true_biases_ne_mps + last.wind_ne_mps;
  }
  double centroid_time_s_;
  bool track_separation_;
  std::optional<double> centroid_at_;
  Vector2d centroid_ = Vector2d::Zero();
  TeamMatrix final_true_biases_;
  SeparationTracker tracker_;
  double min_separation_m_ = std::numeric_limits<double>::infinity();
};

struct Flown {
  RunOutcome outcome;
  TeamMatrix edge_errors_ne_m;  ///< from the true positions at the end
  TeamMatrix bias_estimates_ne_mps;
  TeamMatrix true_biases_ne_mps;
  std::optional<double> centroid_time_s;
  Vector2d centroid_then_ne_m = Vector2d::Zero();
  Vector2d centroid_final_ne_m = Vector2d::Zero();
  double min_separation_m = 0.0;  ///< closest pass over every step (true positions)
  std::optional<TeamSafetyParams> safety;  ///< the safety stage as resolved for the plant
};

// As `formsim run` flies it: the safety block resolved for the plant (ScenarioForPlant).
Flown Fly(const Scenario& given, const std::string& plant, double centroid_time_s = 0.0) {
  ModelFiles models(DataDir() + "/models", given.dynamic.airframe);
  const Scenario s = ScenarioForPlant(given, plant, models);
  Simulation sim(s, MakePlant(s, plant, models));
  Probe probe(centroid_time_s, /*track_separation=*/s.team.safety.has_value());
  sim.AddObserver(&probe);
  Flown f;
  f.outcome = sim.Run();
  const TeamMatrix& p = sim.plant().positions_ne_m();
  f.edge_errors_ne_m = sim.team().controller().EdgeErrors(p);
  f.bias_estimates_ne_mps = sim.team().bias_estimates_ne_mps();
  f.true_biases_ne_mps = probe.final_true_biases_;
  f.centroid_time_s = probe.centroid_at_;
  f.centroid_then_ne_m = probe.centroid_;
  f.centroid_final_ne_m = p.colwise().mean().transpose();
  f.min_separation_m = probe.min_separation_m_;
  f.safety = s.team.safety;
  return f;
}

double LargestEdgeError(const Flown& f) { return f.edge_errors_ne_m.rowwise().norm().maxCoeff(); }

class ScenarioLibraryTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioLibraryTest, LoadsRunsAndShowsWhatItsCommentSays) {
  const std::string stem = GetParam();
  const fs::path path = kLibraryDir / (stem + ".yaml");
  {
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u) << path << " must start with a comment saying what it shows";
  }
  const auto found = Expectations().find(stem);
  const Expectation expectation = found != Expectations().end() ? found->second : Expectation{};
  const Scenario s = LoadScenarioFile(path.string(), expectation.overrides);
  EXPECT_EQ(s.name, stem) << "the scenario's name must be its file name";
  s.Validate();

  using K = Expectation::Kind;
  const Flown f = Fly(s, "kinematic", /*centroid_time_s=*/100.0);
  ASSERT_EQ(f.outcome.status, RunStatus::kCompleted) << f.outcome.message;
  ASSERT_EQ(f.outcome.steps, s.step_count());

  if (s.safety.enabled) {
    // At least the radius to 2.5% (the discrete-time barrier keeps h >= 0 up to the
    // solver's tolerance; observed: swap-8 0.7612 and report-triangle-safe 0.7607 m for 0.76 m).
    ASSERT_TRUE(f.safety.has_value());
    EXPECT_GE(f.min_separation_m, 0.975 * f.safety->radius_m) << "closest pass below the radius";
  }
  if (expectation.kind == K::kConverges) {
    EXPECT_LT(LargestEdgeError(f), kConvergedEdgeError_m) << "edge errors:\n" << f.edge_errors_ne_m;
    EXPECT_TRUE(MatricesNear(f.true_biases_ne_mps, f.bias_estimates_ne_mps,
                             expectation.bias_tolerance_mps));
  }
  if (expectation.kind == K::kUncompensated) {
    ASSERT_FALSE(s.team.compensate);
    const Graph g = s.MakeGraph();
    const Eigen::MatrixXd B = g.IncidenceMatrix();
    const Eigen::MatrixXd L_pinv = testing::PseudoInverse(g.Laplacian());
    const TeamMatrix& b = f.true_biases_ne_mps;  // constant biases
    // 1^T B = 0: the centroid moves at the mean bias, exactly (observed 2e-15 m/s: rounding).
    ASSERT_TRUE(f.centroid_time_s.has_value());
    const Vector2d drift =
        (f.centroid_final_ne_m - f.centroid_then_ne_m) / (f.outcome.sim_time_s - *f.centroid_time_s);
    EXPECT_TRUE(MatricesNear(b.colwise().mean().transpose(), drift, 1e-12));
    // e* = (1/k) B^T L^+ b; the residual is the transient exp(-k lambda_2 t): observed 1.5e-4 m.
    const Eigen::MatrixXd expected = (1.0 / s.team.controller.gain_per_s) * B.transpose() * L_pinv * b;
    EXPECT_TRUE(MatricesNear(expected, f.edge_errors_ne_m, 2e-3));
    EXPECT_GT(expected.norm(), 0.5);  // the distortion is visible, not a rounding residue
  }
}

INSTANTIATE_TEST_SUITE_P(Library, ScenarioLibraryTest, ::testing::ValuesIn(LibraryFiles()),
                         TestName);

TEST(ScenarioLibraryTest, EveryExpectationHasItsFile) {
  const std::vector<std::string> files = LibraryFiles();
  for (const auto& [stem, expectation] : Expectations()) {
    EXPECT_NE(std::find(files.begin(), files.end(), stem), files.end())
        << "scenarios/" << stem << ".yaml is expected by this test but missing";
  }
}

// The dynamic plant (MuJoCo quadrotors): these must converge there too. Bias residuals observed:
// 1.6e-4 (hexagon), 1.3e-4 (ring, "tuned" loop) and 2.1e-4 m/s (stacked pair, in downwash), from
// the vehicles' lag behind their commands; tolerance 2e-3 m/s. report-triangle (the built-in report scenario) is flown on the
// dynamic plant once, by mujoco_test's ReportScenarioTest, with the same checks (edges within
// 5 cm, bias within 2%).
class DynamicLibraryTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DynamicLibraryTest, Converges) {
  const Scenario s = LoadScenarioFile((kLibraryDir / (GetParam() + ".yaml")).string());
  const Flown f = Fly(s, "dynamic");
  ASSERT_EQ(f.outcome.status, RunStatus::kCompleted) << f.outcome.message;
  EXPECT_LT(LargestEdgeError(f), kConvergedEdgeError_m) << "edge errors:\n" << f.edge_errors_ne_m;
  EXPECT_TRUE(MatricesNear(f.true_biases_ne_mps, f.bias_estimates_ne_mps, 2e-3));
}

// What lets ReportScenarioTest (which flies ReportScenario()) stand for report-triangle.yaml on
// the dynamic plant: the file is the built-in scenario, value for value.
TEST(DynamicLibraryTest, ReportTriangleFileIsTheBuiltInReportScenario) {
  const Scenario file = LoadScenarioFile((kLibraryDir / "report-triangle.yaml").string());
  const Scenario built_in = ReportScenario();
  EXPECT_EQ(file.duration_s, built_in.duration_s);
  EXPECT_EQ(file.dt_s, built_in.dt_s);
  EXPECT_EQ(file.edges, built_in.edges);
  EXPECT_EQ(file.displacements_ne_m, built_in.displacements_ne_m);
  EXPECT_EQ(file.initial_positions_ne_m(), built_in.initial_positions_ne_m());
  ASSERT_EQ(file.vehicles.size(), built_in.vehicles.size());
  for (size_t i = 0; i < file.vehicles.size(); ++i) {
    EXPECT_EQ(file.vehicles[i].bias.initial_ne_mps, built_in.vehicles[i].bias.initial_ne_mps);
  }
  EXPECT_EQ(file.team.controller.gain_per_s, built_in.team.controller.gain_per_s);
  EXPECT_EQ(file.team.estimator.fuse_every, built_in.team.estimator.fuse_every);
  EXPECT_EQ(file.team.estimator.initial_covariance_diag, built_in.team.estimator.initial_covariance_diag);
  EXPECT_EQ(file.team.engagement.min_time_s, built_in.team.engagement.min_time_s);
  EXPECT_EQ(file.team.engagement.bias_rate_threshold_mps2,
            built_in.team.engagement.bias_rate_threshold_mps2);
  EXPECT_EQ(file.dynamic.airframe, built_in.dynamic.airframe);
  EXPECT_EQ(file.dynamic.inner_loop, built_in.dynamic.inner_loop);
}

INSTANTIATE_TEST_SUITE_P(Library, DynamicLibraryTest,
                         ::testing::Values("hexagon-cycle", "ring-12", "stacked-pair"), TestName);

// The stacked pair flies one vehicle 2 m above the other at the same horizontal place: on the
// dynamic plant, whose poses give the heights, that is no airframe contact; on the planar
// kinematic plant, which ignores altitudes, the pair converges onto one place and is one.
TEST(StackedPairTest, APairTwoMetresApartInHeightIsAnAirframeContactOnlyOnAPlanarPlant) {
  const Scenario given = LoadScenarioFile((kLibraryDir / "stacked-pair.yaml").string());
  for (const std::string plant : {"dynamic", "kinematic"}) {
    ModelFiles models(DataDir() + "/models", given.dynamic.airframe);
    const Scenario s = ScenarioForPlant(given, plant, models);
    Simulation sim(s, MakePlant(s, plant, models));
    RunStatistics statistics(models.airframe().span_m(), 1);
    sim.AddObserver(&statistics);
    ASSERT_EQ(sim.Run().status, RunStatus::kCompleted) << plant;
    EXPECT_EQ(statistics.airframe_contacts().empty(), plant == "dynamic") << plant;
  }
}

// The benchmark team on the dynamic plant (3000 vehicles in shards of 4): 0.2 s of resting and
// lifting off, to show that it builds and flies (a whole run: docs/performance.md).
TEST(DynamicLibraryLargeTeamTest, TheThreeThousandVehicleRingFlies) {
  const Scenario s =
      LoadScenarioFile((kLibraryDir / "ring-3000.yaml").string(), {"duration_s=0.2"});
  ASSERT_EQ(s.vehicles.size(), 3000u);
  const Flown f = Fly(s, "dynamic");
  ASSERT_EQ(f.outcome.status, RunStatus::kCompleted) << f.outcome.message;
  EXPECT_EQ(f.outcome.steps, 20);
  EXPECT_TRUE(f.edge_errors_ne_m.allFinite());
}

}  // namespace
}  // namespace formsim
