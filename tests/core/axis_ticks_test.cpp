#include "formsim/core/axis_ticks.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace formsim {
namespace {

// The nice steps 1, 2, 2.5, 5 x 10^k for k in -12 .. 12, ascending.
std::vector<double> NiceSteps() {
  std::vector<double> steps;
  for (int k = -12; k <= 12; ++k) {
    for (const double m : {1.0, 2.0, 2.5, 5.0}) steps.push_back(m * std::pow(10.0, k));
  }
  return steps;
}

// Ticks that enclose [lo, hi] at a given step (the count any chooser using that step must draw).
double EnclosingCount(double lo, double hi, double step) {
  return std::ceil(hi / step - 1e-9) - std::floor(lo / step + 1e-9) + 1.0;
}

// Checks every property a tick set must have for the data [lo, hi] and at most max_ticks ticks;
// returns the first that fails, or an empty string.
std::string Problem(const AxisTicks& t, double lo, double hi, int max_ticks) {
  const std::string where = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "], max " +
                            std::to_string(max_ticks) + ": ";
  // The step is 1, 2, 2.5 or 5 times a power of ten (relative 1e-12: the step is one rounded
  // product or quotient of exact numbers, a few ulp at most).
  const double decade = std::pow(10.0, std::floor(std::log10(t.step) + 1e-12));
  const double mantissa = t.step / decade;
  bool nice = false;
  for (const double m : {1.0, 2.0, 2.5, 5.0}) nice = nice || std::abs(mantissa - m) < 1e-12 * m;
  if (!nice) return where + "step " + std::to_string(t.step) + " is not 1, 2, 2.5 or 5 x 10^k";
  // Every tick an integer multiple of the step (first is; the others are built from it).
  const double first_index = t.first / t.step;
  if (std::abs(first_index - std::round(first_index)) > 1e-9) return where + "first tick off the step";
  if (t.count < 2 || t.count > max_ticks) return where + "count " + std::to_string(t.count);
  // They cover the data (the chooser's slack: a billionth of a step).
  if (t.first > lo + 1e-9 * t.step || t.last() < hi - 1e-9 * t.step) {
    return where + "ticks " + std::to_string(t.first) + " .. " + std::to_string(t.last()) +
           " do not cover the data";
  }
  // No tick wasted: the first and last are the closest multiples outside the data.
  if (t.first + t.step <= lo - 1e-9 * t.step || t.last() - t.step >= hi + 1e-9 * t.step) {
    if (hi > lo) return where + "a whole step of ticks beyond the data";
  }
  // The finest nice step that fits: the next finer one needs more than max_ticks ticks.
  if (hi > lo) {
    const std::vector<double> steps = NiceSteps();
    for (size_t s = 1; s < steps.size(); ++s) {
      if (std::abs(steps[s] - t.step) < 1e-12 * t.step &&
          EnclosingCount(lo, hi, steps[s - 1]) <= max_ticks) {
        return where + "step " + std::to_string(steps[s - 1]) + " would fit too";
      }
    }
  }
  // Labels: each reads back as its tick (to a millionth of a step), none has more digits after
  // the point than the ticks need (with one fewer, some tick would be misread), and they are
  // short.
  bool needs_all_decimals = t.decimals == 0;
  for (int i = 0; i < t.count; ++i) {
    const std::string label = t.Label(i);
    if (std::abs(std::strtod(label.c_str(), nullptr) - t.at(i)) > 1e-6 * t.step) {
      return where + "label " + label + " misreads tick " + std::to_string(t.at(i));
    }
    // Short: its significant digits are those of the tick's index n (tick = n * step) and at
    // most two more (the mantissa 2.5), never a rounding tail like 0.30000000000000004.
    std::string digits;
    for (const char ch : label) {
      if (ch >= '0' && ch <= '9') digits += ch;
    }
    digits.erase(0, digits.find_first_not_of('0'));
    if (const size_t end = digits.find_last_not_of('0'); end != std::string::npos) digits.erase(end + 1);
    const long index = std::lround(std::abs(t.at(i)) / t.step);
    if (digits.size() > std::to_string(index).size() + 2) return where + "label " + label + " is long";
    if (label[0] == '-' && std::strtod(label.c_str(), nullptr) == 0.0) {
      return where + "label " + label + " at zero";
    }
    char shorter[64];
    std::snprintf(shorter, sizeof(shorter), "%.*f", t.decimals - 1, t.at(i));
    if (t.decimals > 0 && std::abs(std::strtod(shorter, nullptr) - t.at(i)) > 1e-6 * t.step) {
      needs_all_decimals = true;
    }
  }
  if (!needs_all_decimals) return where + std::to_string(t.decimals) + " decimals, fewer would do";
  return "";
}

TEST(NiceTicksTest, ThePlotsRangesGetRoundLabels) {
  // The live plots' ranges: side lengths 0 .. 4.75 m, a bias estimate -0.01 .. 0.12 m/s, the
  // time axis of a 45 s run and of the report's 400 s.
  struct Case {
    double lo, hi;
    int max_ticks;
    std::vector<std::string> labels;
  };
  const std::vector<Case> cases = {
      {0.0, 4.75, 6, {"0", "1", "2", "3", "4", "5"}},
      {-0.01, 0.12, 6, {"-0.05", "0.00", "0.05", "0.10", "0.15"}},
      {0.0, 45.0, 6, {"0", "10", "20", "30", "40", "50"}},
      {0.0, 400.0, 6, {"0", "100", "200", "300", "400"}},
      {0.0, 400.0, 4, {"0", "200", "400"}},
      {0.0, 10.0, 5, {"0.0", "2.5", "5.0", "7.5", "10.0"}},
      {3.2, 3.2, 6, {"3.0", "3.1", "3.2", "3.3", "3.4"}},  // widened to 3.04 .. 3.36
  };
  for (const Case& c : cases) {
    const AxisTicks t = NiceTicks(c.lo, c.hi, c.max_ticks);
    std::vector<std::string> labels;
    for (int i = 0; i < t.count; ++i) labels.push_back(t.Label(i));
    EXPECT_EQ(labels, c.labels) << c.lo << " .. " << c.hi;
    EXPECT_EQ(Problem(t, c.lo, c.hi, c.max_ticks), "");
  }
}

TEST(NiceTicksTest, EveryRangeGetsNiceCoveringTicksWithinTheCount) {
  // 20000 ranges: widths 1e-4 .. 1e4, offsets across zero and far from it, 3 .. 12 ticks.
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> log_width(-4.0, 4.0), offset(-3.0, 3.0), unit(0.0, 1.0);
  std::uniform_int_distribution<int> ticks(3, 12);
  int failures = 0;
  for (int n = 0; n < 20000 && failures < 5; ++n) {
    const double width = std::pow(10.0, log_width(rng));
    const double lo = offset(rng) * width * (unit(rng) < 0.2 ? 1000.0 : 1.0);
    const double hi = lo + width;
    const int max_ticks = ticks(rng);
    const std::string problem = Problem(NiceTicks(lo, hi, max_ticks), lo, hi, max_ticks);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << problem;
    }
  }
  // Data lying on ticks exactly (0 .. 4, -0.05 .. 0.15): no extra tick for the rounding.
  for (int max_ticks = 3; max_ticks <= 12; ++max_ticks) {
    for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0.0, 4.0}, {-0.05, 0.15}, {0.3, 0.7}}) {
      EXPECT_EQ(Problem(NiceTicks(lo, hi, max_ticks), lo, hi, max_ticks), "");
    }
  }
}

TEST(NiceTicksTest, BadRangesAreRefused) {
  EXPECT_THROW(NiceTicks(1.0, 0.0, 5), std::invalid_argument);
  EXPECT_THROW(NiceTicks(0.0, std::nan(""), 5), std::invalid_argument);
  // Two ticks cannot enclose data on both sides of zero (nor of any other multiple of every
  // step): three is the least count that always fits.
  EXPECT_THROW(NiceTicks(0.0, 1.0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
