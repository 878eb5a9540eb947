// The safety filter's QP: min |v - v_nom|^2 s.t. a_k^T v <= b_k in 2-D, against an
// independently written brute force on thousands of random instances, feasible and infeasible,
// with and without the speed disc.
//
// Brute force: the optimum of a strictly convex QP in 2-D has at most two linearly independent
// active rows, so it is one of: v_nom, the foot of v_nom on one line, the vertex of two lines.
// Every candidate is tested for feasibility and the closest feasible one is the optimum; no
// feasible candidate means the set is empty. The relaxation s* = min_v max_k (n_k^T v - c_k) is an
// LP whose optimum is a vertex of three rows (n_k^T v - s = c_k, a 3 x 3 system) or, when all
// normals are parallel, a point of the midline of an antipodal pair; the brute force evaluates
// max_k (n_k^T v - c_k) at every such candidate and keeps the smallest (the solver instead uses
// the LP dual, so the two are independent).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "formsim/core/safety_filter.hpp"

namespace formsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Row {
  Vector2d n;  // unit
  double c;
};

std::vector<Row> Normalised(const std::vector<HalfPlane>& planes) {
  std::vector<Row> rows;
  for (const HalfPlane& p : planes) rows.push_back({p.a / p.a.norm(), p.b / p.a.norm()});
  return rows;
}

double MaxViolation(const std::vector<Row>& rows, const Vector2d& v, double shift = 0.0) {
  double worst = -kInf;
  for (const Row& r : rows) worst = std::max(worst, r.n.dot(v) - r.c - shift);
  return worst;
}

// Candidate points of the QP (see the file comment); with a disc also the radial projection and
// the circle-line intersections.
std::vector<Vector2d> Candidates(const Vector2d& v_nom, const std::vector<Row>& rows, double shift,
                                 double vmax) {
  std::vector<Vector2d> out{v_nom};
  for (const Row& r : rows) out.push_back(v_nom - (r.n.dot(v_nom) - r.c - shift) * r.n);
  for (size_t k = 0; k < rows.size(); ++k) {
    for (size_t l = k + 1; l < rows.size(); ++l) {
      Eigen::Matrix2d A;
      A << rows[k].n.transpose(), rows[l].n.transpose();
      if (std::abs(A.determinant()) < 1e-9) continue;
      out.push_back(A.inverse() * Vector2d(rows[k].c + shift, rows[l].c + shift));
    }
  }
  if (std::isfinite(vmax)) {
    if (v_nom.norm() > vmax) out.push_back(v_nom.normalized() * vmax);
    for (const Row& r : rows) {
      const double c = r.c + shift;
      if (std::abs(c) > vmax) continue;
      const Vector2d tangent(-r.n.y(), r.n.x());
      const double half = std::sqrt(vmax * vmax - c * c);
      out.push_back(c * r.n + half * tangent);
      out.push_back(c * r.n - half * tangent);
    }
  }
  return out;
}

struct BruteForce {
  bool feasible = false;
  Vector2d v = Vector2d::Zero();
};

BruteForce BruteProject(const Vector2d& v_nom, const std::vector<Row>& rows, double shift,
                        double vmax, double tol) {
  BruteForce best;
  double best_d = kInf;
  for (const Vector2d& q : Candidates(v_nom, rows, shift, vmax)) {
    if (MaxViolation(rows, q, shift) > tol) continue;
    if (std::isfinite(vmax) && q.norm() > vmax * (1.0 + 1e-12) + tol) continue;
    const double d = (q - v_nom).norm();
    if (d < best_d) {
      best_d = d;
      best.v = q;
      best.feasible = true;
    }
  }
  return best;
}

double BruteRelaxation(const std::vector<Row>& rows) {
  double best = kInf;
  auto consider = [&](const Vector2d& v) { best = std::min(best, MaxViolation(rows, v)); };
  for (size_t k = 0; k < rows.size(); ++k) {
    for (size_t l = k + 1; l < rows.size(); ++l) {
      if (rows[k].n.dot(rows[l].n) < -1.0 + 1e-12) consider(0.5 * (rows[k].c - rows[l].c) * rows[k].n);
      for (size_t q = l + 1; q < rows.size(); ++q) {
        Eigen::Matrix3d A;
        A << rows[k].n.x(), rows[k].n.y(), -1.0, rows[l].n.x(), rows[l].n.y(), -1.0,
            rows[q].n.x(), rows[q].n.y(), -1.0;
        if (std::abs(A.determinant()) < 1e-9) continue;
        const Eigen::Vector3d x = A.inverse() * Eigen::Vector3d(rows[k].c, rows[l].c, rows[q].c);
        consider(x.head<2>());
      }
    }
  }
  return best;
}

