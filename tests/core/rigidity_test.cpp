// Rigidity checks against ranks worked out by hand.
//  - Triangle (N = 3, M = 3): three independent edge rows in R_D, so rank 3 = 2N - 3. In R_B each
//    edge gives a rank-1 block (P(g) has rank 1); the three are independent, rank 3.
//  - Square 4-cycle (N = 4, M = 4): rank 4 < 5 for both. Distance: the kernel holds the two
//    translations, the rotation and the square's shear into a rhombus; bearing: the two
//    translations, the scaling and the stretch of the square into a rectangle.
//  - The 4-cycle with one diagonal (M = 5): rank 5 = 2N - 3 for both (the diagonal removes the
//    shear, and, for bearings, the rectangle's aspect).
#include "formsim/core/rigidity.hpp"

#include <gtest/gtest.h>

namespace formsim {
namespace {

TeamMatrix Triangle() { return (TeamMatrix(3, 2) << 0.0, 0.0, 2.0, 0.0, 1.0, 1.5).finished(); }
TeamMatrix Square() {
  return (TeamMatrix(4, 2) << 0.0, 0.0, 2.0, 0.0, 2.0, 2.0, 0.0, 2.0).finished();
}
Graph Cycle4() { return Graph(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}); }

TEST(RigidityTest, TriangleIsRigidForDistancesAndBearings) {
  const Graph g = Graph::Cycle(3);
  for (const RigidityReport& r : {CheckDistanceRigidity(g, Triangle()), CheckBearingRigidity(g, Triangle())}) {
    EXPECT_EQ(r.rank, 3);
    EXPECT_EQ(r.required, 3);
    EXPECT_TRUE(r.rigid());
    EXPECT_TRUE(r.missing_edges.empty());
  }
}

TEST(RigidityTest, FourCycleIsNotRigidAndOneDiagonalIsWhatItLacks) {
  for (const RigidityReport& r :
       {CheckDistanceRigidity(Cycle4(), Square()), CheckBearingRigidity(Cycle4(), Square())}) {
    EXPECT_EQ(r.rank, 4);
    EXPECT_EQ(r.required, 5);
    EXPECT_FALSE(r.rigid());
    // The first non-edge pair in lexicographic order is the diagonal (0, 2); it suffices.
    ASSERT_EQ(r.missing_edges.size(), 1u);
    EXPECT_EQ(r.missing_edges[0], std::make_pair(0, 2));
  }
}

TEST(RigidityTest, FourCycleWithOneDiagonalIsRigid) {
  const Graph g(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {1, 3}});
  for (const RigidityReport& r : {CheckDistanceRigidity(g, Square()), CheckBearingRigidity(g, Square())}) {
    EXPECT_EQ(r.rank, 5);
    EXPECT_TRUE(r.rigid());
  }
}

// A path of N vehicles has M = N - 1 rows in R_D (all independent: rank N - 1); for a generic
// (non-collinear) path R_B has rank N - 1 too (one per edge block). A path of 4 lacks 2 edges.
TEST(RigidityTest, PathRankIsItsEdgeCountAndTheCompletionNamesEnoughEdges) {
  const Graph g = Graph::Path(4);
  const TeamMatrix p = (TeamMatrix(4, 2) << 0.0, 0.0, 1.0, 0.3, 2.1, -0.2, 2.9, 0.8).finished();
  for (const RigidityReport& r : {CheckDistanceRigidity(g, p), CheckBearingRigidity(g, p)}) {
    EXPECT_EQ(r.rank, 3);
    EXPECT_EQ(r.required, 5);
    EXPECT_EQ(r.missing_edges.size(), 2u);
  }
}

// Property: R_D annihilates the planar isometries, R_B the translations and the scaling.
TEST(RigidityTest, KernelsHoldTheMotionsEachLawLeavesFree) {
  const Graph g = Graph::Complete(4);
  const TeamMatrix p = (TeamMatrix(4, 2) << 0.0, 0.0, 2.0, 0.5, 1.5, 2.0, -0.5, 1.0).finished();
  const Eigen::MatrixXd rd = DistanceRigidityMatrix(g, p);
  const Eigen::MatrixXd rb = BearingRigidityMatrix(g, p);
  Eigen::VectorXd north(8), rotation(8), scale(8);
  for (int i = 0; i < 4; ++i) {
    north.segment<2>(2 * i) << 1.0, 0.0;
    rotation.segment<2>(2 * i) << -p(i, 1), p(i, 0);
    scale.segment<2>(2 * i) = p.row(i).transpose();
  }
  EXPECT_LT((rd * north).norm(), 1e-12);
  EXPECT_LT((rd * rotation).norm(), 1e-12);
  EXPECT_GT((rd * scale).norm(), 1.0);  // a scaling changes lengths
  EXPECT_LT((rb * north).norm(), 1e-12);
  EXPECT_LT((rb * scale).norm(), 1e-12);
  EXPECT_GT((rb * rotation).norm(), 0.1);  // a rotation changes bearings
}

TEST(RigidityTest, CoincidentTargetsHaveNoBearing) {
  const TeamMatrix p = (TeamMatrix(2, 2) << 1.0, 1.0, 1.0, 1.0).finished();
  EXPECT_THROW(BearingRigidityMatrix(Graph::Path(2), p), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
