#include "formsim/core/contact_intervals.hpp"

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>

#include "formsim/core/separation.hpp"

namespace formsim {
namespace {

// Every pair below within_m by testing all pairs, sorted by (first, second).
std::vector<ClosestPair> AllPairsBelow(const TeamMatrix& p, double within_m) {
  std::vector<ClosestPair> out;
  for (int i = 0; i < p.rows(); ++i)
    for (int j = i + 1; j < p.rows(); ++j) {
      const double d = (p.row(i) - p.row(j)).norm();
      if (d < within_m) out.push_back({d, i, j});
    }
  return out;
}

// Intervals built the obvious way: per pair, runs of consecutive instants in contact.
std::vector<ContactInterval> NaiveIntervals(
    const std::vector<double>& times, const std::vector<std::vector<ClosestPair>>& per_instant) {
  std::map<std::pair<int, int>, std::vector<std::pair<size_t, double>>> seen;  // instant, distance
  for (size_t k = 0; k < times.size(); ++k)
    for (const ClosestPair& c : per_instant[k]) seen[{c.first, c.second}].push_back({k, c.distance_m});
  std::vector<ContactInterval> out;
  for (const auto& [pair, hits] : seen) {
    for (size_t h = 0; h < hits.size();) {
      ContactInterval c{pair.first, pair.second, times[hits[h].first], 0.0, hits[h].second,
                        times[hits[h].first]};
      size_t e = h;
      while (e + 1 < hits.size() && hits[e + 1].first == hits[e].first + 1) ++e;
      for (size_t q = h; q <= e; ++q) {
        if (hits[q].second < c.min_separation_m) {
          c.min_separation_m = hits[q].second;
          c.min_separation_time_s = times[hits[q].first];
        }
      }
      c.end_s = times[hits[e].first];
      out.push_back(c);
      h = e + 1;
    }
  }
  std::sort(out.begin(), out.end(), [](const ContactInterval& a, const ContactInterval& b) {
    return std::tie(a.start_s, a.first, a.second) < std::tie(b.start_s, b.first, b.second);
  });
  return out;
}

// Two vehicles on straight lines at constant velocities, r(t) = r0 + w t (B minus A), sampled at
// t_k = k dt: the pair is below the span s while |r0 + w t|^2 < s^2, i.e. for t between the roots
// t1,2 = t* -+ sqrt(s^2 - d_min^2) / |w| around the closest approach t* = -r0.w / |w|^2, where
// d_min = |r0 + w t*|. The interval must start at the first sample after t1 and end at the last
// before t2, and its minimum is the smaller of the two samples around t*. A third vehicle stays
// far away. The cases are chosen so that no root lies within 1e-6 s of a sample (checked).
TEST(ContactIntervalsTest, TwoVehiclesCrossingAtConstantVelocity) {
  struct Case {
    Vector2d a0, va, b0, vb;
  };
  const double span_m = 0.66;  // report-quad: 2 (0.23 + 0.10)
  const double dt = 0.01;
  const std::vector<Case> cases = {
      {{-5.0, 0.0}, {1.0, 0.0}, {5.0, 0.1}, {-1.0, 0.0}},        // head on, 0.1 m apart at 5 s
      {{0.0, 0.0}, {0.0, 0.0}, {-3.0, 0.5}, {0.37, 0.013}},      // one at rest, grazing
      {{2.0, -1.0}, {-0.05, 0.11}, {1.0, 2.0}, {0.07, -0.13}},   // slow diagonal pass
      {{10.0, 10.0}, {-0.2, -0.3}, {10.3, 7.0}, {-0.2, 0.25}},  // B north of A throughout
  };
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const Vector2d r0 = c.b0 - c.a0, w = c.vb - c.va;
    const double t_star = -r0.dot(w) / w.squaredNorm();
    const double d_min = (r0 + w * t_star).norm();
    ASSERT_LT(d_min, span_m) << "case " << ci;
    const double half = std::sqrt(span_m * span_m - d_min * d_min) / w.norm();
    const double t1 = t_star - half, t2 = t_star + half;
    ASSERT_GT(t1, 0.0);
    for (double root : {t1, t2}) {
      ASSERT_GT(std::abs(root / dt - std::round(root / dt)), 1e-4) << "case " << ci << ": a root on a sample";
    }
    const long k1 = static_cast<long>(std::floor(t1 / dt)) + 1;  // first sample after t1
    const long k2 = static_cast<long>(std::ceil(t2 / dt)) - 1;   // last sample before t2
    auto distance = [&](long k) { return (r0 + w * (static_cast<double>(k) * dt)).norm(); };
    const long k_lo = static_cast<long>(std::floor(t_star / dt));
    const long k_min = distance(k_lo) <= distance(k_lo + 1) ? k_lo : k_lo + 1;

    SeparationTracker sweep;
    ContactIntervalTracker tracker;
    std::vector<ClosestPair> close;
    const long k_end = static_cast<long>(std::ceil(t2 / dt)) + 100;
    for (long k = 0; k <= k_end; ++k) {
      const double t = static_cast<double>(k) * dt;
      TeamMatrix p(3, 2);
      // Vehicle order: the crossing pair is vehicles 1 and 3 (indices 0 and 2), 2 is far away.
      p.row(0) = (c.a0 + c.va * t).transpose();
      p.row(1) << -100.0, -100.0;
      p.row(2) = (c.b0 + c.vb * t).transpose();
      sweep.Sweep(p, span_m, close);
      tracker.Observe(t, close);
    }
    const std::vector<ContactInterval> got = tracker.intervals();
    ASSERT_EQ(got.size(), 1u) << "case " << ci;
    EXPECT_EQ(got[0].first, 0);
    EXPECT_EQ(got[0].second, 2);
    // The times are the samples themselves (k dt, computed the same way): exact.
    EXPECT_EQ(got[0].start_s, static_cast<double>(k1) * dt) << "case " << ci << ", t1 = " << t1;
    EXPECT_EQ(got[0].end_s, static_cast<double>(k2) * dt) << "case " << ci << ", t2 = " << t2;
    // Positions are summed from two straight lines: rounding of a few 1e-16 m.
    EXPECT_NEAR(got[0].min_separation_m, distance(k_min), 1e-12) << "case " << ci;
    EXPECT_EQ(got[0].min_separation_time_s, static_cast<double>(k_min) * dt) << "case " << ci;
    EXPECT_GE(got[0].min_separation_m, d_min - 1e-12);
  }
}

// Random teams that wander: at every instant the sweep finds exactly the pairs below the span
// that testing all pairs finds (same distances to the bit), and the intervals equal those built
// pair by pair from the brute-force sets.
TEST(ContactIntervalsTest, SweepFindsThePairsBruteForceFindsOnRandomTeams) {
  std::mt19937_64 rng(11);
  size_t intervals_seen = 0;
  for (int n : {2, 3, 12, 150}) {
    for (double span_m : {0.3, 0.66, 4.0}) {
      const double box_m = std::sqrt(static_cast<double>(n)) * 2.0;
      std::uniform_real_distribution<double> u(-box_m, box_m);
      std::normal_distribution<double> step(0.0, 0.15);
      TeamMatrix p(n, 2);
      for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng);
      SeparationTracker sweep;
      ContactIntervalTracker tracker;
      std::vector<ClosestPair> close;
      std::vector<double> times;
      std::vector<std::vector<ClosestPair>> brute;
      for (int k = 0; k < 200; ++k) {
        const double t = 0.1 * k;
        const ClosestPair closest = sweep.Sweep(p, span_m, close);
        const std::vector<ClosestPair> slow = AllPairsBelow(p, span_m);
        ASSERT_EQ(close.size(), slow.size()) << "n " << n << ", span " << span_m << ", k " << k;
        for (size_t q = 0; q < slow.size(); ++q) {
          ASSERT_EQ(close[q].first, slow[q].first);
          ASSERT_EQ(close[q].second, slow[q].second);
          ASSERT_DOUBLE_EQ(close[q].distance_m, slow[q].distance_m);
        }
        if (!slow.empty()) {
          double best = slow.front().distance_m;
          for (const ClosestPair& c : slow) best = std::min(best, c.distance_m);
          ASSERT_DOUBLE_EQ(closest.distance_m, best);
        }
        tracker.Observe(t, close);
        times.push_back(t);
        brute.push_back(slow);
        for (int i = 0; i < n; ++i) p.row(i) += Eigen::RowVector2d(step(rng), step(rng));
      }
      const std::vector<ContactInterval> got = tracker.intervals();
      const std::vector<ContactInterval> want = NaiveIntervals(times, brute);
      ASSERT_EQ(got.size(), want.size()) << "n " << n << ", span " << span_m;
      intervals_seen += want.size();
      EXPECT_EQ(tracker.count(), want.size());
      for (size_t q = 0; q < want.size(); ++q) {
        EXPECT_EQ(got[q].first, want[q].first);
        EXPECT_EQ(got[q].second, want[q].second);
        EXPECT_EQ(got[q].start_s, want[q].start_s);
        EXPECT_EQ(got[q].end_s, want[q].end_s);
        EXPECT_EQ(got[q].min_separation_m, want[q].min_separation_m);
        EXPECT_EQ(got[q].min_separation_time_s, want[q].min_separation_time_s);
      }
    }
  }
  EXPECT_GT(intervals_seen, 100u);  // the teams are dense enough for the check to mean something
}

