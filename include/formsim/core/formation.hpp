#pragma once
/// @file
/// Desired formation as one displacement per edge (report eq. 16, 26).

#include "formsim/core/graph.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Desired displacements delta_j = p*_head - p*_tail, one North/East row per edge of a graph.
/// A formation is realisable only if there are positions p* with B^T p* = delta, that is if the
/// displacements around every cycle of the graph sum to zero; the constructor checks it.
class Formation {
 public:
  /// Displacements around a cycle may miss zero by at most this much (m) before the formation
  /// counts as inconsistent; it admits displacements typed with the report's 3 decimals.
  static constexpr double kCycleTolerance_m = 1e-3;

  /// @param displacements_ne_m M x 2, row j for edge j of @p graph.
  /// @throws std::invalid_argument if the row count differs from the edge count, a value is not
  ///         finite, or a cycle does not close (the message names the edge that closes it).
  Formation(const Graph& graph, TeamMatrix displacements_ne_m);

  /// Formation whose displacements are read off target positions (N x 2): delta_j = p_head - p_tail.
  static Formation FromPositions(const Graph& graph, const TeamMatrix& positions_ne_m);

  /// The formation of RegularPolygonPositions(graph.vehicle_count(), side_m, rotation_deg).
  static Formation RegularPolygon(const Graph& graph, double side_m, double rotation_deg = 0.0);

  const TeamMatrix& displacements_ne_m() const { return displacements_ne_m_; }

  /// One solution p* of B^T p* = delta, with vehicle 1 at the origin (N x 2).
  const TeamMatrix& reference_positions_ne_m() const { return reference_positions_ne_m_; }

 private:
  TeamMatrix displacements_ne_m_;
  TeamMatrix reference_positions_ne_m_;
};

/// Vertices of a regular N-gon with sides @p side_m (m), centred on the origin: vertex i at
/// bearing rotation_deg + 360 i / N (clockwise from North, degrees) on the circumcircle of radius
/// side / (2 sin(pi / N)). N x 2 (North, East); a single vertex sits at the origin.
/// @throws std::invalid_argument if n < 1 or side_m is not > 0.
TeamMatrix RegularPolygonPositions(int n, double side_m, double rotation_deg = 0.0);

}  // namespace formsim
