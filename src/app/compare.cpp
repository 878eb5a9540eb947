#include "formsim/app/compare.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/plot.hpp"
#include "formsim/app/video.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/io/json_util.hpp"
#include "formsim/sim/comparison.hpp"
#include "formsim/sim/inertia_budget.hpp"
#include "formsim/sim/trajectory_recorder.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

std::vector<std::string> Labels(const std::vector<std::string>& plants) {
  std::map<std::string, int> seen;
  std::vector<std::string> labels;
  for (const std::string& p : plants) {
    const int count = ++seen[p];
    labels.push_back(count == 1 ? p : p + "-" + std::to_string(count));
  }
  return labels;
}

std::string Cell(const nlohmann::json& v, int decimals) {
  if (v.is_null()) return "never";
  if (v.is_string()) return v.get<std::string>();
  if (!v.is_number()) return v.dump();
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v.get<double>();
  return s.str();
}

// A run of @p scenario on @p plant into @p dir, without figures or video, and its metrics.
RunMetrics FlyForMetrics(const Scenario& scenario, const std::string& plant, const fs::path& dir,
                         const CompareRequest& request, const std::atomic<bool>* stop,
                         CompareResult& result) {
  TrajectoryRecorder recorder(scenario.output.log_every);
  RunRequest run = request.run_template;
  run.video = VideoRequest{};
  run.plant = plant;
  run.out_dir = dir.string();
  run.force = request.force;
  run.plots = false;
  run.progress = request.progress;
  run.observers.push_back(&recorder);
  result.ablation_runs.push_back(RunScenario(scenario, run, stop));
  return ComputeMetrics(recorder.run());
}

nlohmann::json BudgetJson(const InertiaBudgetEntry& e, const std::vector<std::string>& overrides,
                          const std::string& folder) {
  return {{"cause", e.cause},
          {"engage_time_s", OrNull(e.engage_time_s)},
          {"peak_excursion_mps", OrNull(e.peak_excursion_mps)},
          {"overrides", overrides},
          {"folder", folder}};
}

// The inertia budget of CompareRequest::ablate: the full dynamic plant, then one row per cause.
nlohmann::json InertiaBudget(const Scenario& scenario, const CompareRequest& request,
                             const std::vector<std::string>& labels,
                             const std::vector<RunMetrics>& plant_metrics, const fs::path& dir,
                             const std::atomic<bool>* stop, CompareResult& result) {
  nlohmann::json budget = nlohmann::json::array();
  const auto dynamic = std::find(request.plants.begin(), request.plants.end(), "dynamic");
  if (dynamic != request.plants.end()) {
    const size_t r = static_cast<size_t>(dynamic - request.plants.begin());
    budget.push_back(BudgetJson(BudgetEntry("none", plant_metrics[r]), {}, labels[r]));
  } else {
    const RunMetrics m = FlyForMetrics(scenario, "dynamic", dir / "ablate-none", request, stop, result);
    budget.push_back(BudgetJson(BudgetEntry("none", m), {}, "ablate-none"));
  }
  for (const InertiaCause& cause : InertiaCauses()) {
    if (stop && stop->load()) break;
    Scenario variant = scenario;
    cause.remove(variant.dynamic);
    const std::string folder = "ablate-" + cause.name;
    const RunMetrics m = FlyForMetrics(variant, "dynamic", dir / folder, request, stop, result);
    if (result.ablation_runs.back().outcome.status == RunStatus::kInterrupted) break;
    budget.push_back(BudgetJson(BudgetEntry(cause.name, m), cause.overrides, folder));
  }
  return budget;
}

}  // namespace

