// The decentralised barrier filter in pure single-integrator loops p += dt v written
// here: the rows in closed form, forward invariance on random teams with bounded disturbances,
// the head-on pair's exponential barrier, the antipodal swap of 8 through the centre (deadlock
// and its tie-break), and the grid's neighbours against all pairs.
#include "formsim/core/safety_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace formsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double MinDistance(const TeamMatrix& p) {
  double best = kInf;
  for (int i = 0; i < p.rows(); ++i) {
    for (int j = i + 1; j < p.rows(); ++j) best = std::min(best, (p.row(i) - p.row(j)).norm());
  }
  return best;
}

SafetyParams Params(double radius_m, double gain_per_s, bool right_hand_rule) {
  SafetyParams p;
  p.enabled = true;
  p.radius_m = radius_m;
  p.gain_per_s = gain_per_s;
  p.sensing_radius_m = 5.0;
  p.right_hand_rule = right_hand_rule;
  return p;
}

TEST(SafetyFilterTest, ValidateNamesTheMember) {
  auto message = [](SafetyParams p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SafetyParams p;
  EXPECT_EQ(message(p), "");
  p.radius_m = 0.0;
  EXPECT_NE(message(p).find("safety.radius_m"), std::string::npos);
  p = SafetyParams();
  p.gain_per_s = std::nan("");
  EXPECT_NE(message(p).find("safety.gain_per_s"), std::string::npos);
  p = SafetyParams();
  p.sensing_radius_m = 0.5;
  EXPECT_NE(message(p).find("safety.sensing_radius_m"), std::string::npos);
  p = SafetyParams();
  p.max_speed_mps = -1.0;
  EXPECT_NE(message(p).find("safety.max_speed_mps"), std::string::npos);
  EXPECT_THROW(SafetyFilter(SafetyParams(), 0), std::invalid_argument);
}

TEST(SafetyFilterTest, RowOfAPairIsTheSplitBarrierCondition) {
  // Vehicle 0 at the origin heading North at 1 m/s to vehicle 1, 2 m North; vehicle 1 parked.
  // Row of vehicle 0: -2 p_01^T v <= gamma h / 2 - 2 |p_01| w, p_01 = (-2, 0), h = 4 - r^2:
  // 4 v_N <= gamma (4 - r^2) / 2 - 4 w.
  const double r = 0.8, gamma = 0.6, w = 0.05;
  SafetyFilter filter(Params(r, gamma, false), 2);
  TeamMatrix p(2, 2), v_nom(2, 2), v(2, 2);
  p << 0, 0, 2, 0;
  v_nom << 1, 0.3, 0, 0;
  const std::vector<double> bounds{w, w};
  filter.Apply(p, v_nom, &bounds, &v);
  const double limit_n = (gamma * (4 - r * r) / 2 - 4 * w) / 4;
  EXPECT_NEAR(v(0, 0), limit_n, 1e-14);
  EXPECT_NEAR(v(0, 1), 0.3, 1e-14);
  // Vehicle 1, parked: its row -2 p_10^T v <= ... is 4 v_N >= -(...) and holds at 0.
  EXPECT_NEAR(v(1, 0), 0.0, 1e-14);
  EXPECT_EQ(filter.active()[0], 1);
  EXPECT_EQ(filter.active()[1], 0);
  EXPECT_EQ(filter.infeasible_count(), 0);
  EXPECT_NEAR(filter.min_barrier_m2(), 4 - r * r, 1e-14);
}

// Apply() against the QP of SAFETY-API.md written out here for every vehicle: one row
// -2 p_ij^T v <= gamma h_ij / 2 - 2 |p_ij| w_i per neighbour within the sensing radius (raw,
// unnormalised), solved by ProjectOntoHalfPlanes(AndDisc). This covers the rows, the grid, and
// Apply's skipping of rows that cannot bind (and its rebuild when the reduced QP is infeasible).
// Teams are random in a 14 m box with no minimum separation, so some start inside the radius.
TEST(SafetyFilterTest, ApplyEqualsThePerVehicleQpOnAllSensedRows) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> box(0.0, 14.0), unit(-1.0, 1.0), bound(0.0, 0.3);
  int infeasible = 0, active = 0;
  for (int team = 0; team < 40; ++team) {
    const int n = 60;
    SafetyParams params = Params(0.8, 0.5 + 2.0 * std::abs(unit(rng)), false);
    if (team % 2 == 0) params.max_speed_mps = 0.3 + std::abs(unit(rng));
    SafetyFilter filter(params, n);
    TeamMatrix p(n, 2), v_nom(n, 2), v(n, 2);
    std::vector<double> w(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      p.row(i) << box(rng), box(rng);
      v_nom.row(i) << unit(rng), unit(rng);
      w[static_cast<size_t>(i)] = team % 3 == 0 ? 0.0 : bound(rng);
    }
    filter.Apply(p, v_nom, &w, &v);
    int expected_infeasible = 0;
    for (int i = 0; i < n; ++i) {
      std::vector<HalfPlane> rows;
      for (int j = 0; j < n; ++j) {
        const Vector2d pij = (p.row(i) - p.row(j)).transpose();
        if (j == i || pij.norm() >= params.sensing_radius_m) continue;
        const double h = pij.squaredNorm() - params.radius_m * params.radius_m;
        rows.push_back({-2.0 * pij, params.gain_per_s * h / 2.0 -
                                        2.0 * pij.norm() * w[static_cast<size_t>(i)]});
      }
      const Vector2d nominal = v_nom.row(i).transpose();
      const ProjectionResult expected =
          params.max_speed_mps
              ? ProjectOntoHalfPlanesAndDisc(nominal, rows.data(), static_cast<int>(rows.size()),
                                             *params.max_speed_mps)
              : ProjectOntoHalfPlanes(nominal, rows.data(), static_cast<int>(rows.size()));
      // Same solver on the same rows, up to normalisation rounding and the fallback's loosening
      // (~1e-9 x scale); observed differences ~1e-15 when feasible.
      EXPECT_LE((v.row(i).transpose() - expected.v).norm(), expected.feasible ? 1e-9 : 1e-6)
          << "team " << team << " vehicle " << i;
      EXPECT_EQ(filter.active()[static_cast<size_t>(i)], expected.active > 0 || !expected.feasible ? 1 : 0)
          << "team " << team << " vehicle " << i;
      expected_infeasible += expected.feasible ? 0 : 1;
      active += expected.active > 0;
    }
    EXPECT_EQ(filter.infeasible_count(), expected_infeasible) << "team " << team;
    infeasible += expected_infeasible;
  }
  EXPECT_GT(infeasible, 20);
  EXPECT_GT(active, 400);
}

