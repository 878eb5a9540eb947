#include "formsim/io/study_loader.hpp"

#include <cstdint>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "formsim/io/study_output.hpp"
#include "formsim/io/yaml_reader.hpp"

namespace formsim {
namespace {

const std::vector<std::string> kPlants = {"kinematic", "lagged", "dynamic"};

Study Load(const std::string& text) { return LoadStudyText(text, "s.yaml", kPlants); }

TEST(StudyLoaderTest, GridTimesSamplesTimesPlantsInTheDocumentedOrder) {
  const Study study = Load(
      "name: t\n"
      "plants: [kinematic, lagged]\n"
      "set: {duration_s: 20}\n"
      "grid:\n"
      "  controller.gain: [0.01, 0.02, 0.03]\n"
      "  vehicles[0].bias_ne_mps: [[0.1, 0], [0, 0.1]]\n"
      "random: {count: 4, seed: 7, keys: {measurement.seed: {integers: [0, 9]}}}\n");
  const std::vector<StudyRun> runs = ExpandStudy(study);
  ASSERT_EQ(runs.size(), 3u * 2u * 4u * 2u);
  ASSERT_EQ(StudyRunCount(study), 48);
  EXPECT_EQ(SweptKeys(study),
            (std::vector<std::string>{"controller.gain", "vehicles[0].bias_ne_mps", "measurement.seed"}));
  for (size_t k = 0; k < runs.size(); ++k) {
    const StudyRun& r = runs[k];
    // index = ((gain * 2 + bias) * samples + sample) * plants + plant
    const size_t plant = k % 2, sample = (k / 2) % 4, bias = (k / 8) % 2, gain = k / 16;
    EXPECT_EQ(r.index, static_cast<long>(k));
    EXPECT_EQ(r.plant, kPlants[plant]);
    EXPECT_EQ(r.sample_index, static_cast<long>(sample));
    EXPECT_EQ(r.grid_index, static_cast<long>(gain * 2 + bias));
    ASSERT_EQ(r.overrides.size(), 4u);
    EXPECT_EQ(r.overrides[0], "duration_s=20");
    const char* gains[] = {"0.01", "0.02", "0.03"};
    EXPECT_EQ(r.overrides[1], std::string("controller.gain=") + gains[gain]);
    EXPECT_EQ(r.overrides[2], bias == 0 ? "vehicles[0].bias_ne_mps=[0.1, 0]" : "vehicles[0].bias_ne_mps=[0, 0.1]");
    EXPECT_EQ(r.cells[1], bias == 0 ? "0.1 0" : "0 0.1");  // a vector in one cell, space-separated
    // The same samples at every grid point and on every plant (common random numbers).
    EXPECT_EQ(r.overrides[3], runs[sample * 2].overrides[3]);
    char id[24];
    std::snprintf(id, sizeof(id), "%04zu", k);
    EXPECT_EQ(r.run_id, id);
  }
}

TEST(StudyLoaderTest, RandomDrawsAreInRangeDeterministicAndSeeded) {
  const std::string text =
      "plants: [kinematic]\n"
      "random:\n"
      "  count: 500\n"
      "  seed: SEED\n"
      "  keys:\n"
      "    vehicles[1].bias_ne_mps: {uniform: [[-0.2, 0.1], [0.2, 0.3]]}\n"
      "    measurement.seed: {integers: [3, 5]}\n";
  auto with_seed = [&](const std::string& seed) {
    std::string t = text;
    t.replace(t.find("SEED"), 4, seed);
    return ExpandStudy(Load(t));
  };
  const std::vector<StudyRun> a = with_seed("7"), b = with_seed("7"), c = with_seed("8");
  ASSERT_EQ(a.size(), 500u);
  std::set<long> integers;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].overrides, b[k].overrides);
    double n = 0, e = 0;
    ASSERT_EQ(std::sscanf(a[k].cells[0].c_str(), "%lf %lf", &n, &e), 2) << a[k].cells[0];
    EXPECT_GE(n, -0.2);
    EXPECT_LT(n, 0.2);
    EXPECT_GE(e, 0.1);
    EXPECT_LT(e, 0.3);
    integers.insert(std::stol(a[k].cells[1]));
  }
  EXPECT_EQ(integers, (std::set<long>{3, 4, 5}));  // inclusive bounds; 500 draws hit all three
  EXPECT_NE(a[0].overrides, c[0].overrides);
}

