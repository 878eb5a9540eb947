// The report's scenario (section III, Table I) on the dynamic plant, against the kinematic plant.
// Each run takes a few seconds, so every plant flies once for the whole suite.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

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
    if (std::abs(v.t_s - 10.0) < 1e-9) {
      if (const auto* dp = dynamic_cast<const DynamicPlant*>(&v.plant)) {
        for (int i = 0; i < n; ++i) r_.altitude_at_10s_m.push_back(dp->vehicle_state(i).p_W_m.z());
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

class ReportScenarioTest : public testing::MujocoTest {
 protected:
  static const RunRecord& Run(const std::string& plant_name) {
    static std::map<std::string, RunRecord> runs;
    auto it = runs.find(plant_name);
    if (it == runs.end()) it = runs.emplace(plant_name, Fly(plant_name)).first;
    return it->second;
  }
};

constexpr double kTrueBias = 0.1;  // Table I

TEST_F(ReportScenarioTest, EveryRunCompletes) {
  for (const char* plant : {"kinematic", "report", "tuned"}) {
    EXPECT_EQ(Run(plant).outcome.status, RunStatus::kCompleted)
        << plant << ": " << Run(plant).outcome.message;
  }
}

// The report loop climbs slowly (k_alt = 0.01 1/s^2, k_vz = 1 1/s: a 99 s time constant).
// Observed: 0.33 m at 10 s, 3.929 m at 400 s (the model's 4 (1 - 1.01 e^(-0.0101 t)) gives 3.93 m).
TEST_F(ReportScenarioTest, TakeOffReachesTheSetAltitude) {
  const RunRecord& report = Run("report");
  ASSERT_EQ(report.final_altitude_m.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(report.altitude_at_10s_m[static_cast<size_t>(i)], 1.0)
        << "still well below 4 m at 10 s";
    EXPECT_GT(report.altitude_at_10s_m[static_cast<size_t>(i)], 0.1) << "but off the ground";
    EXPECT_NEAR(report.final_altitude_m[static_cast<size_t>(i)], 4.0, 0.1) << "vehicle " << i + 1;
  }
  const RunRecord& tuned = Run("tuned");
  for (int i = 0; i < 3; ++i) {
    // Observed: 4 m within 1e-6 m long before the end.
    EXPECT_NEAR(tuned.final_altitude_m[static_cast<size_t>(i)], 4.0, 1e-3) << "vehicle " << i + 1;
  }
}

// The vehicle must first accelerate to the bias, so the estimate flattens later than on the
// kinematic plant. Observed: kinematic 10.0 s; tuned 25.3 s; report 60.8 s (all three vehicles).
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
      // The comparison's claim (issue 5), once held by a 400 s run of its own in compare_test:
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
// filter takes the lag for bias. With the report loop all three estimates are 0.0975 m/s when they
// engage (at 60.8 s) and then part, in different directions: observed peaks |b_hat - b| after
// engagement 0.0047 (vehicle 1, above b), 0.0025 (vehicle 2, at engagement; it then converges)
// and 0.0079 m/s (vehicle 3, below b); 0 on the kinematic plant, whose velocity is its command.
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
    // Observed at the end: 0.09995 m/s (-0.05%); the issue asks for the true bias within 2%.
    EXPECT_NEAR(report.final_bias_estimate[k], kTrueBias, 0.02 * kTrueBias) << "vehicle " << i + 1;
    EXPECT_LT(std::abs(report.final_bias_estimate[k] - kTrueBias),
              0.2 * report.peak_bias_deviation[k])
        << "vehicle " << i + 1 << ": the estimate returns";
  }
  EXPECT_GT(peak, 2e-3) << "the inertia effect is measurable (observed 7.9e-3 m/s)";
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

// Observed final edge errors: kinematic 4.6 mm, report 3.5 mm, tuned 5.3 mm; the issue asks for 5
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