// KKT of the (relaxed) QP at v: v_nom - v = sum_{k active} lambda_k n_k with lambda >= 0, checked
// on the active rows alone (one row, or some pair of them).
bool Kkt(const Vector2d& v_nom, const Vector2d& v, const std::vector<Row>& rows, double shift,
         double tol) {
  const Vector2d g = v_nom - v;
  if (g.norm() <= tol) return true;
  std::vector<Row> active;
  for (const Row& r : rows) {
    if (std::abs(r.n.dot(v) - r.c - shift) <= 1e-7) active.push_back(r);
  }
  for (const Row& r : active) {
    const double lambda = g.dot(r.n);
    if (lambda >= -tol && (g - lambda * r.n).norm() <= tol) return true;
  }
  for (size_t k = 0; k < active.size(); ++k) {
    for (size_t l = k + 1; l < active.size(); ++l) {
      Eigen::Matrix2d N;
      N << active[k].n, active[l].n;
      if (std::abs(N.determinant()) < 1e-9) continue;
      const Vector2d lambda = N.inverse() * g;
      if (lambda.minCoeff() >= -tol) return true;
    }
  }
  return false;
}

// Random rows: m in [1, 10], normals at random angles, |a| spread over six decades (the solver
// normalises), c uniform in [c_low, 1] m/s: c_low = -1 makes about half of the instances with
// m >= 3 infeasible.
std::vector<HalfPlane> RandomPlanes(std::mt19937_64& rng, double c_low) {
  std::uniform_int_distribution<int> count(1, 10);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), decade(-3.0, 3.0), c(c_low, 1.0);
  std::vector<HalfPlane> planes(static_cast<size_t>(count(rng)));
  for (HalfPlane& p : planes) {
    const double theta = angle(rng);
    const double scale = std::pow(10.0, decade(rng));
    p.a = scale * Vector2d(std::cos(theta), std::sin(theta));
    p.b = scale * c(rng);
  }
  return planes;
}

TEST(HalfPlaneQpTest, MatchesBruteForceOnRandomInstances) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> nominal(-2.0, 2.0);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const std::vector<HalfPlane> planes = RandomPlanes(rng, trial % 2 == 0 ? -1.0 : -0.2);
    const std::vector<Row> rows = Normalised(planes);
    const Vector2d v_nom(nominal(rng), nominal(rng));
    const ProjectionResult got =
        ProjectOntoHalfPlanes(v_nom, planes.data(), static_cast<int>(planes.size()));
    ASSERT_TRUE(got.v.allFinite()) << "trial " << trial;
    // The brute force's feasibility test at 1e-7 (m/s): far above the solver's 1e-9 x scale
    // (scale <= 2 here) and far below the distances that separate candidates on random data.
    const BruteForce bf = BruteProject(v_nom, rows, 0.0, kInf, 1e-7);
    ASSERT_EQ(bf.feasible, got.feasible) << "trial " << trial;
    if (got.feasible) {
      ++feasible;
      EXPECT_EQ(got.relaxation, 0.0);
      // Observed differences are ~1e-15; 1e-9 leaves room for ill-conditioned vertices.
      EXPECT_LE(MaxViolation(rows, got.v), 2e-9) << "trial " << trial;
      EXPECT_NEAR((got.v - v_nom).norm(), (bf.v - v_nom).norm(), 1e-9) << "trial " << trial;
      EXPECT_LE((got.v - bf.v).norm(), 1e-6) << "trial " << trial;  // unique optimum
      EXPECT_TRUE(Kkt(v_nom, got.v, rows, 0.0, 1e-8)) << "trial " << trial;
      EXPECT_GE(got.active, (got.v - v_nom).norm() > 1e-9 ? 1 : 0);
    } else {
      ++infeasible;
      // The fallback equals its definition: s* from the primal brute force, v the projection
      // onto the set relaxed by s*.
      const double s = BruteRelaxation(rows);
      EXPECT_GT(got.relaxation, 0.0);
      EXPECT_NEAR(got.relaxation, s, 1e-9 * std::max(1.0, s)) << "trial " << trial;
      EXPECT_LE(MaxViolation(rows, got.v, got.relaxation), 1e-7) << "trial " << trial;
      // Optimal for the relaxed QP: feasible (above) and KKT, a complete certificate for a convex
      // QP. The relaxed set is often a single point or a thin sliver (three rows tight at s*), so
      // the brute force's own candidates there are ill-conditioned: the distances agree only to
      // ~1e-9 / sin(sliver angle); observed worst 1.7e-4 over these instances, bound 1e-3.
      EXPECT_TRUE(Kkt(v_nom, got.v, rows, got.relaxation, 1e-6)) << "trial " << trial;
      const BruteForce relaxed = BruteProject(v_nom, rows, s, kInf, 1e-7);
      ASSERT_TRUE(relaxed.feasible);
      EXPECT_NEAR((got.v - v_nom).norm(), (relaxed.v - v_nom).norm(), 1e-3) << "trial " << trial;
      EXPECT_GE(got.active, 1);
    }
  }
  // Both kinds were exercised, thousands each.
  EXPECT_GT(feasible, 2000);
  EXPECT_GT(infeasible, 1000);
}

