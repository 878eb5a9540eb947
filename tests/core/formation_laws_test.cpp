// The distance law (Krick, Broucke and Francis 2009) and the bearing law (Zhao and Zelazo 2016)
// against their definitions, their invariants and their convergence, and through FormationTeam.
#include "formsim/core/formation_laws.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "formsim/core/formation.hpp"
#include "formsim/core/rigidity.hpp"
#include "formsim/core/team.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

using testing::MatricesNear;

// A hexagon of side 2 m with the cycle and three chords from vehicle 0 and one more: 9 = 2N - 3
// edges, rigid for distances and bearings (asserted below, not assumed).
Graph RigidHexagon() {
  return Graph(6, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}, {0, 2}, {0, 3}, {3, 5}});
}
TeamMatrix HexagonTarget() { return RegularPolygonPositions(6, 2.0); }

// The papers' laws written per vehicle, vehicle i summing over its neighbours j with
// x_ij = p_j - p_i as vehicle i knows it: the head of edge e knows -z_head, the tail z_tail.
//   distance: u_i = -k sum_j (|x_ij|^2 - d_ij^2) (-x_ij);  bearing: u_i = -k sum_j P(x_ij/|x_ij|) g*_ij.
TeamMatrix ReferenceLaw(FormationLawKind law, const Graph& g, const TeamMatrix& delta,
                        const TeamMatrix& z_head, const TeamMatrix& z_tail, double k) {
  TeamMatrix u = TeamMatrix::Zero(g.vehicle_count(), 2);
  for (int i = 0; i < g.vehicle_count(); ++i) {
    for (const auto& [j, e] : g.adjacency()[static_cast<size_t>(i)]) {
      (void)j;
      const bool is_head = g.edges()[static_cast<size_t>(e)].head == i;
      const Vector2d x = is_head ? Vector2d(-z_head.row(e).transpose()) : Vector2d(z_tail.row(e).transpose());
      const Vector2d target = is_head ? Vector2d(-delta.row(e).transpose()) : Vector2d(delta.row(e).transpose());
      if (law == FormationLawKind::kDistance) {
        u.row(i) -= k * (x.squaredNorm() - target.squaredNorm()) * (-x).transpose();
      } else {
        const Vector2d gij = x.normalized(), gstar = target.normalized();
        u.row(i) -= k * ((Eigen::Matrix2d::Identity() - gij * gij.transpose()) * gstar).transpose();
      }
    }
  }
  return u;
}

TeamMatrix Command(FormationLawKind law, const Graph& g, const TeamMatrix& delta,
                   const TeamMatrix& p, double k) {
  const TeamMatrix z = RelativeVectors(g, p);
  TeamMatrix u;
  if (law == FormationLawKind::kDistance) {
    DistanceLawCommand(g, TargetDistances(delta), z, z, k, u);
  } else {
    BearingLawCommand(g, delta, z, z, k, u);
  }
  return u;
}

// Forward Euler of dp/dt = u(p).
TeamMatrix Fly(FormationLawKind law, const Graph& g, const TeamMatrix& delta, TeamMatrix p,
               double k, double dt, int steps) {
  for (int s = 0; s < steps; ++s) p += dt * Command(law, g, delta, p, k);
  return p;
}

TEST(FormationLawsTest, NamesRoundTrip) {
  for (FormationLawKind k :
       {FormationLawKind::kDisplacement, FormationLawKind::kDistance, FormationLawKind::kBearing}) {
    EXPECT_EQ(ParseFormationLaw(ToString(k)), k);
  }
  EXPECT_FALSE(ParseFormationLaw("Distance").has_value());
}

