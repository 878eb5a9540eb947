#include "formsim/core/axis_ticks.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace formsim {
namespace {

// Mantissas of the nice steps, in tenths (2.5 is the one that is not a whole number).
constexpr std::array<int, 4> kMantissaTenths = {10, 20, 25, 50};

// m/10 * 10^k, rounded once: dividing by an exact power of ten keeps steps like 0.05 at the
// double nearest to 0.05, as the literal would be.
double StepOf(int tenths, int k) {
  const int e = k - 1;
  return e >= 0 ? tenths * std::pow(10.0, e) : tenths / std::pow(10.0, -e);
}

// Fractions of a step by which the data may pass a tick without needing another one: the
// rounding of lo / step for data that lie on a tick.
constexpr double kSlack = 1e-9;

}  // namespace

double AxisTicks::at(int i) const {
  // first is an integer multiple of step: build every tick from its index, so that no rounding
  // accumulates along the axis.
  return (std::round(first / step) + i) * step;
}

std::string AxisTicks::Label(int i) const {
  char buf[64];
  const double v = at(i);
  // No "-0" for a tick at zero.
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v == 0.0 ? 0.0 : v);
  return buf;
}

AxisTicks NiceTicks(double lo, double hi, int max_ticks) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    throw std::invalid_argument("NiceTicks: needs a finite range with lo <= hi");
  }
  if (max_ticks < 3) throw std::invalid_argument("NiceTicks: max_ticks must be >= 3");
  if (hi == lo) {
    const double half = lo == 0.0 ? 0.5 : 0.05 * std::abs(lo);
    lo -= half;
    hi += half;
  }
  // The smallest step that could fit: the span in max_ticks - 1 intervals. Start one decade
  // below it and take the first nice step whose enclosing ticks number at most max_ticks.
  const double raw = (hi - lo) / (max_ticks - 1);
  int k = static_cast<int>(std::floor(std::log10(raw))) - 1;
  for (;; ++k) {
    for (const int tenths : kMantissaTenths) {
      const double step = StepOf(tenths, k);
      const double i0 = std::floor(lo / step + kSlack);
      const double i1 = std::ceil(hi / step - kSlack);
      const double count = i1 - i0 + 1.0;
      if (count <= max_ticks) {
        AxisTicks t;
        t.step = step;
        t.first = i0 * step;
        t.count = static_cast<int>(count < 2.0 ? 2.0 : count);
        // Digits after the point: -k + 1 for 2.5 x 10^k, -k for the others (never below 0).
        const int digits = (tenths == 25 ? 1 : 0) - k;
        t.decimals = digits > 0 ? digits : 0;
        return t;
      }
    }
  }
}

}  // namespace formsim
