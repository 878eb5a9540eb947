#include "formsim/core/formation.hpp"

#include <cmath>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

TEST(FormationTest, ReferencePositionsRealiseTheDisplacements) {
  const Graph g(3, {{0, 2}, {2, 1}});
  TeamMatrix delta(2, 2);
  delta << 3.464, 2.0, -3.464, 2.0;  // eq. 26
  const Formation f(g, delta);
  const Eigen::MatrixXd B = g.IncidenceMatrix();
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(delta), Eigen::MatrixXd(B.transpose() * f.reference_positions_ne_m()), 1e-12));
  // Side lengths of the report's triangle: 4 m (to the 3 decimals the report typed).
  const TeamMatrix& p = f.reference_positions_ne_m();
  EXPECT_NEAR((p.row(0) - p.row(1)).norm(), 4.0, 1e-3);
  EXPECT_NEAR((p.row(0) - p.row(2)).norm(), 4.0, 1e-3);
  EXPECT_NEAR((p.row(1) - p.row(2)).norm(), 4.0, 1e-3);
}

TEST(FormationTest, ConsistentCycleIsAccepted) {
  const Graph g(3, {{0, 2}, {2, 1}, {1, 0}});
  TeamMatrix delta(3, 2);
  delta << 3.464, 2.0, -3.464, 2.0, 0.0, -4.0;
  EXPECT_NO_THROW(Formation(g, delta));
}

TEST(FormationTest, InconsistentCycleNamesTheClosingEdge) {
  const Graph g(3, {{0, 2}, {2, 1}, {1, 0}});
  TeamMatrix delta(3, 2);
  delta << 3.464, 2.0, -3.464, 2.0, 0.0, -3.0;  // misses by 1 m
  try {
    Formation f(g, delta);
    FAIL() << "an inconsistent cycle was accepted";
  } catch (const std::invalid_argument& e) {
    // Breadth-first from vehicle 1 places vehicles 3 and 2 along edges 1 and 3; edge 2 closes.
    EXPECT_NE(std::string(e.what()).find("edge 2 (3->2) misses by 1 m"), std::string::npos) << e.what();
  }
}

TEST(FormationTest, CountMismatchIsRejected) {
  const Graph g(3, {{0, 2}, {2, 1}});
  EXPECT_THROW(Formation(g, TeamMatrix::Zero(3, 2)), std::invalid_argument);
}

TEST(FormationTest, FromPositionsGivesHeadMinusTail) {
  const Graph g(3, {{0, 1}, {1, 2}});
  TeamMatrix p(3, 2);
  p << 0, 0, 1, 2, 4, 6;
  const Formation f = Formation::FromPositions(g, p);
  TeamMatrix expected(2, 2);
  expected << 1, 2, 3, 4;
  EXPECT_TRUE(MatricesNear(expected, f.displacements_ne_m(), 0.0));
}

// Every side of the polygon is side_m, every vertex is on the circumcircle of radius
// side / (2 sin(pi / N)) about the origin, and vertex i is at bearing rotation + 360 i / N.
// 1e-12 m: the residual is a few ulps of the 50 m radius (observed <= 2e-14).
TEST(FormationTest, RegularPolygonHasEqualSidesOnItsCircumcircle) {
  for (int n = 2; n <= 40; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const double side = 3.0, rotation_deg = 30.0;
    const TeamMatrix p = RegularPolygonPositions(n, side, rotation_deg);
    ASSERT_EQ(p.rows(), n);
    const double radius = side / (2.0 * std::sin(M_PI / n));
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR((p.row((i + 1) % n) - p.row(i)).norm(), side, 1e-12);
      EXPECT_NEAR(p.row(i).norm(), radius, 1e-12);
      const double bearing = std::atan2(p(i, 1), p(i, 0)) * 180.0 / M_PI;  // clockwise from North
      EXPECT_NEAR(std::remainder(bearing - (rotation_deg + 360.0 * i / n), 360.0), 0.0, 1e-9);
    }
    EXPECT_TRUE(MatricesNear(Vector2d::Zero(), Vector2d(p.colwise().mean().transpose()), 1e-12))
        << "the polygon is centred on the origin";
  }
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(1, 2), RegularPolygonPositions(1, 2.0), 0.0));
  EXPECT_THROW(RegularPolygonPositions(0, 2.0), std::invalid_argument);
  EXPECT_THROW(RegularPolygonPositions(3, 0.0), std::invalid_argument);
}

TEST(FormationTest, RegularPolygonOnACycleIsConsistent) {
  const Graph g = Graph::Cycle(5);
  const Formation f = Formation::RegularPolygon(g, 2.0);
  for (int j = 0; j < g.edge_count(); ++j) EXPECT_NEAR(f.displacements_ne_m().row(j).norm(), 2.0, 1e-12);
  EXPECT_NEAR(f.displacements_ne_m().colwise().sum().norm(), 0.0, 1e-12) << "the cycle closes";
}

}  // namespace
}  // namespace formsim