// The distance law is -k times the gradient of V = 1/4 sum_e (|z_e|^2 - d_e^2)^2: central
// differences with h = 1e-6 m agree to about h^2 |V'''| ~ 1e-11; the tolerance is 1e-8.
TEST(FormationLawsTest, DistanceLawIsTheGradientOfItsPotential) {
  const Graph g = RigidHexagon();
  const Formation f = Formation::FromPositions(g, HexagonTarget());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  TeamMatrix p = HexagonTarget();
  for (Eigen::Index c = 0; c < p.size(); ++c) p.data()[c] += jitter(rng);
  const std::vector<double> d = TargetDistances(f.displacements_ne_m());
  auto potential = [&](const TeamMatrix& q) {
    const TeamMatrix z = RelativeVectors(g, q);
    double v = 0.0;
    for (int e = 0; e < g.edge_count(); ++e) {
      const double r = z.row(e).squaredNorm() - d[static_cast<size_t>(e)] * d[static_cast<size_t>(e)];
      v += 0.25 * r * r;
    }
    return v;
  };
  const double k = 0.3, h = 1e-6;
  TeamMatrix minus_k_gradient(6, 2);
  for (Eigen::Index c = 0; c < p.size(); ++c) {
    TeamMatrix plus = p, minus = p;
    plus.data()[c] += h;
    minus.data()[c] -= h;
    minus_k_gradient.data()[c] = -k * (potential(plus) - potential(minus)) / (2 * h);
  }
  EXPECT_TRUE(MatricesNear(minus_k_gradient,
                           Command(FormationLawKind::kDistance, g, f.displacements_ne_m(), p, k), 1e-8));
}

// From 20 random starts within +-0.3 m of the target (side 2 m), rotated by a random angle, the
// distance law ends congruent to the target: every pair distance (not only the edges') within
// 1e-6 m. The linearised rate is 2 k d^2 times the smallest non-zero eigenvalue of R_D^T R_D / d^2
// (0.07 here, printed once): about 0.06/s at k = 0.1; 300 s leave e^-18 ~ 1e-8 of the start's
// 0.3 m. The observed worst residual is about 1e-9 m.
TEST(FormationLawsTest, DistanceLawConvergesToACongruentFormationFromRandomStartsNearTheTarget) {
  const Graph g = RigidHexagon();
  const TeamMatrix target = HexagonTarget();
  ASSERT_TRUE(CheckDistanceRigidity(g, target).rigid());
  const Formation f = Formation::FromPositions(g, target);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), angle(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    const double a = angle(rng);
    Eigen::Matrix2d r;
    r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    TeamMatrix p = target * r.transpose();
    for (Eigen::Index c = 0; c < p.size(); ++c) p.data()[c] += jitter(rng) + 5.0;
    const Vector2d centroid0 = p.colwise().mean().transpose();
    p = Fly(FormationLawKind::kDistance, g, f.displacements_ne_m(), p, 0.1, 0.05, 6000);
    EXPECT_LT(ShapeErrorM(p, target), 1e-6) << "trial " << trial;
    // sum_i u_i = 0: the centroid stays where it started (to rounding).
    EXPECT_LT((p.colwise().mean().transpose() - centroid0).norm(), 1e-12) << "trial " << trial;
  }
}

// A flipped realisation: the quadrilateral (0,0), (2,0), (3,3), (0,2) with the diagonal (1, 3),
// vehicle 0 mirrored across that diagonal (the line N + E = 2) to (2, 2). Every edge keeps its
// length, so the distance law is at rest there, but the pair (0, 2) is sqrt(2) m apart instead of
// 3 sqrt(2): the shape error, 2 sqrt(2) m, names the flip.
TEST(FormationLawsTest, AFlippedRealisationIsAnEquilibriumThatTheShapeErrorDetects) {
  const Graph g(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {1, 3}});
  const TeamMatrix target = (TeamMatrix(4, 2) << 0.0, 0.0, 2.0, 0.0, 3.0, 3.0, 0.0, 2.0).finished();
  ASSERT_TRUE(CheckDistanceRigidity(g, target).rigid());
  const Formation f = Formation::FromPositions(g, target);
  TeamMatrix flipped = target;
  flipped.row(0) << 2.0, 2.0;
  LawErrors errors;
  ComputeLawErrors(g, f.displacements_ne_m(), flipped, errors);
  EXPECT_LT(*std::max_element(errors.distance_m.begin(), errors.distance_m.end()), 1e-15);
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(4, 2),
                           Command(FormationLawKind::kDistance, g, f.displacements_ne_m(), flipped, 1.0),
                           1e-13));  // |z|^2 - d^2 of squares near 10 m^2: rounding 1e-15, times |z|
  EXPECT_NEAR(ShapeErrorM(flipped, target), 2.0 * std::sqrt(2.0), 1e-12);
}

