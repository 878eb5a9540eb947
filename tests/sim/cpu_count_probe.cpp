// Prints the CPU counts this process sees: AvailableCpuCount(), the default thread count
// (ResolveThreadCount(0)) and the threads of a WorkerPool made with it. worker_pool_test runs it
// under `taskset`, which sets the affinity mask before the program starts.
#include <cstdio>

#include "formsim/sim/worker_pool.hpp"

int main() {
  const formsim::WorkerPool pool(formsim::ResolveThreadCount(0));
  std::printf("%d %d %d\n", formsim::AvailableCpuCount(), formsim::ResolveThreadCount(0),
              pool.thread_count());
  return 0;
}
