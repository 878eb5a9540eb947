#pragma once
/// @file
/// Displacement-based consensus controller, report eqs. 16, 18, 19 and 25.

#include "formsim/core/param_table.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/core/graph.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Parameters of the consensus law.
struct ConsensusParams {
  double gain_per_s = 0.015;  ///< k in u = -k B e (1/s), >= 0; the report's Table I value.

  /// @throws std::invalid_argument naming the parameter (as its scenario key) when out of range
  ///         (ConsensusParamTable()).
  void Validate() const;
};

/// The keys of the scenario's `controller:` block: each member's unit, range and doc.
const ParamTable<ConsensusParams>& ConsensusParamTable();

/// u = -k B (B^T p - delta), computed per axis (eq. 25) on the edge list in O(N + M).
/// Each vehicle uses its own row of u; since all vehicles share the same positions, computing the
/// whole team's command at once gives every vehicle exactly the row it would compute itself.
class ConsensusController {
 public:
  ConsensusController(Graph graph, Formation formation, ConsensusParams params);

  /// Edge errors e = B^T p - delta (eq. 16), M x 2.
  TeamMatrix EdgeErrors(const TeamMatrix& positions_ne_m) const;
  /// The same into @p edge_errors_ne_m (resized to M x 2; no allocation once it has that size),
  /// which must not be @p positions_ne_m.
  void EdgeErrors(const TeamMatrix& positions_ne_m, TeamMatrix& edge_errors_ne_m) const;

  /// Team command u = -k B e (eq. 18), N x 2 (m/s), from the edge errors of EdgeErrors().
  TeamMatrix CommandFromErrors(const TeamMatrix& edge_errors_ne_m) const;
  /// The same into @p command_ne_mps (resized to N x 2; no allocation once it has that size),
  /// which must not be @p edge_errors_ne_m.
  void CommandFromErrors(const TeamMatrix& edge_errors_ne_m, TeamMatrix& command_ne_mps) const;

  /// Team command when the two endpoints of an edge see different errors (the network model,
  /// core/network.hpp): u_head -= k e_head, u_tail += k e_tail, N x 2 (m/s). With both equal to
  /// EdgeErrors() this is CommandFromErrors() to the bit.
  TeamMatrix CommandFromEndpointErrors(const TeamMatrix& head_errors_ne_m,
                                       const TeamMatrix& tail_errors_ne_m) const;

  /// Team command from positions, N x 2 (m/s).
  TeamMatrix Command(const TeamMatrix& positions_ne_m) const {
    return CommandFromErrors(EdgeErrors(positions_ne_m));
  }

  /// Lyapunov value V = 0.5 |e|^2 (eq. 19), m^2.
  static double Lyapunov(const TeamMatrix& edge_errors_ne_m) {
    return 0.5 * edge_errors_ne_m.squaredNorm();
  }

  const Graph& graph() const { return graph_; }
  const Formation& formation() const { return formation_; }
  const ConsensusParams& params() const { return params_; }

 private:
  Graph graph_;
  Formation formation_;
  ConsensusParams params_;
};

}  // namespace formsim
