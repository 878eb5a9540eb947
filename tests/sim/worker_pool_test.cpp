// WorkerPool: every call runs once, on any thread count, and exceptions come back to the caller.
#include "formsim/sim/worker_pool.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim {
namespace {

TEST(WorkerPoolTest, EveryCallRunsOnceOnEveryThreadCount) {
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.thread_count(), threads);
    for (int count : {0, 1, 2, 7, 1000}) {
      std::vector<int> runs(static_cast<size_t>(count), 0);  // one writer per element
      pool.ParallelFor(count, [&](int k) { ++runs[static_cast<size_t>(k)]; });
      EXPECT_EQ(std::accumulate(runs.begin(), runs.end(), 0), count);
      for (int k = 0; k < count; ++k) ASSERT_EQ(runs[static_cast<size_t>(k)], 1) << "call " << k;
    }
  }
}

TEST(WorkerPoolTest, RethrowsTheLowestCallsExceptionAfterAllRan) {
  WorkerPool pool(2);
  std::vector<int> runs(50, 0);
  try {
    pool.ParallelFor(50, [&](int k) {
      ++runs[static_cast<size_t>(k)];
      if (k == 17 || k == 31) throw std::runtime_error("call " + std::to_string(k));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "call 17");
  }
  EXPECT_EQ(std::accumulate(runs.begin(), runs.end(), 0), 50);
  pool.ParallelFor(3, [](int) {});  // still usable
}

TEST(WorkerPoolTest, RejectsNoThreadsAndResolvesTheDefault) {
  EXPECT_THROW(WorkerPool(0), std::invalid_argument);
  EXPECT_EQ(ResolveThreadCount(3), 3);
  EXPECT_GE(ResolveThreadCount(0), 1);
}

}  // namespace
}  // namespace formsim