TEST(HalfPlaneQpTest, DiscMatchesBruteForceOnRandomInstances) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> nominal(-2.0, 2.0), speed(0.2, 1.5);
  int disc_active = 0, disjoint = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::vector<HalfPlane> planes = RandomPlanes(rng, -0.4);
    const std::vector<Row> rows = Normalised(planes);
    const Vector2d v_nom(nominal(rng), nominal(rng));
    const double vmax = speed(rng);
    const ProjectionResult got = ProjectOntoHalfPlanesAndDisc(
        v_nom, planes.data(), static_cast<int>(planes.size()), vmax);
    ASSERT_TRUE(got.v.allFinite());
    EXPECT_LE(got.v.norm(), vmax * (1.0 + 1e-12)) << "trial " << trial;  // always kept
    const BruteForce bf = BruteProject(v_nom, rows, 0.0, vmax, 1e-7);
    const BruteForce polygon = BruteProject(v_nom, rows, 0.0, kInf, 1e-7);
    if (!polygon.feasible) {
      EXPECT_FALSE(got.feasible);
      continue;
    }
    ASSERT_EQ(bf.feasible, got.feasible) << "trial " << trial;
    if (got.feasible) {
      if (std::abs(got.v.norm() - vmax) < 1e-9) ++disc_active;
      EXPECT_LE(MaxViolation(rows, got.v), 2e-9) << "trial " << trial;
      EXPECT_NEAR((got.v - v_nom).norm(), (bf.v - v_nom).norm(), 1e-9) << "trial " << trial;
    } else {
      // Rows and disc disjoint: the polygon's projection scaled onto the circle.
      ++disjoint;
      EXPECT_LE((got.v - polygon.v * (vmax / polygon.v.norm())).norm(), 1e-9);
    }
  }
  EXPECT_GT(disc_active, 500);
  EXPECT_GT(disjoint, 50);
}

TEST(HalfPlaneQpTest, FeasibleNominalIsItself) {
  const std::vector<HalfPlane> planes{{Vector2d(1, 0), 1.0}, {Vector2d(0, -3), 3.0}};
  const Vector2d v_nom(0.5, -0.5);
  const ProjectionResult r = ProjectOntoHalfPlanes(v_nom, planes.data(), 2);
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.v, v_nom);
  EXPECT_EQ(r.active, 0);
}

TEST(HalfPlaneQpTest, FallbackOfAStripIsItsMidline) {
  // v_N <= -1 and -v_N <= -1: empty; s* = 1 (both relaxed to v_N = 0), v = (0, v_nom_E).
  const std::vector<HalfPlane> planes{{Vector2d(2, 0), -2.0}, {Vector2d(-1, 0), -1.0}};
  const ProjectionResult r = ProjectOntoHalfPlanes(Vector2d(3, 2), planes.data(), 2);
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.relaxation, 1.0, 1e-12);
  EXPECT_NEAR(r.v.x(), 0.0, 1e-8);
  EXPECT_NEAR(r.v.y(), 2.0, 1e-12);
  EXPECT_EQ(r.active, 2);
}

TEST(HalfPlaneQpTest, FallbackOfABoxedInVehicleIsTheCentre) {
  // Three rows at 120 degrees, each demanding 1 m/s away from the others' side: s* = 1, the
  // relaxed set is the single point 0.
  std::vector<HalfPlane> planes;
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * M_PI * k / 3.0;
    planes.push_back({Vector2d(std::cos(t), std::sin(t)), -1.0});
  }
  const ProjectionResult r = ProjectOntoHalfPlanes(Vector2d(5, -7), planes.data(), 3);
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.relaxation, 1.0, 1e-12);
  EXPECT_LE(r.v.norm(), 1e-7);  // the solver loosens the point by ~1e-9 x scale (scale = 7)
  EXPECT_EQ(r.active, 3);
}

