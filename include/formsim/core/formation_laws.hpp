#pragma once
/// @file
/// The formation laws beside the displacement consensus (consensus.hpp), and their error measures.
///
/// Every law works on edge relative vectors z_e = p_head - p_tail (m), one per edge, as each
/// endpoint of the edge knows it: with the perfect network both endpoints use the measured
/// positions; with the network model (network.hpp) each endpoint uses z = e + delta_e, e being
/// the edge error it formed from the messages it received. Where an endpoint has nothing for an
/// edge the network reports e = 0, so z = delta_e: the target itself, on which every law below
/// contributes nothing, as the displacement law does with e = 0.
///
///  - distance (Krick, Broucke and Francis, IJC 2009, the gradient of
///    V = 1/4 sum_e (|z_e|^2 - d_e^2)^2):
///      u_i = -k sum_{j in N(i)} (|p_i - p_j|^2 - d_ij^2) (p_i - p_j),
///    with d_e = |delta_e|; k in 1/(m^2 s). Needs no common frame: it leaves translation and
///    rotation (and a reflection) free. Its convergence to the target shape is local.
///  - bearing (Zhao and Zelazo, IEEE TAC 2016):
///      u_i = -k sum_{j in N(i)} P(g_ij) g*_ij,  g_ij = (p_j - p_i) / |p_j - p_i|,
///    P(x) = I - x x^T, g*_e = delta_e / |delta_e|; k in m/s. It leaves translation and scale free
///    and keeps both the centroid and sum_i |p_i - c|^2 constant.
///
/// Each edge adds its term to its two endpoints with opposite signs, so sum_i u_i = 0 for both
/// laws (as for the displacement law): the centroid moves only by what is added to the law.
///
/// Pure: Eigen and the standard library only.

#include <optional>
#include <string>
#include <vector>

#include "formsim/core/graph.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Which formation law step 3 of FormationTeam flies.
enum class FormationLawKind { kDisplacement, kDistance, kBearing };

/// "displacement", "distance" or "bearing".
const char* ToString(FormationLawKind kind);
/// The kind named by @p name; empty for any other text.
std::optional<FormationLawKind> ParseFormationLaw(const std::string& name);

/// Target distances d_e = |delta_e| (m), one per row of @p displacements_ne_m (M x 2).
std::vector<double> TargetDistances(const TeamMatrix& displacements_ne_m);

/// Distance law into @p command_ne_mps (N x 2, resized), from the relative vectors each endpoint
/// knows (M x 2 each: @p z_head_ne_m as the head sees the edge, @p z_tail_ne_m as the tail does).
void DistanceLawCommand(const Graph& graph, const std::vector<double>& target_distances_m,
                        const TeamMatrix& z_head_ne_m, const TeamMatrix& z_tail_ne_m,
                        double gain, TeamMatrix& command_ne_mps);

/// Bearing law into @p command_ne_mps (N x 2, resized), from the relative vectors each endpoint
/// knows and the target displacements (whose unit vectors are g*). An edge whose relative vector
/// is zero (the two vehicles on top of each other) contributes nothing: its bearing is undefined.
void BearingLawCommand(const Graph& graph, const TeamMatrix& displacements_ne_m,
                       const TeamMatrix& z_head_ne_m, const TeamMatrix& z_tail_ne_m, double gain,
                       TeamMatrix& command_ne_mps);

/// Relative vectors z_e = p_head - p_tail (M x 2, m) of @p positions_ne_m.
TeamMatrix RelativeVectors(const Graph& graph, const TeamMatrix& positions_ne_m);

/// Per-edge error measures of @p positions_ne_m against @p displacements_ne_m (one per edge):
/// displacement |z_e - delta_e| (m), distance | |z_e| - |delta_e| | (m), bearing: the angle
/// between z_e and delta_e (rad, in [0, pi]; pi/2 for an edge of zero length).
struct LawErrors {
  std::vector<double> displacement_m;
  std::vector<double> distance_m;
  std::vector<double> bearing_rad;
};
void ComputeLawErrors(const Graph& graph, const TeamMatrix& displacements_ne_m,
                      const TeamMatrix& positions_ne_m, LawErrors& errors);

/// The largest | |p_i - p_j| - |p*_i - p*_j| | over all pairs (m), @p target_positions_ne_m any
/// solution of the formation: zero exactly when the team is congruent to the target (rotations,
/// translations and reflections allowed). Under the distance law, edge distance errors near zero
/// with a large shape error mean a flipped realisation: the edges have their lengths but the
/// framework folded (a vertex mirrored across the line of two neighbours, say).
double ShapeErrorM(const TeamMatrix& positions_ne_m, const TeamMatrix& target_positions_ne_m);

}  // namespace formsim
