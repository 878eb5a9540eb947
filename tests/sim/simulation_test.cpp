#include "formsim/sim/simulation.hpp"

#include <Eigen/Dense>

#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/plants/lagged_plant.hpp"
#include "support/linalg_reference.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

// Four vehicles on a path, different biases per vehicle and axis, formation control from the first
// fusion on (t = 0.1 s).
Scenario FourOnAPath(bool compensate) {
  Scenario s;
  s.name = "four";
  s.duration_s = 80.0;
  const double biases[4][2] = {{0.1, 0.05}, {-0.05, 0.02}, {0.0, -0.08}, {0.07, 0.07}};
  for (int i = 0; i < 4; ++i) {
    VehicleSpec v;
    v.id = i + 1;
    v.initial_position_ne_m = Vector2d(i * 1.5, -i * 0.7);
    v.bias.initial_ne_mps = Vector2d(biases[i][0], biases[i][1]);
    s.vehicles.push_back(v);
  }
  s.edges = {{1, 2}, {2, 3}, {3, 4}};
  s.displacements_ne_m = TeamMatrix(3, 2);
  s.displacements_ne_m << 2, 0, 0, 2, -2, 0;
  s.team.controller.gain_per_s = 0.5;
  s.team.estimator.axes = BiasAxes::kPerAxis;
  s.team.compensate = compensate;
  s.team.engagement.min_time_s = 0.0;
  s.team.engagement.bias_rate_threshold_mps2 = 1e9;
  return s;
}

TeamMatrix TrueBiases(const Scenario& s) {
  TeamMatrix b(static_cast<int>(s.vehicles.size()), 2);
  for (size_t i = 0; i < s.vehicles.size(); ++i) b.row(static_cast<int>(i)) = s.vehicles[i].bias.initial_ne_mps.transpose();
  return b;
}

/// Records the team centroid at two instants.
class CentroidProbe final : public StepObserver {
 public:
  CentroidProbe(long a, long b) : a_(a), b_(b) {}
  void OnStep(const StepView& v) override {
    if (v.step == a_) at_a_ = v.plant.positions_ne_m().colwise().mean().transpose();
    if (v.step == b_) at_b_ = v.plant.positions_ne_m().colwise().mean().transpose();
  }
  long a_, b_;
  Vector2d at_a_ = Vector2d::Zero(), at_b_ = Vector2d::Zero();
};

TEST(SimulationTest, WithoutCompensationTheCentroidDriftsAtTheMeanBias) {
  const Scenario s = FourOnAPath(false);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  CentroidProbe probe(1000, 8000);
  sim.AddObserver(&probe);
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  // 1^T B = 0, so the centroid moves with the mean of u + b = mean b, exactly.
  const Vector2d velocity = (probe.at_b_ - probe.at_a_) / 70.0;
  const Vector2d mean_bias = TrueBiases(s).colwise().mean().transpose();
  EXPECT_TRUE(MatricesNear(mean_bias, velocity, 1e-12));
}

TEST(SimulationTest, WithoutCompensationTheShapeErrorIsTheClosedForm) {
  const Scenario s = FourOnAPath(false);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  // Steady state of e_dot = -k B^T B e + B^T b: e = (1/k) B^T L^+ b.
  const Graph g = s.MakeGraph();
  const Eigen::MatrixXd B = g.IncidenceMatrix();
  const Eigen::MatrixXd L_pinv = testing::PseudoInverse(g.Laplacian());
  const Eigen::MatrixXd expected = (1.0 / 0.5) * B.transpose() * L_pinv * TrueBiases(s);
  const TeamMatrix actual = sim.team().controller().EdgeErrors(sim.plant().positions_ne_m());
  // The transient decays like exp(-k lambda_2 t) = exp(-0.5 * 0.586 * 80) ~ 1e-10.
  EXPECT_TRUE(MatricesNear(expected, actual, 1e-8));
  EXPECT_GT(expected.norm(), 0.1);  // the distortion is real, not a vanishing number
}

