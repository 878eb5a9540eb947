// The generic parameter table on a toy family, and the dynamic table's own invariants.

#include "formsim/core/param_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "formsim/sim/dynamic_params.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

struct Inner {
  double gain = 2.0;
};
struct Preset {
  double tau_s = 1.0;
  Inner inner;
};
struct Toy {
  double tau_s = 0.5;
  std::optional<double> gain;  // overrides Preset::inner.gain
  bool on = true;
  std::string mode = "a";
  std::optional<std::uint64_t> seed;
};

const ParamTable<Toy, Preset>& ToyTable() {
  static const ParamTable<Toy, Preset> table = {
      {"tau_s", &Toy::tau_s, "s", ParamRange::Positive(), "a time constant"},
      {"gain", &Toy::gain, "1/s", ParamRange::LeftOpen(0.0, 80.0), "a gain",
       &FieldOf<&Preset::inner, &Inner::gain>},
      {"on", &Toy::on, "", {}, "a switch"},
      {"mode", &Toy::mode, "", ParamRange::OneOf({"a", "b"}), "a choice"},
      {"seed", &Toy::seed, "", ParamRange::Any(), "a seed"},
  };
  return table;
}

TEST(ParamRangeTest, BoundsAndRulesOfEveryKind) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ParamRange positive = ParamRange::Positive();
  EXPECT_FALSE(positive.Contains(0.0));
  EXPECT_TRUE(positive.Contains(1e-300));
  EXPECT_FALSE(positive.Contains(inf));
  EXPECT_FALSE(positive.Contains(nan));
  EXPECT_EQ(positive.Rule(), "must be a finite number > 0");
  const ParamRange non_negative = ParamRange::NonNegative();
  EXPECT_TRUE(non_negative.Contains(0.0));
  EXPECT_FALSE(non_negative.Contains(-1e-300));
  EXPECT_EQ(non_negative.Rule(), "must be a finite number >= 0");
  const ParamRange tilt = ParamRange::LeftOpen(0.0, 80.0);
  EXPECT_FALSE(tilt.Contains(0.0));
  EXPECT_TRUE(tilt.Contains(80.0));
  EXPECT_FALSE(tilt.Contains(std::nextafter(80.0, 100.0)));
  EXPECT_EQ(tilt.Rule(), "must be in (0, 80]");
  const ParamRange closed = ParamRange::Closed(-1.0, 1.0);
  EXPECT_TRUE(closed.Contains(-1.0));
  EXPECT_TRUE(closed.Contains(1.0));
  EXPECT_EQ(closed.Rule(), "must be in [-1, 1]");
  EXPECT_TRUE(ParamRange::Any().Contains(-1e300));
  EXPECT_FALSE(ParamRange::Any().Contains(nan));
  EXPECT_EQ(ParamRange::Any().Rule(), "must be a finite number");
  const ParamRange choice = ParamRange::OneOf({"a", "b"});
  EXPECT_TRUE(choice.Contains(std::string("b")));
  EXPECT_FALSE(choice.Contains(std::string("c")));
  EXPECT_EQ(choice.Rule(), "must be one of a, b");
}

TEST(ParamTableTest, FirstInvalidParamNamesTheFirstBadRowUnderThePrefix) {
  Toy t;
  EXPECT_FALSE(FirstInvalidParam(ToyTable(), t, "toy"));  // an empty override is fine
  t.gain = 90.0;
  t.mode = "c";
  auto bad = FirstInvalidParam(ToyTable(), t, "toy");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->first, "toy.gain");
  EXPECT_EQ(bad->second, "must be in (0, 80], got 90");
  t.gain = 80.0;
  bad = FirstInvalidParam(ToyTable(), t, "toy");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->first, "toy.mode");
  EXPECT_EQ(bad->second, "must be one of a, b, got 'c'");
}

TEST(ParamTableTest, OverridesReplaceOnlyTheGivenPresetFields) {
  Toy t;
  Preset p;
  ApplyParamOverrides(ToyTable(), t, p);
  EXPECT_EQ(p.inner.gain, 2.0);
  EXPECT_EQ(p.tau_s, 1.0);  // Toy::tau_s is not an override: the preset keeps its own
  t.gain = 7.0;
  ApplyParamOverrides(ToyTable(), t, p);
  EXPECT_EQ(p.inner.gain, 7.0);
  EXPECT_EQ(p.tau_s, 1.0);
  p.inner.gain = -1.0;
  const auto bad = FirstInvalidPresetField(ToyTable(), p, "toy");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->first, "toy.gain");
  EXPECT_EQ(bad->second, "must be in (0, 80], got -1");
}

TEST(ParamTableTest, DefaultsAreReadFromTheStruct) {
  const auto& table = ToyTable();
  EXPECT_EQ(ParamDefaultText(table[0]), "0.5");
  EXPECT_EQ(ParamDefaultText(table[1]), "(preset)");
  EXPECT_EQ(ParamDefaultText(table[2]), "true");
  EXPECT_EQ(ParamDefaultText(table[3]), "a");
  EXPECT_EQ(ParamDefaultText(table[4]), "(unset)");
  EXPECT_EQ(ParamKeys(table), (std::vector<std::string>{"tau_s", "gain", "on", "mode", "seed"}));
}

TEST(DynamicParamTableTest, KeysAreUniqueDefaultsInRangeAndOverridesNameAPresetField) {
  std::set<std::string> seen;
  for (const auto& row : DynamicParamTable()) {
    EXPECT_TRUE(seen.insert(row.key).second) << "dynamic." << row.key << " twice";
    EXPECT_NE(std::string(row.doc), "") << row.key;
    // A preset field belongs to an override, whose emptiness means "the preset's value".
    if (row.preset_field) {
      EXPECT_TRUE(std::holds_alternative<std::optional<double> DynamicParams::*>(row.member))
          << row.key;
    }
  }
  EXPECT_FALSE(FirstInvalidParam(DynamicParamTable(), DynamicParams{}, "dynamic"));
}

TEST(DynamicParamTableTest, TheReadmesDynamicRowNamesEveryKey) {
  EXPECT_TRUE(formsim::testing::ReadmeRowNamesEveryKey("| `dynamic` | `airframe`", DynamicParamTable(), "dynamic"));
}

}  // namespace
}  // namespace formsim
