#include "formsim/core/formation.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>

namespace formsim {

Formation::Formation(const Graph& graph, TeamMatrix displacements_ne_m)
    : displacements_ne_m_(std::move(displacements_ne_m)) {
  if (displacements_ne_m_.rows() != graph.edge_count()) {
    throw std::invalid_argument("formation has " + std::to_string(displacements_ne_m_.rows()) +
                                " displacements but the graph has " +
                                std::to_string(graph.edge_count()) + " edges");
  }
  if (!displacements_ne_m_.allFinite()) {
    throw std::invalid_argument("formation displacements must be finite");
  }
  // Place vehicles along a breadth-first spanning forest, then check every edge against the
  // placement: an edge off the tree closes a cycle, and its mismatch is that cycle's sum.
  const int n = graph.vehicle_count();
  reference_positions_ne_m_ = TeamMatrix::Zero(n, 2);
  std::vector<bool> placed(static_cast<size_t>(n), false);
  for (int root = 0; root < n; ++root) {
    if (placed[static_cast<size_t>(root)]) continue;
    placed[static_cast<size_t>(root)] = true;
    std::queue<int> frontier;
    frontier.push(root);
    while (!frontier.empty()) {
      const int v = frontier.front();
      frontier.pop();
      for (const auto& [w, j] : graph.adjacency()[static_cast<size_t>(v)]) {
        if (placed[static_cast<size_t>(w)]) continue;
        const Edge& e = graph.edges()[static_cast<size_t>(j)];
        const double sign = (e.head == w) ? 1.0 : -1.0;  // w = v + delta if w is the head
        reference_positions_ne_m_.row(w) =
            reference_positions_ne_m_.row(v) + sign * displacements_ne_m_.row(j);
        placed[static_cast<size_t>(w)] = true;
        frontier.push(w);
      }
    }
  }
  for (int j = 0; j < graph.edge_count(); ++j) {
    const Edge& e = graph.edges()[static_cast<size_t>(j)];
    const Vector2d implied =
        (reference_positions_ne_m_.row(e.head) - reference_positions_ne_m_.row(e.tail)).transpose();
    const double mismatch = (implied - displacements_ne_m_.row(j).transpose()).norm();
    if (mismatch > kCycleTolerance_m) {
      throw std::invalid_argument(
          "formation is inconsistent: the cycle closed by edge " + std::to_string(j + 1) + " (" +
          std::to_string(e.tail + 1) + "->" + std::to_string(e.head + 1) + ") misses by " +
          FormatNumber(mismatch) + " m (displacements around a cycle must sum to zero)");
    }
  }
}

Formation Formation::FromPositions(const Graph& graph, const TeamMatrix& positions_ne_m) {
  if (positions_ne_m.rows() != graph.vehicle_count()) {
    throw std::invalid_argument("formation has " + std::to_string(positions_ne_m.rows()) +
                                " positions but the team has " +
                                std::to_string(graph.vehicle_count()) + " vehicles");
  }
  TeamMatrix delta(graph.edge_count(), 2);
  for (int j = 0; j < graph.edge_count(); ++j) {
    const Edge& e = graph.edges()[static_cast<size_t>(j)];
    delta.row(j) = positions_ne_m.row(e.head) - positions_ne_m.row(e.tail);
  }
  return Formation(graph, std::move(delta));
}

Formation Formation::RegularPolygon(const Graph& graph, double side_m, double rotation_deg) {
  return FromPositions(graph, RegularPolygonPositions(graph.vehicle_count(), side_m, rotation_deg));
}

TeamMatrix RegularPolygonPositions(int n, double side_m, double rotation_deg) {
  if (n < 1) throw std::invalid_argument("a polygon needs at least one vertex, got " + std::to_string(n));
  if (!(side_m > 0.0)) {
    throw std::invalid_argument("a polygon's side must be > 0 m, got " + FormatNumber(side_m));
  }
  TeamMatrix positions(n, 2);
  const double radius = n >= 2 ? side_m / (2.0 * std::sin(M_PI / n)) : 0.0;
  for (int i = 0; i < n; ++i) {
    const double bearing = (rotation_deg + 360.0 * i / n) * M_PI / 180.0;
    positions.row(i) << radius * std::cos(bearing), radius * std::sin(bearing);
  }
  return positions;
}

}  // namespace formsim