TEST(StudyLoaderTest, DrawsMapTheGeneratorsRangeOntoTheBounds) {
  EXPECT_EQ(DrawUniform(0, -1.0, 3.0), -1.0);
  EXPECT_LT(DrawUniform(std::numeric_limits<std::uint64_t>::max(), -1.0, 3.0), 3.0);
  EXPECT_EQ(DrawUniform(std::uint64_t{1} << 63, -1.0, 3.0), 1.0);  // u = 1/2
  EXPECT_EQ(DrawInteger(0, -2, 2), -2);
  EXPECT_EQ(DrawInteger(4, -2, 2), 2);
  EXPECT_EQ(DrawInteger(5, -2, 2), -2);
  for (const double v : {0.1, 1.0 / 3.0, 1e-300, 12345.678, -0.0625}) {
    EXPECT_EQ(std::stod(ShortestDouble(v)), v) << ShortestDouble(v);
  }
  EXPECT_EQ(ShortestDouble(10.0), "10");
}

struct BadStudy {
  const char* text;
  const char* message;  // the expected start of the error
};

class BadStudyTest : public ::testing::TestWithParam<BadStudy> {};

TEST_P(BadStudyTest, IsRefusedWithItsPlace) {
  try {
    Load(GetParam().text);
    FAIL() << "accepted:\n" << GetParam().text;
  } catch (const ScenarioLoadError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(GetParam().message, 0), 0u)
        << "got: " << e.what() << "\nexpected to start with: " << GetParam().message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadStudyTest,
    ::testing::Values(
        BadStudy{"plants: [kinematic]\ngird: {controller.gain: [1]}\n",
                 "s.yaml:2:1: gird: unknown key (did you mean 'grid'?)"},
        BadStudy{"grid: {controller.gain: [1]}\n", "s.yaml:1:1: plants: missing"},
        BadStudy{"plants: [kinematic, kinematik]\n", "s.yaml:1:21: plants[1]: unknown plant 'kinematik'"},
        BadStudy{"plants: [lagged, lagged]\n", "s.yaml:1:18: plants[1]: plant 'lagged' given twice"},
        BadStudy{"plants: [kinematic]\ngrid:\n  controller.gain: {a: 1}\n",
                 "s.yaml:3:3: grid.controller.gain: expected a value or a list of values"},
        BadStudy{"plants: [kinematic]\ngrid:\n  controller.gain: []\n",
                 "s.yaml:3:20: grid.controller.gain: expected at least 1 entries"},
        BadStudy{"plants: [kinematic]\nset: {controller.gain: 1}\ngrid:\n  controller.gain: [1, 2]\n",
                 "s.yaml:4:3: grid.controller.gain: already given in set"},
        BadStudy{"plants: [kinematic]\nrandom: {count: 0, seed: 1, keys: {measurement.seed: {integers: [0, 9]}}}\n",
                 "s.yaml:2:17: random.count: must be 1 .. 1000000, got 0"},
        BadStudy{"plants: [kinematic]\nrandom: {count: 3, keys: {measurement.seed: {integers: [0, 9]}}}\n",
                 "s.yaml:2:9: random.seed: missing"},
        BadStudy{"plants: [kinematic]\nrandom:\n  count: 3\n  seed: 1\n  keys:\n"
                 "    controller.gain: {uniform: [0.5, 0.1]}\n",
                 "s.yaml:6:32: random.keys.controller.gain.uniform: lo is above hi"},
        BadStudy{"plants: [kinematic]\nrandom:\n  count: 3\n  seed: 1\n  keys:\n"
                 "    vehicles[0].bias_ne_mps: {uniform: [[0, 0], [1]]}\n",
                 "s.yaml:6:49: random.keys.vehicles[0].bias_ne_mps.uniform[1]: expected 2 entries, got 1"},
        BadStudy{"plants: [kinematic]\nrandom:\n  count: 3\n  seed: 1\n  keys:\n"
                 "    measurement.seed: {integers: [0, 1.5]}\n",
                 "s.yaml:6:38: random.keys.measurement.seed.integers[1]: expected an integer, got '1.5'"},
        BadStudy{"plants: [kinematic]\nrandom:\n  count: 3\n  seed: 1\n  keys:\n"
                 "    measurement.seed: {normal: [0, 1]}\n",
                 "s.yaml:6:24: random.keys.measurement.seed.normal: unknown key"},
        BadStudy{"plants: [kinematic]\nkeep: everything\n",
                 "s.yaml:2:7: keep: expected none, summary or all, got 'everything'"},
        BadStudy{"plants: [kinematic]\nscenario: no-such-file.yaml\n",
                 "s.yaml:2:11: scenario: no such scenario file"},
        BadStudy{"plants: [kinematic\n", "s.yaml:"},  // YAML syntax: the parser's place
        BadStudy{"plants: [kinematic]\ngrid: {\"a=b\": [1]}\n",
                 "s.yaml:2:8: grid.a=b: not a scenario key"}));

}  // namespace
}  // namespace formsim


