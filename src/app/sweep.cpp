#include "formsim/app/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/plot.hpp"
#include "formsim/app/run.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/scenario.hpp"
#include "formsim/sim/worker_pool.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

/// What the sweep needs to fly a run: the base scenario's text and the loader's checks per plant.
struct Base {
  std::string text;
  std::string source;
  std::map<std::string, ScenarioContext> contexts;  ///< per plant
};

Scenario LoadRunScenario(const Base& base, const std::vector<std::string>& overrides,
                         const std::string& plant) {
  return LoadScenarioText(base.text, base.source, overrides, base.contexts.at(plant));
}

/// Checks what can be checked before any run: `set` on the base scenario, and that each swept
/// key takes at least one of its values (a value that fails only for some grid points makes
/// those runs rows with status "invalid"; a key that fails for all is a mistake in the file).
void CheckStudyKeys(const Study& study, const Base& base) {
  const std::string plant = study.plants.front();
  try {
    LoadRunScenario(base, study.set, plant);
  } catch (const ScenarioLoadError& e) {
    // Name the `set` entry the message is about, if it is one.
    const std::string message = e.what();
    for (size_t i = 0; i < study.set.size(); ++i) {
      if (message.rfind("--set " + study.set[i] + ":", 0) == 0) {
        throw ScenarioLoadError(study.set_where[i] + ": set." +
                                study.set[i].substr(0, study.set[i].find('=')) + ": " + message);
      }
    }
    throw ScenarioLoadError(study.source + ":1:1: scenario with the study's set: " + message);
  }
  for (const GridKey& g : study.grid) {
    std::string first_error;
    bool any = false;
    for (const StudyValue& v : g.values) {
      std::vector<std::string> o = study.set;
      o.push_back(g.key + "=" + v.yaml);
      try {
        LoadRunScenario(base, o, plant);
        any = true;
        break;
      } catch (const ScenarioLoadError& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
    if (!any) throw ScenarioLoadError(g.where + ": grid." + g.key + ": no value works: " + first_error);
  }
  for (const RandomKey& k : study.random_keys) {
    std::vector<std::string> o = study.set;
    std::string value;
    for (size_t c = 0; c < k.lo.size(); ++c) value += (c ? ", " : "") + ShortestDouble(k.lo[c]);
    if (k.vector) value = "[" + value + "]";
    o.push_back(k.key + "=" + value);
    try {
      LoadRunScenario(base, o, plant);
    } catch (const ScenarioLoadError& e) {
      throw ScenarioLoadError(k.where + ": random.keys." + k.key + ": its lower bound fails: " +
                              e.what());
    }
  }
}

/// Flies one run into DIR/runs/<id>/ and writes its result.json last. Returns the result, or
/// nullopt when @p stop interrupted it (then no result is written: the run is still to do).
std::optional<nlohmann::json> FlyRun(const Study& study, const Base& base, const StudyRun& run,
                                     const fs::path& dir, const std::atomic<bool>* stop) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  fs::remove(dir / "result.json", ec);  // the run is not finished until its new result is there

  nlohmann::json result = {{"run_id", run.run_id},     {"index", run.index},
                           {"plant", run.plant},       {"overrides", run.overrides},
                           {"cells", run.cells},       {"status", "completed"}};
  result["command"] = "formsim run " + (dir / "scenario.resolved.yaml").string() + " --plant " + run.plant;
  StudyMetrics metrics;
  nlohmann::json vehicles = nlohmann::json::array();
  try {
    const Scenario scenario = LoadRunScenario(base, run.overrides, run.plant);
    RunRequest request;
    request.plant = run.plant;
    request.out_dir = dir.string();
    request.force = true;
    request.plots = false;
    request.timeseries = study.keep == StudyKeep::kAll;
    const RunResult flown = RunScenario(scenario, request, stop);
    if (flown.outcome.status == RunStatus::kInterrupted) return std::nullopt;
    result["status"] = ToString(flown.outcome.status);
    if (!flown.outcome.message.empty()) result["message"] = flown.outcome.message;
    metrics = MetricsFromSummary(flown.summary, StudyComparesLaws(study));
    for (const nlohmann::json& v : flown.summary["vehicles"]) {
      vehicles.push_back({{"id", v["id"]},
                          {"engage_time_s", v["engage_time_s"]},
                          {"bias_error_at_engage_ratio", v["bias_error_at_engage_ratio"]}});
    }
    if (study.keep == StudyKeep::kNone) fs::remove(dir / "summary.json", ec);
  } catch (const ScenarioLoadError& e) {
    result["status"] = "invalid";
    result["message"] = e.what();
    for (const char* name : {"scenario.resolved.yaml", "summary.json", "timeseries.csv"}) {
      fs::remove(dir / name, ec);
    }
  } catch (const WriteError&) {
    throw;  // a full disk is not the run's result: no result.json, and the sweep fails
  } catch (const std::exception& e) {
    if (stop != nullptr && stop->load()) return std::nullopt;
    result["status"] = "failed";
    result["message"] = e.what();
  }
  result["metrics"] = MetricsJson(metrics, StudyComparesLaws(study));
  result["vehicles"] = vehicles;
  WriteFileAtomically((dir / "result.json").string(), result.dump(1) + "\n");
  return result;
}

/// @throws UsageError if @p out_dir holds a study.json of another study (other runs, columns,
/// keep or scenario file) than @p study_text.
void CheckSameStudy(const fs::path& out_dir, const std::string& study_text) {
  if (const std::optional<std::string> key = StudyFolderConflict(out_dir.string(), study_text)) {
    throw UsageError("--out " + out_dir.string() + ": holds another study (its study.json " +
                     "differs in '" + *key + "'); use another folder");
  }
}

/// Writes study.json, which every shard of the study writes into the shared folder.
void WriteStudyJson(const fs::path& out_dir, const std::string& study_text) {
  WriteFileAtomically((out_dir / "study.json").string(), study_text, PartialName::kPerProcess);
}

/// Counts the finished runs for the closing message and tells the request's observer.
class RunCounter {
 public:
  RunCounter(SweepObserver* observer, long total) : observer_(observer), total_(total) {
    if (observer_ != nullptr) observer_->OnStart(total_);
  }
  void Done(bool failed) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failed_;
    if (observer_ != nullptr) observer_->OnRunDone(done_, failed_, total_);
  }
  void Finish() {
    if (observer_ != nullptr) observer_->OnFinish();
  }
  long done() const { return done_; }
  long failed() const { return failed_; }

 private:
  SweepObserver* observer_;
  long total_;
  std::mutex mutex_;
  long done_ = 0;
  long failed_ = 0;
};

}  // namespace

