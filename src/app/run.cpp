#include "formsim/app/run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <system_error>
#include <thread>
#include <utility>

#include "formsim/app/data_dir.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/app/plot.hpp"
#include "formsim/app/video.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/summary.hpp"
#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/sim/run_statistics.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

/// A one-line progress display, redrawn at most five times a second.
class ProgressLine final : public StepObserver {
 public:
  explicit ProgressLine(double duration_s) : duration_s_(duration_s) {}
  void OnStep(const StepView& view) override {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\rformsim: t = %7.1f / %.1f s (%3.0f%%)", view.t_s, duration_s_,
                 100.0 * view.t_s / duration_s_);
  }
  void OnFinish(const StepView&, const RunOutcome&) override { std::fprintf(stderr, "\r\033[K"); }

 private:
  double duration_s_;
  std::chrono::steady_clock::time_point last_{};
};

void RemoveFiles(const std::vector<std::string>& paths) {
  std::error_code ec;
  for (const std::string& path : paths) fs::remove(path, ec);
}

/// What an earlier run wrote into @p dir (for --force), besides its summary.json and any leftover
/// "*.partial" (PrepareRunFolder removes those itself, the summary first): the files that summary
/// lists and the fixed output names. Other files are the user's and stay.
std::vector<std::string> OldRunOutputs(const fs::path& dir) {
  std::vector<std::string> names = {"scenario.resolved.yaml", "timeseries.csv",
                                    "summary.draft.json"};
  {
    std::ifstream in(dir / "summary.json");
    const nlohmann::json old = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (old.is_object() && old.contains("files") && old["files"].is_array()) {
      for (const nlohmann::json& f : old["files"]) {
        // Only plain names: a summary must not make --force delete anything outside the folder
        // (nor a *.partial: the new run's are being written while these go).
        if (f.is_string() && fs::path(f.get<std::string>()).filename() == f.get<std::string>() &&
            f.get<std::string>() != "." && f.get<std::string>() != ".." &&
            fs::path(f.get<std::string>()).extension() != ".partial") {
          names.push_back(f.get<std::string>());
        }
      }
    }
  }
  std::vector<std::string> paths;
  for (const std::string& name : names) paths.push_back((dir / name).string());
  return paths;
}

}  // namespace

std::string LocalTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &local);
  return buf;
}

std::string UnusedFolderName(const std::string& base) {
  std::string dir = base;
  for (int i = 2; fs::exists(dir); ++i) dir = base + "-" + std::to_string(i);
  return dir;
}

