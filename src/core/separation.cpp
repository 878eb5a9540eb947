#include "formsim/core/separation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace formsim {
namespace {

// Every pair, in (first, second) order: the first of the closest pairs found is the smallest, and
// the close pairs come out sorted. N > 0 fixes the team's size at compile time, so that the loops
// unroll and the positions stay in registers; N = 0 takes it from @p count.
template <int N>
ClosestPair AllPairs(int count, const double* north, const double* east, double within2,
                     std::vector<ClosestPair>& close_pairs) {
  const int n = N > 0 ? N : count;
  double best2 = std::numeric_limits<double>::infinity();
  int a = 0, b = 1;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dn = north[j] - north[i];
      const double de = east[j] - east[i];
      const double d2 = dn * dn + de * de;
      if (d2 < best2) {
        best2 = d2;
        a = i;
        b = j;
      }
      if (d2 < within2) close_pairs.push_back({std::sqrt(d2), i, j});
    }
  }
  return {std::sqrt(best2), a, b};
}

}  // namespace

ClosestPair SeparationTracker::Closest(const TeamMatrix& p) {
  std::vector<ClosestPair> none;
  return Sweep(p, 0.0, none);
}

ClosestPair SeparationTracker::Sweep(const TeamMatrix& p, double within_m,
                                     std::vector<ClosestPair>& close_pairs) {
  const int n = static_cast<int>(p.rows());
  if (n < 2) throw std::invalid_argument("the closest pair needs at least two vehicles");
  if (!(within_m >= 0.0)) throw std::invalid_argument("within_m must be >= 0");
  close_pairs.clear();
  const double within2 = within_m * within_m;
  const double* north = p.data();
  const double* east = north + n;
  switch (n) {  // the smallest teams' sizes, unrolled
    case 2: return AllPairs<2>(n, north, east, within2, close_pairs);
    case 3: return AllPairs<3>(n, north, east, within2, close_pairs);
    case 4: return AllPairs<4>(n, north, east, within2, close_pairs);
    default: break;
  }
  if (n <= kAllPairsUpTo) return AllPairs<0>(n, north, east, within2, close_pairs);
  double best2 = std::numeric_limits<double>::infinity();
  int a = 0, b = 1;
  if (static_cast<int>(order_.size()) != n) {
    order_.resize(static_cast<size_t>(n));
    std::iota(order_.begin(), order_.end(), 0);
  }
  // Insertion sort by North: O(N) when the previous order is nearly right.
  for (int i = 1; i < n; ++i) {
    const int v = order_[static_cast<size_t>(i)];
    int j = i - 1;
    while (j >= 0 && north[order_[static_cast<size_t>(j)]] > north[v]) {
      order_[static_cast<size_t>(j + 1)] = order_[static_cast<size_t>(j)];
      --j;
    }
    order_[static_cast<size_t>(j + 1)] = v;
  }
  // The sweep's window: no pair further apart along North can be closer than the best pair so
  // far, nor below within_m. Mostly the closest distance, so the hot path is one comparison.
  // Pairs as far as the window are still looked at, so that a tie with the best pair goes to
  // the smaller pair, as in the all-pairs loop above.
  double window2 = best2;
  for (int i = 0; i < n; ++i) {
    const int vi = order_[static_cast<size_t>(i)];
    for (int j = i + 1; j < n; ++j) {
      const int vj = order_[static_cast<size_t>(j)];
      const double dn = north[vj] - north[vi];
      if (dn * dn > window2) break;  // every later vehicle is further North still
      const double de = east[vj] - east[vi];
      const double d2 = dn * dn + de * de;
      if (d2 > window2) continue;
      const int lo = std::min(vi, vj), hi = std::max(vi, vj);
      if (d2 < best2 || (d2 == best2 && (lo < a || (lo == a && hi < b)))) {
        best2 = d2;
        a = lo;
        b = hi;
        window2 = std::max(best2, within2);
      }
      if (d2 < within2) close_pairs.push_back({std::sqrt(d2), lo, hi});
    }
  }
  std::sort(close_pairs.begin(), close_pairs.end(), [](const ClosestPair& x, const ClosestPair& y) {
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  });
  return {std::sqrt(best2), a, b};
}

}  // namespace formsim
