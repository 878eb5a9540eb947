#pragma once
/// @file
/// `formsim plot RUN_DIR`: PNG figures from a run's timeseries.csv and summary.json, and the
/// overlay figures of `formsim compare`. Both run a matplotlib script from
/// `<DataDir()>/scripts/` with /usr/bin/python3 (no shell); the scripts document the figures.

#include <string>
#include <utility>
#include <vector>

namespace formsim {

/// Writes the run's figures into @p run_dir (trajectories, bias estimates, bias rate, side
/// lengths, Lyapunov value and edge errors, separation; with a network block the network, under
/// another law the formation errors, with a wind block the air's velocity at each vehicle; each
/// 1500 x 900 px) through
/// `scripts/plot_run.py` (the formsim_plots package); returns the paths written.
/// @throws std::runtime_error with the script's one-line message (naming the file and, for the
///         CSV, the 1-based line) when the input is bad or the script fails; no PNG is then
///         left half-written.
std::vector<std::string> PlotRun(const std::string& run_dir);

/// Writes compare_trajectories.png, compare_bias_estimates.png and compare_side_lengths.png
/// into @p out_dir through `scripts/plot_compare.py`, overlaying the runs in @p label_dirs
/// (label, run folder) with their plant's line style (kinematic dashed, lagged dotted,
/// dynamic solid).
/// @throws std::invalid_argument when @p label_dirs is empty or a label is empty or holds '='.
/// @throws std::runtime_error with the script's one-line message on failure.
void PlotComparison(const std::string& out_dir,
                    const std::vector<std::pair<std::string, std::string>>& label_dirs);

/// Writes a study folder's figures (study_*.png; see scripts/formsim_plots/study.py) from its
/// study.json, runs.csv and vehicles.csv through `scripts/plot_study.py`; returns the paths.
/// @throws std::runtime_error with the script's one-line message on failure.
std::vector<std::string> PlotStudy(const std::string& study_dir);

/// Whether @p dir is a study folder (holds study.json) rather than a run folder.
bool IsStudyFolder(const std::string& dir);

}  // namespace formsim
