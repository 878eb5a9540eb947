#pragma once
/// @file
/// The inertia budget: which physical causes make the rigid-body plant's bias
/// estimate lag, measured by removing them one at a time (`formsim compare --ablate`).
///
/// The report (section III, Fig. 5) blames "inertia" for the estimate moving once the formation
/// engages: the vehicle does not fly at its velocity command, so the filter's model (assumption
/// 2.1) is wrong for a while. On the dynamic plant that lag has several physical parts; each
/// InertiaCause names one and how to remove it through the scenario's `dynamic:` keys, so that
/// every variant can also be flown on its own with --set.

#include <optional>
#include <string>
#include <vector>

#include "formsim/sim/comparison.hpp"
#include "formsim/sim/dynamic_params.hpp"

namespace formsim {

/// One physical cause of the lag and the scenario keys that remove it, or an effect that the full
/// plant does not have and the keys that add it.
struct InertiaCause {
  std::string name;         ///< "climb", "motor_lag", ... (folder ablate-<name>)
  std::string description;  ///< what is removed (or added), for tables
  /// The overrides that remove it, as `--set` would take them ("dynamic.ideal_motors=true").
  std::vector<std::string> overrides;
  /// Applies the overrides to a scenario's dynamic block.
  void (*remove)(DynamicParams&) = nullptr;
};

/// The causes, in the order they are flown: each cause removed on its own; then "all", which
/// removes them all at once and leaves the horizontal velocity loop alone (and should fly like the
/// lagged plant); then "ground_effect", which adds the ground effect (dynamic.ground_effect) to
/// the full plant.
std::vector<InertiaCause> InertiaCauses();

/// One row of the budget: the dynamic plant with @p cause removed ("none": the full plant).
struct InertiaBudgetEntry {
  std::string cause;
  /// Mean engagement time over the vehicles, s; empty if some vehicle never engaged.
  std::optional<double> engage_time_s;
  /// Largest |b_hat - b| (any vehicle, any axis) after the vehicle's engagement, m/s; empty if no
  /// vehicle engaged.
  std::optional<double> peak_excursion_mps;
};

/// The row of a run's metrics (see ComputeMetrics()).
InertiaBudgetEntry BudgetEntry(const std::string& cause, const RunMetrics& metrics);

}  // namespace formsim
