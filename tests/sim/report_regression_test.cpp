// The report's scenario on the kinematic plant, against numbers derived here from the report's
// equations, independently of the code under test (no number in this file comes from the
// program's output).
//
// Derivation. The kinematic plant is the filter's own model: p(k+1) = p(k) + dt (u_sent(k) + b),
// with u_sent = u_formation - b_hat (section III) and the filter predicting with u_sent (eq. 2).
//  1. The filter's error e = q - q_hat = [p_N - p_N_hat, p_E - p_E_hat, b - b_hat] obeys
//     e <- F e at every prediction (u cancels) and e <- (I - K H) e at every fusion (the sensor
//     is noise-free: y_m = H q). With q_hat(0) = [p(0), 0], e(0) = [0, 0, b]. The gain K comes
//     from the covariance recursion (eqs. 4-13), which depends on no data. So b_hat(k) = b - e_b(k)
//     is one sequence, the same for every vehicle, whatever the formation does. It is computed
//     below in long double with the Joseph form of eq. 13 (the code uses P - K H P in double).
//  2. Engagement: the supervisor's rate is |b_hat(k) - b_hat(k - 10)| / (0.1 s) at each fusion;
//     the latch fires at the first step with t >= min_time_s whose last rate is below 1e-4.
//  3. Positions. Before engagement u_formation = 0, so every vehicle drifts by
//     D(k) = dt sum_{j<k} e_b(j) on both axes. After engagement at step k0,
//     p(k+1) = A p(k) + dt k_c L p* + dt e_b(k) 1, with L = B B^T, A = I - dt k_c L and any p*
//     with B^T p* = delta (the formation). Since A 1 = 1 and L p* = B delta,
//     p(k) - p* - D(k) 1 = A (p(k-1) - p* - D(k-1) 1), hence, per axis,
//         p(k) = p* + D(k) 1 + A^(k - k0) (p(0) - p*),
//     and A^n = sum_i (1 - dt k_c lambda_i)^n v_i v_i^T over the eigenpairs of the path graph
//     1-3-2: lambda = 0, 1, 3 with v = (1,1,1)/sqrt3, (1,-1,0)/sqrt2, (1,1,-2)/sqrt6.
//     The drift D(k) 1 cancels in every difference p_i - p_j: the sides and the closest pass
//     depend on the initial positions, the formation and the gain only.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {
namespace {

using Real = long double;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Vec3 = Eigen::Matrix<Real, 3, 1>;

// The report's settings (Table I, eqs. 4, 6, 7, 14, 26, 27, section III), typed in from the report.
constexpr long kSteps = 40000;  // 400 s at dt = 0.01 s
constexpr double kDt = 0.01;
constexpr Real kGain = 0.015;
constexpr Real kBias = 0.1;
constexpr int kFuseEvery = 10;
constexpr Real kQ = 1e-4L, kR = 1e-4L;  // eqs. 6, 7; P(0) = I (eq. 4)
constexpr double kMinTime = 10.0, kRateThreshold = 1e-4;
const Real kP0[2][3] = {{1.0L, 1.2L, -1.1L}, {1.2L, 2.0L, 2.6L}};  // [axis][vehicle], eq. 27
const Real kDelta[2][2] = {{3.464L, -3.464L}, {2.0L, 2.0L}};       // [axis][edge], eq. 26

// Step 1 of the derivation: b - b_hat after the fusion (if any) of step k, for k = 0..kSteps.
std::vector<Real> BiasErrorSequence() {
  Mat3 F = Mat3::Identity();
  F(0, 2) = F(1, 2) = static_cast<Real>(kDt);
  Eigen::Matrix<Real, 3, 2> G = Eigen::Matrix<Real, 3, 2>::Zero();
  G(0, 0) = G(1, 1) = static_cast<Real>(kDt);
  Eigen::Matrix<Real, 2, 3> H = Eigen::Matrix<Real, 2, 3>::Zero();
  H(0, 0) = H(1, 1) = 1;
  const Eigen::Matrix<Real, 2, 2> Q = kQ * Eigen::Matrix<Real, 2, 2>::Identity();
  const Eigen::Matrix<Real, 2, 2> R = kR * Eigen::Matrix<Real, 2, 2>::Identity();
  Mat3 P = Mat3::Identity();
  Vec3 e(0, 0, kBias);
  std::vector<Real> e_b(kSteps + 1);
  for (long k = 0; k <= kSteps; ++k) {
    if (k > 0 && k % kFuseEvery == 0) {
      const Eigen::Matrix<Real, 3, 2> K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
      const Mat3 I_KH = Mat3::Identity() - K * H;
      P = I_KH * P * I_KH.transpose() + K * R * K.transpose();  // Joseph form of eq. 13
      e = I_KH * e;
    }
    e_b[static_cast<size_t>(k)] = e(2);
    e = F * e;
    P = F * P * F.transpose() + G * Q * G.transpose();
  }
  return e_b;
}

// Everything the derivation predicts for the run.
struct Derived {
  std::vector<Real> e_b;      // b - b_hat, per step
  long engage_step = -1;      // step 2
  Real rate_at_engagement = 0;
  Real positions[2][3] = {};  // [axis][vehicle] at t = 400 s (step 3)
  Real min_separation = 1e9;
  int min_first = -1, min_second = -1;
  long min_step = -1;
  Real second_best_gap = 1e9;  // how much farther the best step's nearest rival step is
};

// The consensus offset A^n (p(0) - p*) of one axis, from the eigenpairs of L.
Vec3 Offset(int axis, long n) {
  const Vec3 p_star(0, kDelta[axis][0] + kDelta[axis][1], kDelta[axis][0]);  // B^T p* = delta
  const Vec3 d0 = Vec3(kP0[axis][0], kP0[axis][1], kP0[axis][2]) - p_star;
  const Vec3 v1 = Vec3(1, -1, 0) / std::sqrt(Real(2));
  const Vec3 v3 = Vec3(1, 1, -2) / std::sqrt(Real(6));
  const Real dt = static_cast<Real>(kDt);
  // The lambda = 0 component of d0 is a constant shift, folded into p* here.
  const Vec3 v0 = Vec3(1, 1, 1) / std::sqrt(Real(3));
  return p_star + v0 * v0.dot(d0) + std::pow(1 - dt * kGain * 1, Real(n)) * v1 * v1.dot(d0) +
         std::pow(1 - dt * kGain * 3, Real(n)) * v3 * v3.dot(d0);
}

Derived Derive() {
  Derived d;
  d.e_b = BiasErrorSequence();
  // Step 2: the latched rule on the derived estimate.
  Real last_rate = -1;
  for (long k = 0; k <= kSteps && d.engage_step < 0; ++k) {
    if (k > 0 && k % kFuseEvery == 0) {
      const double interval = static_cast<double>(k) * kDt - static_cast<double>(k - kFuseEvery) * kDt;
      last_rate = std::abs(d.e_b[static_cast<size_t>(k)] - d.e_b[static_cast<size_t>(k - kFuseEvery)]) /
                  static_cast<Real>(interval);
    }
    if (static_cast<double>(k) * kDt >= kMinTime && last_rate >= 0 && last_rate < kRateThreshold) {
      d.engage_step = k;
      d.rate_at_engagement = last_rate;
    }
  }
  if (d.engage_step < 0) return d;
  // Step 3: the drift D(K) and the closed-form positions at the end.
  Real drift = 0;
  for (long j = 0; j < kSteps; ++j) drift += static_cast<Real>(kDt) * d.e_b[static_cast<size_t>(j)];
  for (int axis = 0; axis < 2; ++axis) {
    const Vec3 p = Offset(axis, kSteps - d.engage_step);
    for (int i = 0; i < 3; ++i) d.positions[axis][i] = p(i) + drift;
  }
  // The closest pass: before engagement the pair distances are the initial ones (a common drift);
  // after, the closed form of every step.
  std::vector<Real> best_per_step(kSteps + 1, 1e9);
  for (long k = 0; k <= kSteps; ++k) {
    const long n = std::max(0L, k - d.engage_step);
    const Vec3 pn = Offset(0, n), pe = Offset(1, n);
    for (int a = 0; a < 3; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        const Real dist = std::hypot(pn(a) - pn(b), pe(a) - pe(b));
        best_per_step[static_cast<size_t>(k)] = std::min(best_per_step[static_cast<size_t>(k)], dist);
        if (dist < d.min_separation) {
          d.min_separation = dist;
          d.min_first = a;
          d.min_second = b;
          d.min_step = k;
        }
      }
    }
  }
  for (long k = 0; k <= kSteps; ++k) {
    if (k != d.min_step) {
      d.second_best_gap =
          std::min(d.second_best_gap, best_per_step[static_cast<size_t>(k)] - d.min_separation);
    }
  }
  return d;
}

class ReportScenarioTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(ReportScenario());
    sim_ = new Simulation(*scenario_, std::make_unique<KinematicPlant>(scenario_->initial_positions_ne_m()));
    stats_ = new RunStatistics();
    sim_->AddObserver(stats_);
    outcome_ = sim_->Run();
    derived_ = new Derived(Derive());
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete stats_;
    delete scenario_;
    delete derived_;
  }
  static double Distance(int a, int b) {
    const TeamMatrix& p = sim_->plant().positions_ne_m();
    return (p.row(a) - p.row(b)).norm();
  }
  static Scenario* scenario_;
  static Simulation* sim_;
  static RunStatistics* stats_;
  static RunOutcome outcome_;
  static Derived* derived_;
};
Scenario* ReportScenarioTest::scenario_ = nullptr;
Simulation* ReportScenarioTest::sim_ = nullptr;
RunStatistics* ReportScenarioTest::stats_ = nullptr;
RunOutcome ReportScenarioTest::outcome_;
Derived* ReportScenarioTest::derived_ = nullptr;

TEST_F(ReportScenarioTest, CompletesAllSteps) {
  EXPECT_EQ(outcome_.status, RunStatus::kCompleted);
  EXPECT_EQ(outcome_.steps, kSteps);
  EXPECT_DOUBLE_EQ(outcome_.sim_time_s, 400.0);
}

