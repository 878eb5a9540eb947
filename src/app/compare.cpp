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
#include "formsim/core/formation.hpp"
#include "formsim/core/formation_laws.hpp"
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

// One run of a comparison: the scenario (under its law), the plant and the label of its column
// and folder.
struct Flight {
  Scenario scenario;
  std::string plant;
  std::string label;
  std::optional<FormationLawKind> law;  ///< --laws: the law it flies
};

// The runs of @p request: one per plant, or with laws one per law and plant (law by law). The
// scenario under each law is checked as loading it with --set controller.law=<law> checks it.
std::vector<Flight> Flights(const Scenario& scenario, const CompareRequest& request) {
  const std::vector<std::string> plant_labels = Labels(request.plants);
  std::vector<Flight> flights;
  if (request.laws.empty()) {
    for (size_t r = 0; r < request.plants.size(); ++r) {
      flights.push_back({scenario, request.plants[r], plant_labels[r], std::nullopt});
    }
    return flights;
  }
  for (size_t l = 0; l < request.laws.size(); ++l) {
    const std::string& name = request.laws[l];
    const std::optional<FormationLawKind> law = ParseFormationLaw(name);
    if (!law) {
      throw UsageError("--laws: unknown law '" + name + "' (choose from displacement, distance, bearing)");
    }
    if (std::find(request.laws.begin(), request.laws.begin() + static_cast<long>(l), name) !=
        request.laws.begin() + static_cast<long>(l)) {
      throw UsageError("--laws: '" + name + "' is named twice");
    }
    Scenario variant = scenario;
    variant.team.law = *law;
    try {
      variant.Validate();
    } catch (const std::invalid_argument& e) {
      throw UsageError("--laws " + name + ": " + e.what());
    }
    for (size_t r = 0; r < request.plants.size(); ++r) {
      flights.push_back({variant, request.plants[r], name + "-" + plant_labels[r], law});
    }
  }
  return flights;
}

// Each law's error measures at the end of a run: the summary's (formation_law) where the run has
// them, else (the displacement law without motion, whose target does not turn) those of the
// recorded final true positions, the instant the summary's edge errors are of.
nlohmann::json LawErrorsJson(const Flight& flight, const RunResult& run, const RecordedRun& recorded) {
  if (run.summary.contains("formation_law")) {
    const nlohmann::json& f = run.summary["formation_law"];
    return {{"max_displacement_error_final_m", f["max_displacement_error_final_m"]},
            {"max_distance_error_final_m", f["max_distance_error_final_m"]},
            {"max_bearing_error_final_rad", f["max_bearing_error_final_rad"]},
            {"shape_error_final_m", f["shape_error_final_m"]},
            {"flipped", f["flipped"]}};
  }
  const Graph graph = flight.scenario.MakeGraph();
  const Formation formation(graph, flight.scenario.displacements_ne_m);
  LawErrors errors;
  ComputeLawErrors(graph, flight.scenario.displacements_ne_m, recorded.positions_ne_m.back(), errors);
  auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  return {{"max_displacement_error_final_m", max_of(errors.displacement_m)},
          {"max_distance_error_final_m", max_of(errors.distance_m)},
          {"max_bearing_error_final_rad", max_of(errors.bearing_rad)},
          {"shape_error_final_m",
           ShapeErrorM(recorded.positions_ne_m.back(), formation.reference_positions_ne_m())},
          {"flipped", false}};
}