std::string PrepareRunFolder(const std::optional<std::string>& requested, const Scenario& scenario,
                             const std::string& plant, bool force,
                             std::vector<std::string>* old_outputs) {
  const std::string dir =
      requested ? *requested
                : UnusedFolderName("runs/" + scenario.name + "-" + plant + "-" + LocalTimestamp());
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw UsageError("--out " + dir + ": exists and is not a folder");
    if (!fs::is_empty(dir, ec) && !force) {
      throw UsageError("--out " + dir +
                       ": the folder exists and is not empty (use --force to overwrite its run)");
    }
    // An old summary.json would make the folder look complete while the new run writes, and an
    // old figure would look like this run's: all go before the new run writes an output. The
    // summary goes first, then old *.partial files (before the new run makes any; its own never
    // pass for results), then the rest, here or by the caller.
    if (force) {
      std::vector<std::string> old = OldRunOutputs(dir);  // from the summary: read it first
      std::error_code remove_ec;
      fs::remove(fs::path(dir) / "summary.json", remove_ec);
      for (const fs::directory_entry& e : fs::directory_iterator(dir, remove_ec)) {
        if (e.path().extension() == ".partial") fs::remove(e.path(), remove_ec);
      }
      if (old_outputs != nullptr) {
        *old_outputs = std::move(old);
      } else {
        RemoveFiles(old);
      }
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("--out " + dir + ": cannot create the folder (" + ec.message() + ")");
  if (::access(dir.c_str(), W_OK) != 0) throw UsageError("--out " + dir + ": the folder is not writable");
  return dir;
}

// A job on its own thread: Wait() joins it and rethrows what it threw; the destructor joins it
// too (a session that throws before Finish), so the thread never outlives what it reads.
class BackgroundJob {
 public:
  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  ~BackgroundJob() {
    if (thread_.joinable()) thread_.join();
  }
  void Start(std::function<void()> job) {
    thread_ = std::thread([this, job = std::move(job)] {
      try {
        job();
      } catch (...) {
        error_ = std::current_exception();
      }
    });
  }
  void Wait() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::thread thread_;
  std::exception_ptr error_;
};

struct RunSession::Parts {
  Parts(const Scenario& s, const RunRequest& r)
      : request(r), models(DataDir() + "/models", s.dynamic.airframe) {}
  RunRequest request;
  ModelFiles models;
  Scenario scenario;  ///< the given one, resolved for the plant (ScenarioForPlant)
  std::unique_ptr<VideoRecorder> video;
  std::unique_ptr<RunStatistics> statistics;
  std::unique_ptr<TimeseriesRecorder> timeseries;
  std::shared_ptr<TimeseriesTable> table;  ///< the in-memory run's timeseries
  std::unique_ptr<ProgressLine> progress;
  bool finished = false;
  /// Writes scenario.resolved.yaml while the run goes (last: joined before the rest goes).
  BackgroundJob resolved_yaml;
};

RunSession::RunSession(const Scenario& given, const RunRequest& request)
    : parts_(std::make_unique<Parts>(given, request)) {
  // The scenario is resolved here, once: the plant, the contact report and the video get configs,
  // and share one reading of the model files (every run needs the airframe's span); the safety
  // block becomes the team's safety stage for this plant.
  Parts& p = *parts_;
  try {
    p.scenario = ScenarioForPlant(given, request.plant, p.models);
  } catch (const ScenarioError& e) {
    throw UsageError(std::string(e.what()) + " (on the " + request.plant + " plant)");
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("dynamic.airframe: ") + e.what());
  }
  const Scenario& scenario = p.scenario;
  std::unique_ptr<Plant> plant;
  try {
    plant = MakePlant(scenario, request.plant, p.models);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--plant ") + request.plant + ": " + e.what());
  }
  double airframe_span_m = 0.0;
  try {
    airframe_span_m = p.models.airframe().span_m();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("dynamic.airframe: ") + e.what());
  }
  // The video's checks (ffmpeg on PATH, camera, paths, OSMesa) come before anything is written.
  if (request.video.enabled()) p.video = PrepareVideo(scenario, request.plant, request.video, p.models);
  if (request.in_memory && request.plots) {
    throw UsageError("figures need a run folder: an in-memory run writes none");
  }
  std::vector<std::string> old_outputs;  // an earlier run's, with --force
  if (!request.in_memory) {
    out_dir_ = PrepareRunFolder(request.out_dir, scenario, request.plant, request.force, &old_outputs);
  }
  const fs::path dir(out_dir_);

  // Emitting the resolved scenario (yaml-cpp) costs about as much as the rest of the start-up,
  // and nothing in the run reads it: it is written on another thread, which Finish() waits for
  // before any output of the run is committed (its error, if any, ends the run there). The same
  // thread first removes an earlier run's outputs (--force): freeing the pages of an old
  // timeseries.csv took about 0.5 ms of the start-up.
  if (!request.in_memory) {
    p.resolved_yaml.Start([path = (dir / "scenario.resolved.yaml").string(), &scenario,
                           old = std::move(old_outputs)] {
      RemoveFiles(old);
      WriteFileAtomically(path, ScenarioToYaml(scenario));
    });
  }

  simulation_ = std::make_unique<Simulation>(scenario, std::move(plant));
  if (request.formation_law) simulation_->SetFormationLaw(request.formation_law);
  // Every outer step, on every plant; the figures of merit at the timeseries' instants.
  p.statistics = std::make_unique<RunStatistics>(airframe_span_m, scenario.output.log_every);
  if (request.timeseries && request.in_memory) {
    p.table = std::make_shared<TimeseriesTable>(scenario, simulation_->plant());
  } else if (request.timeseries) {
    p.timeseries = std::make_unique<TimeseriesRecorder>((dir / "timeseries.csv").string(),
                                                        scenario, simulation_->plant());
  }
  p.progress = std::make_unique<ProgressLine>(scenario.duration_s);
  simulation_->AddObserver(p.statistics.get());
  if (p.timeseries) simulation_->AddObserver(p.timeseries.get());
  if (p.table) simulation_->AddObserver(p.table.get());
  if (request.progress) simulation_->AddObserver(p.progress.get());
  for (StepObserver* o : request.observers) simulation_->AddObserver(o);
  if (p.video) simulation_->AddObserver(p.video.get());  // closes its video in OnFinish, also when stopped
}

