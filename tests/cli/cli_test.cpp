// The formsim program as a user runs it.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "subprocess.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

// One capture folder for the whole test program.
formsim::reliability::ProcessResult RunProcess(const std::vector<std::string>& argv) {
  static const formsim::reliability::TempDir capture("cli-test");
  std::vector<std::string> args(argv.begin() + 1, argv.end());  // argv[0] is FORMSIM_BINARY
  return formsim::reliability::RunFormsim(args, capture.path().string());
}

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("formsim_cli_test_" + name);
  fs::remove_all(d);
  return d;
}

TEST(CliTest, DefaultRunReproducesTheReportScenario) {
  const fs::path out = FreshDir("default");
  const auto r = RunProcess({FORMSIM_BINARY, "run", "--out", out.string(), "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out, out.string() + "\n");  // stdout says where the outputs are
  for (const char* f : {"summary.json", "timeseries.csv", "scenario.resolved.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["scenario"], "report-triangle");
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 400.0);
  for (const auto& [pair, d] : j["pair_distances_final_m"].items()) {
    EXPECT_NEAR(d.get<double>(), 4.0, 0.01) << pair;
  }
  for (const auto& v : j["vehicles"]) {
    EXPECT_NEAR(v["bias_estimate_final_ne_mps"][0].get<double>(), 0.1, 1e-6);
  }
  // No temporary file is left over.
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST(CliTest, ResolvedScenarioRepeatsTheRunExactly) {
  const fs::path a = FreshDir("repeat_a"), b = FreshDir("repeat_b");
  ASSERT_EQ(RunProcess({FORMSIM_BINARY, "run", "--out", a.string(), "--no-plots", "--set",
                        "duration_s=30", "--set", "controller.gain=0.05"})
                .exit_status,
            0);
  const auto r = RunProcess({FORMSIM_BINARY, "run", (a / "scenario.resolved.yaml").string(), "--out",
                             b.string(), "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream ca(a / "timeseries.csv"), cb(b / "timeseries.csv");
  const std::string sa((std::istreambuf_iterator<char>(ca)), {}), sb((std::istreambuf_iterator<char>(cb)), {});
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
}

std::string FileText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// `formsim run` without a scenario or --set takes the built-in scenario as built, without the
// round trip through its YAML (scenario_loader.cpp); the same run with an override that changes
// nothing goes through the YAML. Both must write the same bytes, on both plants without physics.
TEST(CliTest, BuiltInScenarioFliesAsItsYaml) {
  for (const std::string plant : {"kinematic", "lagged"}) {
    const fs::path direct = FreshDir("built_in_" + plant), via_yaml = FreshDir("via_yaml_" + plant);
    ASSERT_EQ(RunProcess({FORMSIM_BINARY, "run", "--plant", plant, "--out", direct.string(),
                          "--no-plots"})
                  .exit_status,
              0);
    ASSERT_EQ(RunProcess({FORMSIM_BINARY, "run", "--plant", plant, "--out", via_yaml.string(),
                          "--no-plots", "--set", "name=report-triangle"})
                  .exit_status,
              0);
    for (const char* f : {"timeseries.csv", "scenario.resolved.yaml"}) {
      const std::string a = FileText(direct / f);
      EXPECT_FALSE(a.empty()) << plant << " " << f;
      EXPECT_EQ(a, FileText(via_yaml / f)) << plant << " " << f;
    }
  }
}

// Safety off: a safety block that is not enabled changes no byte of the run's
// timeseries or resolved scenario, and the summary only by its wall time; on, the timeseries gains
// one safety_active_i column per vehicle, last, and the summary its safety numbers. The resolved
// copy of a safe run repeats it exactly. Kinematic and lagged plants, 60 s of the report scenario
// (past the closest pass at 21 s).
TEST(CliTest, SafetyOffChangesNoByteAndSafetyOnAddsItsColumns) {
  for (const char* plant : {"kinematic", "lagged"}) {
    const fs::path bare = FreshDir(std::string("safety_bare_") + plant);
    const fs::path off = FreshDir(std::string("safety_off_") + plant);
    const fs::path on = FreshDir(std::string("safety_on_") + plant);
    const fs::path again = FreshDir(std::string("safety_again_") + plant);
    const std::vector<std::string> common = {FORMSIM_BINARY, "run", "--plant", plant, "--no-plots",
                                             "--set", "duration_s=60"};
    auto with = [&](const fs::path& out, std::vector<std::string> extra) {
      std::vector<std::string> argv = common;
      argv.insert(argv.end(), {"--out", out.string()});
      argv.insert(argv.end(), extra.begin(), extra.end());
      return RunProcess(argv);
    };
    ASSERT_EQ(with(bare, {}).exit_status, 0);
    ASSERT_EQ(with(off, {"--set", "safety.enabled=false", "--set", "safety.radius_m=0.9", "--set",
                         "safety.max_speed_mps=0.05"})
                  .exit_status,
              0);
    const auto r_on = with(on, {"--set", "safety.enabled=true", "--set", "safety.radius_m=0.7"});
    ASSERT_EQ(r_on.exit_status, 0) << r_on.err;
    EXPECT_EQ(FileText(bare / "timeseries.csv"), FileText(off / "timeseries.csv")) << plant;
    EXPECT_EQ(FileText(bare / "scenario.resolved.yaml"), FileText(off / "scenario.resolved.yaml"));
    nlohmann::json jb = nlohmann::json::parse(FileText(bare / "summary.json"));
    nlohmann::json jo = nlohmann::json::parse(FileText(off / "summary.json"));
    jb.erase("wall_time_s");
    jo.erase("wall_time_s");
    EXPECT_EQ(jb, jo) << plant;
    EXPECT_EQ(jb["safety"], nlohmann::json({{"enabled", false}}));

    std::istringstream bare_ts(FileText(bare / "timeseries.csv")), on_ts(FileText(on / "timeseries.csv"));
    std::string bare_header, on_header;
    std::getline(bare_ts, bare_header);
    std::getline(on_ts, on_header);
    EXPECT_EQ(on_header, bare_header + ",safety_active_1,safety_active_2,safety_active_3") << plant;
    const nlohmann::json js = nlohmann::json::parse(FileText(on / "summary.json"))["safety"];
    EXPECT_EQ(js["enabled"], true);
    EXPECT_EQ(js["radius_m"], 0.7);
    EXPECT_GT(js["active_fraction"].get<double>(), 0.0);  // the closest pass is filtered
    EXPECT_LT(js["active_fraction"].get<double>(), 1.0);
    EXPECT_EQ(js["infeasible_steps"], 0);
    // Kinematic: h >= 0 throughout (observed 1.4e-3 m^2). The lagged plant (10 s lag, no speed
    // limit, so no margin) is not checked here: its bias estimate errs by more than w while the
    // team moves (the inertia effect), docs/safety.md.
    if (std::string(plant) == "kinematic") {
      EXPECT_GT(js["min_barrier"].get<double>(), 0.0);
    }

    ASSERT_EQ(RunProcess({FORMSIM_BINARY, "run", (on / "scenario.resolved.yaml").string(), "--plant",
                          plant, "--no-plots", "--out", again.string()})
                  .exit_status,
              0);
    EXPECT_EQ(FileText(on / "timeseries.csv"), FileText(again / "timeseries.csv")) << plant;
  }
}

// The kinematic plant has no physics timestep, so a step below dynamic.physics_timestep_s
// (0.002 s) is fine on it, and its resolved scenario (which spells the timestep out) repeats it;
// the same file on the dynamic plant is refused at the timestep's line, naming dt_s too.
TEST(CliTest, KinematicRunTakesAStepBelowThePhysicsTimestep) {
  const fs::path out = FreshDir("fine_dt"), again = FreshDir("fine_dt_again"),
                 refused = FreshDir("fine_dt_dynamic");
  const auto r = RunProcess({FORMSIM_BINARY, "run", "--out", out.string(), "--no-plots", "--set",
                             "dt_s=0.001", "--set", "duration_s=2"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(j["dt_s"].get<double>(), 0.001);
  EXPECT_EQ(j["steps"], 2000);

  const std::string resolved = (out / "scenario.resolved.yaml").string();
  EXPECT_EQ(RunProcess({FORMSIM_BINARY, "run", resolved, "--out", again.string(), "--no-plots"})
                .exit_status,
            0);
  const auto dynamic = RunProcess({FORMSIM_BINARY, "run", resolved, "--plant", "dynamic", "--out",
                                   refused.string(), "--no-plots"});
  EXPECT_EQ(dynamic.exit_status, 2);
  EXPECT_EQ(dynamic.err.rfind("formsim: " + resolved + ":", 0), 0u) << dynamic.err;
  EXPECT_NE(dynamic.err.find(": dynamic.physics_timestep_s: dt_s (0.001) must be a whole multiple "
                             "of it (0.002) on the dynamic plant"),
            std::string::npos)
      << dynamic.err;
  EXPECT_FALSE(fs::exists(refused)) << "nothing may be written";
}

TEST(CliTest, ValidatePrintsTheResolvedScenario) {
  const auto r = RunProcess({FORMSIM_BINARY, "validate",
                             std::string(FORMSIM_SOURCE_DIR) + "/scenarios/report-triangle.yaml"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("name: report-triangle"), std::string::npos);
  EXPECT_NE(r.out.find("gain: 0.015"), std::string::npos);
}

// With no file, validate checks and prints the built-in scenario as `run` flies it: the very
// text run writes as scenario.resolved.yaml, --set applied; a bad --set is refused as run
// refuses it.
TEST(CliTest, ValidateWithoutAFilePrintsTheBuiltInScenarioAsRunFliesIt) {
  const auto v = RunProcess({FORMSIM_BINARY, "validate", "--set", "duration_s=0.5"});
  ASSERT_EQ(v.exit_status, 0) << v.err;
  const fs::path out = FreshDir("validate_built_in");
  const auto r = RunProcess({FORMSIM_BINARY, "run", "--out", out.string(), "--no-plots", "--set",
                             "duration_s=0.5"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(out / "scenario.resolved.yaml", std::ios::binary);
  const std::string resolved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(v.out, resolved);
  EXPECT_EQ(v.out.rfind("name: report-triangle\nduration_s: 0.5\n", 0), 0u) << v.out.substr(0, 200);
  const auto bad = RunProcess({FORMSIM_BINARY, "validate", "--set", "controller.gain=-1"});
  const auto bad_run = RunProcess({FORMSIM_BINARY, "run", "--out", (out / "bad").string(), "--set",
                                   "controller.gain=-1"});
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_EQ(bad.err, bad_run.err);
  EXPECT_NE(bad.err.find("controller.gain"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
}

// libmujoco is opened at its first call (src/mujoco/mujoco_runtime.cpp), not at every start: a
// kinematic run never loads it, a dynamic one does. The dynamic loader reports each library it
// loads when LD_DEBUG=files; the children inherit it, this test program does not read it.
TEST(CliTest, OnlyTheDynamicPlantLoadsMujoco) {
  const fs::path kinematic_out = FreshDir("no_mujoco");
  const fs::path dynamic_out = FreshDir("mujoco");
  ASSERT_EQ(setenv("LD_DEBUG", "files", 1), 0);
  const auto kinematic = RunProcess({FORMSIM_BINARY, "run", "--out", kinematic_out.string(),
                                     "--no-plots", "--set", "duration_s=1"});
  const auto dynamic = RunProcess({FORMSIM_BINARY, "run", "--plant", "dynamic", "--out",
                                   dynamic_out.string(), "--no-plots", "--set", "duration_s=0.1"});
  ASSERT_EQ(unsetenv("LD_DEBUG"), 0);
  ASSERT_EQ(kinematic.exit_status, 0) << kinematic.err.substr(kinematic.err.size() > 2000 ? kinematic.err.size() - 2000 : 0);
  ASSERT_EQ(dynamic.exit_status, 0) << dynamic.err.substr(dynamic.err.size() > 2000 ? dynamic.err.size() - 2000 : 0);
  EXPECT_NE(kinematic.err.find("libc.so"), std::string::npos);  // the report lists libraries
  EXPECT_EQ(kinematic.err.find("libmujoco"), std::string::npos);
  EXPECT_NE(dynamic.err.find("libmujoco"), std::string::npos);
#if FORMSIM_STATIC_DEPS
  // Linked statically, for the start-up's sake (CMakeLists.txt): only glibc is shared, until the
  // dynamic plant opens libmujoco, which brings its own libstdc++.
  for (const char* library : {"libstdc++", "libgcc_s", "libyaml-cpp", "libpng", "libz."}) {
    EXPECT_EQ(kinematic.err.find(library), std::string::npos) << library;
  }
  EXPECT_NE(dynamic.err.find("libstdc++"), std::string::npos);
#endif
}

TEST(CliTest, HelpAndVersion) {
  const auto help = RunProcess({FORMSIM_BINARY, "--help"});
  EXPECT_EQ(help.exit_status, 0);
  for (const char* verb : {"run", "validate", "export-model", "plot"}) {
    EXPECT_NE(help.out.find(verb), std::string::npos) << verb;
  }
  const auto version = RunProcess({FORMSIM_BINARY, "--version"});
  EXPECT_EQ(version.exit_status, 0);
  EXPECT_EQ(version.out.rfind("formsim ", 0), 0u) << version.out;
}

std::vector<std::string> LinesStartingWith(const std::string& text, const std::string& prefix) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) lines.push_back(line);
  }
  return lines;
}

// The warning line a run with airframe contacts must print, built from its summary.json.
std::string ExpectedContactWarning(const fs::path& dir, const std::string& plant) {
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& contacts = j["airframe_contacts"];
  const nlohmann::json* closest = &contacts[0];
  for (const auto& c : contacts) {
    if (c["min_separation_m"] < (*closest)["min_separation_m"]) closest = &c;
  }
  char text[200];
  std::snprintf(text, sizeof(text), "formsim: warning: %zu airframe contact%s (closest %.3f m, pair %s at %.2f s)",
                contacts.size(), contacts.size() == 1 ? "" : "s",
                (*closest)["min_separation_m"].get<double>(),
                (*closest)["pair"].get<std::string>().c_str(),
                (*closest)["min_separation_time_s"].get<double>());
  return std::string(text) + " on the " + plant + " plant; see airframe_contacts in " +
         (dir / "summary.json").string();
}

// The report's scenario on the kinematic plant: vehicles 2 and 3 pass a few centimetres apart,
// inside the 0.66 m span of report-quad (the scenario's dynamic.airframe). summary.json lists
// the interval, its minimum is the run's closest approach, stderr says so in one line, and the
// exit status stays 0. A run that ends before the pass has an empty list and no warning.
TEST(CliTest, ReportScenarioWarnsOfTheAirframeContactOfTwoAndThree) {
  const fs::path out = FreshDir("contacts");
  const auto r = RunProcess({FORMSIM_BINARY, "run", "--out", out.string(), "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(j["airframe_span_m"].get<double>(), 0.66);  // 2 (0.23 + 0.10)
  EXPECT_TRUE(j["mujoco_contacts"].is_null());
  ASSERT_TRUE(j["airframe_contacts"].is_array());
  bool two_three = false;
  for (const auto& c : j["airframe_contacts"]) {
    EXPECT_LT(c["min_separation_m"].get<double>(), 0.66);
    EXPECT_LE(c["start_s"].get<double>(), c["min_separation_time_s"].get<double>());
    EXPECT_LE(c["min_separation_time_s"].get<double>(), c["end_s"].get<double>());
    if (c["pair"] == "2-3") {
      two_three = true;
      EXPECT_EQ(c["min_separation_m"], j["min_separation_m"]);
      EXPECT_EQ(c["min_separation_time_s"], j["min_separation_time_s"]);
    }
  }
  EXPECT_TRUE(two_three) << j["airframe_contacts"].dump();
  const std::vector<std::string> warnings = LinesStartingWith(r.err, "formsim: warning:");
  ASSERT_EQ(warnings.size(), 1u) << r.err;
  EXPECT_EQ(warnings[0], ExpectedContactWarning(out, "kinematic"));

  const fs::path early = FreshDir("contacts_early");
  const auto e = RunProcess({FORMSIM_BINARY, "run", "--out", early.string(), "--no-plots", "--set",
                             "duration_s=10"});
  ASSERT_EQ(e.exit_status, 0) << e.err;
  std::ifstream in_early(early / "summary.json");
  const nlohmann::json je = nlohmann::json::parse(in_early);
  ASSERT_TRUE(je["airframe_contacts"].is_array());
  EXPECT_TRUE(je["airframe_contacts"].empty());
  EXPECT_TRUE(LinesStartingWith(e.err, "formsim: warning:").empty()) << e.err;
}

// compare: one warning line per plant, each naming its plant and its own summary.json.
TEST(CliTest, CompareWarnsOncePerPlant) {
  const fs::path out = FreshDir("contacts_compare");
  const auto r = RunProcess({FORMSIM_BINARY, "compare", "--plants", "kinematic,lagged", "--out",
                             out.string(), "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::vector<std::string> warnings = LinesStartingWith(r.err, "formsim: warning:");
  ASSERT_EQ(warnings.size(), 2u) << r.err;
  EXPECT_EQ(warnings[0], ExpectedContactWarning(out / "kinematic", "kinematic"));
  EXPECT_EQ(warnings[1], ExpectedContactWarning(out / "lagged", "lagged"));
}

// compare --laws: the report's triangle with its three edges (rigid for every law) under each law
// on the kinematic and MuJoCo plants. The table has one column per law and plant, in that order,
// and each column is the run `formsim run --set controller.law=LAW --plant PLANT` flies: the same
// summary, and the comparison's numbers are that summary's.
TEST(CliTest, CompareLawsFliesEachLawOnEachPlantAsASingleRunWould) {
  const std::string scenario = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/report-triangle-cycle.yaml";
  const fs::path out = FreshDir("compare_laws");
  // 150 s: both plants have engaged (46 s on MuJoCo) and the laws have parted.
  const auto r = RunProcess({FORMSIM_BINARY, "compare", scenario, "--laws",
                             "displacement,distance,bearing", "--plants", "kinematic,dynamic",
                             "--out", out.string(), "--no-plots", "--set", "duration_s=150"});
  // The distance law's gain is in 1/(m^2 s): on the report's 10 s lag it diverges (exit 3).
  ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 3) << r.err;
  std::ifstream in_c(out / "comparison.json");
  const nlohmann::json c = nlohmann::json::parse(in_c);
  const std::vector<std::string> labels = {"displacement-kinematic", "displacement-dynamic",
                                           "distance-kinematic",     "distance-dynamic",
                                           "bearing-kinematic",      "bearing-dynamic"};
  EXPECT_EQ(c["labels"].get<std::vector<std::string>>(), labels);
  std::ifstream in_md(out / "comparison.md");
  std::stringstream md;
  md << in_md.rdbuf();
  std::string header = "| quantity |";
  for (const std::string& l : labels) header += " " + l + " |";
  EXPECT_NE(md.str().find(header + "\n|---|---:|---:|---:|---:|---:|---:|\n"), std::string::npos) << md.str();

  for (const std::string& label : labels) {
    const std::string law = label.substr(0, label.find('-'));
    const std::string plant = label.substr(label.find('-') + 1);
    const fs::path single = FreshDir("compare_laws_single_" + label);
    const auto s = RunProcess({FORMSIM_BINARY, "run", scenario, "--plant", plant, "--set",
                               "controller.law=" + law, "--set", "duration_s=150", "--out",
                               single.string(), "--no-plots"});
    ASSERT_TRUE(s.exit_status == 0 || s.exit_status == 3) << s.err;
    std::ifstream in_single(single / "summary.json"), in_folder(out / label / "summary.json");
    nlohmann::json expected = nlohmann::json::parse(in_single);
    nlohmann::json flown = nlohmann::json::parse(in_folder);
    expected.erase("wall_time_s");
    flown.erase("wall_time_s");
    EXPECT_EQ(flown, expected) << label;

    const nlohmann::json& run = c["runs"][label];
    EXPECT_EQ(run["law"], law);
    EXPECT_EQ(run["plant"], plant);
    EXPECT_EQ(run["status"], expected["status"]) << label;
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(c["vehicles"][i]["engage_time_s"][label], expected["vehicles"][i]["engage_time_s"]) << label;
    }
    // The comparison's final edge errors are of the summary's last instant (the recorder's copy
    // of the same positions: equal to rounding).
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(run["final_edge_errors_m"][j].get<double>(),
                  expected["edge_errors_final_m"][j].get<double>(), 1e-12) << label;
    }
    const nlohmann::json& errors = run["law_errors"];
    if (law == "displacement") {  // no formation_law block: the comparison computes them
      double largest = 0.0;
      for (const auto& e : expected["edge_errors_final_m"]) largest = std::max(largest, e.get<double>());
      EXPECT_NEAR(errors["max_displacement_error_final_m"].get<double>(), largest, 1e-12) << label;
      EXPECT_FALSE(expected.contains("formation_law")) << label;
    } else {
      const nlohmann::json& f = expected["formation_law"];
      for (const char* key : {"max_displacement_error_final_m", "max_distance_error_final_m",
                              "max_bearing_error_final_rad", "shape_error_final_m", "flipped"}) {
        EXPECT_EQ(errors[key], f[key]) << label << " " << key;
      }
    }
  }
}

// compare --laws refuses a law it does not know, and a law the graph is not rigid for (the
// report's two-edge path: rank 2 of 3 for both rigidity matrices), before any run is flown.
TEST(CliTest, CompareLawsRefusesUnknownLawsAndNonRigidGraphs) {
  const std::string cycle = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/report-triangle-cycle.yaml";
  const std::string path = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/report-triangle.yaml";
  const fs::path out = FreshDir("compare_laws_bad");
  const auto unknown = RunProcess({FORMSIM_BINARY, "compare", cycle, "--laws", "displacement,angle",
                                   "--plants", "kinematic", "--out", out.string()});
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_EQ(unknown.err,
            "formsim: --laws: unknown law 'angle' (choose from displacement, distance, bearing)\n");
  EXPECT_FALSE(fs::exists(out));
  const auto rigid = RunProcess({FORMSIM_BINARY, "compare", path, "--laws", "displacement,distance",
                                 "--plants", "kinematic", "--out", out.string()});
  EXPECT_EQ(rigid.exit_status, 2);
  EXPECT_NE(rigid.err.find("formsim: --laws distance: controller.law: distance needs an "
                           "infinitesimally distance rigid framework"),
            std::string::npos) << rigid.err;
  EXPECT_NE(rigid.err.find("rank 2 of the required 3 (2N - 3); adding the edges [1, 2]"),
            std::string::npos) << rigid.err;
  EXPECT_FALSE(fs::exists(out));
  const auto twice = RunProcess({FORMSIM_BINARY, "compare", cycle, "--laws", "bearing,bearing",
                                 "--plants", "kinematic", "--out", out.string()});
  EXPECT_EQ(twice.exit_status, 2);
  EXPECT_EQ(twice.err, "formsim: --laws: 'bearing' is named twice\n");
  const auto one = RunProcess({FORMSIM_BINARY, "compare", cycle, "--laws", "bearing", "--plants",
                               "kinematic", "--out", out.string()});
  EXPECT_EQ(one.exit_status, 2);
  EXPECT_EQ(one.err, "formsim: --plants, --laws: name at least two plants or two laws to compare\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTest, UnknownVerbIsAUsageError) {
  const auto r = RunProcess({FORMSIM_BINARY, "fly"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("formsim:"), std::string::npos);
}

}  // namespace
}  // namespace formsim
