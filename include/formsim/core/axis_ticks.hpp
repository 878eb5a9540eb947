#pragma once
/// @file
/// Axis ticks at "nice numbers": evenly spaced, the step 1, 2, 2.5 or 5 times a power of ten, the
/// first and last tick multiples of the step that enclose the data (the rule of Heckbert's "Nice
/// numbers for graph labels", Graphics Gems, 1990, with the step chosen as matplotlib's
/// MaxNLocator chooses it: the finest nice step whose ticks, enclosing the data, are at most a
/// given count).

#include <string>

namespace formsim {

/// Ticks first, first + step, ..., first + (count - 1) * step.
struct AxisTicks {
  double first = 0.0;  ///< the lowest tick, an integer multiple of step
  double step = 1.0;   ///< 1, 2, 2.5 or 5 times 10^k
  int count = 2;       ///< ticks, >= 2
  /// Digits after the decimal point that write every tick exactly, and no fewer (0 for a step
  /// of 1 or more, 1 for 0.1, 0.2, 0.5 and 2.5, 2 for 0.25, ...).
  int decimals = 0;

  double last() const { return first + (count - 1) * step; }
  /// Tick @p i (0 .. count - 1), as an integer multiple of the step.
  double at(int i) const;
  /// Tick @p i as text with @p decimals digits after the point ("-0.05", "2.5", "400").
  std::string Label(int i) const;
};

/// The finest nice ticks, at most @p max_ticks of them, whose first and last enclose
/// [@p lo, @p hi]. A range of zero width is widened to lo +- 5% of |lo| (lo +- 0.5 at 0).
/// Three ticks always fit (at a step as wide as the data, the data span at most two intervals);
/// two do not (data on both sides of zero need -step, 0 and step).
/// @throws std::invalid_argument for a non-finite or reversed range, or max_ticks < 3.
AxisTicks NiceTicks(double lo, double hi, int max_ticks);

}  // namespace formsim
