#pragma once
/// @file
/// `formsim sweep`: every run of a study (io/study_loader.hpp), flown in-process on worker
/// threads, each run its own Simulation, with a result file per run and a table of all of them.
///
/// Layout of the study folder (`--out DIR`):
///   DIR/study.json              the resolved study: keys, counts, every run's overrides
///   DIR/runs/<run_id>/          scenario.resolved.yaml (what the run flew), per `keep`
///                               summary.json (summary) or also timeseries.csv (all), and
///                               result.json, written last and atomically: its presence means
///                               the run is finished (whatever its status)
///   DIR/runs.csv, DIR/vehicles.csv, DIR/study_*.png   built from the result files (a whole
///                               sweep at its end, or --collect)

#include <atomic>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "formsim/io/study_loader.hpp"
#include "formsim/io/study_output.hpp"

namespace formsim {

/// Exit status of `--collect` when runs are still missing (their ids are printed).
inline constexpr int kExitRunsMissing = 4;

/// Told how a sweep's runs progress (the CLI draws a progress bar from it). Sweep() calls it from
/// its worker threads, one call at a time.
class SweepObserver {
 public:
  virtual ~SweepObserver() = default;
  /// Before the first run: @p total runs are to be flown by this process.
  virtual void OnStart(long total) = 0;
  /// After each run: @p done runs finished so far, @p failed of them not completed.
  virtual void OnRunDone(long done, long failed, long total) = 0;
  /// After the last run (or the interruption), before the closing message.
  virtual void OnFinish() = 0;
};

/// What `formsim sweep` was asked to do.
struct SweepRequest {
  std::string study_path;
  std::string out_dir;             ///< --out (required)
  int jobs = 0;                    ///< --jobs; 0: the CPUs this process may use (AvailableCpuCount)
  /// --shard I/N (I 0-based): runs with index k mod N == I. When not given, the Slurm array
  /// variables are read (SweepShardFromEnvironment).
  std::optional<std::pair<long, long>> shard;
  bool resume = false;             ///< --resume: skip runs whose result.json is there
  bool collect = false;            ///< --collect: only build the tables and figures
  bool list = false;               ///< --list: print one command per run
  std::optional<std::string> run_id;  ///< --run-id: fly this run only
  bool plots = true;               ///< --no-plots clears it: no study figures
  SweepObserver* progress = nullptr;  ///< told of every finished run (none: nobody)
  std::string program = "formsim"; ///< the program --list names in its commands
};

/// "I/N" -> {I, N} with 0 <= I < N. @throws UsageError naming @p option otherwise.
std::pair<long, long> ParseShard(const std::string& text, const std::string& option);

/// The shard of a Slurm job-array task: I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN (MIN is 0
/// when unset), N = SLURM_ARRAY_TASK_COUNT; nullopt unless ID and COUNT are both set.
/// @throws UsageError if they do not describe a contiguous array (I outside 0 .. N-1).
std::optional<std::pair<long, long>> SweepShardFromEnvironment();

/// Runs `formsim sweep` as @p request says; messages go to @p err, --list to @p out.
/// @return the exit status: 0 (every run asked for has a result, whatever its status),
///         kExitRunsMissing (--collect: some runs have none), 130/143 when @p stop was set (the
///         caller maps the signal), 1 when figures could not be drawn.
/// @throws ScenarioLoadError for a bad study file, UsageError for a bad option or folder
///         (nothing written).
int Sweep(const SweepRequest& request, const std::atomic<bool>* stop, std::ostream& out,
          std::ostream& err);

}  // namespace formsim
