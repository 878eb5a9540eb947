#include "formsim/app/run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>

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

/// Removes what an earlier run wrote into @p dir (for --force): summary.json first, so that the
/// folder stops looking complete before anything else changes, then the files that summary
/// listed, the fixed output names and any leftover "*.partial". Other files are the user's and
/// stay.
void RemoveOldRun(const fs::path& dir) {
  std::vector<std::string> names = {"scenario.resolved.yaml", "timeseries.csv",
                                    "summary.draft.json"};
  {
    std::ifstream in(dir / "summary.json");
    const nlohmann::json old = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (old.is_object() && old.contains("files") && old["files"].is_array()) {
      for (const nlohmann::json& f : old["files"]) {
        // Only plain names: a summary must not make --force delete anything outside the folder.
        if (f.is_string() && fs::path(f.get<std::string>()).filename() == f.get<std::string>() &&
            f.get<std::string>() != "." && f.get<std::string>() != "..") {
          names.push_back(f.get<std::string>());
        }
      }
    }
  }
  std::error_code ec;
  fs::remove(dir / "summary.json", ec);
  for (const std::string& name : names) fs::remove(dir / name, ec);
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".partial") fs::remove(e.path(), ec);
  }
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
                             const std::string& plant, bool force) {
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
    // old figure would look like this run's.
    if (force) RemoveOldRun(dir);
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("--out " + dir + ": cannot create the folder (" + ec.message() + ")");
  if (::access(dir.c_str(), W_OK) != 0) throw UsageError("--out " + dir + ": the folder is not writable");
  return dir;
}

RunResult RunScenario(const Scenario& given, const RunRequest& request,
                      const std::atomic<bool>* stop) {
  // The scenario is resolved here, once: the plant, the contact report and the video get configs,
  // and share one reading of the model files (every run needs the airframe's span); the safety
  // block becomes the team's safety stage for this plant.
  ModelFiles models(DataDir() + "/models", given.dynamic.airframe);
  Scenario resolved;
  try {
    resolved = ScenarioForPlant(given, request.plant, models);
  } catch (const ScenarioError& e) {
    throw UsageError(std::string(e.what()) + " (on the " + request.plant + " plant)");
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("dynamic.airframe: ") + e.what());
  }
  const Scenario& scenario = resolved;
  std::unique_ptr<Plant> plant;
  try {
    plant = MakePlant(scenario, request.plant, models);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--plant ") + request.plant + ": " + e.what());
  }
  double airframe_span_m = 0.0;
  try {
    airframe_span_m = models.airframe().span_m();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("dynamic.airframe: ") + e.what());
  }
  // The video's checks (ffmpeg on PATH, camera, paths, OSMesa) come before anything is written.
  std::unique_ptr<VideoRecorder> video;
  if (request.video.enabled()) video = PrepareVideo(scenario, request.plant, request.video, models);
  RunResult result;
  result.out_dir = PrepareRunFolder(request.out_dir, scenario, request.plant, request.force);
  const fs::path dir(result.out_dir);

  WriteFileAtomically((dir / "scenario.resolved.yaml").string(), ScenarioToYaml(scenario));

  Simulation simulation(scenario, std::move(plant));
  RunStatistics statistics(airframe_span_m);  // every outer step, on every plant
  TimeseriesRecorder timeseries((dir / "timeseries.csv").string(), scenario, simulation.plant());
  ProgressLine progress(scenario.duration_s);
  simulation.AddObserver(&statistics);
  simulation.AddObserver(&timeseries);
  if (request.progress) simulation.AddObserver(&progress);
  for (StepObserver* o : request.observers) simulation.AddObserver(o);
  if (video) simulation.AddObserver(video.get());  // closes its video in OnFinish, also when stopped

  result.outcome = simulation.Run(stop);
  timeseries.Commit();
  result.summary = MakeSummary(simulation, result.outcome, statistics);
  if (const auto contacts = AirframeContactWarning(statistics.airframe_contacts())) {
    result.contact_warning = *contacts + " on the " + request.plant +
                             " plant; see airframe_contacts in " +
                             (dir / "summary.json").string();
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
  if (video) {
    for (const std::string& e : video->errors()) {
      result.warning = (result.warning ? *result.warning + "; " : std::string()) + e;
    }
  }
  nlohmann::json& files = result.summary["files"];
  files = nlohmann::json::array({"scenario.resolved.yaml", "timeseries.csv"});
  for (const std::string& f : result.figures) files.push_back(fs::path(f).filename().string());
  files.push_back("summary.json");
  WriteFileAtomically((dir / "summary.json").string(), result.summary.dump(2) + "\n");
  return result;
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
