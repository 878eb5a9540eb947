// The safety stage's model of the dynamic plant's lag (docs/safety.md): the
// barrier acts on the lead points q = p + tau v, with tau = SafetyLagTimeConstant(). For a linear
// velocity response, the area between a velocity step and the response, divided by the step, is
// the response's mean delay, and it is the tau for which q moves exactly as much as the command
// integrates to. Measured here on the real MuJoCo cascade (velocity loop, attitude loop, motors).
#include <gtest/gtest.h>

#include <cmath>

#include "formsim/app/plant_factory.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class SafetyLagTest : public testing::MujocoTest {};

// The area between a 0.5 m/s step of the set-point and the vehicle's North velocity, over 8 tau
// (the residual step is e^-8 of it), divided by the step: the lag the lead point must use.
double MeasuredLagS(const std::string& preset, double* stop_distance_m) {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), "report-quad");
  c.inner_loop = InnerLoopPreset(preset);
  c.initial_altitude_m = 4.0;
  DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
  const double tau = c.inner_loop.velocity_time_constant_s;
  const double dt = 0.01;
  const double step_mps = 0.5;
  TeamMatrix v_ref = TeamMatrix::Zero(1, 2);
  v_ref(0, 0) = step_mps;
  double area = 0.0;
  const long steps = std::lround(8.0 * tau / dt);
  for (long k = 0; k < steps; ++k) {
    const double before = plant.velocities_ne_mps()(0, 0);
    EXPECT_FALSE(plant.Step(v_ref, dt).has_value());
    const double after = plant.velocities_ne_mps()(0, 0);
    area += dt * (step_mps - 0.5 * (before + after));  // trapezoid
  }
  // Then the command drops to zero: how far the vehicle goes on.
  const double start_north_m = plant.positions_ne_m()(0, 0);
  const double v0 = plant.velocities_ne_mps()(0, 0);
  v_ref.setZero();
  for (long k = 0; k < steps; ++k) EXPECT_FALSE(plant.Step(v_ref, dt).has_value());
  *stop_distance_m = (plant.positions_ne_m()(0, 0) - start_north_m) / v0;
  return area / step_mps;
}

TEST_F(SafetyLagTest, TheLeadPointsLagIsThePlantsMeanVelocityDelay) {
  Scenario s;
  for (const std::string& preset : InnerLoopPresetNames()) {
    s.dynamic.inner_loop = preset;
    double stop_s = 0.0;
    const double measured = MeasuredLagS(preset, &stop_s);
    const double modelled = SafetyLagTimeConstant(s, "dynamic");
    std::printf("%s: mean delay %.4f s, stopping distance / speed %.4f s, modelled %.4f s\n",
                preset.c_str(), measured, stop_s, modelled);
    // Observed: report 10.133 s (1.3% above its 10 s: the 0.01 s control period and the attitude
    // loop), tuned 1.0017 s (0.2%); the stopping distance over speed agrees to 1e-3 s. 2% keeps
    // the lead-point model honest; its residual (<= 0.14 s x speed) is far inside the lag margin.
    EXPECT_NEAR(measured, modelled, 0.02 * modelled) << preset;
    EXPECT_NEAR(stop_s, modelled, 0.02 * modelled) << preset;
  }
}

}  // namespace
}  // namespace formsim
