#pragma once
/// @file
/// Statistics gathered while a run goes: closest approach, airframe contacts and filter
/// consistency.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "formsim/core/contact_intervals.hpp"
#include "formsim/core/separation.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// Observes every step (every outer step, not only the logged rows): minimum separation (true
/// positions), the intervals in which pairs are closer than an airframe's span, the intervals in
/// which the plant's own contact model has pairs touching, NEES and NIS averages per vehicle.
class RunStatistics final : public StepObserver {
 public:
  /// @param airframe_span_m rotor tip to rotor tip (m): two vehicles whose horizontal centre
  ///        distance is below it would touch. Without it, no airframe contacts are tracked.
  /// @throws std::invalid_argument unless the span is finite and > 0.
  explicit RunStatistics(std::optional<double> airframe_span_m = std::nullopt);

  void OnStep(const StepView& view) override;

  /// Closest approach over the run (empty for a one-vehicle team).
  std::optional<ClosestPair> min_separation() const { return min_separation_; }
  double min_separation_time_s() const { return min_separation_time_s_; }
  /// The span given to the constructor.
  std::optional<double> airframe_span_m() const { return airframe_span_m_; }
  /// Intervals with a pair's horizontal centre distance below the span, sorted by start; empty
  /// without a span.
  std::vector<ContactInterval> airframe_contacts() const { return airframe_contacts_.intervals(); }
  size_t airframe_contact_count() const { return airframe_contacts_.count(); }
  /// Intervals in which the plant reported two vehicles touching (Plant::vehicle_contacts), with
  /// their centre distance; empty (nullopt) if the plant has no vehicle-to-vehicle contact.
  std::optional<std::vector<ContactInterval>> plant_contacts() const;
  /// The true biases at the last instant observed (N x 2, m/s), as the simulation applied them.
  const TeamMatrix& last_true_biases_ne_mps() const { return last_true_biases_ne_mps_; }
  /// Averages over the fusions of the run; empty before the first fusion.
  std::optional<double> mean_nis(int vehicle) const;
  std::optional<double> mean_nees(int vehicle) const;

  /// The safety stage over the run (issue 14): counts over every outer step; all zero (and
  /// min_barrier_m2 +inf) when the team has no safety stage.
  struct SafetyTotals {
    long vehicle_steps = 0;            ///< vehicles x steps observed
    long active_vehicle_steps = 0;     ///< of those, with a barrier row active
    long infeasible_steps = 0;         ///< steps in which some vehicle's QP was infeasible
    long infeasible_vehicle_steps = 0; ///< vehicles x steps with an infeasible QP (fallback used)
    long tie_break_vehicle_steps = 0;  ///< vehicles x steps whose nominal the right-hand rule turned
    double min_barrier_m2 = std::numeric_limits<double>::infinity();  ///< min h_ij (lead points)
  };
  const SafetyTotals& safety() const { return safety_; }

 private:
  std::optional<double> airframe_span_m_;
  SeparationTracker tracker_;
  std::vector<ClosestPair> close_pairs_;  ///< scratch: the pairs below the span now
  ContactIntervalTracker airframe_contacts_;
  bool plant_has_contacts_ = false;
  ContactIntervalTracker plant_contacts_;
  std::optional<ClosestPair> min_separation_;
  double min_separation_time_s_ = 0.0;
  TeamMatrix last_true_biases_ne_mps_;
  std::vector<double> nis_sum_;
  std::vector<double> nees_sum_;
  long fusions_ = 0;
  SafetyTotals safety_;
};

/// The one-line warning a run prints when it has airframe contacts, e.g. "2 airframe contacts
/// (closest 0.054 m, pair 2-3 at 79.12 s)"; nullopt when there are none. Pairs are named by
/// vehicle id i-j (1-based, i < j).
std::optional<std::string> AirframeContactWarning(const std::vector<ContactInterval>& contacts);

}  // namespace formsim
