#include "formsim/core/consensus.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

void ConsensusParams::Validate() const {
  if (!std::isfinite(gain_per_s) || gain_per_s < 0.0) {
    throw std::invalid_argument("controller.gain must be a finite number >= 0, got " +
                                FormatNumber(gain_per_s));
  }
}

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

void ConsensusController::EdgeErrors(const TeamMatrix& positions_ne_m, TeamMatrix& e) const {
  e.resize(graph_.edge_count(), 2);
  const TeamMatrix& delta = formation_.displacements_ne_m();
  for (int j = 0; j < graph_.edge_count(); ++j) {
    const Edge& edge = graph_.edges()[static_cast<size_t>(j)];
    e.row(j) = positions_ne_m.row(edge.head) - positions_ne_m.row(edge.tail) - delta.row(j);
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
  u.setZero(graph_.vehicle_count(), 2);
  const double k = params_.gain_per_s;
  for (int j = 0; j < graph_.edge_count(); ++j) {
    const Edge& edge = graph_.edges()[static_cast<size_t>(j)];
    u.row(edge.head) -= k * edge_errors_ne_m.row(j);
    u.row(edge.tail) += k * edge_errors_ne_m.row(j);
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
