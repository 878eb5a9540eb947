// Two runs of the same scenario on the dynamic plant give identical bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "formsim/app/plant_factory.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/sim/simulation.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

// Everything a timeseries row would hold from the plant and the team, every step.
class Tape final : public StepObserver {
 public:
  void OnStep(const StepView& v) override {
    const TeamMatrix& p = v.plant.positions_ne_m();
    values.insert(values.end(), p.data(), p.data() + p.size());
    const TeamMatrix& b = v.team.bias_estimates_ne_mps();
    values.insert(values.end(), b.data(), b.data() + b.size());
    v.plant.AppendExtraColumns(values);
  }
  std::vector<double> values;
};

std::vector<double> RecordRun(const std::string& inner_loop) {
  Scenario s = ReportScenario();
  s.duration_s = 80.0;  // past take-off and engagement
  s.dynamic.inner_loop = inner_loop;
  s.dynamic.vehicle_collisions = true;
  Simulation sim(s, MakeDynamicPlant(s, testing::ModelsDir()));
  Tape tape;
  sim.AddObserver(&tape);
  EXPECT_EQ(sim.Run().status, RunStatus::kCompleted);
  return tape.values;
}

class DeterminismTest : public testing::MujocoTest {};

TEST_F(DeterminismTest, IdenticalRunsGiveIdenticalBytes) {
  for (const char* inner_loop : {"report", "tuned"}) {
    const std::vector<double> first = RecordRun(inner_loop);
    const std::vector<double> second = RecordRun(inner_loop);
    ASSERT_EQ(first.size(), second.size());
    ASSERT_FALSE(first.empty());
    EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)), 0)
        << inner_loop;
  }
}

}  // namespace
}  // namespace formsim
