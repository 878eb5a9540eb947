#include "formsim/core/rigidity.hpp"

#include <stdexcept>
#include <string>

namespace formsim {

namespace {

void CheckSize(const Graph& graph, const TeamMatrix& positions_ne_m) {
  if (positions_ne_m.rows() != graph.vehicle_count()) {
    throw std::invalid_argument("rigidity: " + std::to_string(positions_ne_m.rows()) +
                                " positions for " + std::to_string(graph.vehicle_count()) +
                                " vehicles");
  }
}

int RequiredRank(int n) { return n >= 2 ? 2 * n - 3 : 0; }

using MatrixBuilder = Eigen::MatrixXd (*)(const Graph&, const TeamMatrix&);

// The greedy completion: every non-edge pair, in lexicographic order, kept when it raises the
// rank, until the rank is the required one.
RigidityReport Check(const Graph& graph, const TeamMatrix& positions_ne_m, MatrixBuilder build) {
  RigidityReport report;
  report.required = RequiredRank(graph.vehicle_count());
  report.rank = NumericalRank(build(graph, positions_ne_m));
  const int n = graph.vehicle_count();
  if (report.rigid() || n > kMaxCompletionVehicles) return report;
  std::vector<Edge> edges = graph.edges();
  std::vector<std::vector<char>> is_edge(static_cast<size_t>(n), std::vector<char>(static_cast<size_t>(n), 0));
  for (const Edge& e : edges) {
    is_edge[static_cast<size_t>(e.tail)][static_cast<size_t>(e.head)] = 1;
    is_edge[static_cast<size_t>(e.head)][static_cast<size_t>(e.tail)] = 1;
  }
  int rank = report.rank;
  for (int i = 0; i < n && rank < report.required; ++i) {
    for (int j = i + 1; j < n && rank < report.required; ++j) {
      if (is_edge[static_cast<size_t>(i)][static_cast<size_t>(j)]) continue;
      std::vector<Edge> trial = edges;
      trial.push_back(Edge{i, j});
      const int r = NumericalRank(build(Graph(n, trial), positions_ne_m));
      if (r > rank) {
        rank = r;
        edges = std::move(trial);
        report.missing_edges.emplace_back(i, j);
      }
    }
  }
  return report;
}

}  // namespace

int NumericalRank(const Eigen::MatrixXd& matrix) {
  if (matrix.size() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s(i) > 1e-9 * s(0)) ++rank;
  }
  return rank;
}

Eigen::MatrixXd DistanceRigidityMatrix(const Graph& graph, const TeamMatrix& positions_ne_m) {
  CheckSize(graph, positions_ne_m);
  const int m = graph.edge_count();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m, 2 * graph.vehicle_count());
  for (int e = 0; e < m; ++e) {
    const Edge& edge = graph.edges()[static_cast<size_t>(e)];
    const Vector2d z = (positions_ne_m.row(edge.head) - positions_ne_m.row(edge.tail)).transpose();
    r.block<1, 2>(e, 2 * edge.head) = z.transpose();
    r.block<1, 2>(e, 2 * edge.tail) = -z.transpose();
  }
  return r;
}

Eigen::MatrixXd BearingRigidityMatrix(const Graph& graph, const TeamMatrix& positions_ne_m) {
  CheckSize(graph, positions_ne_m);
  const int m = graph.edge_count();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(2 * m, 2 * graph.vehicle_count());
  for (int e = 0; e < m; ++e) {
    const Edge& edge = graph.edges()[static_cast<size_t>(e)];
    const Vector2d z = (positions_ne_m.row(edge.head) - positions_ne_m.row(edge.tail)).transpose();
    const double length = z.norm();
    if (!(length > 0.0)) {
      throw std::invalid_argument("rigidity: vehicles " + std::to_string(edge.tail + 1) + " and " +
                                  std::to_string(edge.head + 1) +
                                  " share a target position; their bearing is undefined");
    }
    const Vector2d g = z / length;
    const Eigen::Matrix2d block = (Eigen::Matrix2d::Identity() - g * g.transpose()) / length;
    r.block<2, 2>(2 * e, 2 * edge.head) = block;
    r.block<2, 2>(2 * e, 2 * edge.tail) = -block;
  }
  return r;
}

RigidityReport CheckDistanceRigidity(const Graph& graph, const TeamMatrix& positions_ne_m) {
  return Check(graph, positions_ne_m, &DistanceRigidityMatrix);
}

RigidityReport CheckBearingRigidity(const Graph& graph, const TeamMatrix& positions_ne_m) {
  return Check(graph, positions_ne_m, &BearingRigidityMatrix);
}

}  // namespace formsim
