// FormationTeam's safety stage (team.hpp, step 4): where it sits (after the formation
// law, before bias compensation), what it acts on (the lead points y + tau v_model), the bias
// error bounds it is given, and that it works before engagement. The filter itself is tested in
// safety_filter_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "formsim/core/formation.hpp"
#include "formsim/core/team.hpp"

namespace formsim {
namespace {

constexpr double kDt = 0.01;

TeamSafetyParams Stage(double radius_m) {
  TeamSafetyParams s;
  s.radius_m = radius_m;
  s.filter.enabled = true;
  s.filter.radius_m = radius_m;
  s.filter.gain_per_s = 1.0;
  s.filter.sensing_radius_m = 5.0;
  s.disturbance_sigmas = 3.0;
  s.max_disturbance_mps = 0.05;
  return s;
}

FormationTeam Pair(const TeamParams& params, const Vector2d& delta_ne_m) {
  Graph graph(2, {{0, 1}});
  TeamMatrix delta(1, 2);
  delta.row(0) = delta_ne_m.transpose();
  return FormationTeam(ConsensusController(graph, Formation(graph, delta), params.controller), params);
}

// Flies a pair on the kinematic plant y(k+1) = y(k) + dt (u_sent + b); returns the closest pass.
double ClosestPass(FormationTeam& team, TeamMatrix y, const TeamMatrix& b, double duration_s) {
  team.Reset(y);
  double closest = std::numeric_limits<double>::infinity();
  for (long k = 0; k <= std::lround(duration_s / kDt); ++k) {
    closest = std::min(closest, (y.row(0) - y.row(1)).norm());
    const TeamMatrix u = team.Command(k, k * kDt, y);
    team.Predict(kDt);
    y += kDt * (u + b);
  }
  return closest;
}

// Before engagement the formation command is zero, yet two vehicles whose biases carry them at
// each other (0.2 m/s closing, not compensated, as estimator.compensate: false flies) are held
// apart: v_nom = 0 is filtered like any nominal, and the flown velocity's departure from the
// command, the bias itself here, is bounded by w = min(|b_hat| + 3 sigma, cap) (cap 0.2 m/s >= 0.1).
// Without the stage they pass through each other.
TEST(TeamSafetyTest, BeforeEngagementTheStageHoldsApartVehiclesDriftingOnTheirBias) {
  TeamParams params;
  params.engagement.min_time_s = 1e9;  // never engages
  params.compensate = false;
  params.estimator.axes = BiasAxes::kPerAxis;  // the biases differ per axis: the shared model's
  params.estimator.initial_covariance_diag = Eigen::Vector4d(1.0, 1.0, 1.0, 1.0);  // sigma lies
  const TeamMatrix y0 = (TeamMatrix(2, 2) << 0.0, 0.0, 3.0, 0.0).finished();
  const TeamMatrix b = (TeamMatrix(2, 2) << 0.1, 0.0, -0.1, 0.0).finished();
  FormationTeam bare = Pair(params, Vector2d(3.0, 0.0));
  EXPECT_LT(ClosestPass(bare, y0, b, 60.0), 0.01);
  params.safety = Stage(1.0);
  params.safety->max_disturbance_mps = 0.2;
  FormationTeam safe = Pair(params, Vector2d(3.0, 0.0));
  const double closest = ClosestPass(safe, y0, b, 60.0);
  // The discrete barrier keeps h >= 0 (gamma dt = 0.01 <= 1) while |v_flown - v_safe| <= w.
  // Observed: 1.00083 m; the solver's tolerance is 1e-9 relative.
  EXPECT_GE(closest, 1.0 - 1e-6);
  EXPECT_FALSE(safe.engaged(0));
}

// Far apart (beyond the sensing radius) and without a speed limit the filter returns the nominal
// exactly, so the stage changes no bit of u_sent: it sits before the compensation, which is applied
// to its output.
TEST(TeamSafetyTest, UnconstrainedTheStageChangesNoBitOfTheCommand) {
  TeamParams params;
  params.engagement.min_time_s = 0.5;
  params.engagement.bias_rate_threshold_mps2 = 1.0;  // engage at 0.5 s
  const TeamMatrix y0 = (TeamMatrix(2, 2) << 0.0, 0.0, 20.0, 0.0).finished();
  const TeamMatrix b = (TeamMatrix(2, 2) << 0.1, 0.05, -0.02, 0.1).finished();
  FormationTeam bare = Pair(params, Vector2d(30.0, 0.0));
  params.safety = Stage(1.0);
  FormationTeam safe = Pair(params, Vector2d(30.0, 0.0));
  TeamMatrix y = y0;
  bare.Reset(y0);
  safe.Reset(y0);
  for (long k = 0; k <= 300; ++k) {
    const TeamMatrix u = bare.Command(k, k * kDt, y);
    const TeamMatrix& v = safe.Command(k, k * kDt, y);
    ASSERT_EQ(u, v) << "step " << k;
    bare.Predict(kDt);
    safe.Predict(kDt);
    y += kDt * (u + b);
  }
  EXPECT_TRUE(safe.engaged(0));
  // v_safe = u_formation, and u_sent = v_safe - b_hat.
  EXPECT_EQ(safe.v_safe_ne_mps(), safe.u_formation_ne_mps());
  EXPECT_EQ(safe.u_sent_ne_mps(), safe.v_safe_ne_mps() - safe.bias_estimates_ne_mps());
}

// The bound given to the filter is w_i = min(k sigma_i, cap), sigma_i from the bias covariance:
// at P(0) = I (shared model) sigma = sqrt(2) (the error [e, e]), so w = cap; after the filter has
// converged, 3 sigma.
TEST(TeamSafetyTest, TheDisturbanceBoundIsTheCappedKSigmaOfTheBiasEstimate) {
  TeamParams params;
  params.safety = Stage(1.0);
  FormationTeam team = Pair(params, Vector2d(3.0, 0.0));
  const TeamMatrix y = (TeamMatrix(2, 2) << 0.0, 0.0, 3.0, 0.0).finished();
  team.Reset(y);
  team.Command(0, 0.0, y);
  EXPECT_DOUBLE_EQ(team.filter(0).bias_error_sigma_mps(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(team.disturbance_bounds_mps()[0], 0.05);
  for (long k = 1; k <= 2000; ++k) {
    team.Predict(kDt);
    team.Command(k, k * kDt, y);
  }
  const double sigma = team.filter(1).bias_error_sigma_mps();
  ASSERT_LT(3.0 * sigma, 0.05);
  EXPECT_DOUBLE_EQ(team.disturbance_bounds_mps()[1], 3.0 * sigma);
}

// Per-axis model: sigma is the square root of the largest eigenvalue of the 2 x 2 bias block.
TEST(TeamSafetyTest, ThePerAxisBiasSigmaIsTheLargestEigenvalueOfTheBiasBlock) {
  BiasFilterParams p;
  p.axes = BiasAxes::kPerAxis;
  p.initial_covariance_diag = Eigen::Vector4d(1.0, 1.0, 0.04, 0.09);
  BiasFilter f(p);
  f.Reset(Vector2d::Zero());
  EXPECT_DOUBLE_EQ(f.bias_error_sigma_mps(), 0.3);
}

// With a lag tau the barrier acts on q = y + tau v_model, v_model following v_safe through
// v <- v_safe + (v - v_safe) e^(-dt/tau): held positions and a constant nominal give
// q = y + tau v_safe (1 - e^(-k dt / tau)) after k steps.
TEST(TeamSafetyTest, TheLeadPointsFollowTheFirstOrderModelOfTheFlownVelocity) {
  TeamParams params;
  params.engagement.min_time_s = 0.0;
  params.engagement.bias_rate_threshold_mps2 = 1e9;  // engaged from the start
  params.compensate = false;                         // u_sent = v_safe: no estimate involved
  params.safety = Stage(1.0);
  params.safety->lag_time_constant_s = 2.0;
  FormationTeam team = Pair(params, Vector2d(30.0, 0.0));  // far apart: v_safe = v_nom
  const TeamMatrix y = (TeamMatrix(2, 2) << 0.0, 0.0, 20.0, 0.0).finished();
  team.Reset(y);
  // The pair engages at its first fusions; from then on v_safe is constant (y is held).
  long engaged_at = -1;
  const long steps = 300;
  for (long k = 0; k < steps; ++k) {
    team.Command(k, k * kDt, y);
    if (engaged_at < 0 && team.engaged(0) && team.engaged(1)) engaged_at = k;
    team.Predict(kDt);
  }
  ASSERT_GE(engaged_at, 0);
  ASSERT_LT(engaged_at, steps / 2);
  team.Command(steps, steps * kDt, y);
  const TeamMatrix v_safe = team.v_safe_ne_mps();
  ASSERT_GT(v_safe.norm(), 0.1);
  const double age_s = (steps - engaged_at) * kDt;
  const TeamMatrix expected = y + 2.0 * (1.0 - std::exp(-age_s / 2.0)) * v_safe;
  EXPECT_LT((team.lead_points_ne_m() - expected).cwiseAbs().maxCoeff(), 1e-12)
      << team.lead_points_ne_m() << "\nvs\n" << expected;
}

}  // namespace
}  // namespace formsim
