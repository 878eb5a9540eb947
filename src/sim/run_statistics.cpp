#include "formsim/sim/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "formsim/sim/comparison.hpp"

namespace formsim {

RunStatistics::RunStatistics(std::optional<double> airframe_span_m, int sample_every)
    : airframe_span_m_(airframe_span_m), sample_every_(sample_every) {
  if (airframe_span_m && !(std::isfinite(*airframe_span_m) && *airframe_span_m > 0.0)) {
    throw std::invalid_argument("airframe_span_m: must be finite and > 0");
  }
  if (sample_every < 1) throw std::invalid_argument("sample_every: must be >= 1");
}

const TeamMatrix& RunStatistics::Disturbance(const StepView& view) {
  if (view.wind == nullptr) return view.true_biases_ne_mps;
  disturbance_ne_mps_ = view.true_biases_ne_mps + view.wind_ne_mps;
  return disturbance_ne_mps_;
}

std::optional<Vector2d> RunStatistics::measured_gust_sigma_uv_mps() const {
  if (gust_samples_ == 0) return std::nullopt;
  const double count = static_cast<double>(gust_samples_);
  const Vector2d mean = gust_sum_uv_ / count;
  const Vector2d var = (gust_sum_sq_uv_ / count - mean.cwiseProduct(mean)).cwiseMax(0.0);
  return Vector2d(var.cwiseSqrt());
}

void RunStatistics::Sample(const StepView& view, const TeamMatrix& d) {
  last_sampled_step_ = view.step;
  const FormationTeam& team = view.team;
  const int n = team.vehicle_count();
  peak_bias_errors_mps_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!team.engage_time_s(i)) continue;  // latched: engaged now means engaged at or before t
    const double error = (team.bias_estimates_ne_mps().row(i) - d.row(i))
                             .cwiseAbs()
                             .maxCoeff();
    std::optional<double>& peak = peak_bias_errors_mps_[static_cast<size_t>(i)];
    peak = std::max(peak.value_or(0.0), error);
  }
  // Edge errors e_j = p_head - p_tail - delta_j (eq. 18), without a temporary matrix.
  const ConsensusController& controller = team.controller();
  const TeamMatrix& p = view.plant.positions_ne_m();
  const TeamMatrix& delta = controller.formation().displacements_ne_m();
  const std::vector<Edge>& edges = controller.graph().edges();
  double worst_m = 0.0;
  for (size_t j = 0; j < edges.size(); ++j) {
    const double e = (p.row(edges[j].head) - p.row(edges[j].tail) - delta.row(static_cast<int>(j)))
                         .norm();
    worst_m = std::max(worst_m, e);
  }
  if (!edges.empty() && worst_m > kFormedEdgeTolerance_m) {
    formed_time_s_.reset();
  } else if (!formed_time_s_) {
    formed_time_s_ = view.t_s;
  }
}

void RunStatistics::OnFinish(const StepView& last, const RunOutcome&) {
  last_true_biases_ne_mps_ = last.true_biases_ne_mps;
  if (last.step != last_sampled_step_) Sample(last, Disturbance(last));
}