TEST(SimulationTest, WithCompensationTheFormationIsReachedAndBiasesAreEstimated) {
  const Scenario s = FourOnAPath(true);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  ASSERT_EQ(sim.Run().status, RunStatus::kCompleted);
  EXPECT_LT(sim.team().controller().EdgeErrors(sim.plant().positions_ne_m()).norm(), 1e-6);
  EXPECT_TRUE(MatricesNear(TrueBiases(s), sim.team().bias_estimates_ne_mps(), 1e-6));
}

TEST(SimulationTest, TwoRunsAreBitIdentical) {
  Scenario s = ReportScenario();
  s.measurement.noise_std_m = 0.01;
  auto run = [&] {
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    sim.Run();
    return std::make_pair(TeamMatrix(sim.plant().positions_ne_m()),
                          TeamMatrix(sim.team().bias_estimates_ne_mps()));
  };
  const auto a = run();
  const auto b = run();
  EXPECT_TRUE(MatricesNear(a.first, b.first, 0.0));
  EXPECT_TRUE(MatricesNear(a.second, b.second, 0.0));
}

class StopAt final : public StepObserver {
 public:
  StopAt(long step, std::atomic<bool>* flag) : step_(step), flag_(flag) {}
  void OnStep(const StepView& v) override {
    if (v.step == step_) flag_->store(true);
  }
  void OnFinish(const StepView& last, const RunOutcome&) override { finished_at_ = last.step; }
  long step_;
  std::atomic<bool>* flag_;
  long finished_at_ = -1;
};

TEST(SimulationTest, StopFlagEndsTheRunAtTheNextStepBoundary) {
  const Scenario s = ReportScenario();
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  std::atomic<bool> stop{false};
  StopAt observer(1234, &stop);
  sim.AddObserver(&observer);
  const RunOutcome o = sim.Run(&stop);
  EXPECT_EQ(o.status, RunStatus::kInterrupted);
  EXPECT_EQ(o.steps, 1234);
  EXPECT_NEAR(o.sim_time_s, 12.34, 1e-12);
  EXPECT_EQ(observer.finished_at_, 1234);
}

class FaultyPlant final : public Plant {
 public:
  explicit FaultyPlant(int n) : p_(TeamMatrix::Zero(n, 2)) {
    for (int i = 0; i < n; ++i) p_(i, 0) = i;
  }
  std::string name() const override { return "faulty"; }
  int vehicle_count() const override { return static_cast<int>(p_.rows()); }
  const TeamMatrix& positions_ne_m() const override { return p_; }
  TeamMatrix velocities_ne_mps() const override { return TeamMatrix::Zero(p_.rows(), 2); }
  std::optional<PlantFault> Step(const TeamMatrix&, double) override {
    if (++steps_ == 50) return PlantFault{"vehicle 2 flipped", 1};
    return std::nullopt;
  }
  int steps_ = 0;
  TeamMatrix p_;
};

TEST(SimulationTest, PlantFaultEndsTheRunAsDiverged) {
  const Scenario s = ReportScenario();
  Simulation sim(s, std::make_unique<FaultyPlant>(3));
  const RunOutcome o = sim.Run();
  EXPECT_EQ(o.status, RunStatus::kDiverged);
  EXPECT_EQ(o.vehicle, 1);
  EXPECT_EQ(o.message, "vehicle 2 flipped");
  EXPECT_NEAR(o.sim_time_s, 0.5, 1e-12);
}

TEST(SimulationTest, InvalidScenarioIsRejectedWithItsKey) {
  Scenario s = ReportScenario();
  s.edges.push_back({2, 2});
  s.displacements_ne_m.conservativeResize(3, 2);
  try {
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "graph.edges[2]");
  }
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