TEST(ContactIntervalsTest, AnIntervalOpenAtTheEndEndsAtTheLastInstant) {
  ContactIntervalTracker tracker;
  tracker.Observe(0.0, {});
  tracker.Observe(0.5, {{0.2, 0, 1}});
  tracker.Observe(1.0, {{0.1, 0, 1}, {0.3, 1, 2}});
  tracker.Observe(1.5, {{0.4, 1, 2}});
  tracker.Observe(2.0, {{0.05, 0, 1}, {0.2, 1, 2}});
  const std::vector<ContactInterval> got = tracker.intervals();
  ASSERT_EQ(got.size(), 3u);
  // 1-2: from 0.5 to 1.0 (not in contact at 1.5), closest 0.1 at 1.0.
  EXPECT_EQ(std::tie(got[0].first, got[0].second), std::make_tuple(0, 1));
  EXPECT_EQ(got[0].start_s, 0.5);
  EXPECT_EQ(got[0].end_s, 1.0);
  EXPECT_EQ(got[0].min_separation_m, 0.1);
  EXPECT_EQ(got[0].min_separation_time_s, 1.0);
  // 2-3: from 1.0, still open at the last instant 2.0; closest 0.2 at 2.0.
  EXPECT_EQ(std::tie(got[1].first, got[1].second), std::make_tuple(1, 2));
  EXPECT_EQ(got[1].start_s, 1.0);
  EXPECT_EQ(got[1].end_s, 2.0);
  EXPECT_EQ(got[1].min_separation_m, 0.2);
  // 1-2 again: a single instant, the last one.
  EXPECT_EQ(std::tie(got[2].first, got[2].second), std::make_tuple(0, 1));
  EXPECT_EQ(got[2].start_s, 2.0);
  EXPECT_EQ(got[2].end_s, 2.0);
  EXPECT_EQ(got[2].min_separation_m, 0.05);
}

TEST(ContactIntervalsTest, RefusesUnsortedPairsAndTimeGoingBack) {
  ContactIntervalTracker tracker;
  EXPECT_THROW(tracker.Observe(0.0, {{0.1, 1, 2}, {0.1, 0, 1}}), std::invalid_argument);
  EXPECT_THROW(tracker.Observe(0.0, {{0.1, 2, 1}}), std::invalid_argument);
  EXPECT_THROW(tracker.Observe(0.0, {{0.1, 0, 1}, {0.1, 0, 1}}), std::invalid_argument);
  tracker.Observe(1.0, {});
  EXPECT_THROW(tracker.Observe(1.0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
