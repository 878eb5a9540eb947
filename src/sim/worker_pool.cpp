#include "formsim/sim/worker_pool.hpp"

#include <sched.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace formsim {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("WorkerPool: threads must be >= 1, got " + std::to_string(threads));
  }
  workers_.reserve(static_cast<size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) workers_.emplace_back(&WorkerPool::WorkerLoop, this);
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  job_posted_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::ParallelFor(int count, const std::function<void(int)>& fn) {
  if (count <= 0) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    count_ = count;
    errors_.assign(static_cast<size_t>(count), nullptr);
    next_call_.store(0);
    busy_workers_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  job_posted_.notify_all();
  RunCalls();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    job_done_.wait(lock, [this] { return busy_workers_ == 0; });
    fn_ = nullptr;
  }
  for (const std::exception_ptr& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

void WorkerPool::RunCalls() {
  for (int k = next_call_.fetch_add(1); k < count_; k = next_call_.fetch_add(1)) {
    try {
      (*fn_)(k);
    } catch (...) {
      errors_[static_cast<size_t>(k)] = std::current_exception();
    }
  }
}

void WorkerPool::WorkerLoop() {
  long seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      job_posted_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    RunCalls();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_workers_ == 0) job_done_.notify_one();
    }
  }
}

int AvailableCpuCount() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int ResolveThreadCount(int requested) { return requested > 0 ? requested : AvailableCpuCount(); }

}  // namespace formsim