CompareResult CompareScenario(const Scenario& scenario, const CompareRequest& request,
                              const std::atomic<bool>* stop) {
  if (request.plants.size() < 2) throw UsageError("--plants: name at least two plants to compare");
  for (const std::string& p : request.plants) {
    const std::vector<std::string> known = PlantNames();
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      throw UsageError("--plants: unknown plant '" + p + "' (choose from kinematic, lagged, dynamic)");
    }
  }
  // Checked before the first run writes anything, rather than when the run that needs them
  // starts: each plant's rules, and the video's options, paths and ffmpeg.
  for (const std::string& p : request.plants) {
    try {
      scenario.ValidateForPlant(p);
    } catch (const std::invalid_argument& e) {
      throw UsageError("--plants " + p + ": " + e.what());
    }
  }
  if (request.ablate) {
    for (const InertiaCause& cause : InertiaCauses()) {
      Scenario variant = scenario;
      cause.remove(variant.dynamic);
      try {
        variant.ValidateForPlant("dynamic");
      } catch (const std::invalid_argument& e) {
        throw UsageError("--ablate " + cause.name + ": " + e.what());
      }
    }
  }
  if (request.run_template.video.enabled()) CheckVideoRequest(scenario, request.run_template.video);

  CompareResult result;
  // The comparison folder follows the same rules as a run folder (no silent overwrite).
  result.out_dir = PrepareRunFolder(
      request.out_dir ? request.out_dir
                      : UnusedFolderName("runs/compare-" + scenario.name + "-" + LocalTimestamp()),
      scenario, "compare", request.force);
  const fs::path dir(result.out_dir);
  fs::remove(dir / "comparison.json");  // --force: the old result must not pass for the new one

  const std::vector<std::string> labels = Labels(request.plants);
  std::vector<TrajectoryRecorder> recorders(request.plants.size(),
                                            TrajectoryRecorder(scenario.output.log_every));
  // The video (if asked for) shows one run: the dynamic one (else the last), with the kinematic
  // run as translucent ghosts beside it.
  size_t video_run = request.plants.size() - 1;
  for (size_t r = 0; r < request.plants.size(); ++r) {
    if (request.plants[r] == "dynamic") {
      video_run = r;
      break;
    }
  }
  for (size_t r = 0; r < request.plants.size(); ++r) {
    RunRequest run = request.run_template;
    if (r != video_run) {
      run.video = VideoRequest{};
    } else if (run.video.enabled() && !run.video.ghost && request.plants[r] != "kinematic") {
      run.video.ghost = "kinematic";
    }
    run.plant = request.plants[r];
    run.out_dir = (dir / labels[r]).string();
    run.force = request.force;
    run.plots = request.plots;
    run.progress = request.progress;
    run.observers.push_back(&recorders[r]);
    result.runs.push_back(RunScenario(scenario, run, stop));
    if (result.runs.back().outcome.status == RunStatus::kInterrupted) break;
  }

  nlohmann::json& c = result.comparison;
  c["scenario"] = scenario.name;
  c["reference"] = labels.front();
  c["labels"] = labels;  // the order of the runs (c["runs"] is keyed, and JSON objects sort)
  c["formed_edge_tolerance_m"] = kFormedEdgeTolerance_m;
  c["runs"] = nlohmann::json::object();
  std::vector<RunMetrics> metrics;
  for (size_t r = 0; r < result.runs.size(); ++r) {
    metrics.push_back(ComputeMetrics(recorders[r].run()));
    const RunResult& run = result.runs[r];
    c["runs"][labels[r]] = {
        {"plant", request.plants[r]},
        {"folder", labels[r]},
        {"status", ToString(run.outcome.status)},
        {"sim_time_s", run.outcome.sim_time_s},
        {"wall_time_s", run.outcome.wall_time_s},
        {"formed_time_s", OrNull(metrics.back().formed_time_s)},
        {"final_edge_errors_m", metrics.back().final_edge_errors_m},
        {"min_separation_m", run.summary["min_separation_m"]},
    };
  }
  if (request.ablate && result.runs.size() == request.plants.size()) {
    c["inertia_budget"] = InertiaBudget(scenario, request, labels, metrics, dir, stop, result);
  }
  const RecordedRun& reference = recorders.front().run();
  nlohmann::json vehicles = nlohmann::json::array();
  for (size_t i = 0; i < scenario.vehicles.size(); ++i) {
    nlohmann::json v;
    v["id"] = scenario.vehicles[i].id;
    for (size_t r = 0; r < result.runs.size(); ++r) {
      const auto& engage = metrics[r].engage_time_s[i];
      v["engage_time_s"][labels[r]] = OrNull(engage);
      v["peak_bias_error_after_engage_mps"][labels[r]] =
          OrNull(metrics[r].peak_bias_error_after_engage_mps[i]);
      if (r == 0) continue;
      const auto& ref_engage = metrics[0].engage_time_s[i];
      v["engage_time_difference_s"][labels[r]] =
          engage && ref_engage ? nlohmann::json(*engage - *ref_engage) : nlohmann::json(nullptr);
    }
    vehicles.push_back(v);
  }
  nlohmann::json differences = nlohmann::json::object();
  for (size_t r = 1; r < result.runs.size(); ++r) {
    const TrajectoryDifference d = CompareTrajectories(reference, recorders[r].run());
    differences[labels[r]] = {{"rms_m", d.rms_all_m}, {"max_m", d.max_all_m},
                              {"per_vehicle_rms_m", d.rms_m}, {"per_vehicle_max_m", d.max_m}};
  }
  c["vehicles"] = vehicles;
  c["trajectory_distance_to_reference"] = differences;

  if (request.plots && result.runs.size() == request.plants.size()) {
    std::vector<std::pair<std::string, std::string>> label_dirs;
    for (size_t r = 0; r < labels.size(); ++r) label_dirs.emplace_back(labels[r], (dir / labels[r]).string());
    try {
      PlotComparison(result.out_dir, label_dirs);
    } catch (const std::exception& e) {
      result.warning = std::string("comparison figures not written: ") + e.what();
    }
  }
  WriteFileAtomically((dir / "comparison.md").string(), ComparisonMarkdown(c));
  WriteFileAtomically((dir / "comparison.json").string(), c.dump(2) + "\n");
  return result;
}