TEST(SafetyFilterTest, HeadOnPairStopsAtTheRadiusWithExponentialBarrier) {
  // Two vehicles on the North axis at -+3 m, each flying 0.5 m/s at the other, pure projection.
  // Once both rows are active, each holds with equality: 2 p^T (v_0 - v_1) = -gamma h, so the
  // continuous barrier is h(t) = h(t0) exp(-gamma (t - t0)).
  // Euler: dv is along p with |dv| = gamma h / (2 |p|), so
  //   h_{k+1} = h_k (1 - gamma dt) + dt^2 |dv|^2 = h_k (1 - gamma dt + gamma^2 dt^2 q),
  //   q = h / (4 |p|^2) in [0, 1/4),
  // and log(h_{k+1} / h_k) + gamma dt = gamma^2 dt^2 (q - 1/2) + O(dt^3): the log-ratio to the
  // closed form drifts by at most gamma^2 dt^2 / 2 per step, gamma^2 dt (t - t0) / 2 in all. The
  // tolerance is twice that, for the O(dt^3) terms.
  const double r = 0.8, gamma = 1.0, dt = 0.01;
  SafetyFilter filter(Params(r, gamma, false), 2);
  TeamMatrix p(2, 2), v_nom(2, 2), v(2, 2);
  p << -3, 0, 3, 0;
  v_nom << 0.5, 0, -0.5, 0;
  double t = 0.0, t0 = -1.0, h0 = 0.0, worst_log_error = 0.0;
  int active_steps = 0;
  for (int k = 0; k < 3000; ++k) {
    filter.Apply(p, v_nom, nullptr, &v);
    const double h = (p.row(0) - p.row(1)).squaredNorm() - r * r;
    if (filter.active()[0] && filter.active()[1]) {
      if (t0 < 0.0) {
        t0 = t;
        h0 = h;
      }
      ++active_steps;
      const double log_error = std::abs(std::log(h / h0) + gamma * (t - t0));
      EXPECT_LE(log_error, gamma * gamma * dt * (t - t0) + 1e-12) << "t = " << t;
      worst_log_error = std::max(worst_log_error, log_error);
    } else {
      EXPECT_LT(t0, 0.0) << "the rows stopped being active at t = " << t;
    }
    EXPECT_EQ(v(0, 1), 0.0);  // no sidestep without the rule
    p += dt * v;
    t += dt;
    EXPECT_GE((p.row(0) - p.row(1)).norm(), r);
  }
  ASSERT_GT(active_steps, 2000);
  // After 20+ s at gamma = 1, h < h0 e^-20: the pair rests at the radius (|p| - r = h/(|p|+r)).
  const double gap = (p.row(0) - p.row(1)).norm() - r;
  EXPECT_GE(gap, 0.0);
  EXPECT_LE(gap, h0 * std::exp(-gamma * 20.0) / (2 * r) * 1.5);
  EXPECT_GT(worst_log_error, 0.0);
}

