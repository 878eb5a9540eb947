// The report's scenario (section III, Table I) on the dynamic plant, against the kinematic plant.
// Each run takes a few seconds, so every plant flies once for the whole suite.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "formsim/app/plant_factory.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/sim/simulation.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

// What one run leaves behind.
struct RunRecord {
  RunOutcome outcome;
  std::vector<std::optional<double>> engage_time_s;
  std::vector<double> bias_deviation_at_engagement;  ///< |b_hat - b| when the vehicle engaged
  std::vector<double> peak_bias_deviation;           ///< max |b_hat - b| after engagement
  std::vector<double> final_bias_estimate;
  std::vector<double> altitude_at_10s_m;
  std::vector<double> altitude_at_46_6s_m;
  std::vector<double> peak_altitude_m;
  std::vector<double> peak_altitude_time_s;
  std::vector<double> peak_bias_estimate;  ///< max b_hat (North) over the run
  std::vector<double> bias_estimate_min_after_engagement;
  std::vector<double> bias_estimate_max_after_engagement;
  std::vector<double> final_altitude_m;
  std::vector<double> final_edge_error_m;
};

class Recorder final : public StepObserver {
 public:
  explicit Recorder(RunRecord& r) : r_(r) {}
  void OnStep(const StepView& v) override {
    const int n = v.team.vehicle_count();
    r_.peak_bias_deviation.resize(static_cast<size_t>(n), 0.0);
    r_.bias_deviation_at_engagement.resize(static_cast<size_t>(n), -1.0);
    for (int i = 0; i < n; ++i) {
      if (!v.team.engaged(i)) continue;
      const double dev =
          std::abs(v.team.bias_estimates_ne_mps()(i, 0) - v.true_biases_ne_mps(i, 0));
      double& at_engagement = r_.bias_deviation_at_engagement[static_cast<size_t>(i)];
      if (at_engagement < 0.0) at_engagement = dev;
      double& peak = r_.peak_bias_deviation[static_cast<size_t>(i)];
      peak = std::max(peak, dev);
    }
    r_.peak_bias_estimate.resize(static_cast<size_t>(n), 0.0);
    r_.bias_estimate_min_after_engagement.resize(static_cast<size_t>(n), 1e9);
    r_.bias_estimate_max_after_engagement.resize(static_cast<size_t>(n), -1e9);
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      const double b_hat = v.team.bias_estimates_ne_mps()(i, 0);
      r_.peak_bias_estimate[k] = std::max(r_.peak_bias_estimate[k], b_hat);
      if (v.team.engaged(i)) {
        r_.bias_estimate_min_after_engagement[k] =
            std::min(r_.bias_estimate_min_after_engagement[k], b_hat);
        r_.bias_estimate_max_after_engagement[k] =
            std::max(r_.bias_estimate_max_after_engagement[k], b_hat);
      }
    }
    const auto* dp = dynamic_cast<const DynamicPlant*>(&v.plant);
    if (!dp) return;
    r_.peak_altitude_m.resize(static_cast<size_t>(n), 0.0);
    r_.peak_altitude_time_s.resize(static_cast<size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      const double z = dp->vehicle_state(i).p_W_m.z();
      if (std::abs(v.t_s - 10.0) < 1e-9) r_.altitude_at_10s_m.push_back(z);
      if (std::abs(v.t_s - 46.6) < 1e-9) r_.altitude_at_46_6s_m.push_back(z);
      if (z > r_.peak_altitude_m[static_cast<size_t>(i)]) {
        r_.peak_altitude_m[static_cast<size_t>(i)] = z;
        r_.peak_altitude_time_s[static_cast<size_t>(i)] = v.t_s;
      }
    }
  }

 private:
  RunRecord& r_;
};

RunRecord Fly(const std::string& plant_name) {
  Scenario s = ReportScenario();
  std::unique_ptr<Plant> plant;
  if (plant_name == "kinematic") {
    plant = std::make_unique<KinematicPlant>(s.initial_positions_ne_m());
  } else {
    s.dynamic.inner_loop = plant_name;
    plant = MakeDynamicPlant(s, ModelsDir());
  }
  Simulation sim(s, std::move(plant));
  RunRecord r;
  Recorder recorder(r);
  sim.AddObserver(&recorder);
  r.outcome = sim.Run();
  const FormationTeam& team = sim.team();
  for (int i = 0; i < team.vehicle_count(); ++i) {
    r.engage_time_s.push_back(team.engage_time_s(i));
    r.final_bias_estimate.push_back(team.bias_estimates_ne_mps()(i, 0));
    if (const auto* dp = dynamic_cast<const DynamicPlant*>(&sim.plant())) {
      r.final_altitude_m.push_back(dp->vehicle_state(i).p_W_m.z());
    }
  }
  for (int j = 0; j < team.edge_errors_ne_m().rows(); ++j) {
    r.final_edge_error_m.push_back(team.edge_errors_ne_m().row(j).norm());
  }
  return r;
}

