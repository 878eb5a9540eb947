#include "formsim/io/study_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formsim/io/atomic_file.hpp"
#include "formsim/io/scenario_loader.hpp"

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

std::string NumberCell(const std::optional<double>& v) { return v ? ShortestDouble(*v) : ""; }

std::optional<double> NumberOrEmpty(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

nlohmann::json JsonOrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

const char* const kMetricColumns[] = {"engage_time_s_max",      "engage_time_s_min",
                                      "edge_error_final_max_m", "min_separation_m",
                                      "time_to_5cm_s",          "peak_excursion_mps",
                                      "wall_time_s"};
const char* const kLawMetricColumns[] = {"law_error_final_max", "shape_error_final_m"};

}  // namespace

std::string ShellQuote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=:,+@%") == std::string::npos) {
    return text;
  }
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

bool StudyComparesLaws(const Study& study) {
  auto is_law = [](const std::string& key) { return key == "controller.law"; };
  for (const std::string& o : study.set) {
    if (is_law(o.substr(0, o.find('=')))) return true;
  }
  for (const GridKey& g : study.grid) {
    if (is_law(g.key)) return true;
  }
  for (const RandomKey& k : study.random_keys) {
    if (is_law(k.key)) return true;
  }
  return false;
}

StudyMetrics MetricsFromSummary(const nlohmann::json& summary, bool law_metrics) {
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
  if (!law_metrics) return m;
  // Another law than displacement (or motion) writes its errors into formation_law; the
  // displacement law's own error is then edge_errors_final_m, and the shape error that of the
  // pairs' distances (every pair for teams of up to 10, else the edges) against the target's.
  if (summary.contains("formation_law") && summary["formation_law"].is_object()) {
    const nlohmann::json& f = summary["formation_law"];
    const std::string law = f.value("law", "displacement");
    m.law_error_final_max = NumberOrEmpty(f, law == "distance"  ? "max_distance_error_final_m"
                                             : law == "bearing" ? "max_bearing_error_final_rad"
                                                                : "max_displacement_error_final_m");
    m.shape_error_final_m = NumberOrEmpty(f, "shape_error_final_m");
  } else if (summary.contains("pair_distances_final_m") && summary.contains("target_distances_m")) {
    m.law_error_final_max = m.edge_error_final_max_m;
    const nlohmann::json& d = summary["pair_distances_final_m"];
    const nlohmann::json& target = summary["target_distances_m"];
    for (const auto& [pair, value] : d.items()) {
      if (!value.is_number() || !target.contains(pair) || !target[pair].is_number()) continue;
      const double e = std::abs(value.get<double>() - target[pair].get<double>());
      m.shape_error_final_m = std::max(m.shape_error_final_m.value_or(e), e);
    }
  }
  return m;
}

nlohmann::json MetricsJson(const StudyMetrics& m, bool law_metrics) {
  nlohmann::json j = {{"engage_time_s_max", JsonOrNull(m.engage_time_s_max)},
          {"engage_time_s_min", JsonOrNull(m.engage_time_s_min)},
          {"edge_error_final_max_m", JsonOrNull(m.edge_error_final_max_m)},
          {"min_separation_m", JsonOrNull(m.min_separation_m)},
          {"time_to_5cm_s", JsonOrNull(m.time_to_5cm_s)},
          {"peak_excursion_mps", JsonOrNull(m.peak_excursion_mps)},
          {"wall_time_s", JsonOrNull(m.wall_time_s)}};
  if (law_metrics) {
    j["law_error_final_max"] = JsonOrNull(m.law_error_final_max);
    j["shape_error_final_m"] = JsonOrNull(m.shape_error_final_m);
  }
  return j;
}

std::vector<std::string> RunsCsvColumns(const Study& study) {
  std::vector<std::string> columns = {"run_id", "plant"};
  for (const std::string& key : SweptKeys(study)) columns.push_back(key);
  columns.push_back("status");
  for (const char* name : kMetricColumns) columns.push_back(name);
  if (StudyComparesLaws(study)) {
    for (const char* name : kLawMetricColumns) columns.push_back(name);
  }
  return columns;
}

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

std::optional<nlohmann::json> ReadStudyResult(const std::string& runs_dir, const StudyRun& run) {
  std::ifstream in(fs::path(runs_dir) / run.run_id / "result.json");
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("run_id", "") != run.run_id || j.value("plant", "") != run.plant ||
      !j.contains("overrides") || j["overrides"] != nlohmann::json(run.overrides) ||
      !j.contains("status") || !j["status"].is_string()) {
    return std::nullopt;
  }
  return j;
}

std::vector<std::string> WriteStudyTables(const Study& study, const std::vector<StudyRun>& runs,
                                          const std::string& out_dir) {
  const fs::path out(out_dir);
  std::ostringstream table;
  std::ostringstream vehicles;
  const std::vector<std::string> columns = RunsCsvColumns(study);
  for (size_t c = 0; c < columns.size(); ++c) table << (c ? "," : "") << CsvField(columns[c]);
  table << "\n";
  vehicles << "run_id,plant,vehicle,engage_time_s,bias_error_at_engage_ratio,false_trigger\n";
  std::vector<std::string> missing;
  for (const StudyRun& run : runs) {
    const std::optional<nlohmann::json> result = ReadStudyResult((out / "runs").string(), run);
    if (!result) {
      missing.push_back(run.run_id);
      continue;
    }
    table << run.run_id << "," << CsvField(run.plant);
    for (const std::string& cell : run.cells) table << "," << CsvField(cell);
    table << "," << CsvField((*result)["status"].get<std::string>());
    const nlohmann::json metrics = result->value("metrics", nlohmann::json::object());
    for (const char* name : kMetricColumns) table << "," << NumberCell(NumberOrEmpty(metrics, name));
    if (StudyComparesLaws(study)) {
      for (const char* name : kLawMetricColumns) table << "," << NumberCell(NumberOrEmpty(metrics, name));
    }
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

std::optional<std::string> StudyFolderConflict(const std::string& out_dir,
                                               const std::string& study_text) {
  const fs::path path = fs::path(out_dir) / "study.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json now = nlohmann::json::parse(study_text);
  for (const char* key : {"runs", "columns", "keep", "scenario"}) {
    if (!old.is_object() || old.value(key, nlohmann::json()) != now[key]) return std::string(key);
  }
  return std::nullopt;
}

}  // namespace formsim
