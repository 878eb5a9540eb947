#include "formsim/core/formation_laws.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

const char* ToString(FormationLawKind kind) {
  switch (kind) {
    case FormationLawKind::kDisplacement: return "displacement";
    case FormationLawKind::kDistance: return "distance";
    case FormationLawKind::kBearing: return "bearing";
  }
  return "unknown";
}

std::optional<FormationLawKind> ParseFormationLaw(const std::string& name) {
  if (name == "displacement") return FormationLawKind::kDisplacement;
  if (name == "distance") return FormationLawKind::kDistance;
  if (name == "bearing") return FormationLawKind::kBearing;
  return std::nullopt;
}

std::vector<double> TargetDistances(const TeamMatrix& displacements_ne_m) {
  std::vector<double> d(static_cast<size_t>(displacements_ne_m.rows()));
  for (Eigen::Index e = 0; e < displacements_ne_m.rows(); ++e) {
    d[static_cast<size_t>(e)] = displacements_ne_m.row(e).norm();
  }
  return d;
}

void DistanceLawCommand(const Graph& graph, const std::vector<double>& target_distances_m,
                        const TeamMatrix& z_head_ne_m, const TeamMatrix& z_tail_ne_m,
                        double gain, TeamMatrix& u) {
  u.setZero(graph.vehicle_count(), 2);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const Edge& edge = graph.edges()[static_cast<size_t>(e)];
    const double d2 = target_distances_m[static_cast<size_t>(e)] * target_distances_m[static_cast<size_t>(e)];
    // Head: p_head - p_tail = z; tail: p_tail - p_head = -z.
    const Vector2d zh = z_head_ne_m.row(e).transpose();
    const Vector2d zt = z_tail_ne_m.row(e).transpose();
    u.row(edge.head) -= gain * (zh.squaredNorm() - d2) * zh.transpose();
    u.row(edge.tail) += gain * (zt.squaredNorm() - d2) * zt.transpose();
  }
}

namespace {
// P(g) g* for the unit bearing g of z; zero when z has no direction.
Vector2d ProjectedTarget(const Vector2d& z, const Vector2d& g_target) {
  const double length = z.norm();
  if (!(length > 0.0)) return Vector2d::Zero();
  const Vector2d g = z / length;
  return g_target - g * g.dot(g_target);
}
}  // namespace

void BearingLawCommand(const Graph& graph, const TeamMatrix& displacements_ne_m,
                       const TeamMatrix& z_head_ne_m, const TeamMatrix& z_tail_ne_m, double gain,
                       TeamMatrix& u) {
  u.setZero(graph.vehicle_count(), 2);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const Edge& edge = graph.edges()[static_cast<size_t>(e)];
    const Vector2d delta = displacements_ne_m.row(e).transpose();
    const Vector2d g_target = delta / delta.norm();
    // The tail a sees g_ab = z / |z| and g*_ab = g*: u_a -= k P(g_ab) g*_ab. The head b sees
    // g_ba = -g_ab, g*_ba = -g*, and P(-g) = P(g): u_b -= k P(g) (-g*).
    u.row(edge.tail) -= gain * ProjectedTarget(z_tail_ne_m.row(e).transpose(), g_target).transpose();
    u.row(edge.head) += gain * ProjectedTarget(z_head_ne_m.row(e).transpose(), g_target).transpose();
  }
}

TeamMatrix RelativeVectors(const Graph& graph, const TeamMatrix& positions_ne_m) {
  TeamMatrix z(graph.edge_count(), 2);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const Edge& edge = graph.edges()[static_cast<size_t>(e)];
    z.row(e) = positions_ne_m.row(edge.head) - positions_ne_m.row(edge.tail);
  }
  return z;
}

void ComputeLawErrors(const Graph& graph, const TeamMatrix& displacements_ne_m,
                      const TeamMatrix& positions_ne_m, LawErrors& errors) {
  const size_t m = static_cast<size_t>(graph.edge_count());
  errors.displacement_m.resize(m);
  errors.distance_m.resize(m);
  errors.bearing_rad.resize(m);
  for (size_t e = 0; e < m; ++e) {
    const Edge& edge = graph.edges()[e];
    const Eigen::Index row = static_cast<Eigen::Index>(e);
    const Vector2d z = (positions_ne_m.row(edge.head) - positions_ne_m.row(edge.tail)).transpose();
    const Vector2d delta = displacements_ne_m.row(row).transpose();
    errors.displacement_m[e] = (z - delta).norm();
    errors.distance_m[e] = std::abs(z.norm() - delta.norm());
    const double cross = z(0) * delta(1) - z(1) * delta(0);
    errors.bearing_rad[e] = z.norm() > 0.0 ? std::atan2(std::abs(cross), z.dot(delta)) : M_PI / 2;
  }
}

double ShapeErrorM(const TeamMatrix& p, const TeamMatrix& target) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < p.rows(); ++j) {
      worst = std::max(worst, std::abs((p.row(i) - p.row(j)).norm() -
                                       (target.row(i) - target.row(j)).norm()));
    }
  }
  return worst;
}

}  // namespace formsim
