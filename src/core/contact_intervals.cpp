#include "formsim/core/contact_intervals.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace formsim {
namespace {

bool PairLess(int a1, int a2, int b1, int b2) { return a1 != b1 ? a1 < b1 : a2 < b2; }

}  // namespace

void ContactIntervalTracker::Observe(double t_s, const std::vector<ClosestPair>& pairs) {
  if (observed_ && !(t_s > last_t_s_)) {
    throw std::invalid_argument("contact instants must increase");
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!(pairs[k].first < pairs[k].second) ||
        (k > 0 && !PairLess(pairs[k - 1].first, pairs[k - 1].second, pairs[k].first,
                            pairs[k].second))) {
      throw std::invalid_argument("pairs in contact must be sorted, distinct, first < second");
    }
  }
  observed_ = true;
  last_t_s_ = t_s;
  if (pairs.empty() && open_.empty()) return;  // nothing open, nothing new: most instants
  // Merge the open intervals (sorted by pair) with the pairs in contact now (sorted by pair):
  // a pair in both goes on, an open interval whose pair is not in contact now is closed (its end
  // stays the previous instant), a new pair opens an interval.
  next_open_.clear();
  size_t i = 0, k = 0;
  while (i < open_.size() || k < pairs.size()) {
    const bool take_open =
        k == pairs.size() ||
        (i < open_.size() &&
         !PairLess(pairs[k].first, pairs[k].second, open_[i].first, open_[i].second));
    if (take_open && k < pairs.size() && open_[i].first == pairs[k].first &&
        open_[i].second == pairs[k].second) {
      ContactInterval c = open_[i++];
      const ClosestPair& p = pairs[k++];
      c.end_s = t_s;
      if (p.distance_m < c.min_separation_m) {
        c.min_separation_m = p.distance_m;
        c.min_separation_time_s = t_s;
      }
      next_open_.push_back(c);
    } else if (take_open) {
      closed_.push_back(open_[i++]);
    } else {
      const ClosestPair& p = pairs[k++];
      next_open_.push_back({p.first, p.second, t_s, t_s, p.distance_m, t_s});
    }
  }
  open_.swap(next_open_);
}

std::vector<ContactInterval> ContactIntervalTracker::intervals() const {
  std::vector<ContactInterval> all = closed_;
  all.insert(all.end(), open_.begin(), open_.end());
  std::sort(all.begin(), all.end(), [](const ContactInterval& a, const ContactInterval& b) {
    return std::tie(a.start_s, a.first, a.second) < std::tie(b.start_s, b.first, b.second);
  });
  return all;
}

}  // namespace formsim
