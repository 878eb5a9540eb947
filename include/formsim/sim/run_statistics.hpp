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
/// which the plant's own contact model has pairs touching, NEES and NIS averages per vehicle, and
/// each vehicle's bias error at the step it engaged.
///
/// At the sampled instants (every `sample_every` steps and the last instant, the instants of
/// timeseries.csv when it is the scenario's `output.log_every`), it also keeps the figures of
/// merit `formsim compare` computes from the recorded trajectory (ComputeMetrics, same
/// definitions): the peak |b_hat - b| (largest axis) from each vehicle's engagement on, and the
/// first instant from which every edge error stays within kFormedEdgeTolerance_m.
///
/// The bias errors and NEES are against the velocity disturbance d = b + w(t_k) of the report's
/// model p_dot = u + d: the true bias b, plus the wind w with a wind block (docs/air.md). That is
/// what the filter estimates on the kinematic plant; on a plant whose velocity loop rejects the
/// wind (the dynamic plant's ground reference) the error then says how much of w it rejects.
class RunStatistics final : public StepObserver {
 public:
  /// @param airframe_span_m rotor tip to rotor tip (m): two vehicles whose horizontal centre
  ///        distance is below it would touch. Without it, no airframe contacts are tracked.
  /// @param sample_every the sampled instants' spacing in steps (>= 1).
  /// @throws std::invalid_argument unless the span is finite and > 0 and sample_every >= 1.
  explicit RunStatistics(std::optional<double> airframe_span_m = std::nullopt,
                         int sample_every = 1);

  void OnStep(const StepView& view) override;
  void OnFinish(const StepView& last, const RunOutcome& outcome) override;

  /// Closest approach over the run (empty for a one-vehicle team).
  std::optional<ClosestPair> min_separation() const { return min_separation_; }
  double min_separation_time_s() const { return min_separation_time_s_; }
  /// The span given to the constructor.
  std::optional<double> airframe_span_m() const { return airframe_span_m_; }
  /// Intervals with a pair's horizontal centre distance below the span (and, on a plant with
  /// poses, its height difference too), sorted by start; empty without a span.
  std::vector<ContactInterval> airframe_contacts() const { return airframe_contacts_.intervals(); }
  size_t airframe_contact_count() const { return airframe_contacts_.count(); }
  /// Intervals in which the plant reported two vehicles touching (Plant::vehicle_contacts), with
  /// their centre distance; empty (nullopt) if the plant has no vehicle-to-vehicle contact.
  std::optional<std::vector<ContactInterval>> plant_contacts() const;
  /// The true biases at the run's last instant (N x 2, m/s), as the simulation applied them;
  /// empty until OnFinish.
  const TeamMatrix& last_true_biases_ne_mps() const { return last_true_biases_ne_mps_; }
  /// Averages over the fusions of the run; empty before the first fusion.
  std::optional<double> mean_nis(int vehicle) const;
  std::optional<double> mean_nees(int vehicle) const;
  /// b_hat - b (m/s, [north, east]) at the step the vehicle engaged; empty if it never did.
  std::optional<Vector2d> bias_error_at_engage_ne_mps(int vehicle) const;
  /// |b_hat - b| / |b| (Euclidean norms) at the step the vehicle engaged: the relative error of
  /// the estimate the engagement rule accepted. Empty if it never engaged or b was zero then.
  std::optional<double> bias_error_at_engage_ratio(int vehicle) const;
  /// Largest |b_hat - b| (either axis, m/s) over the sampled instants from the vehicle's
  /// engagement on; empty if it never engaged.
  std::optional<double> peak_bias_error_after_engage_mps(int vehicle) const;
  /// First sampled instant from which every edge error norm stays <= kFormedEdgeTolerance_m to
  /// the last instant observed; empty if the last sampled instant was not within it.
  std::optional<double> formed_time_s() const { return formed_time_s_; }

  /// The safety stage over the run: counts over every outer step; all zero (and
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

  /// The gusts' standard deviation measured over every observed step and vehicle (pooled), along
  /// the wind field's longitudinal and lateral axes: [sigma_u, sigma_v], m/s. Empty without gusts.
  std::optional<Vector2d> measured_gust_sigma_uv_mps() const;

 private:
  /// d = b + w at @p view (b alone without wind).
  const TeamMatrix& Disturbance(const StepView& view);
  /// Updates the sampled metrics at the instant @p view, with @p d its disturbance.
  void Sample(const StepView& view, const TeamMatrix& d);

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
  std::vector<double> nees_;  ///< scratch: this fusion's NEES per vehicle
  long fusions_ = 0;
  int sample_every_ = 1;
  long last_sampled_step_ = -1;
  std::vector<std::optional<Vector2d>> engage_bias_errors_ne_mps_;
  std::vector<std::optional<double>> engage_bias_error_ratios_;
  int engagements_seen_ = 0;  ///< vehicles whose bias error at engagement is kept
  std::vector<std::optional<double>> peak_bias_errors_mps_;
  std::optional<double> formed_time_s_;
  SafetyTotals safety_;
  TeamMatrix disturbance_ne_mps_;  ///< scratch: b + w
  long gust_samples_ = 0;
  Vector2d gust_sum_uv_ = Vector2d::Zero();
  Vector2d gust_sum_sq_uv_ = Vector2d::Zero();
};

/// The one-line warning a run prints when it has airframe contacts, e.g. "2 airframe contacts
/// (closest 0.054 m, pair 2-3 at 79.12 s)"; nullopt when there are none. Pairs are named by
/// vehicle id i-j (1-based, i < j).
std::optional<std::string> AirframeContactWarning(const std::vector<ContactInterval>& contacts);

}  // namespace formsim