// From 20 random starts (+-0.3 m, any scale 0.5..2 of the target, translated), the bearing law
// ends at the target's bearings: every edge within 1e-6 rad. The law keeps the centroid and
// sum |p_i - c|^2 in continuous time; forward Euler adds dt^2 sum |u|^2 to the latter per step
// (u orthogonal to p - c), so the spread's relative drift is bounded by dt k^2 M T / spread,
// about 2e-3 here; the tolerance is 1e-2. The linearised rate at k = 0.5 m/s on a spread of a few
// metres is about 0.1/s; 200 s leave e^-20.
TEST(FormationLawsTest, BearingLawConvergesToTheTargetBearingsKeepingCentroidAndScale) {
  const Graph g = RigidHexagon();
  const TeamMatrix target = HexagonTarget();
  ASSERT_TRUE(CheckBearingRigidity(g, target).rigid());
  const Formation f = Formation::FromPositions(g, target);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), scale(0.5, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    TeamMatrix p = scale(rng) * target;
    for (Eigen::Index c = 0; c < p.size(); ++c) p.data()[c] += jitter(rng) - 3.0;
    const Vector2d c0 = p.colwise().mean().transpose();
    const double spread0 = (p.rowwise() - c0.transpose()).squaredNorm();
    p = Fly(FormationLawKind::kBearing, g, f.displacements_ne_m(), p, 0.5, 0.05, 12000);
    LawErrors errors;
    ComputeLawErrors(g, f.displacements_ne_m(), p, errors);
    EXPECT_LT(*std::max_element(errors.bearing_rad.begin(), errors.bearing_rad.end()), 1e-6)
        << "trial " << trial;
    const Vector2d c1 = p.colwise().mean().transpose();
    EXPECT_LT((c1 - c0).norm(), 1e-12) << "trial " << trial;
    EXPECT_NEAR((p.rowwise() - c1.transpose()).squaredNorm() / spread0, 1.0, 1e-2) << "trial " << trial;
  }
}

TEST(FormationLawsTest, ErrorMeasuresInClosedForm) {
  const Graph g = Graph::Path(2);
  const TeamMatrix delta = (TeamMatrix(1, 2) << 2.0, 0.0).finished();
  const TeamMatrix p = (TeamMatrix(2, 2) << 0.0, 0.0, 0.0, 3.0).finished();  // z = (0, 3)
  LawErrors e;
  ComputeLawErrors(g, delta, p, e);
  EXPECT_NEAR(e.displacement_m[0], std::sqrt(13.0), 1e-15);
  EXPECT_NEAR(e.distance_m[0], 1.0, 1e-15);
  EXPECT_NEAR(e.bearing_rad[0], M_PI / 2, 1e-15);
}

// Through FormationTeam: the team's u_formation is the per-vehicle law at the measured positions
// (the vehicles engaged), to rounding (the sums run in another order); with the network's
// `relative` delay of d steps it is the law at the positions of d steps before, and with
// `neighbours` each endpoint's own position now against the other's of d steps before.
struct TeamFixture {
  Graph graph = RigidHexagon();
  TeamParams params;
  explicit TeamFixture(FormationLawKind law) {
    params.law = law;
    params.controller.gain_per_s = 0.2;
    params.compensate = false;
    params.engagement.min_time_s = 0.0;
    params.engagement.bias_rate_threshold_mps2 = 1e9;  // engaged at the first fusion
    params.estimator.fuse_every = 1;
  }
  FormationTeam Make() const {
    return FormationTeam(ConsensusController(graph, Formation::FromPositions(graph, HexagonTarget()),
                                             params.controller),
                         params);
  }
};

