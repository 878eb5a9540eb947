#pragma once
/// @file
/// `formsim run`: a scenario on a plant, written to a run folder.

#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/sim/scenario.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// An input problem found before any work started (bad scenario, option or output folder):
/// exit status 2, nothing written.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Video of a run: `formsim run --video/--frames/--still ...`. See render/ and
/// app/video.hpp.
struct VideoRequest {
  std::optional<std::string> video_path;  ///< --video FILE.mp4 (H.264 through ffmpeg)
  std::optional<std::string> frames_dir;  ///< --frames DIR: frame_000000.png, ...
  std::optional<std::string> still_path;  ///< --still FILE.png: the last frame
  int width = 1280;                       ///< --resolution WxH
  int height = 720;
  double fps = 30.0;                      ///< --fps
  std::optional<double> speed;            ///< --speed: simulated s per video s; default duration / 30
  std::string camera = "top";             ///< --camera top|chase|NAME
  std::optional<std::string> ghost;       ///< --ghost kinematic
  int encoder_nice = 19;                  ///< --encoder-nice: ffmpeg runs this much nicer (0..19)
  /// True if any output is asked for.
  bool enabled() const { return video_path || frames_dir || still_path; }
};

/// What `formsim run` was asked to do (apart from the scenario itself).
struct RunRequest {
  std::string plant = "kinematic";     ///< --plant
  std::optional<std::string> out_dir;  ///< --out; default runs/<scenario>-<plant>-<time>
  bool force = false;                  ///< --force: reuse an existing run folder
  bool plots = true;                   ///< --no-plots clears it
  bool timeseries = true;              ///< false: no timeseries.csv (a study's summary-only runs)
  /// No folder and no file: the timeseries stays in memory (RunResult::table, unless
  /// `timeseries` is false) and the summary in RunResult::summary. Needs `plots` false; out_dir
  /// and force are ignored. A video, if asked for, is still written.
  bool in_memory = false;
  bool progress = false;               ///< a progress line on stderr (when it is a terminal)
  /// Extra observers of the simulation loop (not owned), e.g. a comparison's recorder.
  std::vector<StepObserver*> observers;
  VideoRequest video;
  /// Replaces the consensus command (FormationTeam::SetFormationLaw); empty: the report's law.
  FormationLaw formation_law;
};

class TimeseriesTable;

struct RunResult {
  std::string out_dir;  ///< "" for an in-memory run
  RunOutcome outcome;
  nlohmann::json summary;
  std::vector<std::string> figures;   ///< PNGs written by the plot step
  std::optional<std::string> warning; ///< a non-fatal problem (a figure that failed, say)
  /// "N airframe contacts (closest ..., pair i-j at t s) on the P plant; see airframe_contacts in
  /// DIR/summary.json" when pairs came closer than the airframe span. A finding about the run,
  /// not a failure: unlike `warning`, it leaves the exit status alone.
  std::optional<std::string> contact_warning;
  /// An MJCF airframe's rewrites on its way into the team scene (mujoco/mjcf_import.hpp), which
  /// `formsim run` prints; empty for a preset.
  std::vector<std::string> airframe_rewrites;
  /// The timeseries of an in-memory run (RunRequest::in_memory), else null.
  std::shared_ptr<TimeseriesTable> table;
};

/// Local time as YYYYmmdd-HHMMSS, for default folder names.
std::string LocalTimestamp();

/// @p base if nothing of that name exists, else the first of "<base>-2", "<base>-3", ... that
/// does not: a default folder name that never reuses an earlier run's folder.
std::string UnusedFolderName(const std::string& base);

/// The folder a run writes to: @p requested, or a new one under runs/ named after the scenario,
/// plant and local time. With @p force, an earlier run's outputs there are removed: its
/// summary.json and *.partial files at once, the others too unless @p old_outputs is given (they
/// are then listed in it, for the caller to remove before it commits an output of its own).
/// @throws UsageError if it exists and is not empty (unless @p force), or cannot be created.
std::string PrepareRunFolder(const std::optional<std::string>& requested, const Scenario& scenario,
                             const std::string& plant, bool force,
                             std::vector<std::string>* old_outputs = nullptr);

/// One run in progress, in the pieces RunScenario() is made of, for callers that step the
/// simulation themselves (the Python API): the constructor does everything before the loop
/// (plant, video checks, folder, scenario.resolved.yaml, observers), simulation() is the loop, and
/// Finish() everything after it (timeseries.csv, figures, summary.json).
class RunSession {
 public:
  /// @throws UsageError for a bad plant or folder; std::runtime_error for I/O failures.
  RunSession(const Scenario& scenario, const RunRequest& request);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// The loop, with the run's observers attached; Start() it, Advance() it, then call Finish().
  Simulation& simulation() { return *simulation_; }
  const std::string& out_dir() const { return out_dir_; }

  /// Ends the simulation (Simulation::Finish()) if it has not been finished, then writes the
  /// outputs. @p stop as for RunScenario (no figures once it is set). Call once.
  RunResult Finish(const std::atomic<bool>* stop = nullptr);

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<Simulation> simulation_;
  std::string out_dir_;
};

/// Runs @p scenario as @p request says. Files in the folder, in order of writing:
/// scenario.resolved.yaml, timeseries.csv (rows appended while running), figures, summary.json
/// last, so summary.json's presence means the run's files are complete.
/// @p stop is polled at every step (signal handlers set it).
/// @throws UsageError for a bad plant or folder; std::runtime_error for I/O failures.
RunResult RunScenario(const Scenario& scenario, const RunRequest& request,
                      const std::atomic<bool>* stop = nullptr);

/// Exit status for an outcome: 0 completed, 3 diverged, 130 interrupted (143 after SIGTERM).
int ExitStatus(const RunOutcome& outcome, int signal_number);

}  // namespace formsim