// The first recorded instant from which the run's own law's error stays within
// kFormedEdgeTolerance_m to the end (null: never): per edge |z_e - delta_e| for displacement,
// ||z_e| - |delta_e|| for distance, and for bearing the arc |delta_e| x angle(z_e, delta_e) (the
// distance the head is off its target bearing, on the target's length). Against the scenario's
// fixed target: for a run whose target turns (motion.rotation_deg_per_s) the summary's errors
// are the ones to read.
std::optional<double> LawFormedTime(const Flight& flight, const RecordedRun& recorded) {
  const Graph graph = flight.scenario.MakeGraph();
  const TeamMatrix& delta = flight.scenario.displacements_ne_m;
  const std::vector<double> lengths = TargetDistances(delta);
  std::optional<double> formed;
  LawErrors errors;
  for (size_t k = recorded.t_s.size(); k-- > 0;) {
    ComputeLawErrors(graph, delta, recorded.positions_ne_m[k], errors);
    double worst = 0.0;
    for (size_t e = 0; e < lengths.size(); ++e) {
      const double err = *flight.law == FormationLawKind::kDisplacement ? errors.displacement_m[e]
                         : *flight.law == FormationLawKind::kDistance
                             ? errors.distance_m[e]
                             : lengths[e] * errors.bearing_rad[e];
      worst = std::max(worst, err);
    }
    if (worst > kFormedEdgeTolerance_m) break;
    formed = recorded.t_s[k];
  }
  return formed;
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
  if (request.plants.empty() || (request.laws.size() < 2 && request.plants.size() < 2)) {
    throw UsageError(request.laws.empty()
                         ? "--plants: name at least two plants to compare"
                         : "--plants, --laws: name at least two plants or two laws to compare");
  }
  for (const std::string& p : request.plants) {
    const std::vector<std::string> known = PlantNames();
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      throw UsageError("--plants: unknown plant '" + p + "' (choose from kinematic, lagged, dynamic)");
    }
  }
  if (request.ablate && !request.laws.empty()) {
    throw UsageError("--ablate and --laws exclude each other (ablate one law's scenario: --set controller.law=...)");
  }
  const std::vector<Flight> flights = Flights(scenario, request);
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

  std::vector<std::string> labels;
  for (const Flight& f : flights) labels.push_back(f.label);
  std::vector<TrajectoryRecorder> recorders(flights.size(),
                                            TrajectoryRecorder(scenario.output.log_every));
  // The video (if asked for) shows one run: the (first) dynamic one (else the last), with the
  // kinematic run as translucent ghosts beside it.
  size_t video_run = flights.size() - 1;
  for (size_t r = 0; r < flights.size(); ++r) {
    if (flights[r].plant == "dynamic") {
      video_run = r;
      break;
    }
  }
  for (size_t r = 0; r < flights.size(); ++r) {
    RunRequest run = request.run_template;
    if (r != video_run) {
      run.video = VideoRequest{};
    } else if (run.video.enabled() && !run.video.ghost && flights[r].plant != "kinematic") {
      run.video.ghost = "kinematic";
    }
    run.plant = flights[r].plant;
    run.out_dir = (dir / labels[r]).string();
    run.force = request.force;
    run.plots = request.plots;
    run.progress = request.progress;
    run.observers.push_back(&recorders[r]);
    result.runs.push_back(RunScenario(flights[r].scenario, run, stop));
    if (result.runs.back().outcome.status == RunStatus::kInterrupted) break;
  }

  nlohmann::json& c = result.comparison;
  c["scenario"] = scenario.name;
  c["reference"] = labels.front();
  c["labels"] = labels;  // the order of the runs (c["runs"] is keyed, and JSON objects sort)
  if (!request.laws.empty()) c["laws"] = request.laws;
  c["formed_edge_tolerance_m"] = kFormedEdgeTolerance_m;
  c["runs"] = nlohmann::json::object();
  std::vector<RunMetrics> metrics;
  for (size_t r = 0; r < result.runs.size(); ++r) {
    metrics.push_back(ComputeMetrics(recorders[r].run()));
    const RunResult& run = result.runs[r];
    nlohmann::json& entry = c["runs"][labels[r]];
    entry = {
        {"plant", flights[r].plant},
        {"folder", labels[r]},
        {"status", ToString(run.outcome.status)},
        {"sim_time_s", run.outcome.sim_time_s},
        {"wall_time_s", run.outcome.wall_time_s},
        {"formed_time_s", OrNull(metrics.back().formed_time_s)},
        {"final_edge_errors_m", metrics.back().final_edge_errors_m},
        {"min_separation_m", run.summary["min_separation_m"]},
    };
    if (flights[r].law && !recorders[r].run().t_s.empty()) {
      entry["law"] = ToString(*flights[r].law);
      entry["law_errors"] = LawErrorsJson(flights[r], run, recorders[r].run());
      entry["law_formed_time_s"] = OrNull(LawFormedTime(flights[r], recorders[r].run()));
    }
  }
  if (request.ablate && result.runs.size() == flights.size()) {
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

  if (request.plots && result.runs.size() == flights.size()) {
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
  if (c.contains("laws")) {
    // Each law's own measure (the largest over the edges at the end) and the congruence to the
    // target, for every run whatever its law (formation_laws.hpp).
    auto law_error = [&](const std::string& key) {
      return [&c, key](const std::string& l) {
        const nlohmann::json& run = c["runs"][l];
        return run.contains("law_errors") ? run["law_errors"][key] : nlohmann::json(nullptr);
      };
    };
    row("law", [&](const std::string& l) { return c["runs"][l].value("law", nlohmann::json("-")); }, 0);
    row("largest displacement error at the end", law_error("max_displacement_error_final_m"), 6);
    row("largest distance error at the end", law_error("max_distance_error_final_m"), 6);
    row("largest bearing error at the end (rad)", law_error("max_bearing_error_final_rad"), 6);
    row("shape error at the end (largest pair distance error)", law_error("shape_error_final_m"), 6);
    row("the law's own errors within " + Cell(c["formed_edge_tolerance_m"], 2) + " m from",
        [&](const std::string& l) { return c["runs"][l].value("law_formed_time_s", nlohmann::json(nullptr)); }, 1);
  }
  if (c.contains("inertia_budget") && !c["inertia_budget"].empty()) {
    const nlohmann::json& budget = c["inertia_budget"];
    const nlohmann::json& full = budget.front()["engage_time_s"];
    md << "\n## Inertia budget (dynamic plant, one cause removed, or one effect added, at a time)\n\n"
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
