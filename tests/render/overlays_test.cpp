// The trail simplification that keeps the 3-D overlays to few draw calls.
#include "formsim/render/overlays.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace formsim {
namespace {

double DistanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line) {
  double best = (p - line.front()).norm();
  for (size_t k = 1; k < line.size(); ++k) {
    const Eigen::Vector3d ab = line[k] - line[k - 1];
    const double u = std::clamp((p - line[k - 1]).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
    best = std::min(best, (line[k - 1] + u * ab - p).norm());
  }
  return best;
}

// A trail drawn with a tolerance: straight runs merge (each run at most 15% of the window long),
// a corner stays, and every recorded point lies within the tolerance of what is drawn.
TEST(TrailTest, StraightRunsMergeCornersStayAndNoPointStraysBeyondTheTolerance) {
  Trail trail(100.0, 120);
  std::vector<Eigen::Vector3d> recorded;
  for (int k = 0; k <= 3000; ++k) {  // 100 s at 30 frames a second
    const double t = k / 30.0;
    // East at 0.05 m/s for 50 s, then North, with a slow wobble in the second half.
    const Eigen::Vector3d p = t <= 50.0 ? Eigen::Vector3d(0.05 * t, 0.0, 4.0)
                                        : Eigen::Vector3d(2.5 + 0.01 * std::sin(t), 0.05 * (t - 50.0), 4.0);
    trail.Add(t, p);
    recorded.push_back(p);
  }
  const double tol = 0.002;
  const std::vector<Eigen::Vector3d> all = trail.DrawnPoints(0.0);
  const std::vector<Eigen::Vector3d> drawn = trail.DrawnPoints(tol);
  ASSERT_EQ(all.size(), trail.size());
  EXPECT_LT(drawn.size(), all.size() / 2) << "straight runs should merge";
  EXPECT_GE(drawn.size(), 1u + 100u / 15u) << "no line may span more than 15 s";
  EXPECT_EQ(drawn.front(), all.front());
  EXPECT_EQ(drawn.back(), all.back());
  // The corner at (2.5, 0) is a drawn point.
  double corner = 1e9;
  for (const Eigen::Vector3d& p : drawn) corner = std::min(corner, (p - Eigen::Vector3d(2.5, 0, 4)).norm());
  EXPECT_LT(corner, 0.05);
  for (const Eigen::Vector3d& p : all) EXPECT_LE(DistanceToPolyline(p, drawn), tol + 1e-12);
}

}  // namespace
}  // namespace formsim