std::pair<long, long> ParseShard(const std::string& text, const std::string& option) {
  long i = -1, n = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%ld/%ld%c", &i, &n, &extra) != 2 || n < 1 || i < 0 || i >= n) {
    throw UsageError(option + " " + text +
                     ": expected I/N with 0 <= I < N (shards are numbered from 0), e.g. 0/3");
  }
  return {i, n};
}

std::optional<std::pair<long, long>> SweepShardFromEnvironment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr || count == nullptr || *id == '\0' || *count == '\0') return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  char* end = nullptr;
  const long task = std::strtol(id, &end, 10);
  const bool id_ok = *end == '\0';
  const long n = std::strtol(count, &end, 10);
  const bool count_ok = *end == '\0';
  long first = 0;
  bool min_ok = true;
  if (min != nullptr && *min != '\0') {
    first = std::strtol(min, &end, 10);
    min_ok = *end == '\0';
  }
  const long i = task - first;
  if (!id_ok || !count_ok || !min_ok || n < 1 || i < 0 || i >= n) {
    throw UsageError(std::string("SLURM_ARRAY_TASK_ID=") + id + ", SLURM_ARRAY_TASK_MIN=" +
                     (min ? min : "(unset)") + ", SLURM_ARRAY_TASK_COUNT=" + count +
                     ": not a contiguous job array (use --array=0-N or give --shard I/N)");
  }
  return std::make_pair(i, n);
}

