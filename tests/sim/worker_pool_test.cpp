// WorkerPool: every call runs once, on any thread count, and exceptions come back to the caller.
#include "formsim/sim/worker_pool.hpp"

#include <sched.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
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

/// The CPUs of this process's affinity mask, in order.
std::vector<int> OwnCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  return cpus;
}

/// What tests/sim/cpu_count_probe prints when `taskset -c @p cpu_list` starts it.
std::string ProbeUnderTaskset(const std::string& cpu_list) {
  const std::string command = "taskset -c " + cpu_list + " " FORMSIM_CPU_COUNT_PROBE;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) return "(popen failed)";
  std::array<char, 128> buffer{};
  std::string out;
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe.get()) != nullptr) out += buffer.data();
  return out;
}

// The affinity mask, not the machine, sets the default thread count: `taskset -c C` (as Slurm's
// cpusets do) leaves one CPU, so the count, the default and a default pool are all 1.
TEST(AvailableCpuCountTest, FollowsTheAffinityMaskThatTasksetSets) {
  const std::vector<int> cpus = OwnCpus();
  ASSERT_FALSE(cpus.empty());
  EXPECT_EQ(ProbeUnderTaskset(std::to_string(cpus[0])), "1 1 1\n");
  if (cpus.size() >= 2) {
    EXPECT_EQ(ProbeUnderTaskset(std::to_string(cpus[0]) + "," + std::to_string(cpus[1])), "2 2 2\n");
  } else {
    std::printf("this process may use one CPU only: the two-CPU mask is not tried\n");
  }
  EXPECT_EQ(AvailableCpuCount(), static_cast<int>(cpus.size()));
  EXPECT_EQ(ResolveThreadCount(0), static_cast<int>(cpus.size()));
}

}  // namespace
}  // namespace formsim
