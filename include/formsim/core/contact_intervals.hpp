#pragma once
/// @file
/// Intervals of time in which pairs of vehicles are in contact (closer than a distance, or
/// touching in a physics engine), built from one observation per instant.

#include <vector>

#include "formsim/core/separation.hpp"

namespace formsim {

/// One interval in which a pair was in contact, at the resolution of the instants observed.
struct ContactInterval {
  int first = 0;   ///< 0-based, first < second
  int second = 0;
  double start_s = 0.0;  ///< first instant observed in contact
  double end_s = 0.0;    ///< last instant observed in contact (the last instant of all, if open)
  double min_separation_m = 0.0;       ///< smallest centre distance observed in the interval
  double min_separation_time_s = 0.0;  ///< the first instant it was observed
};

/// Turns "these pairs are in contact at t" into intervals. An interval of a pair starts at the
/// first instant the pair is in contact and ends at the last instant before one at which it is
/// not; a pair observed in contact at the last instant has an open interval, which ends there.
/// A pair in contact at a single instant has start_s == end_s. Nothing in between instants is
/// seen, so the resolution is the spacing of the calls (every outer step of a run).
///
/// Cost per call: O(open intervals + pairs given).
class ContactIntervalTracker {
 public:
  /// The pairs in contact at @p t_s, sorted by (first, second), each with first < second and its
  /// centre distance now. @pre t_s is later than the previous call's.
  /// @throws std::invalid_argument if the pairs are not sorted and distinct or t_s goes back.
  void Observe(double t_s, const std::vector<ClosestPair>& pairs_in_contact);

  /// Every interval so far, sorted by start, then pair; open ones end at the last instant.
  std::vector<ContactInterval> intervals() const;
  /// Number of intervals so far (closed and open).
  size_t count() const { return closed_.size() + open_.size(); }

 private:
  std::vector<ContactInterval> closed_;
  std::vector<ContactInterval> open_;  ///< sorted by (first, second)
  std::vector<ContactInterval> next_open_;
  bool observed_ = false;
  double last_t_s_ = 0.0;
};

}  // namespace formsim
