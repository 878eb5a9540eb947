// A run's steps allocate nothing once under way. Every heap
// allocation of the thread that steps the run is counted at malloc, where both operator new (libstdc++) and
// Eigen's dynamic matrices (std::malloc) end up:
// - in a normal build, by interposing malloc/calloc/realloc, forwarding to glibc's own;
// - under AddressSanitizer (scripts/ci-extra.sh), whose allocator replaces glibc's, with the
//   sanitizer's allocation hook instead (interposing malloc there would bypass ASan's allocator).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <pthread.h>

#include <gtest/gtest.h>

#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/plants/lagged_plant.hpp"
#include "formsim/sim/run_statistics.hpp"
#include "formsim/sim/simulation.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FORMSIM_COUNT_WITH_SANITIZER_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FORMSIM_COUNT_WITH_SANITIZER_HOOK 1
#endif
#endif

namespace {
// Only the stepping thread's allocations count: the steps are what must not allocate, and the
// timeseries writer's thread may still be starting (its thread-local storage, say) when they do.
std::atomic<long> g_allocations{0};
std::atomic<pthread_t> g_counted_thread{};
void Count() {
  if (pthread_equal(pthread_self(), g_counted_thread.load(std::memory_order_relaxed))) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

#if defined(FORMSIM_COUNT_WITH_SANITIZER_HOOK)
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));
namespace {
void CountMalloc(const volatile void*, std::size_t) { Count(); }
void IgnoreFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(CountMalloc, IgnoreFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
}
#endif

namespace formsim {
namespace {

namespace fs = std::filesystem;

/// Counts the allocations between the observer's call at step 1 and OnFinish: the steps after
/// the first, with everything the loop, the plant, the team and the other observers do.
class AllocationProbe final : public StepObserver {
 public:
  void OnStep(const StepView& view) override {
    if (view.step == 1) start_ = g_allocations.load();
  }
  void OnFinish(const StepView&, const RunOutcome&) override { end_ = g_allocations.load(); }
  long allocations() const { return end_ - start_; }

 private:
  long start_ = 0;
  long end_ = 0;
};

// The report scenario for duration_s on the named plant, with the observers of `formsim run`
// (run statistics with the report airframe's span, timeseries.csv).
long CountRun(const std::string& plant_name, double duration_s, double noise_std_m) {
  g_counted_thread.store(pthread_self());  // the test's thread steps the run
  Scenario s = ReportScenario();
  s.duration_s = duration_s;
  s.measurement.noise_std_m = noise_std_m;
  std::unique_ptr<Plant> plant;
  if (plant_name == "lagged") {
    plant = std::make_unique<LaggedPlant>(s.initial_positions_ne_m(), s.lagged);
  } else {
    plant = std::make_unique<KinematicPlant>(s.initial_positions_ne_m());
  }
  Simulation sim(s, std::move(plant));
  RunStatistics statistics(0.66);
  const fs::path dir = fs::temp_directory_path() / ("formsim_step_allocations_" + plant_name);
  fs::create_directories(dir);
  TimeseriesRecorder timeseries((dir / "timeseries.csv").string(), s, sim.plant());
  AllocationProbe probe;
  sim.AddObserver(&statistics);
  sim.AddObserver(&timeseries);
  sim.AddObserver(&probe);
  EXPECT_EQ(sim.Run().status, RunStatus::kCompleted);
  timeseries.Commit();
  fs::remove_all(dir);
  return probe.allocations();
}

// Property: the allocations made while stepping do not grow with the number of steps. The only
// ones left are events (an airframe contact opening an interval: at 17.6 s in the report scenario
// on the kinematic plant, at 53 s on the lagged one; the first rows growing the CSV row buffer),
// which both runs contain; a per-step allocation anywhere would add 30,000 to the longer run.
TEST(StepAllocationsTest, StepsAllocateNothingOnceUnderWay) {
  for (const std::string plant : {"kinematic", "lagged"}) {
    for (const double noise_std_m : {0.0, 0.01}) {
      SCOPED_TRACE(plant + ", noise " + std::to_string(noise_std_m));
      const long short_run = CountRun(plant, 100.0, noise_std_m);
      const long long_run = CountRun(plant, 400.0, noise_std_m);
      EXPECT_EQ(long_run, short_run);
      EXPECT_LE(short_run, 10);  // a handful of events, not one a step
      EXPECT_GE(g_allocations.load(), 1);  // the counter counts (the runs above allocate)
    }
  }
}

}  // namespace
}  // namespace formsim
