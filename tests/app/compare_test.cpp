// formsim compare: real runs of the report's scenario on several plants.

#include "formsim/app/compare.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli/subprocess.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/render/ffmpeg_encoder.hpp"
#include "formsim/sim/inertia_budget.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

fs::path Fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("formsim_compare_test_" + name);
  fs::remove_all(d);
  return d;
}

CompareResult Compare(const std::vector<std::string>& plants, const std::string& name,
                      const std::vector<std::string>& overrides = {}) {
  CompareRequest request;
  request.plants = plants;
  request.out_dir = Fresh(name).string();
  request.plots = false;
  return CompareScenario(LoadBuiltInScenario(overrides), request);
}

TEST(CompareTest, APlantAgainstItselfHasNoDifferences) {
  const CompareResult r = Compare({"kinematic", "kinematic"}, "self", {"duration_s=60"});
  const nlohmann::json& c = r.comparison;
  EXPECT_EQ(c["trajectory_distance_to_reference"]["kinematic-2"]["rms_m"], 0.0);
  EXPECT_EQ(c["trajectory_distance_to_reference"]["kinematic-2"]["max_m"], 0.0);
  for (const auto& v : c["vehicles"]) {
    EXPECT_EQ(v["engage_time_difference_s"]["kinematic-2"], 0.0);
    EXPECT_EQ(v["peak_bias_error_after_engage_mps"]["kinematic"],
              v["peak_bias_error_after_engage_mps"]["kinematic-2"]);
  }
  EXPECT_EQ(c["runs"]["kinematic"]["final_edge_errors_m"], c["runs"]["kinematic-2"]["final_edge_errors_m"]);
  for (const char* f : {"comparison.json", "comparison.md", "kinematic/summary.json", "kinematic-2/summary.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(r.out_dir) / f)) << f;
  }
}

TEST(CompareTest, NumbersMatchTheRunsOwnSummaries) {
  const CompareResult r = Compare({"kinematic", "lagged"}, "summaries");
  for (size_t k = 0; k < r.runs.size(); ++k) {
    const std::string label = k == 0 ? "kinematic" : "lagged";
    std::ifstream in(fs::path(r.out_dir) / label / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(r.comparison["vehicles"][i]["engage_time_s"][label], s["vehicles"][i]["engage_time_s"]);
    }
    // The comparison's final edge errors come from the same last instant as the summary's.
    for (size_t j = 0; j < 2; ++j) {
      EXPECT_NEAR(r.comparison["runs"][label]["final_edge_errors_m"][j].get<double>(),
                  s["edge_errors_final_m"][j].get<double>(), 1e-12);
    }
  }
}

TEST(CompareTest, AVelocityLagDelaysEngagementAndDisturbsTheEstimate) {
  const CompareResult r = Compare({"kinematic", "lagged"}, "lagged");
  for (const auto& v : r.comparison["vehicles"]) {
    EXPECT_GT(v["engage_time_difference_s"]["lagged"].get<double>(), 5.0) << v.dump();
    EXPECT_GT(v["peak_bias_error_after_engage_mps"]["lagged"].get<double>(),
              10.0 * v["peak_bias_error_after_engage_mps"]["kinematic"].get<double>())
        << v.dump();
  }
}

TEST(CompareTest, NeedsTwoKnownPlants) {
  EXPECT_THROW(Compare({"kinematic"}, "one"), UsageError);
  EXPECT_THROW(Compare({"kinematic", "warp"}, "unknown"), UsageError);
  EXPECT_FALSE(fs::exists(Fresh("unknown")));
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

TEST(CompareTest, TheVideoShowsTheDynamicRunWithKinematicGhosts) {
  const fs::path video = Fresh("video.mp4");
  CompareRequest request;
  request.plants = {"kinematic", "dynamic"};
  request.out_dir = Fresh("video").string();
  request.plots = false;
  request.run_template.video.video_path = video.string();
  request.run_template.video.width = 160;
  request.run_template.video.height = 120;
  request.run_template.video.fps = 10;
  request.run_template.video.speed = 5;
  const CompareResult r = CompareScenario(LoadBuiltInScenario({"duration_s=10"}), request);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_FALSE(r.warning.has_value()) << *r.warning;
  ASSERT_TRUE(fs::exists(video));
  const std::optional<std::string> ffprobe = FindExecutable("ffprobe");
  ASSERT_TRUE(ffprobe.has_value()) << "ffprobe is needed (scripts/install-deps.sh)";
  reliability::Subprocess probe({*ffprobe, "-v", "error", "-select_streams", "v:0", "-count_frames",
                                 "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0",
                                 video.string()},
                                video.parent_path().string());
  const reliability::ProcessResult pr = probe.Wait();
  ASSERT_EQ(pr.exit_status, 0) << pr.err;
  const int frames = std::stoi(pr.out);
  EXPECT_EQ(frames, 21);  // 10 s at 5 simulated s per video s, 10 fps, both ends included
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// The comparison's check on the report's scenario (the dynamic plant engages later, and its estimate
// strays further after engagement) is mujoco_test's ReportScenarioTest, which flies the 400 s
// dynamic run once for all its checks; here, the comparison's plumbing on the dynamic plant is
// TheVideoShowsTheDynamicRunWithKinematicGhosts (10 s).

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// --ablate flies the dynamic plant once per physical cause removed, each through its
// own dynamic.* keys, and writes the budget to comparison.json and comparison.md. 60 s is past
// every variant's engagement on the report's scenario.
TEST(CompareTest, AblateWritesTheInertiaBudget) {
  CompareRequest request;
  request.plants = {"kinematic", "dynamic"};
  request.out_dir = Fresh("ablate").string();
  request.plots = false;
  request.ablate = true;
  const CompareResult r = CompareScenario(LoadBuiltInScenario({"duration_s=60"}), request);
  const nlohmann::json& budget = r.comparison["inertia_budget"];
  const std::vector<InertiaCause> causes = InertiaCauses();
  ASSERT_EQ(budget.size(), causes.size() + 1) << budget.dump(1);
  ASSERT_GE(budget.size(), 4u);
  EXPECT_EQ(budget[0]["cause"], "none");
  EXPECT_EQ(budget[0]["folder"], "dynamic") << "the full plant is the comparison's dynamic run";
  // The full plant's row is the dynamic run's own engagement, averaged.
  double mean = 0.0;
  for (const auto& v : r.comparison["vehicles"]) mean += v["engage_time_s"]["dynamic"].get<double>();
  EXPECT_NEAR(budget[0]["engage_time_s"].get<double>(), mean / 3.0, 1e-12);
  const std::string md = ComparisonMarkdown(r.comparison);
  EXPECT_NE(md.find("| cause removed |"), std::string::npos) << md;
  for (size_t k = 0; k < causes.size(); ++k) {
    const nlohmann::json& e = budget[k + 1];
    EXPECT_EQ(e["cause"], causes[k].name);
    ASSERT_TRUE(e["engage_time_s"].is_number()) << e.dump();
    EXPECT_GT(e["peak_excursion_mps"].get<double>(), 0.0) << e.dump();
    EXPECT_NE(md.find("| " + causes[k].name + " |"), std::string::npos) << causes[k].name;
    // Each variant is a plain scenario: its resolved copy carries the keys that removed the cause.
    const fs::path folder = fs::path(r.out_dir) / e["folder"].get<std::string>();
    std::ifstream in(folder / "scenario.resolved.yaml");
    const std::string resolved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const std::string& o : causes[k].overrides) {
      const std::string key = o.substr(o.find('.') + 1, o.find('=') - o.find('.') - 1);
      const std::string value = o.substr(o.find('=') + 1);
      EXPECT_NE(resolved.find(key + ": " + value), std::string::npos) << folder << ": " << o;
    }
    EXPECT_TRUE(fs::exists(folder / "summary.json")) << folder;
  }
}

}  // namespace
}  // namespace formsim
