#pragma once
/// @file
/// Decentralised collision-avoidance safety filter: a barrier certificate for single
/// integrators after Wang, Ames and Egerstedt, "Safety barrier certificates for collisions-free
/// multirobot systems", IEEE T-RO 2017, solved per vehicle by a small exact 2-D QP.
///
/// Pure core: Eigen and the standard library only.

#include <optional>
#include <vector>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Scenario block `safety:` (all validated; units in the names).
struct SafetyParams {
  bool enabled = false;                 ///< off: the filter is not even built (bit-identical runs)
  double radius_m = 0.76;               ///< r: minimum centre distance kept (> 0). The scenario's
                                        ///< default is dynamic.airframe span + 0.1 m (safety-int)
  double gain_per_s = 1.0;              ///< gamma in  dh/dt >= -gamma h  (1/s, > 0)
  double sensing_radius_m = 5.0;        ///< neighbours within this centre distance (> radius_m)
  std::optional<double> max_speed_mps;  ///< optional |v| limit on the filtered velocity (> 0)
  /// Deadlock tie-break (see SafetyFilter): when the projection stalls a vehicle, its nominal is
  /// turned 90 degrees to its right and projected again. On by default; off gives the pure
  /// projection (used by the head-on closed-form test).
  bool right_hand_rule = true;
  /// Stall threshold kappa of the tie-break (dimensionless, in (0, 1)): the rule fires when
  /// |v_projected| < kappa * min(|v_nominal|, max_speed_mps).
  double stall_fraction = 0.1;
  /// Rows per vehicle at most (>= 1): the closest sensed neighbours (ties by index) get a row, the
  /// others none, so that a vehicle's QP stays small in a crowd (the fallback's exact dual is
  /// O(rows^3)). Why 32 loses no safety: while every pair is at least r apart, the discs of radius
  /// r/2 around the vehicles are disjoint, so at most ((2r + r/2) / (r/2))^2 = 25 of them lie
  /// within 2r of a vehicle (area bound); every neighbour closer than 2r therefore has its row,
  /// and a pair farther than 2r cannot reach r in one step unless dt |v_i - v_j| > r.
  int max_neighbours = 32;

  /// @throws std::invalid_argument naming the member and its value when out of range
  ///         (SafetyFilterParamTable()) or when sensing_radius_m is not above radius_m.
  void Validate() const;
  /// What is wrong with sensing_radius_m against the barrier radius @p barrier_radius_m (it must
  /// exceed it), as the text after the key "safety.sensing_radius_m"; none when nothing is.
  /// @p radius_text says what the radius is made of ("safety.radius_m (0.76)"). Validate(), the
  /// scenario's check and the app's resolution share it.
  std::optional<std::string> SensingRadiusProblem(double barrier_radius_m,
                                                  const std::string& radius_text) const;
};

/// The ranges of SafetyParams' members, keyed by the scenario's `safety:` names (the scenario's
/// own table, sim/safety_params.hpp, takes its ranges from these rows).
const ParamTable<SafetyParams>& SafetyFilterParamTable();

/// One half-plane a^T v <= b on a 2-D velocity (m/s): a is dimensionless or any unit, b in a's
/// unit times m/s.
struct HalfPlane {
  Vector2d a = Vector2d::Zero();
  double b = 0.0;
};

/// Exact solution of  min |v - v_nom|^2  s.t.  a_k^T v <= b_k  for all k  (2-D, identity Hessian).
struct ProjectionResult {
  Vector2d v = Vector2d::Zero();
  bool feasible = true;     ///< false: the half-planes have no common point; v is the fallback
  double relaxation = 0.0;  ///< fallback only: the smallest s >= 0 such that a_k^T v <= b_k + s|a_k|
                            ///< for all k is feasible; v is then the projection onto that set
  int active = 0;           ///< constraints active at v (within tolerance)
};

/// Projects @p v_nom onto the intersection of @p count half-planes (exact, O(count^2)).
///
/// Method: the half-planes are normalised (n_k = a_k/|a_k|, c_k = b_k/|a_k|) and added one at a
/// time (the incremental method of Seidel's LP, deterministic order). The optimum of the first k
/// rows is kept; if row k is violated by it, the new optimum lies on row k's line (the objective
/// is strictly convex), and is the point of that line's feasible interval (a 1-D problem against
/// rows 0..k-1) closest to the foot of v_nom; an empty interval proves the whole set empty.
///
/// Tolerance: with scale = max(1, |v_nom|_inf, max_k |c_k|), a row counts as satisfied when
/// n_k^T v - c_k <= 1e-9 scale (m/s, normalised residual), and as active when
/// |n_k^T v - c_k'| <= 1e-8 scale (c_k' = c_k + relaxation).
///
/// Infeasible set (feasible = false): `relaxation` is s* = min_v max_k (n_k^T v - c_k), computed
/// exactly from the LP dual (the best antipodal pair or triple of normals containing the origin,
/// O(count^3), only in this case), and v is the projection of v_nom onto {n_k^T v <= c_k + s*}
/// (loosened by the tolerance until the incremental solver accepts it).
///
/// Degenerate rows: a row with a = 0 (or whose c_k over/underflows) is dropped when b >= 0 (it
/// holds for every v); with b < 0 it makes the set infeasible but no relaxation of the documented
/// form can repair it, so it is ignored by the fallback. Inputs must be finite; the result is
/// always finite for finite inputs.
ProjectionResult ProjectOntoHalfPlanes(const Vector2d& v_nom, const HalfPlane* planes, int count);

