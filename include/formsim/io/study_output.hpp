#pragma once
/// @file
/// A study folder's files (app/sweep.hpp describes the layout): study.json, each run's
/// result.json read back, runs.csv and vehicles.csv, and the shell commands `sweep --list` prints.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/io/study_loader.hpp"

namespace formsim {

/// @p text quoted for a POSIX shell when it holds anything but safe characters.
std::string ShellQuote(const std::string& text);

/// A CSV field, quoted when it holds a comma, quote or line break.
std::string CsvField(const std::string& text);

/// One row of runs.csv from a run's summary.json (the metrics; see docs/studies.md).
struct StudyMetrics {
  std::optional<double> engage_time_s_max;      ///< empty if any vehicle never engaged
  std::optional<double> engage_time_s_min;      ///< empty if none engaged
  std::optional<double> edge_error_final_max_m;
  std::optional<double> min_separation_m;
  std::optional<double> time_to_5cm_s;          ///< summary's formed_time_s
  std::optional<double> peak_excursion_mps;     ///< max over vehicles of the peak |b_hat - b|
  std::optional<double> wall_time_s;            ///< the simulation loop's
  /// Studies of formation laws (StudyComparesLaws) only, else empty: the run's own law's error
  /// measure at the end, the largest over the edges (displacement and distance in m, bearing in
  /// rad; core/formation_laws.hpp), and the shape error (the largest error of all pairs'
  /// distances against the target's, m).
  std::optional<double> law_error_final_max;
  std::optional<double> shape_error_final_m;
};

/// Whether @p study sets or sweeps controller.law: its runs.csv then has the law columns.
bool StudyComparesLaws(const Study& study);

/// The metrics of a run from its summary.json; with @p law_metrics also the law's.
StudyMetrics MetricsFromSummary(const nlohmann::json& summary, bool law_metrics = false);

/// The metrics as result.json holds them (null for an empty one), in runs.csv's column order;
/// the law's only when @p law_metrics.
nlohmann::json MetricsJson(const StudyMetrics& metrics, bool law_metrics = false);

/// runs.csv's header: run_id, plant, the swept keys, status and the metrics (with
/// law_error_final_max and shape_error_final_m after them for a study of formation laws).
std::vector<std::string> RunsCsvColumns(const Study& study);

/// The study with everything a shard, --collect and a reader need: its keys, counts and runs.
/// Its text is the same whichever shard writes it (no times, no process ids).
nlohmann::json StudyJson(const Study& study, const std::vector<StudyRun>& runs,
                         const std::vector<std::string>& columns);

/// <runs_dir>/<run_id>/result.json if it is there and belongs to @p run of this study (its id,
/// plant and overrides, and a status).
std::optional<nlohmann::json> ReadStudyResult(const std::string& runs_dir, const StudyRun& run);

/// Writes <out_dir>/runs.csv and vehicles.csv (atomically) from the result files there are.
/// @return the ids of the runs without a result, in study order.
std::vector<std::string> WriteStudyTables(const Study& study, const std::vector<StudyRun>& runs,
                                          const std::string& out_dir);

/// The first of the keys "runs", "columns", "keep", "scenario" in which <out_dir>/study.json
/// differs from @p study_text (an unreadable file differs in "runs"); nullopt when the folder
/// has no study.json or it is this study.
std::optional<std::string> StudyFolderConflict(const std::string& out_dir,
                                               const std::string& study_text);

}  // namespace formsim