TEST(ScenarioTest, DynamicSensorKeysReplaceTheMeasurementOnTheDynamicPlantOnly) {
  Scenario s = ReportScenario();
  s.measurement.noise_std_m = 0.02;
  s.measurement.seed = 5;
  EXPECT_EQ(s.SensorParamsFor("dynamic").noise_std_m, 0.02);  // not given: measurement.* holds
  s.dynamic.measurement_noise_std_m = 0.01;
  s.dynamic.seed = 9;
  EXPECT_EQ(s.SensorParamsFor("dynamic").noise_std_m, 0.01);
  EXPECT_EQ(s.SensorParamsFor("dynamic").seed, 9u);
  EXPECT_EQ(s.SensorParamsFor("kinematic").noise_std_m, 0.02);
  EXPECT_EQ(s.SensorParamsFor("kinematic").seed, 5u);
}

TEST(ScenarioTest, OutOfRangeDynamicGainIsRejectedWithItsKey) {
  Scenario s = ReportScenario();
  s.dynamic.velocity_time_constant_s = -1.0;
  try {
    s.Validate();
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "dynamic.velocity_time_constant_s");
  }
}

/// Records every step's positions, commands and estimates, and the instant OnFinish saw.
class Tape final : public StepObserver {
 public:
  void OnStep(const StepView& v) override {
    steps.push_back(v.step);
    rows.push_back(v.plant.positions_ne_m());
    rows.push_back(v.team.u_sent_ne_mps());
    rows.push_back(v.team.bias_estimates_ne_mps());
  }
  void OnFinish(const StepView& last, const RunOutcome&) override { finished_at = last.step; }
  std::vector<long> steps;
  std::vector<TeamMatrix> rows;
  long finished_at = -1;
};