// Step 2: the filter obeys its own model, so its estimate has flattened before min_time_s (the
// derived rate at 10 s is 2.4e-9 m/s^2, against the threshold 1e-4), and the latch fires at the
// first step of t >= 10 s, for every vehicle alike (they share one b_hat sequence).
TEST_F(ReportScenarioTest, EveryVehicleEngagesWhenTheDerivedRateFirstAllows) {
  ASSERT_GE(derived_->engage_step, 0) << "the derived rate never falls below the threshold";
  const double t_engage = static_cast<double>(derived_->engage_step) * kDt;
  EXPECT_EQ(derived_->engage_step, 1000) << "derived rate at engagement " << derived_->rate_at_engagement;
  EXPECT_LT(derived_->rate_at_engagement, kRateThreshold);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(sim_->team().engage_time_s(i).has_value()) << "vehicle " << i + 1;
    EXPECT_EQ(*sim_->team().engage_time_s(i), t_engage) << "vehicle " << i + 1;  // same expression
  }
}

// Step 3 at t = 400 s. Observed residual against the closed form: at most 6.1e-14 m (39000 steps
// of double rounding; Release, g++ 12); the tolerance 1e-12 m is about 16x that, and far below
// what engaging one step later would move (about 1e-5 m).
TEST_F(ReportScenarioTest, FinalPositionsMatchTheClosedForm) {
  const TeamMatrix& p = sim_->plant().positions_ne_m();
  for (int i = 0; i < 3; ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_NEAR(p(i, axis), static_cast<double>(derived_->positions[axis][i]), 1e-12)
          << "vehicle " << i + 1 << " axis " << axis;
    }
  }
  // Eq. 26's triangle has sides 4 m (vehicles 1-2: delta_1 + delta_2 = (0, 4)) and 3.99991 m; the
  // slowest mode (lambda = 1) keeps (1 - 0.015 dt)^39000 = 2.9e-3 of the initial error, under 0.01 m.
  for (double d : {Distance(0, 1), Distance(0, 2), Distance(1, 2)}) EXPECT_NEAR(d, 4.0, 0.01);
}

// Step 1 at t = 400 s: the code's estimate against the long-double recursion. Observed residual
// at most 6.9e-17 m/s (5 ulp of 0.1); tolerance 1e-15 m/s, about 15x.
TEST_F(ReportScenarioTest, BiasEstimatesMatchTheDerivedRecursion) {
  const double derived_b_hat = static_cast<double>(kBias - derived_->e_b.back());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sim_->team().bias_estimates_ne_mps()(i, 0), derived_b_hat, 1e-15) << "vehicle " << i + 1;
    EXPECT_NEAR(sim_->team().bias_estimates_ne_mps()(i, 1), derived_b_hat, 1e-15) << "vehicle " << i + 1;
    EXPECT_EQ(sim_->team().filter(i).fusions_rejected(), 0);
  }
}

// The report's defect (no collision avoidance): the closest pass of the closed-form trajectory.
// Residual observed 1.9e-15 m; tolerance 1e-13 m (about 50x: a distance of 5 cm after 1100 steps
// of rounding). The step must be the same: the derived minimum beats every other step by more than
// 1e-8 m (checked; 1.7e-5 m observed), far above that tolerance.
TEST_F(ReportScenarioTest, ClosestPassIsTheClosedFormsMinimum) {
  ASSERT_TRUE(stats_->min_separation().has_value());
  ASSERT_GT(derived_->second_best_gap, 1e-8) << "the derived minimum is too flat to pin its step";
  EXPECT_NEAR(stats_->min_separation()->distance_m, static_cast<double>(derived_->min_separation), 1e-13);
  EXPECT_EQ(stats_->min_separation()->first, derived_->min_first);
  EXPECT_EQ(stats_->min_separation()->second, derived_->min_second);
  EXPECT_EQ(stats_->min_separation_time_s(), static_cast<double>(derived_->min_step) * kDt);
  EXPECT_LT(derived_->min_separation, 0.1) << "the pass is not within centimetres";
}

}  // namespace
}  // namespace formsim