constexpr double kTrueBias = 0.1;  // Table I

class ReportScenarioTest : public testing::MujocoTest {
 protected:
  static const RunRecord& Run(const std::string& plant_name) {
    static std::map<std::string, RunRecord> runs;
    auto it = runs.find(plant_name);
    if (it == runs.end()) it = runs.emplace(plant_name, Fly(plant_name)).first;
    return it->second;
  }
};


TEST_F(ReportScenarioTest, EveryRunCompletes) {
  for (const char* plant : {"kinematic", "report", "tuned"}) {
    EXPECT_EQ(Run(plant).outcome.status, RunStatus::kCompleted)
        << plant << ": " << Run(plant).outcome.message;
  }
}

// The report loop climbs as the report's program did (reference-implementation.md, "Inner loop":
// about 0.80 m at 10 s, 3.90 m at 46.6 s, an overshoot to 4.076 m at 66.6 s, 4.000 m at 400 s):
// those are facts about another program, so the tolerances allow for its differences (rotor-speed
// motor lag): observed here 0.805, 3.893, 4.075 m at 66.8 s and 4.000 m.
TEST_F(ReportScenarioTest, TakeOffClimbsLikeTheReportsProgram) {
  const RunRecord& report = Run("report");
  ASSERT_EQ(report.final_altitude_m.size(), 3u);
  ASSERT_EQ(report.altitude_at_46_6s_m.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(report.altitude_at_10s_m[i], 0.80, 0.03) << "vehicle " << i + 1;
    EXPECT_NEAR(report.altitude_at_46_6s_m[i], 3.90, 0.03) << "vehicle " << i + 1;
    EXPECT_NEAR(report.peak_altitude_m[i], 4.076, 0.01) << "vehicle " << i + 1;
    EXPECT_NEAR(report.peak_altitude_time_s[i], 66.6, 2.0) << "vehicle " << i + 1;
    EXPECT_NEAR(report.final_altitude_m[i], 4.0, 1e-3) << "vehicle " << i + 1;
  }
  const RunRecord& tuned = Run("tuned");
  for (int i = 0; i < 3; ++i) {
    // Observed: 4 m within 1e-6 m long before the end.
    EXPECT_NEAR(tuned.final_altitude_m[static_cast<size_t>(i)], 4.0, 1e-3) << "vehicle " << i + 1;
  }
}

// The report's timeline (section III, Fig. 5): the derivative of the estimate goes through zero
// "right before t = 50 s", and the formation engages then; after engagement the estimates move
// away from the truth in different directions for different vehicles. The test asks for the
// peak estimate between 0.103 and 0.13 m/s (the report's program: 0.106 at 45 s).
TEST_F(ReportScenarioTest, ReportPresetEngagesJustBeforeFiftySecondsAndEstimatesPartBothWays) {
  const RunRecord& report = Run("report");
  double peak = 0.0;
  bool one_above = false;
  bool one_below = false;
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(report.engage_time_s[i].has_value()) << "vehicle " << i + 1;
    EXPECT_GE(*report.engage_time_s[i], 40.0) << "vehicle " << i + 1;
    EXPECT_LT(*report.engage_time_s[i], 50.0) << "vehicle " << i + 1;
    peak = std::max(peak, report.peak_bias_estimate[i]);
    one_above = one_above || report.bias_estimate_max_after_engagement[i] > kTrueBias + 2e-3;
    one_below = one_below || report.bias_estimate_min_after_engagement[i] < kTrueBias - 2e-3;
  }
  EXPECT_GE(peak, 0.103);
  EXPECT_LE(peak, 0.13);
  EXPECT_TRUE(one_above) << "some estimate rises above b after engagement";
  EXPECT_TRUE(one_below) << "and some falls below it";
}