TEST(SafetyFilterTest, HeadOnPairPassesWithTheRightHandRule) {
  const double r = 0.8, dt = 0.01;
  SafetyParams params = Params(r, 1.0, true);
  params.max_speed_mps = 0.5;
  SafetyFilter filter(params, 2);
  TeamMatrix p(2, 2), goal(2, 2), v(2, 2);
  p << -3, 0, 3, 0;
  goal << 3, 0, -3, 0;
  int tie_breaks = 0;
  for (int k = 0; k < 6000; ++k) {
    const TeamMatrix v_nom = 0.5 * (goal - p);
    filter.Apply(p, v_nom, nullptr, &v);
    tie_breaks += filter.tie_break_count();
    if (k == 0) {
      EXPECT_EQ(filter.tie_break_count(), 0);
    }
    p += dt * v;
    ASSERT_GE((p.row(0) - p.row(1)).norm(), r) << "step " << k;
  }
  EXPECT_GT(tie_breaks, 0);
  EXPECT_LT((p - goal).rowwise().norm().maxCoeff(), 0.01);
}

// Random teams (2..20 vehicles, random positions at least 1.05 r apart in a 12 m box), go-to-goal
// (goals also 1.5 r apart) or constant nominals, a constant disturbance per vehicle of random
// direction and size up to its bound w_i in [0, 0.1] m/s, gains gamma in [0.5, 4] 1/s, half of
// them with a speed limit; flown: p += dt (v_safe + d_i).
// Claim: h_ij >= 0 at every step. Derivation: with both rows of a pair holding,
//   h_{k+1} = h_k + 2 dt p^T dv + dt^2 |dv|^2 >= (1 - gamma dt) h_k,
// exact for the Euler step (the dt^2 term is >= 0), so no O(dt^2) dip: the only slack is the
// solver's residual (rows hold to 1e-9 x scale m/s, i.e. dh >= -4 |p| 1e-9 dt per step, summed
// over 1000 steps < 1e-9 m^2) and rounding of h. The check is |p_ij| >= r - 1e-9 m.
// The guarantee needs every QP feasible; the test asserts it was (no fallback used). Its limit: a
// row asks vehicle i to retreat at up to w_i once gamma h / (4 |p|) < w_i, and three such rows
// around i box it in (infeasible). With gamma = 0.1 and w = 0.2 that happened in crowds (h below
// 8 |p| m^2); with these ranges the retreat starts below |p| ~ 1.02 r and no vehicle is boxed.
TEST(SafetyFilterTest, RandomTeamsNeverComeCloserThanTheRadius) {
  std::mt19937_64 rng(2017);
  std::uniform_real_distribution<double> box(0.0, 12.0), unit(-1.0, 1.0), bound(0.0, 0.1),
      angle(-M_PI, M_PI), limit(0.4, 1.5), gain(0.5, 4.0);
  std::uniform_int_distribution<int> size(2, 20);
  const double r = 0.8, dt = 0.01;
  int active_steps = 0;
  for (int team = 0; team < 40; ++team) {
    const int n = size(rng);
    SafetyParams params = Params(r, gain(rng), team % 3 != 0);
    if (team % 2 == 0) params.max_speed_mps = limit(rng);
    SafetyFilter filter(params, n);
    TeamMatrix p(n, 2), goal(n, 2), constant(n, 2), d(n, 2), v(n, 2);
    std::vector<double> w(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      do {
        p.row(i) << box(rng), box(rng);
      } while (i > 0 && MinDistance(p.topRows(i + 1)) < 1.05 * r);
      do {
        goal.row(i) << box(rng), box(rng);
      } while (i > 0 && MinDistance(goal.topRows(i + 1)) < 1.5 * r);
      constant.row(i) << unit(rng), unit(rng);
      w[static_cast<size_t>(i)] = bound(rng);
      const double theta = angle(rng);
      d.row(i) = w[static_cast<size_t>(i)] * std::sqrt(std::abs(unit(rng))) *
                 Eigen::RowVector2d(std::cos(theta), std::sin(theta));
    }
    const bool go_to_goal = team % 4 != 1;
    for (int k = 0; k < 1000; ++k) {
      TeamMatrix v_nom = go_to_goal ? TeamMatrix(0.8 * (goal - p)) : constant;
      for (int i = 0; i < n; ++i) {
        const double speed = v_nom.row(i).norm();
        if (speed > 1.0) v_nom.row(i) /= speed;
      }
      filter.Apply(p, v_nom, &w, &v);
      ASSERT_EQ(filter.infeasible_count(), 0) << "team " << team << " step " << k;
      for (int i = 0; i < n; ++i) active_steps += filter.active()[static_cast<size_t>(i)];
      p += dt * (v + d);
      ASSERT_GE(MinDistance(p), r - 1e-9) << "team " << team << " (" << n << " vehicles), step "
                                           << k;
    }
  }
  EXPECT_GT(active_steps, 10000);  // the filter was at work, not idle
}

