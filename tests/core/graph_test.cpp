#include "formsim/core/graph.hpp"

#include <cmath>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

Graph ReportGraph() { return Graph(3, {{0, 2}, {2, 1}}); }  // eq. 14: edges (1,3), (3,2)

// Edge lists as (tail, head) pairs, 0-based, for comparing whole lists in one expectation.
std::vector<std::pair<int, int>> Pairs(const Graph& g) {
  std::vector<std::pair<int, int>> out;
  for (const Edge& e : g.edges()) out.emplace_back(e.tail, e.head);
  return out;
}

using P = std::vector<std::pair<int, int>>;

TEST(GraphTest, IncidenceMatrixIsTheReportsEquation15) {
  Eigen::MatrixXd expected(3, 2);
  expected << -1, 0,
               0, 1,
               1, -1;
  EXPECT_TRUE(MatricesNear(expected, ReportGraph().IncidenceMatrix(), 0.0));
}

TEST(GraphTest, LaplacianIsBBTransposed) {
  const Graph g = ReportGraph();
  Eigen::MatrixXd expected(3, 3);
  expected << 1, 0, -1,
              0, 1, -1,
             -1, -1, 2;
  EXPECT_TRUE(MatricesNear(expected, g.Laplacian(), 0.0));
  const Eigen::MatrixXd B = g.IncidenceMatrix();
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(B * B.transpose()), g.Laplacian(), 0.0));
}

TEST(GraphTest, AlgebraicConnectivityMatchesClosedFormsForEveryFamily) {
  for (int n = 3; n <= 12; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    // Path: 2 - 2 cos(pi / n); cycle: 2 - 2 cos(2 pi / n); complete: n.
    EXPECT_NEAR(Graph::Path(n).AlgebraicConnectivity(), 2.0 - 2.0 * std::cos(M_PI / n), 1e-12);
    EXPECT_NEAR(Graph::Cycle(n).AlgebraicConnectivity(), 2.0 - 2.0 * std::cos(2.0 * M_PI / n), 1e-12);
    EXPECT_NEAR(Graph::Complete(n).AlgebraicConnectivity(), static_cast<double>(n), 1e-12);
    // Star K(1, n-1): Laplacian spectrum {0, 1 (n-2 times), n}, whatever the center.
    EXPECT_NEAR(Graph::Star(n, 0).AlgebraicConnectivity(), 1.0, 1e-12);
    EXPECT_NEAR(Graph::Star(n, n / 2).AlgebraicConnectivity(), 1.0, 1e-12);
  }
  EXPECT_NEAR(ReportGraph().AlgebraicConnectivity(), 1.0, 1e-12);
}

TEST(GraphTest, ConnectivityCheck) {
  EXPECT_TRUE(ReportGraph().IsConnected());
  EXPECT_FALSE(Graph(4, {{0, 1}, {2, 3}}).IsConnected());
  EXPECT_FALSE(Graph(2, {}).IsConnected());
  EXPECT_TRUE(Graph(1, {}).IsConnected());
  EXPECT_NEAR(Graph(4, {{0, 1}, {2, 3}}).AlgebraicConnectivity(), 0.0, 1e-12);
}

TEST(GraphTest, SpanningTreeHasNMinusOneEdges) {
  EXPECT_EQ(Graph::Cycle(6).SpanningTreeEdges().size(), 5u);
  EXPECT_EQ(Graph::Complete(5).SpanningTreeEdges().size(), 4u);
}

// The order and orientation of the edges are part of a scenario's meaning (one displacement per
// edge, head minus tail), so the families' lists are pinned whole, from their definitions.
TEST(GraphTest, FamiliesListTheirEdgesInOrder) {
  EXPECT_EQ(Pairs(Graph::Path(4)), (P{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_EQ(Pairs(Graph::Cycle(4)), (P{{0, 1}, {1, 2}, {2, 3}, {3, 0}}));
  EXPECT_EQ(Pairs(Graph::Complete(4)), (P{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(Pairs(Graph::Star(4, 2)), (P{{2, 0}, {2, 1}, {2, 3}}));
  // Fewer than three vertices: a closing edge would duplicate one, so the cycle is the path.
  EXPECT_EQ(Pairs(Graph::Cycle(2)), (P{{0, 1}}));
  EXPECT_EQ(Pairs(Graph::Cycle(1)), P{});
  EXPECT_EQ(Pairs(Graph::Complete(1)), P{});
}

TEST(GraphTest, FamiliesHaveTheirEdgeCountsAndAreConnected) {
  for (int n = 1; n <= 9; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    EXPECT_EQ(Graph::Path(n).edge_count(), n - 1);
    EXPECT_EQ(Graph::Cycle(n).edge_count(), n >= 3 ? n : n - 1);
    EXPECT_EQ(Graph::Complete(n).edge_count(), n * (n - 1) / 2);
    for (int c = 0; c < n; ++c) EXPECT_EQ(Graph::Star(n, c).edge_count(), n - 1);
    EXPECT_TRUE(Graph::Path(n).IsConnected());
    EXPECT_TRUE(Graph::Cycle(n).IsConnected());
    EXPECT_TRUE(Graph::Complete(n).IsConnected());
    EXPECT_TRUE(Graph::Star(n, n - 1).IsConnected());
  }
}

TEST(GraphTest, FamiliesRejectAnEmptyTeamAndAStarCenterOutside) {
  EXPECT_THROW(Graph::Path(0), std::invalid_argument);
  EXPECT_THROW(Graph::Cycle(0), std::invalid_argument);
  EXPECT_THROW(Graph::Complete(0), std::invalid_argument);
  EXPECT_THROW(Graph::Star(3, 3), std::invalid_argument);
  EXPECT_THROW(Graph::Star(3, -1), std::invalid_argument);
}

TEST(GraphTest, RejectsBadEdges) {
  EXPECT_THROW(Graph(3, {{0, 0}}), std::invalid_argument);          // self-loop
  EXPECT_THROW(Graph(3, {{0, 3}}), std::invalid_argument);          // dangling
  EXPECT_THROW(Graph(3, {{-1, 1}}), std::invalid_argument);
  EXPECT_THROW(Graph(3, {{0, 1}, {1, 0}}), std::invalid_argument);  // duplicate, reversed
  EXPECT_THROW(Graph(0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
