#pragma once
/// @file
/// Undirected team graph with oriented edges (report section II.B, eqs. 14-15).

#include <vector>

#include <Eigen/Dense>

namespace formsim {

/// An edge between two vehicles, 0-based indices. Its orientation (tail -> head) fixes the sign of
/// its column in the incidence matrix and of its desired displacement (head minus tail).
struct Edge {
  int tail = 0;
  int head = 0;
};

/// The communication/sensing graph of a team: N vertices (vehicles) and M oriented edges.
/// Immutable after construction.
class Graph {
 public:
  /// @throws std::invalid_argument if vehicle_count < 1, an edge names a vertex outside [0, N),
  ///         an edge is a self-loop, or the same pair appears twice (in either orientation).
  Graph(int vehicle_count, std::vector<Edge> edges);

  /// The graph families a scenario can name (graph.type). Edges are listed in the order below,
  /// each oriented from the lower to the higher index except the closing and star edges.
  /// @throws std::invalid_argument if n < 1 (and, for Star, if center is outside [0, n)).
  /// Path: edges (i, i+1) for i = 0..n-2; lambda_2 = 2 - 2 cos(pi / n).
  static Graph Path(int n);
  /// Cycle: the path plus the closing edge (n-1, 0) when n >= 3 (with fewer vertices it would
  /// duplicate an edge, so the cycle is the path); lambda_2 = 2 - 2 cos(2 pi / n).
  static Graph Cycle(int n);
  /// Complete: (i, j) for every i < j, row by row; n (n-1) / 2 edges, lambda_2 = n.
  static Graph Complete(int n);
  /// Star: (center, i) for every i != center, in increasing i; lambda_2 = 1 for n >= 3.
  static Graph Star(int n, int center);

  int vehicle_count() const { return vehicle_count_; }
  int edge_count() const { return static_cast<int>(edges_.size()); }
  const std::vector<Edge>& edges() const { return edges_; }

  /// Incidence matrix B (N x M), eq. 15: column j has -1 at edge j's tail and +1 at its head.
  /// Dense; meant for tests and small teams (the controller works on the edge list).
  Eigen::MatrixXd IncidenceMatrix() const;

  /// Graph Laplacian L = B B^T (N x N), dense.
  Eigen::MatrixXd Laplacian() const;

  /// True when every vertex can be reached from vertex 0 (breadth-first search, O(N + M)).
  bool IsConnected() const;

  /// Second-smallest eigenvalue of L (Fiedler value); > 0 exactly when the graph is connected.
  /// Dense eigen-decomposition, O(N^3): only for teams of modest size.
  double AlgebraicConnectivity() const;

  /// Indices of the edges of a breadth-first spanning forest (the rest close cycles).
  std::vector<int> SpanningTreeEdges() const;

  /// Adjacency as lists of (neighbour, edge index) pairs, one list per vertex.
  const std::vector<std::vector<std::pair<int, int>>>& adjacency() const { return adjacency_; }

 private:
  int vehicle_count_;
  std::vector<Edge> edges_;
  std::vector<std::vector<std::pair<int, int>>> adjacency_;
};

}  // namespace formsim