std::string ComparisonMarkdown(const nlohmann::json& c) {
  // Runs in the order they were made (an interrupted comparison has fewer runs than labels).
  std::vector<std::string> labels;
  for (const std::string l : c["labels"]) {
    if (c["runs"].contains(l)) labels.push_back(l);
  }
  const std::string ref = c["reference"];

  std::ostringstream md;
  md << "# " << c["scenario"].get<std::string>() << ": ";
  for (size_t i = 0; i < labels.size(); ++i) md << (i ? " vs " : "") << labels[i];
  md << "\n\nReference: " << ref << ". Times in s, distances in m, biases in m/s.\n\n";
  md << "| quantity |";
  for (const std::string& l : labels) md << " " << l << " |";
  md << "\n|---|";
  for (size_t i = 0; i < labels.size(); ++i) md << "---:|";
  md << "\n";
  auto row = [&](const std::string& name, auto&& value, int decimals) {
    md << "| " << name << " |";
    for (const std::string& l : labels) md << " " << Cell(value(l), decimals) << " |";
    md << "\n";
  };
  row("status", [&](const std::string& l) { return c["runs"][l]["status"]; }, 0);
  for (const auto& v : c["vehicles"]) {
    const std::string id = std::to_string(v["id"].get<int>());
    row("engagement time, vehicle " + id, [&](const std::string& l) { return v["engage_time_s"][l]; }, 2);
  }
  for (const auto& v : c["vehicles"]) {
    const std::string id = std::to_string(v["id"].get<int>());
    row("engagement delay vs " + ref + ", vehicle " + id, [&](const std::string& l) {
      return l == ref ? nlohmann::json(0.0) : v["engage_time_difference_s"][l];
    }, 2);
  }
  for (const auto& v : c["vehicles"]) {
    const std::string id = std::to_string(v["id"].get<int>());
    row("peak abs(b_hat - b) after engagement, vehicle " + id,
        [&](const std::string& l) { return v["peak_bias_error_after_engage_mps"][l]; }, 5);
  }
  const size_t edges = c["runs"][ref]["final_edge_errors_m"].size();
  for (size_t j = 0; j < edges; ++j) {
    row("final error of edge " + std::to_string(j + 1),
        [&](const std::string& l) { return c["runs"][l]["final_edge_errors_m"][j]; }, 4);
  }
  row("every edge within " + Cell(c["formed_edge_tolerance_m"], 2) + " m from",
      [&](const std::string& l) { return c["runs"][l]["formed_time_s"]; }, 1);
  row("RMS distance to " + ref + "'s trajectory", [&](const std::string& l) {
    return l == ref ? nlohmann::json(0.0) : c["trajectory_distance_to_reference"][l]["rms_m"];
  }, 3);
  row("max distance to " + ref + "'s trajectory", [&](const std::string& l) {
    return l == ref ? nlohmann::json(0.0) : c["trajectory_distance_to_reference"][l]["max_m"];
  }, 3);
  row("minimum separation", [&](const std::string& l) { return c["runs"][l]["min_separation_m"]; }, 3);
  if (c.contains("inertia_budget") && !c["inertia_budget"].empty()) {
    const nlohmann::json& budget = c["inertia_budget"];
    const nlohmann::json& full = budget.front()["engage_time_s"];
    md << "\n## Inertia budget (dynamic plant, one cause removed at a time)\n\n"
       << "Engagement: mean over the vehicles. Excursion: the largest abs(b_hat - b) after "
          "engagement.\n\n"
       << "| cause removed | overrides | engagement | change | peak excursion |\n"
       << "|---|---|---:|---:|---:|\n";
    for (const auto& e : budget) {
      std::string overrides;
      for (const std::string o : e["overrides"]) overrides += (overrides.empty() ? "" : ", ") + o;
      const nlohmann::json& t = e["engage_time_s"];
      const nlohmann::json change = t.is_number() && full.is_number()
                                        ? nlohmann::json(t.get<double>() - full.get<double>())
                                        : nlohmann::json(nullptr);
      md << "| " << e["cause"].get<std::string>() << " | " << (overrides.empty() ? "-" : overrides)
         << " | " << Cell(t, 2) << " | " << Cell(change, 2) << " | "
         << Cell(e["peak_excursion_mps"], 5) << " |\n";
    }
  }
  return md.str();
}

}  // namespace formsim