// The vehicle must first accelerate to the bias, so the estimate flattens later than on the
// kinematic plant. Observed: kinematic 10.0 s; tuned 25.3 s; report 46.2 s (all three vehicles).
TEST_F(ReportScenarioTest, EveryVehicleEngagesLaterThanOnTheKinematicPlant) {
  const RunRecord& kinematic = Run("kinematic");
  for (const char* plant : {"report", "tuned"}) {
    const RunRecord& dynamic = Run(plant);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(kinematic.engage_time_s[static_cast<size_t>(i)].has_value());
      ASSERT_TRUE(dynamic.engage_time_s[static_cast<size_t>(i)].has_value())
          << plant << " vehicle " << i + 1;
      EXPECT_GT(*dynamic.engage_time_s[static_cast<size_t>(i)],
                *kinematic.engage_time_s[static_cast<size_t>(i)])
          << plant << " vehicle " << i + 1;
      // The comparison's claim:
      // the report loop's 10 s velocity lag delays engagement by far more than 20 s.
      if (std::string(plant) == "report") {
        EXPECT_GT(*dynamic.engage_time_s[static_cast<size_t>(i)] -
                      *kinematic.engage_time_s[static_cast<size_t>(i)],
                  20.0)
            << "vehicle " << i + 1;
      }
    }
  }
}

// Report section III, Fig. 5: when the formation engages, the vehicle lags its new command and the
// filter takes the lag for bias. With the report loop the estimates engage at 46.2 s near the top
// of their overshoot (0.104 m/s) and then part: observed peaks |b_hat - b| after engagement
// 0.0105 (vehicle 1, above b), 0.0072 (vehicle 2, above) and 0.0057 m/s (vehicle 3, below b);
// 0 on the kinematic plant, whose velocity is its command.
TEST_F(ReportScenarioTest, BiasEstimateMovesAfterEngagementAndReturns) {
  const RunRecord& kinematic = Run("kinematic");
  const RunRecord& report = Run("report");
  double peak = 0.0;
  double at_engagement = 0.0;
  for (int i = 0; i < 3; ++i) {
    const size_t k = static_cast<size_t>(i);
    EXPECT_LT(kinematic.peak_bias_deviation[k], 1e-5) << "vehicle " << i + 1;
    peak = std::max(peak, report.peak_bias_deviation[k]);
    at_engagement = std::max(at_engagement, report.bias_deviation_at_engagement[k]);
    // Observed at the end: 0.1005 m/s (+0.5%); the issue asks for the true bias within 2%.
    EXPECT_NEAR(report.final_bias_estimate[k], kTrueBias, 0.02 * kTrueBias) << "vehicle " << i + 1;
    EXPECT_LT(std::abs(report.final_bias_estimate[k] - kTrueBias),
              0.2 * report.peak_bias_deviation[k])
        << "vehicle " << i + 1 << ": the estimate returns";
  }
  EXPECT_GT(peak, 2e-3) << "the inertia effect is measurable (observed 1.05e-2 m/s)";
  EXPECT_GT(peak, 2.0 * at_engagement) << "the estimates move away after engagement";
  // A well-tuned vehicle follows its command closely: a smaller effect.
  const RunRecord& tuned = Run("tuned");
  double report_peak = 0.0;
  double tuned_peak = 0.0;
  for (int i = 0; i < 3; ++i) {
    report_peak = std::max(report_peak, report.peak_bias_deviation[static_cast<size_t>(i)]);
    tuned_peak = std::max(tuned_peak, tuned.peak_bias_deviation[static_cast<size_t>(i)]);
    EXPECT_NEAR(tuned.final_bias_estimate[static_cast<size_t>(i)], kTrueBias, 0.02 * kTrueBias);
  }
  EXPECT_LT(tuned_peak, report_peak);
}

// Observed final edge errors: kinematic 4.6 mm, report 2.7 mm, tuned 5.3 mm; the issue asks for 5
// cm.
TEST_F(ReportScenarioTest, AllEdgesEndWithinFiveCentimetres) {
  for (const char* plant : {"kinematic", "report", "tuned"}) {
    const RunRecord& r = Run(plant);
    ASSERT_EQ(r.final_edge_error_m.size(), 2u);
    for (size_t j = 0; j < r.final_edge_error_m.size(); ++j) {
      EXPECT_LT(r.final_edge_error_m[j], 0.05) << plant << " edge " << j;
    }
  }
}

}  // namespace
}  // namespace formsim
