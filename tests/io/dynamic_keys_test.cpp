// The dynamic: block against its table (DynamicParamTable()): every row is loaded, written and
// read back, refused out of range and misspelt, through the real loader and writer. The loops run
// over the table, so a new row is tested without a new line here.

#include "formsim/io/dynamic_keys.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "formsim/core/format.hpp"
#include "test_util.hpp"
#include "formsim/io/scenario_loader.hpp"

namespace formsim {
namespace {

using Row = Param<DynamicParams, InnerLoopParams>;

// A small valid scenario; the dynamic block is its last line, so its line number is known.
const char* kScenario = R"(name: keys
vehicles:
  - {id: 1, initial_position_ne_m: [0, 0], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1, 0], bias_ne_mps: [0.1, 0.1]}
graph: {edges: [[1, 2]]}
formation: {displacements_ne_m: [[1, 0]]}
dynamic:
)";
constexpr int kKeyLine = 8;  // the line after "dynamic:"

std::string WithKey(const std::string& key, const std::string& value) {
  return std::string(kScenario) + "  " + key + ": " + value + "\n";
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenarioText(text, "s.yaml", overrides);
  } catch (const ScenarioLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

bool IsInteger(const Row& row) {
  return std::holds_alternative<std::uint64_t DynamicParams::*>(row.member) ||
         std::holds_alternative<std::optional<std::uint64_t> DynamicParams::*>(row.member);
}
bool IsNumber(const Row& row) {
  return std::holds_alternative<double DynamicParams::*>(row.member) ||
         std::holds_alternative<std::optional<double> DynamicParams::*>(row.member);
}

// A valid value for the row that differs from its default, as YAML text.
std::string ValidValue(const Row& row) {
  const DynamicParams defaults;
  if (IsInteger(row)) return "12345";
  if (std::holds_alternative<bool DynamicParams::*>(row.member)) {
    return formsim::testing::ParamMemberText(row, defaults) == "true" ? "false" : "true";
  }
  if (std::holds_alternative<std::string DynamicParams::*>(row.member) ||
      std::holds_alternative<ParamEnum<DynamicParams>>(row.member)) {
    return row.range.choices.empty() ? "some-other-name" : row.range.choices.back();
  }
  const ParamRange& r = row.range;
  double v = 1.25;  // unbounded both ways
  if (std::isfinite(r.lo) && std::isfinite(r.hi)) {
    v = r.lo + 0.75 * (r.hi - r.lo);
  } else if (std::isfinite(r.lo)) {
    v = r.lo + 1.25;
  } else if (std::isfinite(r.hi)) {
    v = r.hi - 1.25;
  }
  return FormatNumber(v);
}

// Values the row must refuse, as YAML text: each finite end (when open) and beyond it.
std::vector<std::string> OutOfRangeValues(const Row& row) {
  if (IsInteger(row)) return {"-1"};
  if (std::holds_alternative<bool DynamicParams::*>(row.member)) return {"maybe"};
  if (std::holds_alternative<std::string DynamicParams::*>(row.member)) {
    if (row.range.choices.empty()) return {};
    return {"not-one-of-them"};
  }
  if (std::holds_alternative<ParamEnum<DynamicParams>>(row.member)) return {"not-one-of-them"};
  const ParamRange& r = row.range;
  std::vector<std::string> out;
  if (std::isfinite(r.lo)) {
    if (r.lo_open) out.push_back(FormatNumber(r.lo));
    out.push_back(FormatNumber(r.lo - 0.5));
  }
  if (std::isfinite(r.hi)) {
    if (r.hi_open) out.push_back(FormatNumber(r.hi));
    out.push_back(FormatNumber(r.hi + 0.5));
  }
  return out;
}

TEST(DynamicKeysTest, EveryRowLoadsIntoItsMemberFromTheFileAndFromSet) {
  const DynamicParams defaults;
  for (const Row& row : DynamicParamTable()) {
    const std::string value = ValidValue(row);
    ASSERT_NE(formsim::testing::ParamMemberText(row, defaults), value) << row.key << ": the test value is the default";
    const Scenario s = LoadScenarioText(WithKey(row.key, value), "s.yaml");
    EXPECT_EQ(formsim::testing::ParamMemberText(row, s.dynamic), value) << "dynamic." << row.key;
    const Scenario set = LoadScenarioText(kScenario, "s.yaml",
                                          {std::string("dynamic.") + row.key + "=" + value});
    EXPECT_EQ(formsim::testing::ParamMemberText(row, set.dynamic), value) << "--set dynamic." << row.key;
  }
}

TEST(DynamicKeysTest, EveryRowRoundTripsThroughTheResolvedScenario) {
  const DynamicParams defaults;
  const std::string resolved_plain =
      ScenarioToYaml(LoadScenarioText(std::string(kScenario) + "  {}\n", "s.yaml"));
  ASSERT_NE(resolved_plain.find("\ndynamic:\n"), std::string::npos) << resolved_plain;
  const std::string plain = resolved_plain.substr(resolved_plain.find("\ndynamic:\n"));  // last
  for (const Row& row : DynamicParamTable()) {
    const std::string value = ValidValue(row);
    const std::string resolved = ScenarioToYaml(LoadScenarioText(WithKey(row.key, value), "s.yaml"));
    const Scenario again = LoadScenarioText(resolved, "resolved.yaml");
    EXPECT_EQ(formsim::testing::ParamMemberText(row, again.dynamic), value) << "dynamic." << row.key << " in\n" << resolved;
    // An override not given is not written, so the resolved scenario keeps following its preset;
    // nor is a key at a default that is left out of the copy: an air effect's switch when off,
    // velocity_reference at ground (the resolved copy it had without them).
    const bool written = plain.find(std::string("  ") + row.key + ":") != std::string::npos;
    const std::string key = row.key;
    const bool air_effect = key == "ground_effect" || key == "downwash";
    EXPECT_EQ(written, !air_effect && key != "velocity_reference" &&
                           formsim::testing::ParamMemberText(row, defaults) != "(empty)")
        << "dynamic." << row.key;
    if (air_effect) {
      EXPECT_NE(resolved.find("  " + key + ": true"), std::string::npos) << resolved;
    }
  }
}

TEST(DynamicKeysTest, EveryOutOfRangeValueIsRefusedNamingItsKeyAndLine) {
  int refused = 0;
  for (const Row& row : DynamicParamTable()) {
    const std::string key = std::string("dynamic.") + row.key;
    for (const std::string& bad : OutOfRangeValues(row)) {
      // The value starts after "  <key>: ".
      std::ostringstream where;
      where << "s.yaml:" << kKeyLine << ":" << std::string(row.key).size() + 5 << ": " << key
            << ": ";
      const std::string from_file = ErrorOf(WithKey(row.key, bad));
      EXPECT_EQ(from_file.rfind(where.str(), 0), 0u) << "expected " << where.str() << "...\ngot "
                                                     << from_file;
      const std::string option = key + "=" + bad;
      const std::string from_set = ErrorOf(kScenario, {option});
      EXPECT_EQ(from_set.rfind("--set " + option + ": " + key + ": ", 0), 0u) << from_set;
      if (IsNumber(row)) {
        EXPECT_NE(from_file.find(", got " + bad), std::string::npos) << from_file;
      }
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
}

TEST(DynamicKeysTest, AMisspeltKeyIsRefusedAndTheNearestKeySuggested) {
  for (const Row& row : DynamicParamTable()) {
    const std::string typo = std::string(row.key) + "x";
    const std::string e = ErrorOf(WithKey(typo, "1"));
    EXPECT_EQ(e, "s.yaml:" + std::to_string(kKeyLine) + ":3: dynamic." + typo +
                     ": unknown key (did you mean '" + row.key + "'?)");
  }
}

TEST(DynamicKeysTest, TheLoadersAllowedKeysAreTheTablesKeys) {
  // A name far from every key makes the loader list all it allows.
  const std::string e = ErrorOf(WithKey("qqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqq", "1"));
  const std::string marker = "(known keys:";
  const size_t at = e.find(marker);
  ASSERT_NE(at, std::string::npos) << e;
  std::istringstream list(e.substr(at + marker.size(), e.rfind(')') - at - marker.size()));
  std::vector<std::string> allowed;
  for (std::string k; list >> k;) allowed.push_back(k);
  EXPECT_EQ(allowed, ParamKeys(DynamicParamTable()));
}

}  // namespace
}  // namespace formsim
