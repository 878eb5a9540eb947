#include "formsim/app/sweep.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/plot.hpp"
#include "formsim/app/run.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/scenario.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

const char* KeepName(StudyKeep keep) {
  switch (keep) {
    case StudyKeep::kNone: return "none";
    case StudyKeep::kSummary: return "summary";
    case StudyKeep::kAll: return "all";
  }
  return "summary";
}

/// The CPUs this process may run on (Slurm and taskset restrict them), at least 1.
int AvailableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

/// @p text quoted for a POSIX shell when it holds anything but safe characters.
std::string ShellQuote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=:,+@%") == std::string::npos) {
    return text;
  }
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// A CSV field, quoted when it holds a comma, quote or line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string NumberCell(const std::optional<double>& v) { return v ? ShortestDouble(*v) : ""; }

std::optional<double> NumberOrEmpty(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

nlohmann::json JsonOrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// Writes @p content to @p path through a temporary name unique to this process, so that shards
/// writing the same file into a shared folder never write into one temporary file.
void WriteSharedFile(const fs::path& path, const std::string& content) {
  const fs::path temp = path.string() + "." + std::to_string(::getpid()) + ".partial";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + temp.string() + ": " + ec.message());
}

/// The study with everything a shard, --collect and a reader need: its keys, counts and runs.
/// Its text is the same whichever shard writes it (no times, no process ids).
nlohmann::json StudyJson(const Study& study, const std::vector<StudyRun>& runs,
                         const std::vector<std::string>& columns) {
  nlohmann::json j;
  j["name"] = study.name;
  j["description"] = study.description;
  j["scenario"] = study.scenario_path ? nlohmann::json(*study.scenario_path)
                                      : nlohmann::json(kBuiltInScenarioSource);
  j["plants"] = study.plants;
  j["set"] = study.set;
  nlohmann::json grid = nlohmann::json::array();
  for (const GridKey& g : study.grid) {
    nlohmann::json values = nlohmann::json::array();
    for (const StudyValue& v : g.values) values.push_back(v.cell);
    grid.push_back({{"key", g.key}, {"values", values}});
  }
  j["grid"] = grid;
  nlohmann::json random_keys = nlohmann::json::array();
  for (const RandomKey& k : study.random_keys) {
    random_keys.push_back({{"key", k.key},
                           {"kind", k.kind == RandomKey::Kind::kUniform ? "uniform" : "integers"},
                           {"lo", k.lo},
                           {"hi", k.hi},
                           {"vector", k.vector}});
  }
  j["random"] = {{"count", study.random_count}, {"seed", study.random_seed}, {"keys", random_keys}};
  j["keep"] = KeepName(study.keep);
  long grid_points = 1;
  for (const GridKey& g : study.grid) grid_points *= static_cast<long>(g.values.size());
  j["counts"] = {{"grid_points", grid_points},
                 {"samples", std::max(1, study.random_count)},
                 {"plants", study.plants.size()},
                 {"runs", runs.size()}};
  j["swept_keys"] = SweptKeys(study);
  j["columns"] = columns;
  nlohmann::json list = nlohmann::json::array();
  for (const StudyRun& r : runs) {
    list.push_back({{"run_id", r.run_id},
                    {"plant", r.plant},
                    {"grid_index", r.grid_index},
                    {"sample_index", r.sample_index},
                    {"overrides", r.overrides},
                    {"cells", r.cells}});
  }
  j["runs"] = list;
  return j;
}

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

nlohmann::json MetricsJson(const StudyMetrics& m) {
  return {{"engage_time_s_max", JsonOrNull(m.engage_time_s_max)},
          {"engage_time_s_min", JsonOrNull(m.engage_time_s_min)},
          {"edge_error_final_max_m", JsonOrNull(m.edge_error_final_max_m)},
          {"min_separation_m", JsonOrNull(m.min_separation_m)},
          {"time_to_5cm_s", JsonOrNull(m.time_to_5cm_s)},
          {"peak_excursion_mps", JsonOrNull(m.peak_excursion_mps)},
          {"wall_time_s", JsonOrNull(m.wall_time_s)}};
}

const char* const kMetricColumns[] = {"engage_time_s_max",      "engage_time_s_min",
                                      "edge_error_final_max_m", "min_separation_m",
                                      "time_to_5cm_s",          "peak_excursion_mps",
                                      "wall_time_s"};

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
    metrics = MetricsFromSummary(flown.summary);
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
  } catch (const std::exception& e) {
    if (stop != nullptr && stop->load()) return std::nullopt;
    result["status"] = "failed";
    result["message"] = e.what();
  }
  result["metrics"] = MetricsJson(metrics);
  result["vehicles"] = vehicles;
  WriteFileAtomically((dir / "result.json").string(), result.dump(1) + "\n");
  return result;
}

