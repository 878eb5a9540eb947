#include "formsim/core/network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "formsim/core/format.hpp"

namespace formsim {

const ParamTable<NetworkParams>& NetworkParamTable() {
  using N = NetworkParams;
  // clang-format off
  static const ParamTable<N> table = {
    // One hour: past it a link is no link (the delay line is bounded again by the team's size:
    // RunLimits::kMaxDelayLineRows).
    {"delay_s", &N::delay_s, "s", ParamRange::Closed(0.0, 3600.0), "transport delay of every link, rounded to whole dt_s steps"},
    {"delay_applies_to", &N::delay_applies_to, "", ParamRange::OneOf({"relative", "neighbours"}), "relative: p_i(t - tau) - p_j(t - tau); neighbours: own position now, the neighbour's delayed"},
    // [0, 1): a link that loses everything is no link.
    {"loss_probability", &N::loss_probability, "", ParamRange::RightOpen(0.0, 1.0), "each message on each directed link is lost with this probability; the last received is held"},
    {"range_m", &N::range_m, "m", ParamRange::LeftOpen(0.0, 1e6), "a link exists only while the pair is within this distance (absent: always)"},
    {"range_hysteresis_m", &N::range_hysteresis_m, "m", ParamRange::Closed(0.0, 1e6), "a link that is down comes back only within range_m minus this (< range_m; 0: one threshold)"},
    {"seed", &N::seed, "", ParamRange::Any(), "seed of the loss draws"},
  };
  // clang-format on
  return table;
}

void NetworkParams::Validate() const {
  ThrowIfInvalidParam(NetworkParamTable(), *this, "network");
  if (const auto problem = RangeHysteresisProblem()) {
    throw std::invalid_argument("network.range_hysteresis_m " + *problem);
  }
}

std::optional<std::string> NetworkParams::RangeHysteresisProblem() const {
  if (range_hysteresis_m > 0.0 && !range_m) return "needs network.range_m";
  if (range_m && range_hysteresis_m >= *range_m) {
    return "must be below network.range_m (" + FormatNumber(*range_m) + "), got " +
           FormatNumber(range_hysteresis_m);
  }
  return std::nullopt;
}

long NetworkParams::DelaySteps(double dt_s) const { return std::lround(delay_s / dt_s); }

Network::Network(const Graph& graph, NetworkParams params, double dt_s)
    : graph_(graph), params_(std::move(params)), dt_s_(dt_s) {
  params_.Validate();
  if (!std::isfinite(dt_s_) || dt_s_ <= 0.0) {
    throw std::invalid_argument("network: dt_s must be a finite number > 0, got " + FormatNumber(dt_s_));
  }
  if (params_.delay_s / dt_s_ > 1e9) {
    throw std::invalid_argument("network.delay_s: " + FormatNumber(params_.delay_s) + " s is more than 1e9 steps of " +
                                FormatNumber(dt_s_) + " s");
  }
  delay_steps_ = static_cast<int>(params_.DelaySteps(dt_s_));
  neighbours_model_ = params_.delay_applies_to == "neighbours";
  const int n = graph_.vehicle_count();
  const int m = graph_.edge_count();
  history_ = TeamMatrix::Zero(static_cast<Eigen::Index>(delay_steps_ + 1) * n, 2);
  held_sender_ = TeamMatrix::Zero(2 * m, 2);
  held_own_ = TeamMatrix::Zero(2 * m, 2);
  held_valid_.assign(static_cast<size_t>(2 * m), 1);
  link_up_.assign(static_cast<size_t>(m), 1);
  head_errors_ = TeamMatrix::Zero(m, 2);
  tail_errors_ = TeamMatrix::Zero(m, 2);
  bfs_seen_.assign(static_cast<size_t>(n), 0);
  bfs_queue_.reserve(static_cast<size_t>(n));
  Reset(TeamMatrix::Zero(n, 2));
}

void Network::Reset(const TeamMatrix& initial_positions_ne_m) {
  const int n = graph_.vehicle_count();
  for (int slot = 0; slot <= delay_steps_; ++slot) {
    history_.middleRows(static_cast<Eigen::Index>(slot) * n, n) = initial_positions_ne_m;
  }
  for (int e = 0; e < graph_.edge_count(); ++e) {
    const Edge& edge = graph_.edges()[static_cast<size_t>(e)];
    held_sender_.row(2 * e) = initial_positions_ne_m.row(edge.tail);
    held_own_.row(2 * e) = initial_positions_ne_m.row(edge.head);
    held_sender_.row(2 * e + 1) = initial_positions_ne_m.row(edge.head);
    held_own_.row(2 * e + 1) = initial_positions_ne_m.row(edge.tail);
  }
  std::fill(held_valid_.begin(), held_valid_.end(), 1);
  std::fill(link_up_.begin(), link_up_.end(), 1);
  head_errors_.setZero();
  tail_errors_.setZero();
  rng_.seed(params_.seed);
  step_ = 0;
  links_up_ = graph_.edge_count();
  connected_ = true;
  topology_known_ = false;
  lambda2_.reset();
  messages_lost_ = 0;
  steps_disconnected_ = 0;
  min_lambda2_.reset();
}

double Network::Draw() {
  // 53 random bits as a double in [0, 1): the same on every platform (std::uniform_real_distribution
  // is not specified to the bit).
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

void Network::Step(const TeamMatrix& measured_positions_ne_m, const TeamMatrix& displacements_ne_m) {
  const int n = graph_.vehicle_count();
  const int ring = delay_steps_ + 1;
  // The snapshot sent now enters the ring; the one due now (sent d steps ago, or the history
  // before t = 0) sits in the slot that will be overwritten next.
  const Eigen::Index write_row = static_cast<Eigen::Index>(step_ % ring) * n;
  const Eigen::Index read_row = static_cast<Eigen::Index>((step_ + 1) % ring) * n;
  history_.middleRows(write_row, n) = measured_positions_ne_m;

  const double loss = params_.loss_probability;
  const bool ranged = params_.range_m.has_value();
  const double range2 = ranged ? *params_.range_m * *params_.range_m : 0.0;
  // A link that is down comes back within range_m - hysteresis (range_m when there is none).
  const double back = ranged ? *params_.range_m - params_.range_hysteresis_m : 0.0;
  const double back2 = back * back;
  bool topology_changed = !topology_known_;
  for (int e = 0; e < graph_.edge_count(); ++e) {
    const Edge& edge = graph_.edges()[static_cast<size_t>(e)];
    // Draws first, for both directions, whatever the range says (the draw order is fixed).
    const bool lost_to_head = loss > 0.0 && Draw() < loss;
    const bool lost_to_tail = loss > 0.0 && Draw() < loss;
    char up = 1;
    if (ranged) {
      const double d2 =
          (measured_positions_ne_m.row(edge.head) - measured_positions_ne_m.row(edge.tail))
              .squaredNorm();
      up = d2 <= (link_up_[static_cast<size_t>(e)] ? range2 : back2) ? 1 : 0;
    }
    if (up != link_up_[static_cast<size_t>(e)]) {
      link_up_[static_cast<size_t>(e)] = up;
      links_up_ += up ? 1 : -1;
      topology_changed = true;
    }
    const auto deliver = [&](int row, int sender, int receiver, bool lost) {
      if (!up) {
        held_valid_[static_cast<size_t>(row)] = 0;
        return;
      }
      if (lost) {
        ++messages_lost_;
        return;
      }
      held_sender_.row(row) = history_.row(read_row + sender);
      held_own_.row(row) = history_.row(read_row + receiver);
      held_valid_[static_cast<size_t>(row)] = 1;
    };
    deliver(2 * e, edge.tail, edge.head, lost_to_head);
    deliver(2 * e + 1, edge.head, edge.tail, lost_to_tail);

    // Each endpoint's edge error from what it has. relative: both positions of the held message's
    // send time; neighbours: its own position now, the neighbour's as received.
    if (held_valid_[static_cast<size_t>(2 * e)]) {
      const Eigen::RowVector2d own =
          neighbours_model_ ? Eigen::RowVector2d(measured_positions_ne_m.row(edge.head))
                            : Eigen::RowVector2d(held_own_.row(2 * e));
      head_errors_.row(e) = own - held_sender_.row(2 * e) - displacements_ne_m.row(e);
    } else {
      head_errors_.row(e).setZero();
    }
    if (held_valid_[static_cast<size_t>(2 * e + 1)]) {
      const Eigen::RowVector2d own =
          neighbours_model_ ? Eigen::RowVector2d(measured_positions_ne_m.row(edge.tail))
                            : Eigen::RowVector2d(held_own_.row(2 * e + 1));
      tail_errors_.row(e) = held_sender_.row(2 * e + 1) - own - displacements_ne_m.row(e);
    } else {
      tail_errors_.row(e).setZero();
    }
  }
  if (topology_changed) UpdateConnectivity();
  if (!connected_) ++steps_disconnected_;
  ++step_;
}

void Network::UpdateConnectivity() {
  topology_known_ = true;
  const int n = graph_.vehicle_count();
  // Breadth-first search from vehicle 0 over the up links.
  std::fill(bfs_seen_.begin(), bfs_seen_.end(), 0);
  bfs_queue_.clear();
  bfs_queue_.push_back(0);
  bfs_seen_[0] = 1;
  for (size_t head = 0; head < bfs_queue_.size(); ++head) {
    const int v = bfs_queue_[head];
    for (const auto& [w, e] : graph_.adjacency()[static_cast<size_t>(v)]) {
      if (link_up_[static_cast<size_t>(e)] && !bfs_seen_[static_cast<size_t>(w)]) {
        bfs_seen_[static_cast<size_t>(w)] = 1;
        bfs_queue_.push_back(w);
      }
    }
  }
  connected_ = static_cast<int>(bfs_queue_.size()) == n;
  lambda2_.reset();
  if (n >= 2 && n <= kMaxLambda2Vehicles) {
    if (!connected_) {
      lambda2_ = 0.0;  // exactly: the Laplacian of a split graph has a second zero eigenvalue
    } else {
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
      for (int e = 0; e < graph_.edge_count(); ++e) {
        if (!link_up_[static_cast<size_t>(e)]) continue;
        const Edge& edge = graph_.edges()[static_cast<size_t>(e)];
        L(edge.tail, edge.tail) += 1.0;
        L(edge.head, edge.head) += 1.0;
        L(edge.tail, edge.head) -= 1.0;
        L(edge.head, edge.tail) -= 1.0;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(L, Eigen::EigenvaluesOnly);
      lambda2_ = solver.eigenvalues()(1);
    }
    if (!min_lambda2_ || *lambda2_ < *min_lambda2_) min_lambda2_ = lambda2_;
  }
}

}  // namespace formsim
