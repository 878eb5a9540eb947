#include "formsim/core/separation.hpp"

#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace formsim {
namespace {

ClosestPair BruteForce(const TeamMatrix& p) {
  ClosestPair best{std::numeric_limits<double>::infinity(), 0, 1};
  for (int i = 0; i < p.rows(); ++i)
    for (int j = i + 1; j < p.rows(); ++j) {
      const double d = (p.row(i) - p.row(j)).norm();
      if (d < best.distance_m) best = {d, i, j};
    }
  return best;
}

TEST(SeparationTest, MatchesAllPairsOnMovingRandomTeams) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::normal_distribution<double> step(0.0, 0.5);
  for (int n : {2, 3, 4, 5, 10, 200}) {  // unrolled 2 to 4, all pairs to 8, the sweep
    SeparationTracker tracker;
    TeamMatrix p(n, 2);
    for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng);
    for (int call = 0; call < 50; ++call) {
      const ClosestPair fast = tracker.Closest(p);
      const ClosestPair slow = BruteForce(p);
      ASSERT_DOUBLE_EQ(fast.distance_m, slow.distance_m) << "n = " << n << ", call " << call;
      ASSERT_LT(fast.first, fast.second);
      EXPECT_DOUBLE_EQ((p.row(fast.first) - p.row(fast.second)).norm(), fast.distance_m);
      for (int i = 0; i < n; ++i) p.row(i) += Eigen::RowVector2d(step(rng), step(rng));
    }
  }
}

// On a lattice many pairs are exactly as close as the closest: every path (all pairs for a small
// team, the sweep for a large one) must name the smallest (first, second) of them, and report
// every pair below the threshold, sorted, as all pairs do.
TEST(SeparationTest, TiesGoToTheSmallestPairOnBothPaths) {
  constexpr int kAll = SeparationTracker::kAllPairsUpTo;
  for (int n : {2, 3, 4, 5, kAll, kAll + 1, 30}) {
    TeamMatrix p(n, 2);
    // Vehicles on a 1 m lattice, numbered against the North order so that the sweep sees them in
    // another order than (first, second).
    for (int i = 0; i < n; ++i) p.row(i) << static_cast<double>((n - 1 - i) % 5), static_cast<double>((n - 1 - i) / 5);
    SeparationTracker tracker;
    std::vector<ClosestPair> close;
    const ClosestPair c = tracker.Sweep(p, 1.5, close);
    std::vector<ClosestPair> expected;
    ClosestPair best{std::numeric_limits<double>::infinity(), 0, 1};
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double d = (p.row(i) - p.row(j)).norm();
        if (d < best.distance_m) best = {d, i, j};
        if (d < 1.5) expected.push_back({d, i, j});
      }
    }
    EXPECT_EQ(c.distance_m, 1.0) << "n = " << n;
    EXPECT_EQ(c.first, best.first) << "n = " << n;
    EXPECT_EQ(c.second, best.second) << "n = " << n;
    ASSERT_EQ(close.size(), expected.size()) << "n = " << n;
    for (size_t k = 0; k < close.size(); ++k) {
      EXPECT_EQ(close[k].first, expected[k].first) << "n = " << n << ", pair " << k;
      EXPECT_EQ(close[k].second, expected[k].second) << "n = " << n << ", pair " << k;
      EXPECT_DOUBLE_EQ(close[k].distance_m, expected[k].distance_m) << "n = " << n;
    }
  }
}

TEST(SeparationTest, CoincidentVehiclesHaveZeroSeparation) {
  SeparationTracker tracker;
  TeamMatrix p(3, 2);
  p << 0, 0, 5, 5, 0, 0;
  const ClosestPair c = tracker.Closest(p);
  EXPECT_EQ(c.distance_m, 0.0);
  EXPECT_EQ(c.first, 0);
  EXPECT_EQ(c.second, 2);
}

}  // namespace
}  // namespace formsim
