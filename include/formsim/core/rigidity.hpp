#pragma once
/// @file
/// Infinitesimal distance and bearing rigidity of a planar framework (graph + positions).
///
/// Distance rigidity (Asimow and Roth 1978; Krick, Broucke and Francis, IJC 2009): the rigidity
/// matrix R_D (M x 2N) has, in row e for the edge (tail a, head b) with z_e = p_b - p_a, the block
/// z_e^T in the columns of b and -z_e^T in those of a (one half of the gradient of |z_e|^2). Its
/// kernel holds at least the planar isometries (two translations, one rotation), so the framework
/// is infinitesimally rigid exactly when rank R_D = 2N - 3 (N >= 2).
///
/// Bearing rigidity (Zhao and Zelazo, IEEE TAC 2016): R_B (2M x 2N) has, in rows 2e..2e+1,
/// P(g_e) / |z_e| in the columns of b and -P(g_e) / |z_e| in those of a, with g_e = z_e / |z_e|
/// and P(x) = I - x x^T. Its kernel holds at least the two translations and the scaling, so the
/// framework is infinitesimally bearing rigid exactly when rank R_B = 2N - 3 (N >= 2).
///
/// Pure: Eigen and the standard library only.

#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "formsim/core/graph.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Teams above this size get no missing edges named (the greedy completion tries every pair, an
/// SVD each).
constexpr int kMaxCompletionVehicles = 30;

/// What a rigidity check found.
struct RigidityReport {
  int rank = 0;       ///< numerical rank of the rigidity matrix
  int required = 0;   ///< 2N - 3 (N >= 2), 0 for a single vehicle
  /// Vehicle pairs (0-based, i < j) that are not edges and that, added in this order, bring the
  /// rank to `required` (chosen greedily in lexicographic pair order); empty when rigid or above
  /// kMaxCompletionVehicles.
  std::vector<std::pair<int, int>> missing_edges;
  bool rigid() const { return rank >= required; }
};

/// R_D at @p positions_ne_m (N x 2, m), M x 2N. @throws std::invalid_argument on a size mismatch.
Eigen::MatrixXd DistanceRigidityMatrix(const Graph& graph, const TeamMatrix& positions_ne_m);

/// R_B at @p positions_ne_m (N x 2, m), 2M x 2N (1/m).
/// @throws std::invalid_argument on a size mismatch or an edge of zero length.
Eigen::MatrixXd BearingRigidityMatrix(const Graph& graph, const TeamMatrix& positions_ne_m);

/// Numerical rank: singular values above 1e-9 times the largest (the matrices above have entries
/// of the size of the formation, or of one over it; an exact rank loss leaves about 1e-16
/// relative, a generic rigid framework nothing below about 1e-3).
int NumericalRank(const Eigen::MatrixXd& matrix);

/// Rank of R_D at the target positions, with the missing edges named.
RigidityReport CheckDistanceRigidity(const Graph& graph, const TeamMatrix& positions_ne_m);
/// Rank of R_B at the target positions, with the missing edges named.
/// @throws std::invalid_argument if two target positions coincide.
RigidityReport CheckBearingRigidity(const Graph& graph, const TeamMatrix& positions_ne_m);

}  // namespace formsim
