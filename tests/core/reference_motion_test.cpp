// Formations that move: the reference path, the leaders' velocity estimator, and FormationTeam
// flying a moving target on a kinematic plant y(k+1) = y(k) + dt u_sent (no bias, no noise).
#include "formsim/core/reference_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "formsim/core/formation.hpp"
#include "formsim/core/team.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

using testing::MatricesNear;

ReferenceMotionParams Velocity(double vn, double ve) {
  ReferenceMotionParams m;
  m.velocity_ne_mps = Vector2d(vn, ve);
  return m;
}

TEST(ReferenceMotionTest, PathRunsAlongTheWaypointsAtTheSpeedAndStopsAtTheEnd) {
  ReferenceMotionParams m;
  m.waypoints_ne_m = {Vector2d(0, 0), Vector2d(10, 0), Vector2d(10, 10)};
  m.speed_mps = 0.5;
  m.Validate(3);
  const ReferencePath path(m);
  EXPECT_DOUBLE_EQ(path.length_m(), 20.0);
  EXPECT_TRUE(MatricesNear(Vector2d(5, 0), path.Position(10.0, Vector2d(7, 7)), 1e-15));
  EXPECT_TRUE(MatricesNear(Vector2d(0.5, 0), path.Velocity(10.0), 1e-15));
  EXPECT_TRUE(MatricesNear(Vector2d(10, 2.5), path.Position(25.0, Vector2d::Zero()), 1e-15));
  EXPECT_TRUE(MatricesNear(Vector2d(0, 0.5), path.Velocity(25.0), 1e-15));
  EXPECT_TRUE(MatricesNear(Vector2d(10, 10), path.Position(100.0, Vector2d::Zero()), 1e-15));
  EXPECT_TRUE(MatricesNear(Vector2d(0, 0), path.Velocity(100.0), 0.0));
  const ReferencePath line(Velocity(0.2, -0.1));
  EXPECT_TRUE(MatricesNear(Vector2d(3, 0), line.Position(10.0, Vector2d(1, 1)), 1e-15));
}

TEST(ReferenceMotionTest, ValidateNamesTheKey) {
  ReferenceMotionParams both = Velocity(0.2, 0);
  both.waypoints_ne_m = {Vector2d(0, 0), Vector2d(1, 0)};
  both.speed_mps = 1.0;
  EXPECT_THROW(both.Validate(3), std::invalid_argument);
  EXPECT_THROW(ReferenceMotionParams{}.Validate(3), std::invalid_argument);
  ReferenceMotionParams no_speed;
  no_speed.waypoints_ne_m = {Vector2d(0, 0), Vector2d(1, 0)};
  try {
    no_speed.Validate(3);
    ADD_FAILURE() << "no speed accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("formation.motion.speed_mps ", 0), 0u) << e.what();
  }
  ReferenceMotionParams bad_leader = Velocity(0.2, 0);
  bad_leader.leaders = {3};
  EXPECT_THROW(bad_leader.Validate(3), std::invalid_argument);
}

// The follower of a two-vehicle line, after j estimator steps: v (1 - (1 - gamma dt)^(j - 1))
// (its first step still sees the leader's old zero), forward Euler's closed form.
TEST(ReferenceMotionTest, FollowerEstimateIsForwardEulersFirstOrderResponse) {
  const double gamma = 0.8, dt = 0.05;
  LeaderVelocityEstimator est(Graph::Path(2), {0}, gamma, dt);
  const Vector2d v(0.2, -0.1);
  for (int j = 1; j <= 100; ++j) {
    est.Step(v, dt);
    const double expected = 1.0 - std::pow(1.0 - gamma * dt, j - 1);
    ASSERT_TRUE(MatricesNear(Vector2d(v * expected), Vector2d(est.estimates_ne_mps().row(1).transpose()), 1e-15))
        << "j " << j;
    ASSERT_TRUE(MatricesNear(v, Vector2d(est.estimates_ne_mps().row(0).transpose()), 0.0));
  }
}