RunSession::~RunSession() = default;

RunResult RunSession::Finish(const std::atomic<bool>* stop) {
  Parts& p = *parts_;
  if (p.finished) throw std::logic_error("RunSession::Finish called twice");
  p.finished = true;
  const RunRequest& request = p.request;
  const fs::path dir(out_dir_);
  RunResult result;
  result.out_dir = out_dir_;
  // The earlier run's outputs are gone and the resolved scenario is written before any output
  // is committed (the video's, in the observers' OnFinish, is the first); its error, if any,
  // ends the run once the observers have finished.
  std::exception_ptr resolved_error;
  try {
    p.resolved_yaml.Wait();
  } catch (...) {
    resolved_error = std::current_exception();
  }
  result.outcome = simulation_->Finish();
  if (resolved_error) std::rethrow_exception(resolved_error);
  if (p.timeseries) p.timeseries->Commit();
  result.summary = MakeSummary(*simulation_, result.outcome, *p.statistics);
  if (const auto mjcf = p.models.mjcf()) result.airframe_rewrites = mjcf->rewrites;
  if (const auto contacts = AirframeContactWarning(p.statistics->airframe_contacts())) {
    result.contact_warning = *contacts + " on the " + request.plant +
                             " plant; see airframe_contacts in " +
                             (request.in_memory ? std::string("the summary")
                                                : (dir / "summary.json").string());
  }

  // After an interruption the user wants the program to end: no figures.
  const bool stopping = stop != nullptr && stop->load();
  if (request.plots && !stopping && result.outcome.status != RunStatus::kInterrupted) {
    // The figures read summary.json; give them a copy under another name, then write the real
    // one last.
    const std::string draft = (dir / "summary.draft.json").string();
    WriteFileAtomically(draft, result.summary.dump(2) + "\n");
    try {
      result.figures = PlotRun(result.out_dir);
    } catch (const std::exception& e) {
      result.warning = std::string("figures not written: ") + e.what();
    }
    std::remove(draft.c_str());
  }
  if (p.video) {
    for (const std::string& e : p.video->errors()) {
      result.warning = (result.warning ? *result.warning + "; " : std::string()) + e;
    }
  }
  if (request.in_memory) {
    result.table = std::move(p.table);
    return result;  // nothing written: no "files" to list
  }
  nlohmann::json& files = result.summary["files"];
  files = nlohmann::json::array({"scenario.resolved.yaml"});
  if (p.timeseries) files.push_back("timeseries.csv");
  for (const std::string& f : result.figures) files.push_back(fs::path(f).filename().string());
  files.push_back("summary.json");
  WriteFileAtomically((dir / "summary.json").string(), result.summary.dump(2) + "\n");
  return result;
}

RunResult RunScenario(const Scenario& scenario, const RunRequest& request,
                      const std::atomic<bool>* stop) {
  RunSession session(scenario, request);
  Simulation& simulation = session.simulation();
  simulation.Start();
  simulation.Advance(scenario.step_count(), stop);
  return session.Finish(stop);
}

int ExitStatus(const RunOutcome& outcome, int signal_number) {
  switch (outcome.status) {
    case RunStatus::kCompleted: return 0;
    case RunStatus::kDiverged: return 3;
    case RunStatus::kInterrupted: return 128 + (signal_number > 0 ? signal_number : 2);
  }
  return 1;
}

}  // namespace formsim