// Start/Advance/Finish (the Python API's stepping) is the same loop as Run(): chunks of any size,
// including ones that stop exactly at the end, give the same steps, bit for bit.
TEST(SimulationTest, SteppingInPiecesIsTheRunBitForBit) {
  Scenario s = ReportScenario();
  s.duration_s = 30.0;
  s.measurement.noise_std_m = 0.01;  // the sensor's random stream must advance identically too
  Simulation whole(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  Tape a;
  whole.AddObserver(&a);
  const RunOutcome oa = whole.Run();
  for (long chunk : {1L, 7L, 1000L, 3000L}) {
    Simulation pieces(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    Tape b;
    pieces.AddObserver(&b);
    pieces.Start();
    EXPECT_EQ(pieces.step(), 0);
    long taken = 0;
    while (!pieces.ended()) taken += pieces.Advance(chunk);
    EXPECT_EQ(taken, s.step_count());
    EXPECT_EQ(pieces.Advance(5), 0);  // nothing after the end
    const RunOutcome ob = pieces.Finish();
    EXPECT_EQ(ob.status, RunStatus::kCompleted);
    EXPECT_EQ(ob.steps, oa.steps);
    EXPECT_EQ(b.steps, a.steps) << "chunk " << chunk;
    ASSERT_EQ(b.rows.size(), a.rows.size());
    for (size_t i = 0; i < a.rows.size(); ++i) ASSERT_EQ(b.rows[i], a.rows[i]) << "chunk " << chunk << " row " << i;
    EXPECT_EQ(b.finished_at, a.finished_at);
  }
}

// A stop flag pauses Advance() without ending the run; Interrupt() (or Finish()) ends it there.
TEST(SimulationTest, AStopFlagPausesAdvanceAndFinishEndsTheRunAsInterrupted) {
  const Scenario s = ReportScenario();
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  std::atomic<bool> stop{false};
  StopAt observer(250, &stop);
  sim.AddObserver(&observer);
  sim.Start();
  EXPECT_EQ(sim.Advance(1000, &stop), 250);
  EXPECT_FALSE(sim.ended());
  stop = false;
  EXPECT_EQ(sim.Advance(100, &stop), 100);
  EXPECT_EQ(sim.step(), 350);
  const RunOutcome o = sim.Finish();
  EXPECT_EQ(o.status, RunStatus::kInterrupted);
  EXPECT_EQ(o.steps, 350);
  EXPECT_NEAR(o.sim_time_s, 3.5, 1e-12);
  EXPECT_EQ(observer.finished_at_, 350);
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// Records what observers see of the air, and checks on the kinematic plant that each step flew
// p(k+1) = p(k) + dt (v_ref(k) + w(t_k)).
class WindProbe final : public StepObserver {
 public:
  explicit WindProbe(double dt_s) : dt_s_(dt_s) {}
  void OnStep(const StepView& v) override {
    has_field = has_field && v.wind != nullptr;
    if (v.step > 0 && v.plant.name() == "kinematic") {
      const TeamMatrix flown = prev_p_ + dt_s_ * (prev_v_ref_ + prev_w_);
      // The same sum the plant forms, in the same order: equal to the bit.
      max_step_error = std::max(max_step_error, (v.plant.positions_ne_m() - flown).cwiseAbs().maxCoeff());
    }
    prev_p_ = v.plant.positions_ne_m();
    prev_v_ref_ = v.v_ref_ne_mps;
    prev_w_ = v.wind_ne_mps;
    winds.push_back(v.wind_ne_mps);
  }
  std::vector<TeamMatrix> winds;
  bool has_field = true;
  double max_step_error = 0.0;

 private:
  double dt_s_;
  TeamMatrix prev_p_, prev_v_ref_, prev_w_;
};

Scenario FourOnAPathInWind(GustCorrelation correlation) {
  Scenario s = FourOnAPath(true);
  s.duration_s = 5.0;
  WindKeys w;
  w.mean_ne_mps = Vector2d(0.3, -0.4);
  w.sinusoid_amplitude_ne_mps = Vector2d(0.05, 0.1);
  w.sinusoid_period_s = 2.0;
  WindGustKeys g;
  g.sigma_mps = 0.5;
  g.length_scale_m = 3.0;
  g.correlation = correlation;
  g.seed = 7;
  w.gusts = g;
  s.wind = w;
  return s;
}

TEST(SimulationWindTest, ObserversSeeTheWindFieldAtEachOuterStepOnEveryPlant) {
  for (const GustCorrelation c : {GustCorrelation::kIndependent, GustCorrelation::kShared}) {
    const Scenario s = FourOnAPathInWind(c);
    // The field on its own, stepped as the loop steps it: w(t_k), k = 0 .. K.
    WindField field(ResolveWind(*s.wind, s.dynamic.takeoff_altitude_m), 4, s.dt_s);
    std::vector<TeamMatrix> expected;
    for (long k = 0; k <= s.step_count(); ++k) {
      if (k > 0) field.Step();
      expected.push_back(field.air_velocity_ne_mps());
    }
    std::vector<std::unique_ptr<Plant>> plants;
    plants.push_back(std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    plants.push_back(std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), LaggedParams{1.0}));
    for (auto& plant : plants) {
      const std::string name = plant->name();
      Simulation sim(s, std::move(plant));
      WindProbe probe(s.dt_s);
      sim.AddObserver(&probe);
      sim.Run();
      ASSERT_EQ(probe.winds.size(), expected.size()) << name;
      EXPECT_TRUE(probe.has_field) << name;
      for (size_t k = 0; k < expected.size(); ++k) {
        ASSERT_TRUE(MatricesNear(expected[k], probe.winds[k], 0.0)) << name << " at step " << k;
      }
      if (name == "kinematic") {
        EXPECT_EQ(probe.max_step_error, 0.0);
      }
    }
    // Shared: every vehicle feels the same gust; independent: they differ.
    const TeamMatrix& last = expected.back();
    const bool same = (last.rowwise() - last.row(0)).cwiseAbs().maxCoeff() == 0.0;
    EXPECT_EQ(same, c == GustCorrelation::kShared);
  }
}

TEST(SimulationWindTest, WithoutAWindBlockTheAirIsStillAndNoFieldIsBuilt) {
  const Scenario s = FourOnAPath(true);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  EXPECT_EQ(sim.wind(), nullptr);
  sim.Start();
  EXPECT_EQ(sim.view().wind, nullptr);
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(4, 2), sim.view().wind_ne_mps, 0.0));
}

}  // namespace
}  // namespace formsim
