#include "formsim/core/consensus.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

const ParamTable<ConsensusParams>& ConsensusParamTable() {
  using C = ConsensusParams;
  // clang-format off
  static const ParamTable<C> table = {
    // 100 1/s: a time constant of 10 ms, the scenario's smallest sensible step.
    {"gain", &C::gain_per_s, "1/s", ParamRange::Closed(0.0, 100.0), "k in u = -k B (B^T p - delta) (report Table I: 0.015)"},
  };
  // clang-format on
  return table;
}

void ConsensusParams::Validate() const { ThrowIfInvalidParam(ConsensusParamTable(), *this, "controller"); }

ConsensusController::ConsensusController(Graph graph, Formation formation, ConsensusParams params)
    : graph_(std::move(graph)), formation_(std::move(formation)), params_(params) {
  params_.Validate();
  if (formation_.displacements_ne_m().rows() != graph_.edge_count()) {
    throw std::invalid_argument("formation and graph disagree on the edge count");
  }
}

TeamMatrix ConsensusController::EdgeErrors(const TeamMatrix& positions_ne_m) const {
  TeamMatrix e;
  EdgeErrors(positions_ne_m, e);
  return e;
}

// The two loops below work on the column-major N x 2 storage directly (North column, then East):
// the same operations, in the same order, as the row expressions they replace, without the cost
// of a dynamic-size Eigen expression per edge, which dominated for a small team.
void ConsensusController::EdgeErrors(const TeamMatrix& positions_ne_m, TeamMatrix& e) const {
  const Eigen::Index m = graph_.edge_count();
  const Eigen::Index n = positions_ne_m.rows();
  if (e.rows() != m) e.resize(m, 2);
  const double* p = positions_ne_m.data();
  const double* delta = formation_.displacements_ne_m().data();
  double* out = e.data();
  const std::vector<Edge>& edges = graph_.edges();
  for (Eigen::Index j = 0; j < m; ++j) {
    const Edge& edge = edges[static_cast<size_t>(j)];
    out[j] = p[edge.head] - p[edge.tail] - delta[j];                  // e = p_head - p_tail - delta
    out[j + m] = p[edge.head + n] - p[edge.tail + n] - delta[j + m];
  }
}

TeamMatrix ConsensusController::CommandFromErrors(const TeamMatrix& edge_errors_ne_m) const {
  TeamMatrix u;
  CommandFromErrors(edge_errors_ne_m, u);
  return u;
}

void ConsensusController::CommandFromErrors(const TeamMatrix& edge_errors_ne_m,
                                            TeamMatrix& u) const {
  // (B e)_i = sum over edges of +e_j at the head, -e_j at the tail; u = -k B e.
  const Eigen::Index n = graph_.vehicle_count();
  const Eigen::Index m = graph_.edge_count();
  if (u.rows() != n) u.resize(n, 2);
  const double k = params_.gain_per_s;
  const double* e = edge_errors_ne_m.data();
  double* out = u.data();
  for (Eigen::Index c = 0; c < 2 * n; ++c) out[c] = 0.0;
  const std::vector<Edge>& edges = graph_.edges();
  for (Eigen::Index j = 0; j < m; ++j) {
    const Edge& edge = edges[static_cast<size_t>(j)];
    out[edge.head] -= k * e[j];
    out[edge.head + n] -= k * e[j + m];
    out[edge.tail] += k * e[j];
    out[edge.tail + n] += k * e[j + m];
  }
}

TeamMatrix ConsensusController::CommandFromEndpointErrors(const TeamMatrix& head_errors_ne_m,
                                                          const TeamMatrix& tail_errors_ne_m) const {
  TeamMatrix u = TeamMatrix::Zero(graph_.vehicle_count(), 2);
  const double k = params_.gain_per_s;
  for (int j = 0; j < graph_.edge_count(); ++j) {
    const Edge& edge = graph_.edges()[static_cast<size_t>(j)];
    u.row(edge.head) -= k * head_errors_ne_m.row(j);
    u.row(edge.tail) += k * tail_errors_ne_m.row(j);
  }
  return u;
}

}  // namespace formsim
