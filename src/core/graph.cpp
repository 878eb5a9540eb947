#include "formsim/core/graph.hpp"

#include <algorithm>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>

namespace formsim {

Graph::Graph(int vehicle_count, std::vector<Edge> edges)
    : vehicle_count_(vehicle_count), edges_(std::move(edges)) {
  if (vehicle_count_ < 1) {
    throw std::invalid_argument("a graph needs at least one vehicle, got " +
                                std::to_string(vehicle_count_));
  }
  adjacency_.resize(static_cast<size_t>(vehicle_count_));
  std::set<std::pair<int, int>> seen;
  for (size_t j = 0; j < edges_.size(); ++j) {
    const Edge& e = edges_[j];
    const std::string name = "edge " + std::to_string(j + 1);
    if (e.tail < 0 || e.tail >= vehicle_count_ || e.head < 0 || e.head >= vehicle_count_) {
      throw std::invalid_argument(name + " names a vehicle outside 1.." +
                                  std::to_string(vehicle_count_));
    }
    if (e.tail == e.head) {
      throw std::invalid_argument(name + " is a self-loop on vehicle " + std::to_string(e.tail + 1));
    }
    const auto key = std::minmax(e.tail, e.head);
    if (!seen.insert(key).second) {
      throw std::invalid_argument(name + " duplicates an earlier edge between vehicles " +
                                  std::to_string(key.first + 1) + " and " +
                                  std::to_string(key.second + 1));
    }
    adjacency_[static_cast<size_t>(e.tail)].emplace_back(e.head, static_cast<int>(j));
    adjacency_[static_cast<size_t>(e.head)].emplace_back(e.tail, static_cast<int>(j));
  }
}

Eigen::MatrixXd Graph::IncidenceMatrix() const {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(vehicle_count_, edge_count());
  for (int j = 0; j < edge_count(); ++j) {
    B(edges_[static_cast<size_t>(j)].tail, j) = -1.0;
    B(edges_[static_cast<size_t>(j)].head, j) = 1.0;
  }
  return B;
}

Eigen::MatrixXd Graph::Laplacian() const {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(vehicle_count_, vehicle_count_);
  for (const Edge& e : edges_) {
    L(e.tail, e.tail) += 1.0;
    L(e.head, e.head) += 1.0;
    L(e.tail, e.head) -= 1.0;
    L(e.head, e.tail) -= 1.0;
  }
  return L;
}

std::vector<int> Graph::SpanningTreeEdges() const {
  std::vector<int> tree;
  std::vector<bool> visited(static_cast<size_t>(vehicle_count_), false);
  for (int root = 0; root < vehicle_count_; ++root) {
    if (visited[static_cast<size_t>(root)]) continue;
    std::queue<int> frontier;
    frontier.push(root);
    visited[static_cast<size_t>(root)] = true;
    while (!frontier.empty()) {
      const int v = frontier.front();
      frontier.pop();
      for (const auto& [w, j] : adjacency_[static_cast<size_t>(v)]) {
        if (!visited[static_cast<size_t>(w)]) {
          visited[static_cast<size_t>(w)] = true;
          tree.push_back(j);
          frontier.push(w);
        }
      }
    }
  }
  return tree;
}

bool Graph::IsConnected() const {
  return static_cast<int>(SpanningTreeEdges().size()) == vehicle_count_ - 1;
}

double Graph::AlgebraicConnectivity() const {
  if (vehicle_count_ < 2) return 0.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(Laplacian(), Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(1);  // ascending order; eigenvalue 0 belongs to the all-ones vector
}

Graph Graph::Path(int n) {
  std::vector<Edge> e;
  for (int i = 0; i + 1 < n; ++i) e.push_back({i, i + 1});
  return Graph(n, std::move(e));
}

Graph Graph::Cycle(int n) {
  std::vector<Edge> e;
  for (int i = 0; i + 1 < n; ++i) e.push_back({i, i + 1});
  if (n >= 3) e.push_back({n - 1, 0});
  return Graph(n, std::move(e));
}

Graph Graph::Complete(int n) {
  std::vector<Edge> e;
  if (n > 1) e.reserve(static_cast<size_t>(n) * static_cast<size_t>(n - 1) / 2);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) e.push_back({i, j});
  }
  return Graph(n, std::move(e));
}

Graph Graph::Star(int n, int center) {
  if (center < 0 || center >= n) {
    throw std::invalid_argument("a star's center must be a vehicle 1.." + std::to_string(n) +
                                ", got " + std::to_string(center + 1));
  }
  std::vector<Edge> e;
  for (int i = 0; i < n; ++i) {
    if (i != center) e.push_back({center, i});
  }
  return Graph(n, std::move(e));
}

}  // namespace formsim