/// The same with the disc |v| <= max_speed_mps added (exact, not a polygon approximation):
/// if the half-plane projection lies in the disc it is the answer; otherwise the disc is active
/// at the optimum, which is then the closest feasible point among the radial projection of v_nom
/// onto the circle and the circle's intersections with the rows' lines.
/// If the half-planes and the disc have no common point (a vehicle that would need more than
/// max_speed_mps to satisfy its rows), feasible = false and v is the half-plane result (itself the
/// documented fallback if the half-planes alone are infeasible) scaled radially onto the disc: the
/// speed limit is kept, the rows are not. @pre max_speed_mps > 0.
ProjectionResult ProjectOntoHalfPlanesAndDisc(const Vector2d& v_nom, const HalfPlane* planes,
                                              int count, double max_speed_mps);

/// Decentralised barrier filter (Wang, Ames, Egerstedt 2017, single integrator).
/// For vehicle i and each neighbour j with |p_i - p_j| < sensing_radius_m:
///   h_ij = |p_ij|^2 - r^2,  p_ij = p_i - p_j;  team condition dh/dt >= -gamma h, split equally:
///   vehicle i enforces  -2 p_ij^T v_i <= gamma h_ij / 2 - 2 |p_ij| w_i   (w_i: disturbance bound,
///   m/s, of vehicle i: |v_flown - v_commanded| <= w_i; 0 when unknown).
/// Summing the two vehicles' rows gives dh_ij/dt >= -gamma h_ij for every flown velocity within the
/// bounds. With max_speed_mps the exact disc |v| <= vmax is added (ProjectOntoHalfPlanesAndDisc).
///
/// Discrete time: for p += dt v, h(p + dt dv) = h + 2 dt p^T dv + dt^2 |dv|^2 >= (1 - gamma dt) h
/// whenever both rows hold, so a forward-Euler (kinematic) loop keeps h >= 0 exactly when
/// gamma dt <= 1 (the dt^2 term has the safe sign), provided that a pair cannot cross from beyond
/// the sensing radius to inside the safety radius in one step (dt |dv| < sensing - radius).
///
/// Coincident vehicles (|p_ij| < 1e-9 r): the direction p_ij/|p_ij| is replaced by North for the
/// lower index and South for the higher (i < j: vehicle i escapes North), and |p_ij| by 1e-9 r in
/// the row, so the pair separates along a deterministic line.
///
/// Deadlock tie-break (right-hand rule, params.right_hand_rule): a pure projection stalls in
/// symmetric encounters: two vehicles head-on on one line slow down to zero at the radius, and
/// a ring of vehicles heading through its centre (antipodal swap) shrinks to a regular polygon of
/// side r whose vehicles each sit at a vertex of their two neighbours' rows. The rule: if, after
/// the projection v*, some barrier row is active and |v*| < kappa min(|v_nom|, vmax) (the nominal
/// lies nearly inside the cone of the active rows' normals), the nominal is rotated 90 degrees to
/// the vehicle's right ((n, e) -> (-e, n)) and projected instead. The result satisfies every row,
/// so the safety argument above is untouched. Head-on pairs then sidestep to their right and pass
/// (like right-hand traffic); a ring rotates as a roundabout, and once it has turned, each
/// vehicle's go-to-goal nominal itself has a tangential component in the turning direction.
/// 90 degrees (not less) because a vehicle of a ring of n sees its two blocking neighbours at
/// +-(90 - 180/n) degrees from its heading, and the nominal must leave that cone.
/// While the rule fires the command is the projection of the turned nominal, not the QP optimum
/// for the nominal itself (deliberately: that optimum is the stall). In the swap of 8 the rule
/// fires intermittently (the ring sidesteps, un-stalls, shrinks, stalls again) and turns the ring
/// by 75 to 125 degrees (measured with go-to-goal gains of 0.06 and 0.5 1/s from a 4 m circle)
/// before the go-to-goal nominal alone carries it on.
/// Cases that remain: jams where the turned nominal is itself blocked (a vehicle boxed in on all
/// sides, dense crowds whose right-hand sidesteps block each other), stalls that are not nearly
/// complete (|v*| >= kappa |v_nom|: slow but moving, not treated), and targets closer than r to
/// each other: the pair cannot settle; without the rule it stalls at the radius, with it it keeps
/// creeping around the stall (go-to-goal 0.5 1/s, goals 0.4 m apart, r = 0.76 m: 0.19 m of path
/// in 100 s, the rule firing in 9% of the vehicle-steps over 200 s). Only the
/// nominal changes: a vehicle whose nominal is zero (parked) is never moved by the rule.
///
/// Rows per vehicle are capped at params.max_neighbours (the closest; see there why this keeps
/// the guarantee while the team is safe).
///
/// Neighbours come from a uniform spatial grid of cell size sensing_radius_m, hashed into a table
/// of at least 2N buckets (so that a spread-out team costs no memory per empty cell): a counting
/// sort per call that also copies the positions into bucket order, then each vehicle scans the
/// 3 x 3 cells around its own (contiguous, branch-free). O(N + pairs sensed) per call; buffers are
/// allocated in the constructor and the candidate buffer grows only when a vehicle's 3 x 3 cells
/// hold more vehicles than ever before (no allocation per call in steady state).
class SafetyFilter {
 public:
  /// @throws std::invalid_argument if params are invalid or vehicle_count < 1.
  SafetyFilter(SafetyParams params, int vehicle_count);  // allocates everything once