/// The run's result.json if it is there and belongs to this run of this study.
std::optional<nlohmann::json> ReadResult(const fs::path& runs_dir, const StudyRun& run) {
  std::ifstream in(runs_dir / run.run_id / "result.json");
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("run_id", "") != run.run_id || j.value("plant", "") != run.plant ||
      !j.contains("overrides") || j["overrides"] != nlohmann::json(run.overrides) ||
      !j.contains("status") || !j["status"].is_string()) {
    return std::nullopt;
  }
  return j;
}

/// A progress bar on stderr: runs done, failed, elapsed time and ETA, redrawn at most 5 times a
/// second.
class ProgressBar {
 public:
  ProgressBar(bool enabled, long total, std::ostream& err)
      : enabled_(enabled), total_(total), err_(err), start_(std::chrono::steady_clock::now()) {}
  void Done(bool failed) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failed_;
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done_ != total_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = done_ > 0 ? elapsed / static_cast<double>(done_) *
                                       static_cast<double>(total_ - done_)
                                 : 0.0;
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    char line[200];
    std::snprintf(line, sizeof(line), "\rformsim sweep: [%s%s] %ld/%ld done, %ld failed, ETA %.0f s",
                  std::string(static_cast<size_t>(filled), '#').c_str(),
                  std::string(static_cast<size_t>(width - filled), '.').c_str(), done_, total_,
                  failed_, eta);
    err_ << line << std::flush;
  }
  void Finish() {
    if (enabled_) err_ << "\r\033[K" << std::flush;
  }
  long done() const { return done_; }
  long failed() const { return failed_; }

 private:
  bool enabled_;
  long total_;
  std::ostream& err_;
  std::mutex mutex_;
  long done_ = 0;
  long failed_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
};

/// Builds runs.csv and vehicles.csv from the result files there are; returns the runs missing.
std::vector<std::string> WriteTables(const Study& study, const std::vector<StudyRun>& runs,
                                     const fs::path& out) {
  std::ostringstream table;
  std::ostringstream vehicles;
  const std::vector<std::string> columns = RunsCsvColumns(study);
  for (size_t c = 0; c < columns.size(); ++c) table << (c ? "," : "") << CsvField(columns[c]);
  table << "\n";
  vehicles << "run_id,plant,vehicle,engage_time_s,bias_error_at_engage_ratio,false_trigger\n";
  std::vector<std::string> missing;
  for (const StudyRun& run : runs) {
    const std::optional<nlohmann::json> result = ReadResult(out / "runs", run);
    if (!result) {
      missing.push_back(run.run_id);
      continue;
    }
    table << run.run_id << "," << CsvField(run.plant);
    for (const std::string& cell : run.cells) table << "," << CsvField(cell);
    table << "," << CsvField((*result)["status"].get<std::string>());
    const nlohmann::json metrics = result->value("metrics", nlohmann::json::object());
    for (const char* name : kMetricColumns) table << "," << NumberCell(NumberOrEmpty(metrics, name));
    table << "\n";
    for (const nlohmann::json& v : result->value("vehicles", nlohmann::json::array())) {
      const std::optional<double> engage = NumberOrEmpty(v, "engage_time_s");
      const std::optional<double> ratio = NumberOrEmpty(v, "bias_error_at_engage_ratio");
      vehicles << run.run_id << "," << CsvField(run.plant) << ","
               << (v.contains("id") ? v["id"].dump() : "") << "," << NumberCell(engage) << ","
               << NumberCell(ratio) << "," << (ratio ? (*ratio > 0.10 ? "1" : "0") : "") << "\n";
    }
  }
  WriteFileAtomically((out / "runs.csv").string(), table.str());
  WriteFileAtomically((out / "vehicles.csv").string(), vehicles.str());
  return missing;
}

/// @throws UsageError if @p out_dir holds a study.json of another study (other runs, columns,
/// keep or scenario file) than @p study_text.
void CheckSameStudy(const fs::path& out_dir, const std::string& study_text) {
  std::error_code ec;
  if (!fs::exists(out_dir / "study.json", ec)) return;
  std::ifstream in(out_dir / "study.json");
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json now = nlohmann::json::parse(study_text);
  for (const char* key : {"runs", "columns", "keep", "scenario"}) {
    if (!old.is_object() || old.value(key, nlohmann::json()) != now[key]) {
      throw UsageError("--out " + out_dir.string() + ": holds another study (its study.json " +
                       "differs in '" + key + "'); use another folder");
    }
  }
}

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