// Eight vehicles on a circle of 4 m swap with the one opposite: go-to-goal 0.5 (goal - p) limited
// to 0.5 m/s. Pure projection: the ring shrinks to an octagon of side ~r and stalls; with the
// right-hand rule it turns as a roundabout and every vehicle reaches its goal, never closer than
// the radius (to 2.5%; the derivation above gives r - 1e-9).
struct SwapOutcome {
  double min_distance_m = kInf;
  double worst_goal_error_m = 0.0;
};

SwapOutcome Swap8(bool right_hand_rule) {
  const int n = 8;
  const double r = 0.8, dt = 0.01, radius_m = 4.0;
  SafetyParams params = Params(r, 1.0, right_hand_rule);
  params.max_speed_mps = 0.5;
  SafetyFilter filter(params, n);
  TeamMatrix p(n, 2), goal(n, 2), v(n, 2);
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * M_PI * i / n;
    p.row(i) << radius_m * std::cos(theta), radius_m * std::sin(theta);
    goal.row(i) = -p.row(i);
  }
  SwapOutcome out;
  for (int k = 0; k < 12000; ++k) {  // 120 s; straight through would take 16 s
    filter.Apply(p, TeamMatrix(0.5 * (goal - p)), nullptr, &v);
    p += dt * v;
    out.min_distance_m = std::min(out.min_distance_m, MinDistance(p));
  }
  out.worst_goal_error_m = (p - goal).rowwise().norm().maxCoeff();
  return out;
}

TEST(SafetyFilterTest, AntipodalSwapOfEightReachesTheGoalsWithTheRightHandRule) {
  const SwapOutcome with_rule = Swap8(true);
  EXPECT_GE(with_rule.min_distance_m, 0.8 * (1.0 - 0.025));
  EXPECT_GE(with_rule.min_distance_m, 0.8 - 1e-9);
  EXPECT_LT(with_rule.worst_goal_error_m, 0.05);
  const SwapOutcome pure = Swap8(false);  // the deadlock the rule resolves
  EXPECT_GE(pure.min_distance_m, 0.8 - 1e-9);
  EXPECT_GT(pure.worst_goal_error_m, 1.0);
}

TEST(SafetyFilterTest, CoincidentVehiclesSeparateAlongNorth) {
  SafetyFilter filter(Params(0.8, 1.0, true), 2);
  TeamMatrix p(2, 2), v_nom = TeamMatrix::Zero(2, 2), v(2, 2);
  p << 1, 1, 1, 1;
  filter.Apply(p, v_nom, nullptr, &v);
  ASSERT_TRUE(v.allFinite());
  EXPECT_GT(v(0, 0), 0.0);  // lower index escapes North
  EXPECT_LT(v(1, 0), 0.0);
  EXPECT_EQ(v(0, 1), 0.0);
  EXPECT_NEAR(filter.min_barrier_m2(), -0.64, 1e-15);
}

TEST(SafetyFilterTest, GridNeighboursEqualAllPairs) {
  std::mt19937_64 rng(5);
  for (int team = 0; team < 60; ++team) {
    const int n = 1 + static_cast<int>(rng() % 300);
    // Dense, sparse and far-flung teams, and ones on cell boundaries (integer multiples of 5).
    const double spread = std::pow(10.0, -1.0 + 5.0 * (team % 7) / 6.0);
    std::uniform_real_distribution<double> u(-spread, spread);
    TeamMatrix p(n, 2);
    for (int i = 0; i < n; ++i) {
      if (team % 5 == 4) {
        p.row(i) << 5.0 * std::round(u(rng) / 5.0), 5.0 * std::round(u(rng) / 5.0);
      } else {
        p.row(i) << u(rng) + 1e6 * (team % 3 == 2), u(rng);
      }
    }
    SafetyFilter filter(Params(0.8, 1.0, true), n);
    TeamMatrix v(n, 2);
    filter.Apply(p, TeamMatrix::Zero(n, 2), nullptr, &v);
    double min_h = kInf;
    for (int i = 0; i < n; ++i) {
      std::vector<int> expected;
      for (int j = 0; j < n; ++j) {
        const double d2 = (p.row(i) - p.row(j)).squaredNorm();
        if (j != i && std::sqrt(d2) < 5.0) {
          expected.push_back(j);
          min_h = std::min(min_h, d2 - 0.8 * 0.8);
        }
      }
      ASSERT_EQ(filter.Neighbours(p, i), expected) << "team " << team << " vehicle " << i;
    }
    EXPECT_DOUBLE_EQ(filter.min_barrier_m2(), min_h);
  }
}

}  // namespace
}  // namespace formsim