int Sweep(const SweepRequest& request, const std::atomic<bool>* stop, std::ostream& out,
          std::ostream& err) {
  const Study study = LoadStudyFile(request.study_path, PlantNames());
  const std::vector<StudyRun> runs = ExpandStudy(study);
  if (request.out_dir.empty()) throw UsageError("--out DIR is required");
  const fs::path out_dir(request.out_dir);

  // Which runs this process is about.
  std::optional<std::pair<long, long>> shard = request.shard;
  if (!shard && !request.run_id) shard = SweepShardFromEnvironment();
  std::vector<const StudyRun*> mine;
  for (const StudyRun& run : runs) {
    if (request.run_id) {
      if (run.run_id == *request.run_id) mine.push_back(&run);
    } else if (!shard || run.index % shard->second == shard->first) {
      mine.push_back(&run);
    }
  }
  if (request.run_id && mine.empty()) {
    throw UsageError("--run-id " + *request.run_id + ": no such run (ids are " + runs.front().run_id +
                     " .. " + runs.back().run_id + ")");
  }

  const std::vector<std::string> columns = RunsCsvColumns(study);
  const std::string study_text = StudyJson(study, runs, columns).dump(1) + "\n";

  // The base scenario and the checks that need it, before anything is written or listed: a
  // study that a sweep refuses gets no commands either (each would fail under GNU parallel).
  Base base;
  if (!request.collect) {
    if (study.scenario_path) {
      base.text = ReadInputFile(*study.scenario_path, "scenario");
      base.source = *study.scenario_path;
    } else {
      base.text = ScenarioToYaml(ReportScenario());
      base.source = kBuiltInScenarioSource;
    }
    for (const std::string& plant : study.plants) base.contexts[plant] = ScenarioContextFor({plant});
    CheckStudyKeys(study, base);
  }

  if (request.list) {
    // One command per run (or per run still to do, with --resume), absolute paths so that GNU
    // parallel may start them from anywhere; each writes the same files as a sweep does.
    const std::string program = ShellQuote(request.program);
    const std::string study_path = ShellQuote(fs::absolute(request.study_path).string());
    const std::string out_path = ShellQuote(fs::absolute(out_dir).string());
    for (const StudyRun* run : mine) {
      if (request.resume && ReadStudyResult((out_dir / "runs").string(), *run)) continue;
      out << program << " sweep " << study_path << " --out " << out_path << " --run-id "
          << run->run_id << "\n";
    }
    return 0;
  }

  if (request.collect) {
    if (!fs::is_directory(out_dir)) throw UsageError("--out " + out_dir.string() + ": no such study folder");
    CheckSameStudy(out_dir, study_text);
    const std::vector<std::string> missing = WriteStudyTables(study, runs, out_dir.string());
    WriteStudyJson(out_dir, study_text);
    int status = 0;
    if (request.plots && missing.size() < runs.size()) {
      try {
        PlotStudy(out_dir.string());
      } catch (const std::exception& e) {
        err << "formsim: warning: study figures not written: " << e.what() << "\n";
        status = 1;
      }
    }
    err << "formsim sweep: " << (runs.size() - missing.size()) << " of " << runs.size()
        << " runs collected into " << (out_dir / "runs.csv").string() << "\n";
    if (!missing.empty()) {
      err << "formsim sweep: " << missing.size() << " runs missing:";
      for (const std::string& id : missing) err << " " << id;
      err << "\n";
      return kExitRunsMissing;
    }
    return status;
  }

  // The folder: a new one, or one holding this very study (shards share it).
  std::error_code ec;
  CheckSameStudy(out_dir, study_text);
  if (!fs::exists(out_dir / "study.json", ec) && fs::exists(out_dir, ec) &&
      !fs::is_directory(out_dir, ec)) {
    throw UsageError("--out " + out_dir.string() + ": exists and is not a folder");
  }
  fs::create_directories(out_dir / "runs", ec);
  if (ec) throw UsageError("--out " + out_dir.string() + ": cannot create the folder (" + ec.message() + ")");
  if (::access(out_dir.c_str(), W_OK) != 0) throw UsageError("--out " + out_dir.string() + ": not writable");
  WriteStudyJson(out_dir, study_text);

  std::vector<const StudyRun*> todo;
  long skipped = 0;
  for (const StudyRun* run : mine) {
    if (request.resume && ReadStudyResult((out_dir / "runs").string(), *run)) {
      ++skipped;
      continue;
    }
    todo.push_back(run);
  }

  const int jobs = std::max(1, std::min<int>(ResolveThreadCount(request.jobs),
                                             static_cast<int>(std::max<size_t>(1, todo.size()))));
  RunCounter progress(request.progress, static_cast<long>(todo.size()));
  std::atomic<long> interrupted{0};
  std::mutex error_mutex;
  std::string first_error;
  // Each call flies one run; the pool's threads take the runs in order, a new one as soon as
  // one is done. Once stopped, the calls left return at once.
  WorkerPool pool(jobs);
  pool.ParallelFor(static_cast<int>(todo.size()), [&](int k) {
    if (stop != nullptr && stop->load()) return;
    const StudyRun& run = *todo[static_cast<size_t>(k)];
    try {
      const std::optional<nlohmann::json> result =
          FlyRun(study, base, run, out_dir / "runs" / run.run_id, stop);
      if (!result) {
        ++interrupted;
        return;
      }
      progress.Done((*result)["status"] != "completed");
    } catch (const std::exception& e) {  // the result file itself could not be written
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (first_error.empty()) first_error = run.run_id + ": " + e.what();
      progress.Done(true);
    }
  });
  progress.Finish();

  if (!first_error.empty()) throw WriteError("result not written: " + first_error);
  const bool stopped = (stop != nullptr && stop->load()) || interrupted.load() > 0;
  err << "formsim sweep: " << progress.done() << " runs flown (" << progress.failed()
      << " not completed), " << skipped << " already done, " << runs.size() << " in the study"
      << (shard ? ", shard " + std::to_string(shard->first) + "/" + std::to_string(shard->second)
                : std::string())
      << (stopped ? "; interrupted" : "") << "\n";
  if (stopped) return 130;  // the caller maps the signal (130 SIGINT, 143 SIGTERM)

  // A whole sweep ends with its table and figures; shards and single runs leave that to
  // --collect, since other shards may still be writing.
  if (!shard && !request.run_id) {
    const std::vector<std::string> missing = WriteStudyTables(study, runs, out_dir.string());
    if (request.plots) {
      try {
        PlotStudy(out_dir.string());
      } catch (const std::exception& e) {
        err << "formsim: warning: study figures not written: " << e.what() << "\n";
        return 1;
      }
    }
    if (!missing.empty()) {
      err << "formsim sweep: " << missing.size() << " runs missing\n";
      return kExitRunsMissing;
    }
    out << (out_dir / "runs.csv").string() << "\n";
  }
  return 0;
}

}  // namespace formsim
