#pragma once
/// @file
/// summary.json: the run's result in one object. It is the last file a run writes.

#include <nlohmann/json.hpp>

#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// Builds the summary of a finished (or stopped) run. Keys: see docs/outputs.md.
nlohmann::json MakeSummary(const Simulation& simulation, const RunOutcome& outcome,
                           const RunStatistics& statistics);

}  // namespace formsim
