#pragma once
/// @file
/// The radio network between the vehicles: transport delay, lost messages and
/// range-limited links, placed between the measured positions and the consensus law.
///
/// Every vehicle j broadcasts its measured position p_j(t) at every outer step; over the directed
/// link j -> i it reaches vehicle i after the transport delay tau = d dt (d = round(delay_s / dt)
/// whole steps). Each message on each directed link is lost independently with probability
/// loss_probability; the receiver then holds the last message it received on that link. Under
/// range_m a link exists only while the pair is within range; a link out of range delivers
/// nothing, and one that has come back into range contributes only once a message has arrived.
///
/// What an endpoint knows about its edge, for the edge e = (tail a, head b) with desired
/// displacement delta_e (head minus tail), when vehicle i's last message from j was sent at s:
///  - `relative`: e_i = (p_b(s) - p_a(s)) - delta_e, both positions from the same send time, as a
///    shared pipeline (or a relative sensor with latency) would give them. With no loss both
///    endpoints see p(t - tau), and the team obeys u = -k L x(t - tau), whose closed form applies
///    (Olfati-Saber and Murray, IEEE TAC 2004): stable exactly when tau < pi / (2 k lambda_max(L)).
///  - `neighbours`: the endpoint's own position now, the neighbour's as received:
///    u_i = -k sum_j (x_i(t) - x_j(s)). Stable for every delay (see docs/network.md: with
///    x_i's own term undelayed the loop is D^-1 A e^{-s tau} around (s / (k) + D), small gain).
///
/// Range is tested on the positions measured now (what the team has; equal to the true positions
/// without measurement noise), the same for both directions, so a link is up or down as a pair.
///
/// Draw order (so that a seed fixes the run): one mt19937_64 seeded with `seed`; at every Step,
/// for every edge in edge order, first the message tail -> head, then head -> tail, one draw each,
/// whether the link is in range or not (so range does not shift the sequence). No draws at all
/// when loss_probability is 0.
///
/// Cost: Step is O(N + M) and allocates nothing (the delay line is one ring of d + 1 position
/// snapshots, sized at construction: since every link has the same delay, the delay lines of all
/// links out of vehicle j carry the same samples, so one ring per vehicle holds them all). The
/// connectivity of the graph of up links is recomputed only when that set changes: a
/// breadth-first search, plus, for teams of up to kMaxLambda2Vehicles, a dense eigen-solve for
/// lambda_2 (larger teams report no lambda_2).
///
/// Pure: Eigen and the standard library only.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "formsim/core/graph.hpp"
#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// The `network:` block of a scenario. Ranges are in NetworkParamTable(), checked by Validate.
struct NetworkParams {
  double delay_s = 0.0;                        ///< transport delay of every link, s (>= 0)
  std::string delay_applies_to = "relative";   ///< "relative" or "neighbours" (file comment)
  double loss_probability = 0.0;               ///< per message per directed link, in [0, 1)
  std::optional<double> range_m;               ///< links exist only within this distance, m (> 0)
  /// Hysteresis of the range gate, m (>= 0, < range_m; needs range_m): a link that is up goes
  /// down beyond range_m, and a link that is down comes back only within range_m minus this, so
  /// that a pair hovering at the range does not make its link flap at every step. 0: one
  /// threshold.
  double range_hysteresis_m = 0.0;
  std::uint64_t seed = 1;                      ///< the loss draws

  /// @throws std::invalid_argument naming the key when out of range.
  void Validate() const;
  /// What is wrong with range_hysteresis_m against range_m (needs it, must stay below it), as
  /// the text after the key; none when nothing is. Validate() and the scenario's check share it.
  std::optional<std::string> RangeHysteresisProblem() const;
  /// The delay in whole steps of @p dt_s: round(delay_s / dt_s).
  long DelaySteps(double dt_s) const;
};

/// The keys of the scenario's `network:` block, in the order the resolved scenario writes them:
/// each member's unit, range and doc. Reading and writing the block, `--set network.KEY=...`,
/// the allowed-key list, Scenario::Validate and NetworkParams::Validate loop over this table.
const ParamTable<NetworkParams>& NetworkParamTable();

/// The network of one team (see the file comment). Model: graph, delay, probabilities, fixed at
/// construction; state: the delay line, the held messages, the generator and the statistics.
class Network {
 public:
  /// Teams above this size get no lambda_2 (a dense O(N^3) eigen-solve at every change).
  static constexpr int kMaxLambda2Vehicles = 100;

  /// @throws std::invalid_argument if a parameter is out of range or dt_s <= 0.
  Network(const Graph& graph, NetworkParams params, double dt_s);

  /// Fills the delay line with @p initial_positions_ne_m (the history before t = 0), as if every
  /// link had received them; clears the statistics and reseeds the generator.
  void Reset(const TeamMatrix& initial_positions_ne_m);

  /// One outer step: the positions measured now enter the delay line, the messages due now are
  /// delivered or lost, links are gated by range, and each endpoint's edge error is formed.
  void Step(const TeamMatrix& measured_positions_ne_m, const TeamMatrix& displacements_ne_m);

  /// Edge errors as the head / tail of each edge sees them (M x 2, m): e = p_head - p_tail - delta
  /// from that endpoint's information; zero where the endpoint has none (link down, or nothing
  /// received since it came up), so that the edge then contributes nothing to its command.
  const TeamMatrix& head_errors_ne_m() const { return head_errors_; }
  const TeamMatrix& tail_errors_ne_m() const { return tail_errors_; }

  int delay_steps() const { return delay_steps_; }
  double delay_used_s() const { return delay_steps_ * dt_s_; }
  const NetworkParams& params() const { return params_; }
  const Graph& graph() const { return graph_; }

  /// State after the last Step (before any: every link up).
  bool link_up(int edge) const { return link_up_[static_cast<size_t>(edge)] != 0; }
  int links_up() const { return links_up_; }
  /// Whether the graph of up links connects the whole team.
  bool connected() const { return connected_; }
  /// Algebraic connectivity of the graph of up links; empty above kMaxLambda2Vehicles or N < 2.
  std::optional<double> lambda2() const { return lambda2_; }

  /// Statistics since Reset: messages lost by the loss draw (on links in range), the smallest
  /// lambda_2 seen, and the number of steps at which the up graph was disconnected.
  long messages_lost() const { return messages_lost_; }
  std::optional<double> min_lambda2() const { return min_lambda2_; }
  long steps_disconnected() const { return steps_disconnected_; }

 private:
  void UpdateConnectivity();
  double Draw();

  Graph graph_;
  NetworkParams params_;
  double dt_s_;
  int delay_steps_;
  bool neighbours_model_;

  /// Ring of delay_steps_ + 1 snapshots: row slot * N + i is vehicle i's position at that slot.
  TeamMatrix history_;
  long step_ = 0;
  /// Per directed link, row 2 e (the head receiving from the tail) and 2 e + 1 (the tail
  /// receiving from the head): the sender's and the receiver's own position at the send time of
  /// the last message received, and whether that message is usable.
  TeamMatrix held_sender_;
  TeamMatrix held_own_;
  std::vector<char> held_valid_;
  std::vector<char> link_up_;
  TeamMatrix head_errors_;
  TeamMatrix tail_errors_;
  std::mt19937_64 rng_;

  int links_up_ = 0;
  bool connected_ = true;
  bool topology_known_ = false;
  std::optional<double> lambda2_;
  std::vector<int> bfs_queue_;
  std::vector<char> bfs_seen_;

  long messages_lost_ = 0;
  long steps_disconnected_ = 0;
  std::optional<double> min_lambda2_;
};

}  // namespace formsim