  /// v_nominal, v_safe: N x 2 (m/s, North/East); positions N x 2 (m, North/East).
  /// disturbance_mps: nullptr or N bounds w_i (m/s). v_safe may alias nothing else.
  /// Neighbours come from a uniform spatial grid (cell = sensing radius): O(N) per call.
  /// @pre every entry finite (a NaN position or nominal gives NaN rows for that vehicle; the
  /// grid itself stays well-defined).
  /// @throws std::invalid_argument if the sizes do not match the vehicle count.
  void Apply(const TeamMatrix& positions_ne_m, const TeamMatrix& v_nominal_ne_mps,
             const std::vector<double>* disturbance_mps, TeamMatrix* v_safe_ne_mps);

  // Results of the last Apply():
  /// Per vehicle: 1 if any barrier row (not the speed limit) is active at its filtered velocity,
  /// or if its QP was infeasible and the fallback set the velocity.
  const std::vector<unsigned char>& active() const { return active_; }
  /// Vehicles whose QP was infeasible (fallback used).
  int infeasible_count() const { return infeasible_count_; }
  /// min h_ij over all sensed pairs (m^2; +inf if none).
  double min_barrier_m2() const { return min_barrier_m2_; }
  /// Vehicles whose nominal the right-hand rule turned in the last Apply().
  int tie_break_count() const { return tie_break_count_; }
  const SafetyParams& params() const { return params_; }

  /// Every j != i with |p_i - p_j| < sensing_radius_m found by the grid, in increasing j (for
  /// tests). @pre Apply() was last called with these @p positions_ne_m.
  std::vector<int> Neighbours(const TeamMatrix& positions_ne_m, int i) const;

 private:
  void BuildGrid(const TeamMatrix& positions_ne_m);
  /// A sensed neighbour j of vehicle i: p_ij = p_i - p_j (m) and |p_ij|^2 (m^2).
  struct Sensed {
    int id;
    double dn_m, de_m, d2_m2;
  };
  /// Writes the sensed neighbours of i (in grid order) to the front of *buffer, which only grows
  /// (branch-free scan: every candidate is written, the count advances when it is sensed);
  /// returns how many.
  int GatherNeighbours(const TeamMatrix& positions_ne_m, int i, std::vector<Sensed>* buffer) const;

  SafetyParams params_;
  int n_;
  // Grid (spatial hash of cells of size sensing_radius_m).
  std::vector<long long> cell_n_, cell_e_;  // per vehicle: its cell's integer coordinates
  std::vector<unsigned> bucket_of_;         // per vehicle: its bucket
  std::vector<int> bucket_start_;           // table size + 1 (counting sort offsets)
  std::vector<int> sorted_;                 // vehicles sorted by bucket
  std::vector<double> sorted_n_m_, sorted_e_m_;  // their positions, in that order (contiguous scans)
  unsigned bucket_mask_ = 0;
  // Per-vehicle scratch.
  std::vector<Sensed> neighbours_;
  std::vector<HalfPlane> planes_;
  // Results.
  std::vector<unsigned char> active_;
  int infeasible_count_ = 0;
  int tie_break_count_ = 0;
  double min_barrier_m2_ = 0.0;
};

}  // namespace formsim
