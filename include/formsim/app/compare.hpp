#pragma once
/// @file
/// `formsim compare`: one scenario on several plants (and, with laws, under several formation
/// laws), and how the runs differ.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/app/run.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

struct CompareRequest {
  /// Plants to run, in order; the first is the reference the others are compared with.
  /// The same plant may appear twice (its runs are then labelled "kinematic", "kinematic-2").
  std::vector<std::string> plants = {"kinematic", "dynamic"};
  std::optional<std::string> out_dir;  ///< default runs/compare-<scenario>-<time>
  bool force = false;
  bool plots = true;
  bool progress = false;
  /// --ablate: after the plants, fly the dynamic plant again once per InertiaCause (a cause
  /// removed, or the ground effect added: sim/inertia_budget.hpp), into OUT/ablate-<cause>/ (no figures, no video), and write the
  /// budget to comparison.json (`inertia_budget`) and comparison.md. The full plant's row is the
  /// dynamic run of `plants` (flown into OUT/ablate-none/ if `plants` has none).
  bool ablate = false;
  /// --laws: fly the scenario once per formation law named here ("displacement", "distance",
  /// "bearing"; core/formation_laws.hpp) on every plant, each as `--set controller.law=<law>`
  /// would fly it. The runs, law by law and within a law plant by plant, are labelled
  /// "<law>-<plant label>" (their folders too), and comparison.json and comparison.md gain each
  /// law's error measures. Empty: the scenario's own law, runs labelled by plant alone.
  std::vector<std::string> laws;
  /// Settings for the runs taken from a RunRequest template: its video goes to the dynamic run
  /// (else the last), with the kinematic run drawn as ghosts.
  RunRequest run_template;
};

struct CompareResult {
  std::string out_dir;
  nlohmann::json comparison;  ///< what comparison.json holds
  std::vector<RunResult> runs;           ///< one per plant (per law and plant), in order
  std::vector<RunResult> ablation_runs;  ///< --ablate: one per cause (and "none" if flown)
  std::optional<std::string> warning;
};

/// Runs @p scenario on every plant (under every law of CompareRequest::laws) into OUT/<label>/
/// (each a complete run folder), then writes OUT/comparison.json, OUT/comparison.md and the
/// overlay figures (OUT/compare_*.png).
/// @throws UsageError for bad plants, laws or folders, and for a law the scenario's graph is not
///         rigid for (before any run starts).
CompareResult CompareScenario(const Scenario& scenario, const CompareRequest& request,
                              const std::atomic<bool>* stop = nullptr);

/// The Markdown table of a comparison.json.
std::string ComparisonMarkdown(const nlohmann::json& comparison);

}  // namespace formsim
