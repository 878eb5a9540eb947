// The MuJoCo plant in a steady wind (docs/air.md): the drag on the velocity through the air, and
// the inner loop's two velocity references, against their closed-form steady states.
#include "formsim/mujoco/dynamic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "formsim/io/airframe_loader.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class WindPlantTest : public testing::MujocoTest {};

// One report-quad with the report loop (tau_v = 10 s), hovering at its set-point from the start.
DynamicPlantConfig Hovering(VelocityReference reference) {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), "report-quad");
  c.inner_loop = InnerLoopPreset("report");
  c.initial_altitude_m = c.takeoff_altitude_m;
  c.velocity_reference = reference;
  return c;
}

// The ground velocity after @p duration_s holding v_ref in the wind w (both [north, east]).
Vector2d SettledVelocity(VelocityReference reference, const Vector2d& v_ref, const Vector2d& w,
                         double duration_s) {
  DynamicPlant plant(Hovering(reference), TeamMatrix::Zero(1, 2));
  TeamMatrix command(1, 2), air(1, 2);
  command.row(0) = v_ref.transpose();
  air.row(0) = w.transpose();
  plant.SetAirVelocities(air);
  for (long k = 0; k < std::lround(duration_s / 0.01); ++k) {
    const auto fault = plant.Step(command, 0.01);
    if (fault) {
      ADD_FAILURE() << fault->message;
      break;
    }
  }
  return plant.velocities_ne_mps().row(0).transpose();
}

// The ground-referenced loop's steady state on one axis. The loop asks for
//   a = (v_ref - v) / tau + c v |v|             (c = CDl / m: the drag it knows, on v)
// and the air takes c (v - w) |v - w| (the drag on the velocity through the air), so at rest
//   0 = (v_ref - v) / tau + c v |v| - c (v - w) |v - w|,
// whose right-hand side falls with v wherever 2 c (|v| + |v - w|) < 1 / tau (here by far):
// one root, found by bisection between v_ref and v_ref + w.
double GroundSteadyVelocity(double v_ref, double w, double tau, double c) {
  const auto f = [&](double v) {
    return (v_ref - v) / tau + c * v * std::abs(v) - c * (v - w) * std::abs(v - w);
  };
  double lo = std::min(v_ref, v_ref + w), hi = std::max(v_ref, v_ref + w);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// With v_ref = 0 and |v| << w the root is v = c w^2 tau / (1 + 2 c w tau) to first order: the
// loop is pushed by the drag of the wind it does not know, c w^2, against its own gain 1 / tau.
// For report-quad (c = 9e-3 / 0.65 1/m) in a hover in w = (0.2, -0.1) m/s: 5.26 and -1.35 mm/s.
// After 150 s (15 tau) the transient e^-15 is 3e-7 of the step; the residual observed against the
// root is at most 6e-9 m/s, so the tolerance is 1e-7 m/s (under 1e-4 of the smaller drift).
TEST_F(WindPlantTest, TheGroundReferencedLoopDriftsAtItsSteadyStateWithTheDragOnTheAirVelocity) {
  const DynamicPlantConfig config = Hovering(VelocityReference::kGround);
  const double c = config.airframe.linear_drag_coefficient_n_s2_per_m2 / config.airframe.mass_kg;
  const double tau = config.inner_loop.velocity_time_constant_s;
  const Vector2d w(0.2, -0.1);
  for (const Vector2d& v_ref : {Vector2d(0.0, 0.0), Vector2d(0.3, 0.1)}) {
    const Vector2d v = SettledVelocity(VelocityReference::kGround, v_ref, w, 150.0);
    for (int axis = 0; axis < 2; ++axis) {
      const double expected = GroundSteadyVelocity(v_ref(axis), w(axis), tau, c);
      EXPECT_NEAR(v(axis), expected, 1e-7) << "axis " << axis << ", v_ref " << v_ref.transpose();
      // The drift is the wind's doing: it has the wind's sign (v |v| - (v - w) |v - w| has the
      // sign of w), and in a hover it is far below the wind.
      EXPECT_GT((expected - v_ref(axis)) * w(axis), 0.0);
      if (v_ref.isZero()) {
        EXPECT_LT(std::abs(expected), 0.05 * std::abs(w(axis)));
      }
    }
  }
}

// The air-referenced loop asks for a = (v_ref - (v - w)) / tau + c (v - w) |v - w|: its drag
// compensation is the drag itself, so at rest v - w = v_ref: the ground velocity is v_ref + w,
// the report's p_dot = u + b with b = w. Same transient and tolerance as above (observed residual
// at most 3.2e-9 m/s).
TEST_F(WindPlantTest, TheAirReferencedLoopFliesTheSetPointPlusTheWind) {
  const Vector2d w(0.2, -0.1);
  for (const Vector2d& v_ref : {Vector2d(0.0, 0.0), Vector2d(0.3, 0.1)}) {
    const Vector2d v = SettledVelocity(VelocityReference::kAir, v_ref, w, 150.0);
    EXPECT_NEAR(v(0), v_ref(0) + w(0), 1e-7) << v_ref.transpose();
    EXPECT_NEAR(v(1), v_ref(1) + w(1), 1e-7) << v_ref.transpose();
  }
}

// In still air the two references are one loop: SetAirVelocities with zeros changes nothing, to
// the bit, against a plant that was never given the air.
TEST_F(WindPlantTest, StillAirLeavesBothReferencesAsTheyWere) {
  TeamMatrix command(1, 2);
  command << 0.3, 0.1;
  DynamicPlant plain(Hovering(VelocityReference::kGround), TeamMatrix::Zero(1, 2));
  DynamicPlant air(Hovering(VelocityReference::kAir), TeamMatrix::Zero(1, 2));
  air.SetAirVelocities(TeamMatrix::Zero(1, 2));
  for (int k = 0; k < 500; ++k) {
    ASSERT_FALSE(plain.Step(command, 0.01).has_value());
    ASSERT_FALSE(air.Step(command, 0.01).has_value());
  }
  EXPECT_EQ(plain.positions_ne_m(), air.positions_ne_m());
  EXPECT_EQ(plain.velocities_ne_mps(), air.velocities_ne_mps());
}

// A team that starts airborne starts in its loop's hover: with the air reference that is at rest
// in the air, so the first wind given before the first step sets the ground velocity to w exactly
// (and the loop sees v - w = 0); with the ground reference it stays at rest over the ground. A
// later wind changes only the air, not the vehicle's velocity.
TEST_F(WindPlantTest, AnAirReferencedTeamStartsAtRestInTheAir) {
  const Vector2d w(0.1, -0.05);
  TeamMatrix air(1, 2);
  air.row(0) = w.transpose();
  for (VelocityReference reference : {VelocityReference::kAir, VelocityReference::kGround}) {
    DynamicPlant plant(Hovering(reference), TeamMatrix::Zero(1, 2));
    plant.SetAirVelocities(air);
    const Vector2d expected = reference == VelocityReference::kAir ? w : Vector2d::Zero();
    EXPECT_EQ(plant.velocities_ne_mps().row(0).transpose(), expected);
    ASSERT_FALSE(plant.Step(TeamMatrix::Zero(1, 2), 0.01));
    const Vector2d after_step = plant.velocities_ne_mps().row(0).transpose();
    plant.SetAirVelocities(2.0 * air);
    EXPECT_EQ(plant.velocities_ne_mps().row(0).transpose(), after_step);
  }
}

}  // namespace
}  // namespace formsim