StudyMetrics MetricsFromSummary(const nlohmann::json& summary) {
  StudyMetrics m;
  bool all_engaged = true;
  for (const nlohmann::json& v : summary.value("vehicles", nlohmann::json::array())) {
    const std::optional<double> t = NumberOrEmpty(v, "engage_time_s");
    if (!t) {
      all_engaged = false;
    } else {
      m.engage_time_s_max = std::max(m.engage_time_s_max.value_or(*t), *t);
      m.engage_time_s_min = std::min(m.engage_time_s_min.value_or(*t), *t);
    }
    if (const std::optional<double> peak = NumberOrEmpty(v, "peak_bias_error_after_engage_mps")) {
      m.peak_excursion_mps = std::max(m.peak_excursion_mps.value_or(*peak), *peak);
    }
  }
  if (!all_engaged) m.engage_time_s_max.reset();
  for (const nlohmann::json& e : summary.value("edge_errors_final_m", nlohmann::json::array())) {
    if (!e.is_number()) continue;
    const double v = e.get<double>();
    m.edge_error_final_max_m = std::max(m.edge_error_final_max_m.value_or(v), v);
  }
  m.min_separation_m = NumberOrEmpty(summary, "min_separation_m");
  m.time_to_5cm_s = NumberOrEmpty(summary, "formed_time_s");
  m.wall_time_s = NumberOrEmpty(summary, "wall_time_s");
  return m;
}

std::vector<std::string> RunsCsvColumns(const Study& study) {
  std::vector<std::string> columns = {"run_id", "plant"};
  for (const std::string& key : SweptKeys(study)) columns.push_back(key);
  columns.push_back("status");
  for (const char* name : kMetricColumns) columns.push_back(name);
  return columns;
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

  if (request.list) {
    // One command per run (or per run still to do, with --resume), absolute paths so that GNU
    // parallel may start them from anywhere; each writes the same files as a sweep does.
    const std::string program = ShellQuote(request.program);
    const std::string study_path = ShellQuote(fs::absolute(request.study_path).string());
    const std::string out_path = ShellQuote(fs::absolute(out_dir).string());
    for (const StudyRun* run : mine) {
      if (request.resume && ReadResult(out_dir / "runs", *run)) continue;
      out << program << " sweep " << study_path << " --out " << out_path << " --run-id "
          << run->run_id << "\n";
    }
    return 0;
  }

  if (request.collect) {
    if (!fs::is_directory(out_dir)) throw UsageError("--out " + out_dir.string() + ": no such study folder");
    CheckSameStudy(out_dir, study_text);
    const std::vector<std::string> missing = WriteTables(study, runs, out_dir);
    WriteSharedFile(out_dir / "study.json", study_text);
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

  // The base scenario and the checks that need it, before anything is written.
  Base base;
  if (study.scenario_path) {
    base.text = ReadInputFile(*study.scenario_path, "scenario");
    base.source = *study.scenario_path;
  } else {
    base.text = ScenarioToYaml(ReportScenario());
    base.source = kBuiltInScenarioSource;
  }
  for (const std::string& plant : study.plants) base.contexts[plant] = ScenarioContextFor({plant});
  CheckStudyKeys(study, base);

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
  WriteSharedFile(out_dir / "study.json", study_text);

  std::vector<const StudyRun*> todo;
  long skipped = 0;
  for (const StudyRun* run : mine) {
    if (request.resume && ReadResult(out_dir / "runs", *run)) {
      ++skipped;
      continue;
    }
    todo.push_back(run);
  }

  const int jobs = std::max(1, std::min<int>(request.jobs > 0 ? request.jobs : AvailableCpus(),
                                             static_cast<int>(std::max<size_t>(1, todo.size()))));
  ProgressBar progress(request.progress, static_cast<long>(todo.size()), err);
  std::atomic<size_t> next{0};
  std::atomic<long> interrupted{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (;;) {
      if (stop != nullptr && stop->load()) return;
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        const std::optional<nlohmann::json> result =
            FlyRun(study, base, *todo[k], out_dir / "runs" / todo[k]->run_id, stop);
        if (!result) {
          ++interrupted;
          return;
        }
        progress.Done((*result)["status"] != "completed");
      } catch (const std::exception& e) {  // the result file itself could not be written
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = todo[k]->run_id + ": " + e.what();
        progress.Done(true);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  progress.Finish();

  if (!first_error.empty()) throw std::runtime_error("result not written: " + first_error);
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
    const std::vector<std::string> missing = WriteTables(study, runs, out_dir);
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
