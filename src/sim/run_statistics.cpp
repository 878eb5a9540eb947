#include "formsim/sim/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace formsim {

RunStatistics::RunStatistics(std::optional<double> airframe_span_m)
    : airframe_span_m_(airframe_span_m) {
  if (airframe_span_m && !(std::isfinite(*airframe_span_m) && *airframe_span_m > 0.0)) {
    throw std::invalid_argument("airframe_span_m: must be finite and > 0");
  }
}

void RunStatistics::OnStep(const StepView& view) {
  last_true_biases_ne_mps_ = view.true_biases_ne_mps;
  const int n = view.team.vehicle_count();
  const TeamMatrix& p = view.plant.positions_ne_m();
  if (n >= 2) {
    // One sweep gives the closest pair and, with a span, every pair below it.
    const ClosestPair c = airframe_span_m_ ? tracker_.Sweep(p, *airframe_span_m_, close_pairs_)
                                           : tracker_.Closest(p);
    if (!min_separation_ || c.distance_m < min_separation_->distance_m) {
      min_separation_ = c;
      min_separation_time_s_ = view.t_s;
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
    for (int i = 0; i < n; ++i) {
      nis_sum_[static_cast<size_t>(i)] += view.team.last_nis()[static_cast<size_t>(i)];
      nees_sum_[static_cast<size_t>(i)] += view.team.filter(i).Nees(
          p.row(i).transpose(), view.true_biases_ne_mps.row(i).transpose());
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