TEST(FormationLawsTest, TeamFliesTheChosenLawAndTheNetworkDelaysItsPositions) {
  for (FormationLawKind law : {FormationLawKind::kDistance, FormationLawKind::kBearing}) {
    const TeamFixture f(law);
    const TeamMatrix delta = Formation::FromPositions(f.graph, HexagonTarget()).displacements_ne_m();
    FormationTeam team = f.Make();
    const double dt = 0.1;
    const int delay_steps = 3;
    NetworkParams net;
    net.delay_s = delay_steps * dt;
    FormationTeam delayed = f.Make();
    delayed.SetNetwork(Network(f.graph, net, dt));
    net.delay_applies_to = "neighbours";  // each endpoint: its own position now, the other's old
    FormationTeam own_now = f.Make();
    own_now.SetNetwork(Network(f.graph, net, dt));
    std::vector<TeamMatrix> history;
    TeamMatrix p = HexagonTarget();
    p(0, 0) += 0.4;
    p(3, 1) -= 0.3;
    team.Reset(p);
    delayed.Reset(p);
    own_now.Reset(p);
    for (long k = 0; k < 30; ++k) {
      history.push_back(p);
      team.Command(k, k * dt, p);
      delayed.Command(k, k * dt, p);
      own_now.Command(k, k * dt, p);
      if (k >= 1) {  // engaged from the first fusion on
        const TeamMatrix z = RelativeVectors(f.graph, p);
        ASSERT_TRUE(MatricesNear(ReferenceLaw(law, f.graph, delta, z, z, 0.2), team.u_formation_ne_mps(), 1e-15)) << ToString(law) << " k " << k;
        const TeamMatrix& old = history[static_cast<size_t>(std::max<long>(0, k - delay_steps))];
        // z = (e + delta) from the delay line: equal to the old relative vectors to rounding.
        ASSERT_TRUE(MatricesNear(Command(law, f.graph, delta, old, 0.2), delayed.u_formation_ne_mps(), 1e-14))
            << ToString(law) << " k " << k;
        TeamMatrix z_head(f.graph.edge_count(), 2), z_tail(f.graph.edge_count(), 2);
        for (int e = 0; e < f.graph.edge_count(); ++e) {
          const Edge& edge = f.graph.edges()[static_cast<size_t>(e)];
          z_head.row(e) = p.row(edge.head) - old.row(edge.tail);
          z_tail.row(e) = old.row(edge.head) - p.row(edge.tail);
        }
        ASSERT_TRUE(MatricesNear(ReferenceLaw(law, f.graph, delta, z_head, z_tail, 0.2), own_now.u_formation_ne_mps(), 1e-14))
            << ToString(law) << " k " << k;
      }
      p += dt * team.u_sent_ne_mps();
    }
    ASSERT_NE(team.law_stage(), nullptr);
    EXPECT_EQ(team.law_stage()->law(), law);
  }
}

TEST(FormationLawsTest, TeamRefusesAFrameworkThatIsNotRigidForTheLaw) {
  for (FormationLawKind law : {FormationLawKind::kDistance, FormationLawKind::kBearing}) {
    const Graph g = Graph::Cycle(4);
    const TeamMatrix square = RegularPolygonPositions(4, 2.0);
    TeamParams params;
    params.law = law;
    try {
      FormationTeam team(ConsensusController(g, Formation::FromPositions(g, square), params.controller),
                         params);
      ADD_FAILURE() << ToString(law) << ": a 4-cycle was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("rank 4 of the required 5"), std::string::npos) << what;
      EXPECT_NE(what.find("[1, 3]"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace formsim
