#include "formsim/core/reference_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "formsim/core/format.hpp"

namespace formsim {

namespace {
[[noreturn]] void Fail(const std::string& key, const std::string& problem) {
  throw std::invalid_argument("formation.motion." + key + " " + problem);
}
}  // namespace

const ParamTable<ReferenceMotionParams>& ReferenceMotionParamTable() {
  using M = ReferenceMotionParams;
  // Bounds: 50 m/s is beyond any rotorcraft of the library; a turn of more than a revolution a
  // second is no formation's.
  // clang-format off
  static const ParamTable<M> table = {
    {"velocity_ne_mps", &M::velocity_ne_mps, "m/s", ParamRange::Closed(-50.0, 50.0), "the reference's constant velocity, [north, east] (or waypoints_ne_m)"},
    {"speed_mps", &M::speed_mps, "m/s", ParamRange::Closed(0.0, 50.0), "along waypoints_ne_m (> 0 with them)"},
    {"rotation_deg_per_s", &M::rotation_deg_per_s, "deg/s", ParamRange::Closed(-360.0, 360.0), "the target's turn about the centroid"},
    {"estimator_gain_per_s", &M::estimator_gain_per_s, "1/s", ParamRange::Positive(), "gamma of the followers' reference-velocity estimator"},
    {"path_gain_per_s", &M::path_gain_per_s, "1/s", ParamRange::NonNegative(), "k_r: informed vehicles add k_r (r - centroid); 0: feed-forward only"},
  };
  // clang-format on
  return table;
}

const ParamTable<ReferenceMotionListEntry>& ReferenceMotionListParamTable() {
  using E = ReferenceMotionListEntry;
  // clang-format off
  static const ParamTable<E> table = {
    {"waypoints_ne_m", &E::waypoints_ne_m, "m", ParamRange::Closed(-1e6, 1e6), "each entry: a point of the centroid's path, [north, east] (>= 2 points, or velocity_ne_mps)"},
    {"leaders", &E::leaders, "", ParamRange::Integers(1, 1e6), "each entry: an informed vehicle's id, once each (a vehicle of the scenario; absent: every vehicle)"},
  };
  // clang-format on
  return table;
}

void ReferenceMotionParams::Validate(int vehicle_count) const {
  const bool has_velocity = velocity_ne_mps.has_value();
  const bool has_path = !waypoints_ne_m.empty();
  if (has_velocity == has_path) {
    Fail("velocity_ne_mps", "or waypoints_ne_m: give exactly one of the two");
  }
  ThrowIfInvalidParam(ReferenceMotionParamTable(), *this, "formation.motion");
  const auto& list = ReferenceMotionListParamTable();
  for (size_t i = 0; i < waypoints_ne_m.size(); ++i) {
    ReferenceMotionListEntry entry;
    entry.waypoints_ne_m = waypoints_ne_m[i];
    if (const auto issue = ParamProblem(ParamRow(list, "waypoints_ne_m"), entry)) {
      Fail("waypoints_ne_m[" + std::to_string(i) + "]" + issue->entry, issue->problem);
    }
  }
  if (has_path) {
    if (waypoints_ne_m.size() < 2) Fail("waypoints_ne_m", "needs at least 2 waypoints");
    if (speed_mps <= 0.0) {
      Fail("speed_mps", "must be a finite number > 0 with waypoints_ne_m, got " + FormatNumber(speed_mps));
    }
  }
  for (size_t i = 0; i < leaders.size(); ++i) {
    const int leader = leaders[i];
    ReferenceMotionListEntry entry;
    entry.leaders = leader + 1;
    if (const auto issue = ParamProblem(ParamRow(list, "leaders"), entry)) {
      Fail("leaders[" + std::to_string(i) + "]", issue->problem);
    }
    if (leader >= vehicle_count) {
      Fail("leaders[" + std::to_string(i) + "]", "names vehicle " + std::to_string(leader + 1) +
                          ", which does not exist (ids are 1.." + std::to_string(vehicle_count) +
                          ")");
    }
    if (std::find(leaders.begin(), leaders.begin() + static_cast<long>(i), leader) !=
        leaders.begin() + static_cast<long>(i)) {
      Fail("leaders[" + std::to_string(i) + "]", "names vehicle " + std::to_string(leader + 1) + " twice");
    }
  }
}

std::vector<int> VehiclesUnreachedFromLeaders(const Graph& graph, const std::vector<int>& leaders) {
  const int n = graph.vehicle_count();
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<int> queue;
  for (int leader : leaders) {
    if (leader >= 0 && leader < n && !seen[static_cast<size_t>(leader)]) {
      seen[static_cast<size_t>(leader)] = 1;
      queue.push_back(leader);
    }
  }
  for (size_t q = 0; q < queue.size(); ++q) {
    for (const auto& [neighbour, edge] : graph.adjacency()[static_cast<size_t>(queue[q])]) {
      (void)edge;
      if (!seen[static_cast<size_t>(neighbour)]) {
        seen[static_cast<size_t>(neighbour)] = 1;
        queue.push_back(neighbour);
      }
    }
  }
  std::vector<int> unreached;
  for (int i = 0; i < n; ++i) {
    if (!seen[static_cast<size_t>(i)]) unreached.push_back(i);
  }
  return unreached;
}

ReferencePath::ReferencePath(ReferenceMotionParams params) : params_(std::move(params)) {
  if (!params_.waypoints_ne_m.empty()) {
    cumulative_m_.push_back(0.0);
    for (size_t i = 1; i < params_.waypoints_ne_m.size(); ++i) {
      cumulative_m_.push_back(cumulative_m_.back() +
                              (params_.waypoints_ne_m[i] - params_.waypoints_ne_m[i - 1]).norm());
    }
  }
}

Vector2d ReferencePath::Position(double s, const Vector2d& start_ne_m) const {
  if (params_.velocity_ne_mps) return start_ne_m + s * *params_.velocity_ne_mps;
  const std::vector<Vector2d>& w = params_.waypoints_ne_m;
  const double along = std::max(0.0, s) * params_.speed_mps;
  for (size_t i = 1; i < w.size(); ++i) {
    if (along < cumulative_m_[i]) {
      const double segment = cumulative_m_[i] - cumulative_m_[i - 1];
      const double f = segment > 0.0 ? (along - cumulative_m_[i - 1]) / segment : 1.0;
      return w[i - 1] + f * (w[i] - w[i - 1]);
    }
  }
  return w.back();
}

Vector2d ReferencePath::Velocity(double s) const {
  if (params_.velocity_ne_mps) return *params_.velocity_ne_mps;
  const std::vector<Vector2d>& w = params_.waypoints_ne_m;
  const double along = std::max(0.0, s) * params_.speed_mps;
  for (size_t i = 1; i < w.size(); ++i) {
    if (along < cumulative_m_[i]) {
      const Vector2d d = w[i] - w[i - 1];
      const double segment = d.norm();
      if (segment > 0.0) return params_.speed_mps * d / segment;
    }
  }
  return Vector2d::Zero();
}

LeaderVelocityEstimator::LeaderVelocityEstimator(const Graph& graph, std::vector<int> leaders,
                                                 double gain_per_s, double dt_s)
    : graph_(graph), gain_per_s_(gain_per_s) {
  const int n = graph_.vehicle_count();
  is_leader_.assign(static_cast<size_t>(n), 0);
  if (leaders.empty()) throw std::invalid_argument("formation.motion.leaders must name at least one vehicle");
  for (int leader : leaders) {
    if (leader < 0 || leader >= n) {
      throw std::invalid_argument("formation.motion.leaders names vehicle " + std::to_string(leader + 1) + ", which does not exist");
    }
    is_leader_[static_cast<size_t>(leader)] = 1;
  }
  const std::vector<int> unreached = VehiclesUnreachedFromLeaders(graph_, leaders);
  if (!unreached.empty()) {
    std::string names;
    for (int v : unreached) names += (names.empty() ? "" : ", ") + std::to_string(v + 1);
    throw std::invalid_argument(
        "formation.motion.leaders has no spanning tree rooted at a leader: no leader reaches "
        "vehicle(s) " + names + " through the graph, so they cannot estimate the reference velocity");
  }
  if (!std::isfinite(gain_per_s) || gain_per_s <= 0.0) {
    throw std::invalid_argument("formation.motion.estimator_gain_per_s must be > 0, got " +
                                FormatNumber(gain_per_s));
  }
  size_t max_degree = 0;
  for (const auto& list : graph_.adjacency()) max_degree = std::max(max_degree, list.size());
  if (gain_per_s * dt_s * static_cast<double>(max_degree) > 1.0) {
    throw std::invalid_argument(
        "formation.motion.estimator_gain_per_s times dt_s times the graph's largest degree = " +
        FormatNumber(gain_per_s * dt_s * static_cast<double>(max_degree)) +
        " exceeds 1: the followers' forward-Euler estimator could be unstable");
  }
  Reset();
}

void LeaderVelocityEstimator::Reset() {
  estimates_ = TeamMatrix::Zero(graph_.vehicle_count(), 2);
  next_ = estimates_;
}

void LeaderVelocityEstimator::Step(const Vector2d& reference_ne_mps, double dt_s) {
  const int n = graph_.vehicle_count();
  for (int i = 0; i < n; ++i) {
    if (is_leader_[static_cast<size_t>(i)]) {
      next_.row(i) = reference_ne_mps.transpose();
      continue;
    }
    Vector2d sum = Vector2d::Zero();
    for (const auto& [j, edge] : graph_.adjacency()[static_cast<size_t>(i)]) {
      (void)edge;
      sum += (estimates_.row(j) - estimates_.row(i)).transpose();
    }
    next_.row(i) = estimates_.row(i) + gain_per_s_ * dt_s * sum.transpose();
  }
  estimates_.swap(next_);
}

}  // namespace formsim
