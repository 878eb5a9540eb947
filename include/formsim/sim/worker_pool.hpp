#pragma once
/// @file
/// A fixed set of threads for independent pieces of work, such as the shards of a large team on
/// the dynamic plant (DynamicPlant). Standard library only.

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace formsim {

/// Runs the calls fn(0) .. fn(count - 1) of ParallelFor on `threads` threads: the caller and
/// threads - 1 workers started once, in the constructor, and joined in the destructor.
///
/// Which thread runs which call varies from run to run, so the calls must be independent (each
/// touches only its own data and reads what none of them writes); then the results do not depend
/// on the thread count. ParallelFor returns after every call has returned, and everything the
/// calls wrote is then visible to the caller.
class WorkerPool {
 public:
  /// @param threads threads that run calls, the caller of ParallelFor included; 1 runs every call
  ///        on the caller and starts no thread.
  /// @throws std::invalid_argument if threads < 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int thread_count() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs fn(k) for every k in [0, count), each once, and waits for all of them. If calls throw,
  /// all calls still run, and the exception of the lowest k is rethrown. Not reentrant: one
  /// ParallelFor at a time, and fn must not call ParallelFor.
  void ParallelFor(int count, const std::function<void(int)>& fn);

 private:
  void WorkerLoop();
  /// Takes the next unclaimed k of the present job until none is left.
  void RunCalls();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable job_posted_;
  std::condition_variable job_done_;
  // The present job. Written by ParallelFor under mutex_ before generation_ changes; workers read
  // them after seeing the new generation_ under mutex_, and ParallelFor changes them only after
  // every worker has reported back (busy_workers_ == 0, under mutex_).
  const std::function<void(int)>* fn_ = nullptr;
  int count_ = 0;
  std::vector<std::exception_ptr> errors_;  ///< errors_[k]: call k's exception (one writer each)
  std::atomic<int> next_call_{0};
  long generation_ = 0;   ///< counts jobs; guarded by mutex_
  int busy_workers_ = 0;  ///< workers not yet done with the present job; guarded by mutex_
  bool stopping_ = false;  ///< guarded by mutex_
};

/// The CPUs this process may run on: the count of its affinity mask (sched_getaffinity, which
/// Slurm, `taskset` and cpusets restrict), or std::thread::hardware_concurrency() where the mask
/// cannot be read; at least 1. Every default thread count of the program comes from it.
int AvailableCpuCount();

/// Threads for a pool: @p requested if > 0, else AvailableCpuCount().
int ResolveThreadCount(int requested);

}  // namespace formsim