TEST(ReferenceMotionTest, LeadersMustReachEveryVehicle) {
  const Graph split(4, {{0, 1}, {2, 3}});
  EXPECT_EQ(VehiclesUnreachedFromLeaders(split, {0}), (std::vector<int>{2, 3}));
  EXPECT_TRUE(VehiclesUnreachedFromLeaders(split, {1, 2}).empty());
  try {
    LeaderVelocityEstimator est(split, {0}, 1.0, 0.01);
    ADD_FAILURE() << "a graph without a spanning tree from the leader was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle(s) 3, 4"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(LeaderVelocityEstimator(split, {0, 3}, 1.0, 0.01));
  // gamma dt max_degree > 1: refused.
  EXPECT_THROW(LeaderVelocityEstimator(Graph::Star(5, 0), {0}, 30.0, 0.01), std::invalid_argument);
}

// The team on a kinematic plant, engaged at the first fusion (k = 1).
struct Flight {
  Graph graph;
  TeamMatrix target;
  TeamParams params;
  Flight(Graph g, TeamMatrix t, FormationLawKind law, double gain) : graph(std::move(g)), target(std::move(t)) {
    params.law = law;
    params.controller.gain_per_s = gain;
    params.compensate = false;
    params.engagement.min_time_s = 0.0;
    params.engagement.bias_rate_threshold_mps2 = 1e9;
    params.estimator.fuse_every = 1;
  }
  FormationTeam Make(const ReferenceMotionParams& motion, double dt) const {
    FormationTeam team(ConsensusController(graph, Formation::FromPositions(graph, target),
                                           params.controller),
                       params);
    team.SetMotion(motion, dt);
    return team;
  }
};

double MaxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// A triangle at 0.2 m/s North, under each law, from a start 0.2 m off the target: after 300 s
// the centroid moves at exactly the reference velocity (the laws' terms sum to zero), the
// centroid's error is what it was at t0 (zero: a velocity reference starts at the centroid), and
// the edge errors of the law have decayed (displacement: e^(-k lambda t) with k lambda = 0.6/s;
// distance and bearing at their linearised rates, > 0.05/s here), below 1e-6.
TEST(ReferenceMotionTest, MovingTriangleKeepsItsShapeAndItsCentroidFollowsTheReference) {
  for (auto [law, gain] : {std::pair{FormationLawKind::kDisplacement, 0.2},
                           std::pair{FormationLawKind::kDistance, 0.1},
                           std::pair{FormationLawKind::kBearing, 0.5}}) {
    const Flight f(Graph::Cycle(3), RegularPolygonPositions(3, 2.0), law, gain);
    const double dt = 0.05;
    FormationTeam team = f.Make(Velocity(0.2, 0.0), dt);
    TeamMatrix p = f.target;
    p(0, 0) += 0.2;
    p(1, 1) -= 0.1;
    team.Reset(p);
    const int steps = 6000;
    Vector2d centroid_before = Vector2d::Zero();
    for (long k = 0; k <= steps; ++k) {
      team.Command(k, k * dt, p);
      if (k == steps - 1) centroid_before = p.colwise().mean().transpose();
      if (k < steps) p += dt * team.u_sent_ne_mps();
    }
    const FormationLawStage& stage = *team.law_stage();
    ASSERT_TRUE(stage.motion_start_s().has_value());
    EXPECT_DOUBLE_EQ(*stage.motion_start_s(), dt);
    const Vector2d centroid_velocity = (p.colwise().mean().transpose() - centroid_before) / dt;
    EXPECT_TRUE(MatricesNear(Vector2d(0.2, 0.0), centroid_velocity, 1e-12)) << ToString(law);
    // Rounding of positions near 60 m over 6000 steps: observed 4e-12 m.
    EXPECT_LT(stage.centroid_error_ne_m().norm(), 1e-10) << ToString(law);
    const LawErrors& e = stage.errors();
    const double error = law == FormationLawKind::kBearing ? MaxOf(e.bearing_rad) : MaxOf(e.distance_m);
    EXPECT_LT(error, 1e-6) << ToString(law);
    if (law == FormationLawKind::kDisplacement) {
      EXPECT_LT(MaxOf(e.displacement_m), 1e-6);
    }
  }
}

// Leader-follower on a two-vehicle line (leader 0): the follower's estimate is a first-order
// response, so the centroid, moving at the mean of the two, lags the reference by
// (v / (2 gamma)) (1 - (1 - gamma dt)^K) after K steps (the estimator test's closed form, summed);
// in continuous time (v / (2 gamma)) (1 - e^(-gamma s)), within v dt of it. The formation holds:
// its edge error follows the follower's estimate error v e^(-gamma s) over 2 k, 2e-6 m at
// s = 30 s, 1e-11 m at the end (60 s).
TEST(ReferenceMotionTest, LeaderFollowerCentroidLagsByTheFirstOrderTrackersClosedForm) {
  const Graph line = Graph::Path(2);
  const TeamMatrix target = (TeamMatrix(2, 2) << 0.0, 0.0, 0.0, 2.0).finished();
  const Flight f(line, target, FormationLawKind::kDisplacement, 0.5);
  const double dt = 0.01, gamma = 0.4;
  ReferenceMotionParams motion = Velocity(0.2, 0.0);
  motion.leaders = {0};
  motion.estimator_gain_per_s = gamma;
  FormationTeam team = f.Make(motion, dt);
  TeamMatrix p = target;
  team.Reset(p);
  const Vector2d v(0.2, 0.0);
  for (long k = 0; k <= 6000; ++k) {
    team.Command(k, k * dt, p);
    const FormationLawStage& stage = *team.law_stage();
    if (k >= 1) {
      const long K = k - 1;  // steps flown since t0 = dt
      const double discrete = (1.0 - std::pow(1.0 - gamma * dt, static_cast<double>(K))) / (2 * gamma);
      ASSERT_TRUE(MatricesNear(Vector2d(-v * discrete), stage.centroid_error_ne_m(), 1e-12)) << "k " << k;
      const double s = K * dt;
      ASSERT_TRUE(MatricesNear(Vector2d(-v * (1.0 - std::exp(-gamma * s)) / (2 * gamma)),
                               stage.centroid_error_ne_m(), v.norm() * dt)) << "k " << k;
    }
    p += dt * team.u_sent_ne_mps();
  }
  EXPECT_LT(MaxOf(team.law_stage()->errors().displacement_m), 1e-6);
}

TEST(ReferenceMotionTest, TeamRefusesLeadersWithoutASpanningTreeAndRotationOutsideDisplacement) {
  const Graph split(4, {{0, 1}, {2, 3}});
  const TeamMatrix target = RegularPolygonPositions(4, 2.0);
  const Flight f(split, target, FormationLawKind::kDisplacement, 0.5);
  ReferenceMotionParams motion = Velocity(0.2, 0.0);
  motion.leaders = {1};
  EXPECT_THROW(f.Make(motion, 0.01), std::invalid_argument);
  motion.leaders = {1, 2};
  EXPECT_NO_THROW(f.Make(motion, 0.01));
  const Flight d(Graph::Cycle(3), RegularPolygonPositions(3, 2.0), FormationLawKind::kDistance, 0.1);
  ReferenceMotionParams turning = Velocity(0.0, 0.0);
  turning.rotation_deg_per_s = 5.0;
  EXPECT_THROW(d.Make(turning, 0.01), std::invalid_argument);
}

// Rotation at omega about the centroid under the displacement law: the target's displacements
// turn as R(omega s) delta and the feed-forward is the target points' velocity, so a team that
// starts on the target stays on it (edge errors at rounding, 1e-12) and, after 90 deg, each
// displacement is the start's turned by 90 deg (North to East).
TEST(ReferenceMotionTest, RotatingTargetIsFlownExactlyFromTheTarget) {
  const Flight f(Graph::Cycle(3), RegularPolygonPositions(3, 2.0), FormationLawKind::kDisplacement, 0.5);
  const double dt = 0.01;
  ReferenceMotionParams motion = Velocity(0.0, 0.0);
  motion.rotation_deg_per_s = 9.0;  // 90 deg in 10 s
  FormationTeam team = f.Make(motion, dt);
  TeamMatrix p = f.target;
  team.Reset(p);
  double worst = 0.0;
  for (long k = 0; k <= 1001; ++k) {
    team.Command(k, k * dt, p);
    worst = std::max(worst, MaxOf(team.law_stage()->errors().displacement_m));
    if (k <= 1000) p += dt * team.u_sent_ne_mps();
  }
  // Forward Euler on a rotation drifts by O(omega^2 dt) per unit time: 1e-3 m over 10 s here.
  EXPECT_LT(worst, 5e-3);
  const TeamMatrix z = p.row(1) - p.row(0);
  const TeamMatrix z0 = f.target.row(1) - f.target.row(0);
  EXPECT_TRUE(MatricesNear((TeamMatrix(1, 2) << -z0(0, 1), z0(0, 0)).finished(), z, 5e-3));
}

}  // namespace
}  // namespace formsim
