// The safety: block against its table (SafetyParamTable()): every row loads from the
// file and from --set, round-trips through the resolved scenario, is refused out of range or
// misspelt with file:line:col and key; the cross-check of the radii names its key and line too.
// The loops run over the table, so a new row is tested without a new line here.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "formsim/core/format.hpp"
#include "test_util.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/safety_params.hpp"

namespace formsim {
namespace {

using Row = Param<SafetyKeys>;

// A small valid scenario; the safety block is its last line, so its line number is known.
const char* kScenario = R"(name: keys
vehicles:
  - {id: 1, initial_position_ne_m: [0, 0], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1, 0], bias_ne_mps: [0.1, 0.1]}
graph: {edges: [[1, 2]]}
formation: {displacements_ne_m: [[1, 0]]}
safety:
)";
constexpr int kKeyLine = 8;  // the line after "safety:"

std::string WithKeys(const std::vector<std::pair<std::string, std::string>>& keys) {
  std::string text = kScenario;
  for (const auto& [k, v] : keys) text += "  " + k + ": " + v + "\n";
  return text;
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenarioText(text, "s.yaml", overrides);
  } catch (const ScenarioLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

bool IsBool(const Row& row) { return std::holds_alternative<bool SafetyKeys::*>(row.member); }

// A value in range that is not the default (bools: true; numbers: 0.5 below the radius' 1.5).
std::string ValidValue(const Row& row) {
  if (IsBool(row)) return "true";
  return std::string(row.key) == "sensing_radius_m" ? "7.5" : "0.25";
}


TEST(SafetyKeysTest, EveryRowLoadsFromTheFileAndFromSetAndRoundTrips) {
  const SafetyKeys defaults;
  for (const Row& row : SafetyParamTable()) {
    const std::string value = ValidValue(row);
    ASSERT_NE(formsim::testing::ParamMemberText(row, defaults), value) << row.key;
    // Enabled, so that the resolved scenario writes the block.
    const bool is_enabled = std::string(row.key) == "enabled";
    std::vector<std::pair<std::string, std::string>> keys = {{row.key, value}};
    std::vector<std::string> sets = {std::string("safety.") + row.key + "=" + value};
    if (!is_enabled) {
      keys.insert(keys.begin(), {"enabled", "true"});
      sets.insert(sets.begin(), "safety.enabled=true");
    }
    const Scenario s = LoadScenarioText(WithKeys(keys), "s.yaml");
    EXPECT_EQ(formsim::testing::ParamMemberText(row, s.safety), value) << "safety." << row.key;
    const Scenario set = LoadScenarioText(kScenario, "s.yaml", sets);
    EXPECT_EQ(formsim::testing::ParamMemberText(row, set.safety), value) << "--set safety." << row.key;
    const std::string resolved = ScenarioToYaml(s);
    EXPECT_EQ(formsim::testing::ParamMemberText(row, LoadScenarioText(resolved, "r.yaml").safety), value) << resolved;
  }
}

TEST(SafetyKeysTest, ADisabledBlockIsNotWrittenAndTheDefaultRadiusStaysOpen) {
  // Off: the resolved scenario is the one written before the block existed.
  const Scenario off = LoadScenarioText(WithKeys({{"gain_per_s", "2"}}), "s.yaml");
  EXPECT_EQ(ScenarioToYaml(off).find("safety"), std::string::npos);
  // On without a radius: it stays empty (the airframe's span decides, ResolveSafety).
  const Scenario on = LoadScenarioText(WithKeys({{"enabled", "true"}}), "s.yaml");
  const std::string resolved = ScenarioToYaml(on);
  EXPECT_NE(resolved.find("\nsafety:\n"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("radius_m"), resolved.find("sensing_radius_m") + 8) << resolved;
  EXPECT_FALSE(LoadScenarioText(resolved, "r.yaml").safety.radius_m.has_value());
}

TEST(SafetyKeysTest, EveryOutOfRangeValueIsRefusedNamingItsKeyAndLine) {
  int refused = 0;
  for (const Row& row : SafetyParamTable()) {
    if (IsBool(row)) continue;
    const std::string key = std::string("safety.") + row.key;
    for (const std::string bad : {"-1", row.range.lo_open ? "0" : "-0.5"}) {
      std::ostringstream where;  // the value starts after "  <key>: "
      where << "s.yaml:" << kKeyLine << ":" << std::string(row.key).size() + 5 << ": " << key << ": ";
      const std::string from_file = ErrorOf(WithKeys({{row.key, bad}}));
      EXPECT_EQ(from_file.rfind(where.str(), 0), 0u) << "expected " << where.str() << "...\ngot "
                                                     << from_file;
      EXPECT_NE(from_file.find(", got " + bad), std::string::npos) << from_file;
      const std::string option = key + "=" + bad;
      const std::string from_set = ErrorOf(kScenario, {option});
      EXPECT_EQ(from_set.rfind("--set " + option + ": " + key + ": ", 0), 0u) << from_set;
      ++refused;
    }
  }
  EXPECT_EQ(refused, 2 * 6);  // six number rows
}

TEST(SafetyKeysTest, AMisspeltKeyIsRefusedAndTheNearestKeySuggested) {
  for (const Row& row : SafetyParamTable()) {
    const std::string typo = std::string(row.key) + "x";
    EXPECT_EQ(ErrorOf(WithKeys({{typo, "1"}})),
              "s.yaml:" + std::to_string(kKeyLine) + ":3: safety." + typo +
                  ": unknown key (did you mean '" + row.key + "'?)");
  }
}

TEST(SafetyKeysTest, ASensingRadiusNotAboveTheRadiusIsRefusedAtItsLine) {
  const std::string e = ErrorOf(WithKeys({{"radius_m", "2"}, {"sensing_radius_m", "1.5"}}));
  EXPECT_EQ(e.rfind("s.yaml:" + std::to_string(kKeyLine + 1) +
                        ":21: safety.sensing_radius_m: must exceed safety.radius_m (2), got 1.5",
                    0),
            0u)
      << e;
}

// The default radius is the airframe's span + 0.1 m; on a lagging plant the barrier radius grows
// by 2 tau (v_max + w_max), and a sensing radius that does not exceed it is refused.
TEST(SafetyKeysTest, ResolveSafetyDerivesTheRadiusAndTheLagMargin) {
  SafetyKeys k;
  EXPECT_FALSE(ResolveSafety(k, 0.66, 0.0).has_value());  // disabled: no stage
  k.enabled = true;
  std::optional<TeamSafetyParams> t = ResolveSafety(k, 0.66, 0.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(t->radius_m, 0.76);
  EXPECT_DOUBLE_EQ(t->filter.radius_m, 0.76);
  EXPECT_DOUBLE_EQ(t->lag_margin_m, 0.0);
  // A lag without a speed limit: no bound on |v|, no margin (the guarantee is on the lead points).
  t = ResolveSafety(k, 0.66, 1.0);
  EXPECT_DOUBLE_EQ(t->lag_time_constant_s, 1.0);
  EXPECT_DOUBLE_EQ(t->lag_margin_m, 0.0);
  k.max_speed_mps = 0.3;
  k.max_disturbance_mps = 0.05;
  k.radius_m = 0.9;
  t = ResolveSafety(k, 0.66, 1.0);
  EXPECT_DOUBLE_EQ(t->radius_m, 0.9);
  EXPECT_NEAR(t->lag_margin_m, 2.0 * 1.0 * (0.3 + 0.05), 1e-15);
  EXPECT_NEAR(t->filter.radius_m, 0.9 + 0.7, 1e-15);
  ASSERT_TRUE(t->filter.max_speed_mps.has_value());
  EXPECT_DOUBLE_EQ(*t->filter.max_speed_mps, 0.3);
  // tau = 10 s: margin 7 m, beyond the 5 m sensing radius.
  try {
    ResolveSafety(k, 0.66, 10.0);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "safety.sensing_radius_m");
  }
}

// docs/scenarios.md's table of blocks has a `safety` row naming every key of the table.
TEST(SafetyKeysTest, TheReadmesSafetyRowNamesEveryKey) {
  EXPECT_TRUE(formsim::testing::ReadmeRowNamesEveryKey("| `safety` |", SafetyParamTable(), "safety"));
}

}  // namespace
}  // namespace formsim