namespace formsim {
namespace {

// The law columns of a study that sets or sweeps controller.law: runs.csv names them after the
// others, and each run's own law's error and the shape error come from its summary: the
// formation_law block under another law, else the edges' errors and every pair's distance
// against the target's (here |3.9 - 4| = 0.1 m for pair 1-2, the largest).
TEST(StudyOutputTest, AStudyOfLawsTabulatesEachRunsOwnLawError) {
  const Study plain = Load("plants: [kinematic]\ngrid: {controller.gain: [0.01, 0.02]}\n");
  const Study laws = Load("plants: [kinematic]\ngrid: {controller.law: [displacement, bearing]}\n");
  const Study set = Load("plants: [kinematic]\nset: {controller.law: displacement}\n"
                         "grid: {controller.gain: [0.001, 0.002]}\n");
  EXPECT_FALSE(StudyComparesLaws(plain));
  EXPECT_TRUE(StudyComparesLaws(laws));
  EXPECT_TRUE(StudyComparesLaws(set));
  const std::vector<std::string> columns = RunsCsvColumns(laws);
  ASSERT_GE(columns.size(), 2u);
  EXPECT_EQ(columns[columns.size() - 2], "law_error_final_max");
  EXPECT_EQ(columns.back(), "shape_error_final_m");
  EXPECT_EQ(RunsCsvColumns(plain).back(), "wall_time_s");

  const nlohmann::json displacement = nlohmann::json::parse(R"({
      "edge_errors_final_m": [0.25, 0.5],
      "pair_distances_final_m": {"1-2": 3.9, "1-3": 4.05, "2-3": 4.0},
      "target_distances_m": {"1-2": 4.0, "1-3": 4.0, "2-3": 4.0}})");
  const StudyMetrics d = MetricsFromSummary(displacement, true);
  EXPECT_EQ(d.law_error_final_max, 0.5);
  ASSERT_TRUE(d.shape_error_final_m.has_value());
  EXPECT_NEAR(*d.shape_error_final_m, 0.1, 1e-15);
  EXPECT_FALSE(MetricsFromSummary(displacement).law_error_final_max.has_value());
  EXPECT_FALSE(MetricsJson(MetricsFromSummary(displacement)).contains("law_error_final_max"));
  EXPECT_EQ(MetricsJson(d, true)["law_error_final_max"], 0.5);

  for (const auto& [law, expected] : std::vector<std::pair<std::string, double>>{
           {"displacement", 1.0}, {"distance", 2.0}, {"bearing", 3.0}}) {
    nlohmann::json s = displacement;
    s["formation_law"] = {{"law", law},
                          {"max_displacement_error_final_m", 1.0},
                          {"max_distance_error_final_m", 2.0},
                          {"max_bearing_error_final_rad", 3.0},
                          {"shape_error_final_m", 4.0}};
    const StudyMetrics m = MetricsFromSummary(s, true);
    EXPECT_EQ(m.law_error_final_max, expected) << law;
    EXPECT_EQ(m.shape_error_final_m, 4.0) << law;
  }
}

}  // namespace
}  // namespace formsim
