#include "formsim/core/generators.hpp"

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

TEST(GeneratorsTest, GridFillsRowsOfCeilSqrtColumns) {
  // 10 vehicles: ceil(sqrt(10)) = 4 columns, rows of 4, 4 and 2.
  TeamMatrix expected(10, 2);
  expected << 0, 0, 0, 2, 0, 4, 0, 6,
              2, 0, 2, 2, 2, 4, 2, 6,
              4, 0, 4, 2;
  EXPECT_TRUE(MatricesNear(expected, GridPositions(10, 2.0), 0.0));
  // A perfect square fills its square.
  EXPECT_TRUE(MatricesNear(Vector2d(1.5, 1.5), Vector2d(GridPositions(9, 0.75).row(8).transpose()), 0.0));
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(1, 2), GridPositions(1, 5.0), 0.0));
  EXPECT_THROW(GridPositions(3, 0.0), std::invalid_argument);
  EXPECT_THROW(GridPositions(0, 1.0), std::invalid_argument);
}

// The draws are one mt19937_64 stream, North then East per vehicle: checked against the stream
// drawn here by hand, so a change of order (all North first, or East first) fails.
TEST(GeneratorsTest, RandomBoxDrawsNorthThenEastFromOneSeededStream) {
  const Vector2d lo(-5, 10), hi(5, 12);
  const TeamMatrix p = RandomBoxPositions(50, lo, hi, 7);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> north(-5, 5), east(10, 12);
  for (int i = 0; i < 50; ++i) {
    const double n = north(rng);
    EXPECT_EQ(p(i, 0), n) << "vehicle " << i + 1;
    EXPECT_EQ(p(i, 1), east(rng)) << "vehicle " << i + 1;
    EXPECT_TRUE((p.row(i).transpose().array() >= lo.array()).all() &&
                (p.row(i).transpose().array() < hi.array()).all());
  }
  EXPECT_TRUE(MatricesNear(p, RandomBoxPositions(50, lo, hi, 7), 0.0)) << "same seed, same team";
  EXPECT_GT((p - RandomBoxPositions(50, lo, hi, 8)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(RandomBoxPositions(3, hi, lo, 1), std::invalid_argument);
  EXPECT_THROW(RandomBoxPositions(3, lo, Vector2d(5, 10), 1), std::invalid_argument);  // flat box
}

TEST(GeneratorsTest, RandomUniformBiasesDrawBothAxesFromOneRange) {
  const int n = 4000;
  const TeamMatrix b = RandomUniformBiases(n, -0.1, 0.3, 2);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> dist(-0.1, 0.3);
  for (int i = 0; i < 5; ++i) {
    const double north = dist(rng);
    EXPECT_EQ(b(i, 0), north);
    EXPECT_EQ(b(i, 1), dist(rng));
  }
  EXPECT_GE(b.minCoeff(), -0.1);
  EXPECT_LT(b.maxCoeff(), 0.3);
  // Mean of n uniform draws on [a, b): (a + b) / 2 = 0.1 with standard error 0.4 / sqrt(12 n)
  // = 0.0018; 5 standard errors.
  EXPECT_NEAR(b.col(0).mean(), 0.1, 0.01);
  EXPECT_NEAR(b.col(1).mean(), 0.1, 0.01);
  EXPECT_THROW(RandomUniformBiases(3, 0.1, 0.1, 2), std::invalid_argument);
}

TEST(GeneratorsTest, ConstantBiasesRepeatTheValue) {
  const TeamMatrix b = ConstantBiases(3, Vector2d(0.1, -0.2));
  TeamMatrix expected(3, 2);
  expected << 0.1, -0.2, 0.1, -0.2, 0.1, -0.2;
  EXPECT_TRUE(MatricesNear(expected, b, 0.0));
  EXPECT_THROW(ConstantBiases(0, Vector2d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
