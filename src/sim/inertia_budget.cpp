#include "formsim/sim/inertia_budget.hpp"

#include <algorithm>

namespace formsim {

std::vector<InertiaCause> InertiaCauses() {
  return {
      {"climb", "ground start and climb (start hovering at the take-off altitude)",
       {"dynamic.start_airborne=true"}, [](DynamicParams& d) { d.start_airborne = true; }},
      {"motor_lag", "motor lag (rotors give the commanded thrust at once)",
       {"dynamic.ideal_motors=true"}, [](DynamicParams& d) { d.ideal_motors = true; }},
      {"attitude", "attitude dynamics (the commanded tilt is reached at once)",
       {"dynamic.ideal_attitude=true"}, [](DynamicParams& d) { d.ideal_attitude = true; }},
      {"drag", "aerodynamic drag", {"dynamic.aerodynamic_drag=false"},
       [](DynamicParams& d) { d.aerodynamic_drag = false; }},
      {"gravity_estimate", "online gravity estimate (the altitude loop knows g)",
       {"dynamic.gravity_estimate=false"},
       [](DynamicParams& d) { d.gravity_estimate = false; }},
      {"all", "all of the above (the velocity loop is left)",
       {"dynamic.start_airborne=true", "dynamic.ideal_motors=true", "dynamic.ideal_attitude=true",
        "dynamic.aerodynamic_drag=false", "dynamic.gravity_estimate=false"},
       [](DynamicParams& d) {
         d.start_airborne = d.ideal_motors = d.ideal_attitude = true;
         d.aerodynamic_drag = false;
         d.gravity_estimate = false;
       }},
      // An effect the full plant does not have, added on its own.
      {"ground_effect", "ground effect added (rotor thrust grows near the ground, docs/air.md)",
       {"dynamic.ground_effect=true"}, [](DynamicParams& d) { d.ground_effect = true; }},
  };
}

InertiaBudgetEntry BudgetEntry(const std::string& cause, const RunMetrics& metrics) {
  InertiaBudgetEntry e;
  e.cause = cause;
  double sum = 0.0;
  bool all_engaged = !metrics.engage_time_s.empty();
  for (const auto& t : metrics.engage_time_s) {
    if (t) {
      sum += *t;
    } else {
      all_engaged = false;
    }
  }
  if (all_engaged) e.engage_time_s = sum / static_cast<double>(metrics.engage_time_s.size());
  for (const auto& peak : metrics.peak_bias_error_after_engage_mps) {
    if (peak) e.peak_excursion_mps = std::max(e.peak_excursion_mps.value_or(0.0), *peak);
  }
  return e;
}

}  // namespace formsim