void RunStatistics::OnStep(const StepView& view) {
  const int n = view.team.vehicle_count();
  const TeamMatrix& d = Disturbance(view);
  if (view.wind != nullptr && view.wind->params().gusts) {
    const WindField& w = *view.wind;
    for (int i = 0; i < n; ++i) {
      const Vector2d g = view.wind_ne_mps.row(i).transpose() - w.steady_ne_mps();
      const Vector2d uv(g.dot(w.longitudinal_axis_ne()), g.dot(w.lateral_axis_ne()));
      gust_sum_uv_ += uv;
      gust_sum_sq_uv_ += uv.cwiseProduct(uv);
    }
    gust_samples_ += n;
  }
  if (engage_bias_errors_ne_mps_.size() != static_cast<size_t>(n)) {
    engage_bias_errors_ne_mps_.assign(static_cast<size_t>(n), std::nullopt);
    engage_bias_error_ratios_.assign(static_cast<size_t>(n), std::nullopt);
    engagements_seen_ = 0;
  }
  // Engagement is latched: once every vehicle's has been seen, there is nothing left to look at.
  for (int i = 0; i < n && engagements_seen_ < n; ++i) {
    std::optional<Vector2d>& at_engage = engage_bias_errors_ne_mps_[static_cast<size_t>(i)];
    if (!at_engage && view.team.engage_time_s(i)) {
      at_engage = (view.team.bias_estimates_ne_mps().row(i) - d.row(i)).transpose();
      const double b = d.row(i).norm();
      if (b > 0.0) engage_bias_error_ratios_[static_cast<size_t>(i)] = at_engage->norm() / b;
      ++engagements_seen_;
    }
  }
  if (view.step % sample_every_ == 0) Sample(view, d);
  const TeamMatrix& p = view.plant.positions_ne_m();
  if (n >= 2) {
    // One sweep gives the closest pair and, with a span, every pair below it.
    const ClosestPair c = airframe_span_m_ ? tracker_.Sweep(p, *airframe_span_m_, close_pairs_)
                                           : tracker_.Closest(p);
    if (!min_separation_ || c.distance_m < min_separation_->distance_m) {
      min_separation_ = c;
      min_separation_time_s_ = view.t_s;
    }
    if (airframe_span_m_ && !close_pairs_.empty()) {
      // Vehicles flown at their own altitudes (the dynamic plant's poses) pass above one another:
      // a pair more than a span apart in height does not touch.
      if (const auto poses = view.plant.poses_W()) {
        const double span = *airframe_span_m_;
        close_pairs_.erase(std::remove_if(close_pairs_.begin(), close_pairs_.end(),
                                          [&](const ClosestPair& c) {
                                            const auto z = [&](int i) {
                                              return (*poses)[static_cast<size_t>(i)].p_W.z();
                                            };
                                            const double dz = z(c.first) - z(c.second);
                                            return std::abs(dz) >= span;
                                          }),
                           close_pairs_.end());
      }
    }
    if (airframe_span_m_) airframe_contacts_.Observe(view.t_s, close_pairs_);
  }
  if (const auto touching = view.plant.vehicle_contacts()) {
    plant_has_contacts_ = true;
    std::vector<ClosestPair> pairs;
    pairs.reserve(touching->size());
    for (const auto& [a, b] : *touching) pairs.push_back({(p.row(a) - p.row(b)).norm(), a, b});
    plant_contacts_.Observe(view.t_s, pairs);
  }
  if (const SafetyFilter* f = view.team.safety_filter()) {
    safety_.vehicle_steps += n;
    for (unsigned char a : f->active()) safety_.active_vehicle_steps += a != 0 ? 1 : 0;
    if (f->infeasible_count() > 0) ++safety_.infeasible_steps;
    safety_.infeasible_vehicle_steps += f->infeasible_count();
    safety_.tie_break_vehicle_steps += f->tie_break_count();
    safety_.min_barrier_m2 = std::min(safety_.min_barrier_m2, f->min_barrier_m2());
  }
  if (view.team.fused_this_step()) {
    nis_sum_.resize(static_cast<size_t>(n), 0.0);
    nees_sum_.resize(static_cast<size_t>(n), 0.0);
    view.team.filters().Nees(p, d, nees_);
    for (int i = 0; i < n; ++i) {
      nis_sum_[static_cast<size_t>(i)] += view.team.last_nis()[static_cast<size_t>(i)];
      nees_sum_[static_cast<size_t>(i)] += nees_[static_cast<size_t>(i)];
    }
    ++fusions_;
  }
}

std::optional<std::vector<ContactInterval>> RunStatistics::plant_contacts() const {
  if (!plant_has_contacts_) return std::nullopt;
  return plant_contacts_.intervals();
}

std::optional<double> RunStatistics::mean_nis(int vehicle) const {
  if (fusions_ == 0) return std::nullopt;
  return nis_sum_[static_cast<size_t>(vehicle)] / static_cast<double>(fusions_);
}

std::optional<double> RunStatistics::mean_nees(int vehicle) const {
  if (fusions_ == 0) return std::nullopt;
  return nees_sum_[static_cast<size_t>(vehicle)] / static_cast<double>(fusions_);
}

std::optional<Vector2d> RunStatistics::bias_error_at_engage_ne_mps(int vehicle) const {
  if (static_cast<size_t>(vehicle) >= engage_bias_errors_ne_mps_.size()) return std::nullopt;
  return engage_bias_errors_ne_mps_[static_cast<size_t>(vehicle)];
}

std::optional<double> RunStatistics::bias_error_at_engage_ratio(int vehicle) const {
  if (static_cast<size_t>(vehicle) >= engage_bias_error_ratios_.size()) return std::nullopt;
  return engage_bias_error_ratios_[static_cast<size_t>(vehicle)];
}

std::optional<double> RunStatistics::peak_bias_error_after_engage_mps(int vehicle) const {
  if (static_cast<size_t>(vehicle) >= peak_bias_errors_mps_.size()) return std::nullopt;
  return peak_bias_errors_mps_[static_cast<size_t>(vehicle)];
}

std::optional<std::string> AirframeContactWarning(const std::vector<ContactInterval>& contacts) {
  if (contacts.empty()) return std::nullopt;
  const ContactInterval* closest = &contacts.front();
  for (const ContactInterval& c : contacts) {
    if (c.min_separation_m < closest->min_separation_m) closest = &c;
  }
  char text[160];
  std::snprintf(text, sizeof(text), "%zu airframe contact%s (closest %.3f m, pair %d-%d at %.2f s)",
                contacts.size(), contacts.size() == 1 ? "" : "s", closest->min_separation_m,
                closest->first + 1, closest->second + 1, closest->min_separation_time_s);
  return std::string(text);
}

}  // namespace formsim
