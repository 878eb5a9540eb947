#pragma once
/// @file
/// Closest pair of vehicles in the horizontal plane, and every pair closer than a distance.

#include <vector>

#include "formsim/core/types.hpp"

namespace formsim {

/// A pair of vehicles and their horizontal centre distance at one instant (the closest pair of a
/// team, or one of the pairs closer than a threshold).
struct ClosestPair {
  double distance_m = 0.0;
  int first = 0;   ///< 0-based, first < second
  int second = 0;
};

/// Finds the closest pair by sort-and-sweep along North. The order of the previous call is kept and
/// repaired by insertion sort, which is linear when vehicles move little between calls, so a step
/// costs O(N) for a team that keeps its shape instead of O(N^2) for all pairs. Teams of at most
/// kAllPairsUpTo vehicles take every pair instead, which is cheaper there. Of pairs at the same
/// smallest distance, the one with the smallest (first, second) is the closest pair.
class SeparationTracker {
 public:
  /// Team sizes up to this one look at every pair.
  static constexpr int kAllPairsUpTo = 8;

  /// @pre positions has at least 2 rows.
  ClosestPair Closest(const TeamMatrix& positions_ne_m);

  /// The closest pair, and in the same sweep every pair whose distance is below @p within_m
  /// (strictly), written to @p close_pairs sorted by (first, second). The sweep's window along
  /// North is max(closest distance so far, within_m): a pair below within_m is never further
  /// apart along North than within_m, so none is missed, and with a window no wider than the
  /// closest pair's distance the cost stays that of Closest() (O(N + pairs found) per call for a
  /// team that keeps its shape).
  /// @pre positions has at least 2 rows; within_m >= 0.
  ClosestPair Sweep(const TeamMatrix& positions_ne_m, double within_m,
                    std::vector<ClosestPair>& close_pairs);

 private:
  std::vector<int> order_;
};

}  // namespace formsim