TEST(HalfPlaneQpTest, DegenerateRowsAreHandled) {
  const Vector2d v_nom(1.0, 1.0);
  // a = 0 with b >= 0: holds for every v.
  {
    const std::vector<HalfPlane> planes{{Vector2d::Zero(), 0.0}, {Vector2d(1, 0), 0.0}};
    const ProjectionResult r = ProjectOntoHalfPlanes(v_nom, planes.data(), 2);
    EXPECT_TRUE(r.feasible);
    EXPECT_NEAR((r.v - Vector2d(0, 1)).norm(), 0.0, 1e-15);
  }
  // a = 0 with b < 0: empty, and ignored by the fallback (which then projects on the rest).
  {
    const std::vector<HalfPlane> planes{{Vector2d::Zero(), -1.0}, {Vector2d(1, 0), 0.0}};
    const ProjectionResult r = ProjectOntoHalfPlanes(v_nom, planes.data(), 2);
    EXPECT_FALSE(r.feasible);
    EXPECT_EQ(r.relaxation, 0.0);
    EXPECT_LE((r.v - Vector2d(0, 1)).norm(), 1e-8);
  }
  // No rows at all.
  EXPECT_EQ(ProjectOntoHalfPlanes(v_nom, nullptr, 0).v, v_nom);
  // Duplicated and exactly parallel rows.
  {
    const std::vector<HalfPlane> planes{
        {Vector2d(1, 0), 0.5}, {Vector2d(1, 0), 0.5}, {Vector2d(2, 0), 0.2}, {Vector2d(-1, 0), 1.0}};
    const ProjectionResult r = ProjectOntoHalfPlanes(v_nom, planes.data(), 4);
    EXPECT_TRUE(r.feasible);
    EXPECT_NEAR((r.v - Vector2d(0.1, 1.0)).norm(), 0.0, 1e-12);
  }
  // Huge and tiny magnitudes: finite and right.
  {
    const std::vector<HalfPlane> planes{{Vector2d(1e-200, 0), -1e-200}, {Vector2d(0, 1e200), 1e200}};
    const ProjectionResult r = ProjectOntoHalfPlanes(Vector2d(1e150, 1e150), planes.data(), 2);
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(r.v.allFinite());
    EXPECT_NEAR(r.v.x(), -1.0, 1e-12 * 1e150);
    EXPECT_NEAR(r.v.y(), 1.0, 1e-12 * 1e150);
    const std::vector<HalfPlane> boxed{{Vector2d(1e300, 0), -1e300}, {Vector2d(-1e300, 0), -1e300}};
    const ProjectionResult b = ProjectOntoHalfPlanes(Vector2d(3, -2), boxed.data(), 2);
    EXPECT_FALSE(b.feasible);
    EXPECT_TRUE(b.v.allFinite());
    EXPECT_NEAR(b.relaxation, 1.0, 1e-12);
  }
  // Nearly parallel lines meeting far away (the vertex is at v_E = 1e8).
  {
    const double eps = 1e-8;
    const std::vector<HalfPlane> planes{{Vector2d(1, eps), 0.0}, {Vector2d(-1, eps), 2.0}};
    const ProjectionResult r = ProjectOntoHalfPlanes(Vector2d(5, 0), planes.data(), 2);
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(r.v.allFinite());
    EXPECT_LE(planes[0].a.dot(r.v) - planes[0].b, 1e-9);
    EXPECT_LE(planes[1].a.dot(r.v) - planes[1].b, 1e-9);
  }
}

TEST(HalfPlaneQpTest, DiscAloneIsTheRadialProjection) {
  const ProjectionResult r = ProjectOntoHalfPlanesAndDisc(Vector2d(3, 4), nullptr, 0, 0.5);
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.v - Vector2d(0.3, 0.4)).norm(), 0.0, 1e-15);
  const ProjectionResult inside = ProjectOntoHalfPlanesAndDisc(Vector2d(0.1, 0.2), nullptr, 0, 0.5);
  EXPECT_EQ(inside.v, Vector2d(0.1, 0.2));
}

}  // namespace
}  // namespace formsim
