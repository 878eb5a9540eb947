// The order of operations inside one outer step of FormationTeam (team.hpp): at step k, t = k dt,
//  1. fuse y if k > 0 and k is a multiple of fuse_every; the supervisor records the new estimate,
//     its rate taken over that fusion interval;
//  2. the engagement rule at t (latched);
//  3. u_formation = -k B (B^T y - delta), zero for a vehicle that has not engaged;
//  4. u_sent = u_formation - b_hat (b_hat after this step's fusion);
//  5. Predict(dt) with u_sent.
// Each test checks a consequence that a swapped order would change.
#include "formsim/core/team.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "formsim/core/formation.hpp"

namespace formsim {
namespace {

constexpr double kDt = 0.1;
constexpr int kFuseEvery = 3;  // not the default 10, so that "every 10th step" would fail too
constexpr double kGain = 0.5;

struct Fixture {
  Graph graph{2, {{0, 1}}};
  TeamMatrix delta = (TeamMatrix(1, 2) << 1.0, -0.5).finished();  // desired p_1 - p_0 (B^T p)
  TeamParams params;
  Fixture() {
    params.controller.gain_per_s = kGain;
    params.estimator.fuse_every = kFuseEvery;
    params.engagement.min_time_s = 1.0;
    // With P(0) = I and biases 0.1 and -0.05, the rates fall through 1e-6 m/s^2 at the fusions
    // of k = 30 and k = 27 (printed once): after min_time, and at different steps per vehicle.
    params.engagement.bias_rate_threshold_mps2 = 1e-6;
  }
  FormationTeam Make() const {
    return FormationTeam(ConsensusController(graph, Formation(graph, delta), params.controller),
                         params);
  }
};

TeamMatrix Start() { return (TeamMatrix(2, 2) << 0.0, 0.0, 2.0, 1.0).finished(); }

std::string Rows(const TeamMatrix& m) {
  std::ostringstream s;
  s << m.format(Eigen::IOFormat(Eigen::FullPrecision, 0, ", ", "; "));
  return s.str();
}

// The team against the same components (BiasFilter, EngagementSupervisor, the consensus law
// written out) composed in the documented order, step by step, on a closed loop with a true bias:
// every output must agree to the bit. The plant is y(k+1) = y(k) + dt (u_sent + b).
TEST(FormationTeamTest, OneOuterStepRunsFuseRateEngageConsensusCompensatePredictInThisOrder) {
  const Fixture f;
  FormationTeam team = f.Make();
  const TeamMatrix y0 = Start();
  team.Reset(y0);
  std::vector<BiasFilter> filters(2, BiasFilter(f.params.estimator));
  std::vector<EngagementSupervisor> supervisors(2, EngagementSupervisor(f.params.engagement));
  for (int i = 0; i < 2; ++i) {
    filters[i].Reset(y0.row(i).transpose());
    supervisors[i].Reset(0.0, Vector2d::Zero());
  }
  const TeamMatrix b_true = (TeamMatrix(2, 2) << 0.1, 0.1, -0.05, -0.05).finished();
  TeamMatrix y = y0;
  TeamMatrix b_hat = TeamMatrix::Zero(2, 2);
  std::vector<long> engage_step(2, -1);
  for (long k = 0; k < 120; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const TeamMatrix u_sent = team.Command(k, t, y);
    // 1.
    const bool fuse = k > 0 && k % kFuseEvery == 0;
    ASSERT_EQ(team.fused_this_step(), fuse) << "k = " << k;
    TeamMatrix expected_u_formation(2, 2);
    const Vector2d e = (y.row(1) - y.row(0) - f.delta.row(0)).transpose();  // B^T y - delta
    const Vector2d u0 = kGain * e, u1 = -kGain * e;                         // -k B e
    for (int i = 0; i < 2; ++i) {
      if (fuse) {
        filters[i].Fuse(y.row(i).transpose());
        b_hat.row(i) = filters[i].bias_ne_mps().transpose();
        supervisors[i].OnFusion(t, filters[i].bias_ne_mps());
      }
      // 2.
      supervisors[i].Update(t);
      if (supervisors[i].engaged() && engage_step[i] < 0) engage_step[i] = k;
      // 3.
      const Vector2d row = supervisors[i].engaged() ? (i == 0 ? u0 : u1) : Vector2d::Zero();
      expected_u_formation.row(i) = row.transpose();
      ASSERT_EQ(team.engaged(i), supervisors[i].engaged()) << "vehicle " << i << ", k = " << k;
    }
    ASSERT_EQ(team.bias_estimates_ne_mps(), b_hat) << "k = " << k << ": " << Rows(b_hat);
    ASSERT_TRUE(team.u_formation_ne_mps().isApprox(expected_u_formation, 1e-14) ||
                (expected_u_formation.isZero() && team.u_formation_ne_mps().isZero()))
        << "k = " << k << "\nexpected " << Rows(expected_u_formation) << "\nactual   "
        << Rows(team.u_formation_ne_mps());
    // 4.
    const TeamMatrix expected_u_sent = team.u_formation_ne_mps() - b_hat;
    ASSERT_EQ(u_sent, expected_u_sent) << "k = " << k << "\nexpected " << Rows(expected_u_sent)
                                       << "\nactual   " << Rows(u_sent);
    // 5. The filters predict with what was sent: x <- x + dt (u_sent + b_hat) (eq. 2).
    team.Predict(kDt);
    for (int i = 0; i < 2; ++i) {
      const Vector2d before = filters[i].position_ne_m();
      filters[i].Predict(u_sent.row(i).transpose(), kDt);
      const Vector2d closed_form =
          before + kDt * (u_sent.row(i).transpose() + filters[i].bias_ne_mps());
      ASSERT_LT((team.filter(i).position_ne_m() - closed_form).norm(), 1e-12)
          << "vehicle " << i << ", k = " << k;
      ASSERT_EQ(team.filter(i).position_ne_m(), filters[i].position_ne_m()) << "k = " << k;
    }
    y += kDt * (u_sent + b_true);
  }
  // The engagement happened in the loop, on a fusion step after min_time (where the rate changes;
  // had the rule run before this step's fusion, it would have fired one step later), and the
  // formation command was on in that very step (had consensus run before the rule, it would have
  // been zero).
  for (int i = 0; i < 2; ++i) {
    ASSERT_GE(engage_step[i], 0) << "vehicle " << i << " never engaged: the test lost its point";
    EXPECT_EQ(engage_step[i] % kFuseEvery, 0) << "vehicle " << i;
    EXPECT_GT(static_cast<double>(engage_step[i]) * kDt, f.params.engagement.min_time_s)
        << "vehicle " << i << ": engaged at the first allowed step, which does not test the rate";
    EXPECT_DOUBLE_EQ(*team.engage_time_s(i), static_cast<double>(engage_step[i]) * kDt);
  }
}

// The same facts without an oracle, on the step of engagement: step by step until a vehicle
// engages, then its command row is its consensus row, and u_sent subtracts the estimate fused in
// this same step, which differs from the previous step's.
TEST(FormationTeamTest, OnTheStepOfEngagementTheCommandUsesThisStepsEstimate) {
  const Fixture f;
  FormationTeam team = f.Make();
  TeamMatrix y = Start();
  team.Reset(y);
  const TeamMatrix b_true = TeamMatrix::Constant(2, 2, 0.1);
  TeamMatrix previous_b_hat = team.bias_estimates_ne_mps();
  for (long k = 0; k < 200; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const TeamMatrix u_sent = team.Command(k, t, y);
    if (team.engaged(0)) {
      ASSERT_TRUE(team.fused_this_step()) << "k = " << k;
      const Vector2d e = (y.row(1) - y.row(0) - f.delta.row(0)).transpose();
      EXPECT_TRUE(team.u_formation_ne_mps().row(0).isApprox(kGain * e.transpose(), 1e-14))
          << Rows(team.u_formation_ne_mps());
      EXPECT_NE(team.bias_estimates_ne_mps().row(0), previous_b_hat.row(0));
      EXPECT_EQ(u_sent.row(0), team.u_formation_ne_mps().row(0) - team.bias_estimates_ne_mps().row(0));
      EXPECT_EQ(team.bias_estimates_ne_mps().row(0), team.filter(0).bias_ne_mps().transpose());
      return;
    }
    previous_b_hat = team.bias_estimates_ne_mps();
    team.Predict(kDt);
    y += kDt * (u_sent + b_true);
  }
  FAIL() << "vehicle 1 never engaged";
}

// A FormationLaw replaces step 3's consensus command only: it sees the step, t, the
// measured positions and the engagement flags; vehicles not engaged still get zero, and bias
// compensation (step 4) still applies. The vehicles engage at different steps (fixture), so
// both rules are checked on one vehicle engaged and the other not.
TEST(FormationTeamTest, FormationLawReplacesTheConsensusCommandOnly) {
  const Fixture f;
  FormationTeam team = f.Make();
  TeamMatrix y = Start();
  team.Reset(y);
  long calls = 0;
  const TeamMatrix law_u = (TeamMatrix(2, 2) << 0.25, -0.5, 0.75, 1.0).finished();
  team.SetFormationLaw([&](long step, double t_s, const TeamMatrix& measured,
                           const std::vector<bool>& engaged, TeamMatrix& u) {
    EXPECT_EQ(step, calls);
    EXPECT_EQ(t_s, static_cast<double>(step) * kDt);
    EXPECT_EQ(measured, y);
    ASSERT_EQ(engaged.size(), 2u);
    EXPECT_EQ(engaged[0], team.engaged(0));
    EXPECT_EQ(engaged[1], team.engaged(1));
    // On entry: the consensus command of this step (eq. 25).
    EXPECT_EQ(u, ConsensusController(f.graph, Formation(f.graph, f.delta), f.params.controller)
                     .Command(measured));
    u = law_u;
    ++calls;
  });
  const TeamMatrix b_true = (TeamMatrix(2, 2) << 0.1, 0.1, -0.05, -0.05).finished();  // as in the first test
  bool seen_mixed = false;
  for (long k = 0; k < 60; ++k) {
    const TeamMatrix u_sent = team.Command(k, static_cast<double>(k) * kDt, y);
    for (int i = 0; i < 2; ++i) {
      const Eigen::RowVector2d expected = team.engaged(i) ? Eigen::RowVector2d(law_u.row(i)) : Eigen::RowVector2d::Zero();
      EXPECT_EQ(team.u_formation_ne_mps().row(i), expected) << "k = " << k << ", vehicle " << i;
      EXPECT_EQ(u_sent.row(i), expected - team.bias_estimates_ne_mps().row(i)) << "k = " << k;
    }
    seen_mixed = seen_mixed || team.engaged(0) != team.engaged(1);
    team.Predict(kDt);
    y += kDt * (u_sent + b_true);
  }
  EXPECT_EQ(calls, 60);
  EXPECT_TRUE(seen_mixed) << "the fixture should engage the vehicles at different steps";
  EXPECT_TRUE(team.engaged(0) && team.engaged(1));
}

TEST(FormationTeamTest, FormationLawOfTheWrongSizeIsRefusedNamingTheStep) {
  const Fixture f;
  FormationTeam team = f.Make();
  team.Reset(Start());
  team.SetFormationLaw([](long, double, const TeamMatrix&, const std::vector<bool>&, TeamMatrix& u) {
    u = TeamMatrix::Zero(3, 2);
  });
  try {
    team.Command(7, 0.7, Start());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formsim
