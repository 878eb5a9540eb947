#include "formsim/sim/comparison.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "formsim/plants/lagged_plant.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {
namespace {

RecordedRun Synthetic(const std::vector<double>& edge_errors, double offset_north) {
  RecordedRun r;
  r.plant = "test";
  for (size_t k = 0; k < edge_errors.size(); ++k) {
    r.t_s.push_back(static_cast<double>(k));
    TeamMatrix p(2, 2);
    p << 0.0 + offset_north, 0.0, 1.0 + offset_north, static_cast<double>(k);
    r.positions_ne_m.push_back(p);
    TeamMatrix be(2, 2);
    be << 0.01 * static_cast<double>(k), 0.0, -0.02, 0.0;
    r.bias_errors_ne_mps.push_back(be);
    r.edge_error_norms_m.push_back(Eigen::VectorXd::Constant(1, edge_errors[k]));
  }
  r.engage_time_s = {2.0, std::nullopt};
  return r;
}

TEST(ComparisonTest, FormedTimeIsWhenEdgesStayWithinTolerance) {
  // Dips below 5 cm at t = 2, comes back above at t = 3, stays below from t = 4.
  const RunMetrics m = ComputeMetrics(Synthetic({1.0, 0.5, 0.01, 0.2, 0.04, 0.03, 0.01}, 0.0));
  ASSERT_TRUE(m.formed_time_s.has_value());
  EXPECT_DOUBLE_EQ(*m.formed_time_s, 4.0);
  EXPECT_DOUBLE_EQ(m.final_edge_errors_m.at(0), 0.01);
  EXPECT_FALSE(ComputeMetrics(Synthetic({1.0, 0.5, 0.2}, 0.0)).formed_time_s.has_value());
}

TEST(ComparisonTest, PeakBiasErrorCountsOnlyAfterEngagement) {
  const RunMetrics m = ComputeMetrics(Synthetic({1, 1, 1, 1, 1}, 0.0));
  ASSERT_TRUE(m.peak_bias_error_after_engage_mps[0].has_value());
  EXPECT_DOUBLE_EQ(*m.peak_bias_error_after_engage_mps[0], 0.04);  // t = 4
  EXPECT_FALSE(m.peak_bias_error_after_engage_mps[1].has_value());  // never engaged
}

TEST(ComparisonTest, TrajectoryDistanceOfARunToItselfIsZeroAndToAShiftIsTheShift) {
  const RecordedRun a = Synthetic({1, 1, 1}, 0.0);
  const TrajectoryDifference same = CompareTrajectories(a, a);
  EXPECT_EQ(same.rms_all_m, 0.0);
  EXPECT_EQ(same.max_all_m, 0.0);
  const TrajectoryDifference shifted = CompareTrajectories(a, Synthetic({1, 1, 1}, 0.25));
  EXPECT_DOUBLE_EQ(shifted.rms_all_m, 0.25);
  EXPECT_DOUBLE_EQ(shifted.max_m[1], 0.25);
}

// RunStatistics keeps the figures of merit while the run goes (summary.json, a study's rows);
// ComputeMetrics derives them afterwards from the recorded trajectory (formsim compare). Sampled
// at the same instants, the two definitions must agree to the bit, on a run where all of them are
// non-trivial: the report's scenario on a 10 s velocity lag (estimates swing after engagement).
TEST(ComparisonTest, RunStatisticsKeepsWhatComputeMetricsDerives) {
  Scenario s = ReportScenario();
  s.duration_s = 300.0;  // long enough for every edge to come within 5 cm (lagged: 232 s)
  const int every = s.output.log_every;
  Simulation sim(s, std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), LaggedParams{10.0}));
  RunStatistics stats(std::nullopt, every);
  TrajectoryRecorder recorder(every);
  sim.AddObserver(&stats);
  sim.AddObserver(&recorder);
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  const RunMetrics m = ComputeMetrics(recorder.run());
  ASSERT_TRUE(m.formed_time_s.has_value());
  ASSERT_TRUE(stats.formed_time_s().has_value());
  EXPECT_EQ(*stats.formed_time_s(), *m.formed_time_s);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(m.peak_bias_error_after_engage_mps[static_cast<size_t>(i)].has_value()) << i;
    ASSERT_TRUE(stats.peak_bias_error_after_engage_mps(i).has_value()) << i;
    EXPECT_EQ(*stats.peak_bias_error_after_engage_mps(i),
              *m.peak_bias_error_after_engage_mps[static_cast<size_t>(i)])
        << "vehicle " << i + 1;
    EXPECT_GT(*stats.peak_bias_error_after_engage_mps(i), 0.0);
  }
}

// A team that starts in formation and leaves it: every edge is within 5 cm at t = 0, then an
// uncompensated bias difference pulls vehicle 3 away for good, so neither definition may call the
// team formed.
TEST(ComparisonTest, RunStatisticsForgetsAFormationThatWasLeft) {
  Scenario s = ReportScenario();
  s.duration_s = 60.0;
  s.team.compensate = false;
  s.vehicles[0].initial_position_ne_m = Vector2d(0.0, 0.0);
  s.vehicles[1].initial_position_ne_m = Vector2d(0.0, 4.0);
  s.vehicles[2].initial_position_ne_m = Vector2d(3.464, 2.0);  // edges 1-3 and 3-2 exact
  s.vehicles[2].bias.initial_ne_mps = Vector2d(0.05, 0.1);
  Simulation sim(s, std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), LaggedParams{10.0}));
  RunStatistics stats(std::nullopt, s.output.log_every);
  TrajectoryRecorder recorder(s.output.log_every);
  sim.AddObserver(&stats);
  sim.AddObserver(&recorder);
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  ASSERT_LE(recorder.run().edge_error_norms_m.front().maxCoeff(), kFormedEdgeTolerance_m);
  EXPECT_FALSE(ComputeMetrics(recorder.run()).formed_time_s.has_value());
  EXPECT_FALSE(stats.formed_time_s().has_value());
}

// The estimate's error at the engaging step, b_hat - b, against the filter's own estimate at that
// step; its ratio to |b| is what the study's false-trigger rate counts.
TEST(ComparisonTest, RunStatisticsRecordsTheEstimateErrorAtEngagement) {
  Scenario s = ReportScenario();
  s.duration_s = 60.0;
  // Probes b_hat at the step each vehicle engages (observers run in order: this one first).
  class AtEngage final : public StepObserver {
   public:
    void OnStep(const StepView& v) override {
      for (int i = 0; i < 3; ++i) {
        if (!seen[i] && v.team.engage_time_s(i)) {
          seen[i] = true;
          error[i] = (v.team.bias_estimates_ne_mps().row(i) - v.true_biases_ne_mps.row(i)).transpose();
        }
      }
    }
    bool seen[3] = {false, false, false};
    Vector2d error[3];
  } probe;
  Simulation sim(s, std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), LaggedParams{10.0}));
  RunStatistics stats;
  sim.AddObserver(&probe);
  sim.AddObserver(&stats);
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  const double b = std::sqrt(0.1 * 0.1 + 0.1 * 0.1);  // the report's bias, both axes 0.1 m/s
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(probe.seen[i]);
    ASSERT_TRUE(stats.bias_error_at_engage_ne_mps(i).has_value());
    EXPECT_EQ(*stats.bias_error_at_engage_ne_mps(i), probe.error[i]);
    ASSERT_TRUE(stats.bias_error_at_engage_ratio(i).has_value());
    EXPECT_DOUBLE_EQ(*stats.bias_error_at_engage_ratio(i), probe.error[i].norm() / b);
  }
}

}  // namespace
}  // namespace formsim
