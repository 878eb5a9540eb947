// The closed loop of one vehicle: hover, velocity tracking, a biased set-point, and the plant's
// interface (frames, columns, faults).
#include "formsim/mujoco/dynamic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "formsim/io/airframe_loader.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class DynamicPlantTest : public testing::MujocoTest {};

DynamicPlantConfig Config(const std::string& airframe, const std::string& preset,
                          std::optional<double> initial_altitude_m) {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), airframe);
  c.inner_loop = InnerLoopPreset(preset);
  c.initial_altitude_m = initial_altitude_m;
  return c;
}

// Runs the plant for duration_s holding v_ref; fails the test on a fault.
void Fly(DynamicPlant& plant, const TeamMatrix& v_ref, double duration_s, double dt_s = 0.01) {
  const long steps = std::lround(duration_s / dt_s);
  for (long k = 0; k < steps; ++k) {
    const auto fault = plant.Step(v_ref, dt_s);
    ASSERT_FALSE(fault.has_value()) << fault->message;
  }
}

struct HoverResult {
  double max_altitude_error_m = 0.0;
  double max_drift_m = 0.0;
};

HoverResult Hover(DynamicPlant& plant, double duration_s) {
  const TeamMatrix zero = TeamMatrix::Zero(1, 2);
  const Vector2d start = plant.positions_ne_m().row(0).transpose();
  HoverResult r;
  for (long k = 0; k < std::lround(duration_s / 0.01); ++k) {
    const auto fault = plant.Step(zero, 0.01);
    if (fault) {
      ADD_FAILURE() << fault->message;
      break;
    }
    r.max_altitude_error_m =
        std::max(r.max_altitude_error_m,
                 std::abs(plant.vehicle_state(0).p_W_m.z() - plant.config().takeoff_altitude_m));
    r.max_drift_m =
        std::max(r.max_drift_m, (plant.positions_ne_m().row(0).transpose() - start).norm());
  }
  return r;
}

// Every airframe preset hovers within 1 cm for 60 s: after a take-off from the ground with the
// tuned loop (20 s to settle), and started at the set-point with the report loop (whose climb takes
// minutes).
TEST_F(DynamicPlantTest, EveryAirframeHovers) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    {
      DynamicPlant plant(Config(name, "tuned", std::nullopt), TeamMatrix::Zero(1, 2));
      Fly(plant, TeamMatrix::Zero(1, 2), 20.0);
      const HoverResult r = Hover(plant, 60.0);
      // Observed: altitude error below 1e-6 m and drift below 1e-9 m: nothing disturbs the hover.
      EXPECT_LT(r.max_altitude_error_m, 0.01) << name << " tuned";
      EXPECT_LT(r.max_drift_m, 0.01) << name << " tuned";
    }
    {
      DynamicPlant plant(Config(name, "report", 4.0), TeamMatrix::Zero(1, 2));
      const HoverResult r = Hover(plant, 60.0);
      EXPECT_LT(r.max_altitude_error_m, 0.01) << name << " report";
      EXPECT_LT(r.max_drift_m, 0.01) << name << " report";
    }
  }
}

// A step of the horizontal set-point: the velocity reaches 1 - 1/e of the step after about tau_v.
TEST_F(DynamicPlantTest, VelocityStepFollowsTheConfiguredTimeConstant) {
  for (const std::string& airframe : AirframeNames(ModelsDir())) {
    for (const std::string& preset : InnerLoopPresetNames()) {
      DynamicPlant plant(Config(airframe, preset, 4.0), TeamMatrix::Zero(1, 2));
      const double tau = plant.config().inner_loop.velocity_time_constant_s;
      const double h = plant.config().physics_timestep_s;
      TeamMatrix v_ref = TeamMatrix::Zero(1, 2);
      v_ref(0, 0) = 1.0;  // 1 m/s North
      double t63 = -1.0;
      for (long k = 1; k <= std::lround(6.0 * tau / h) && t63 < 0.0; ++k) {
        ASSERT_FALSE(plant.Step(v_ref, h).has_value());
        if (plant.velocities_ne_mps()(0, 0) >= 1.0 - std::exp(-1.0)) t63 = k * h;
      }
      // Observed t63 / tau: report 1.03 (report-quad), 1.01 (crazyflie2); tuned 0.97 and 1.06.
      // The attitude loop's lag is what separates the cascade from a pure first-order response.
      EXPECT_NEAR(t63, tau, 0.10 * tau) << airframe << " / " << preset;
      // North set-point, North motion: East stays still (frame mapping x = East, y = North).
      EXPECT_LT(std::abs(plant.velocities_ne_mps()(0, 1)), 1e-6) << airframe << " / " << preset;
    }
  }
}

// Zero command plus bias b: v_ref = b, and the vehicle settles at velocity b (report eq. 1).
TEST_F(DynamicPlantTest, ZeroCommandWithBiasSettlesAtTheBias) {
  for (const std::string& preset : InnerLoopPresetNames()) {
    DynamicPlant plant(Config("report-quad", preset, std::nullopt), TeamMatrix::Zero(1, 2));
    TeamMatrix b(1, 2);
    b << 0.1, -0.05;
    const double tau = plant.config().inner_loop.velocity_time_constant_s;
    Fly(plant, b, 20.0 * tau);
    const TeamMatrix v = plant.velocities_ne_mps();
    // Observed residual: about 1e-8 m/s with drag compensation (without it, tau CDl b^2 / m
    // = 1.4e-3).
    EXPECT_LT((v - b).norm(), 1e-5) << preset << ": v = " << v << ", b = " << b;
  }
}

TEST_F(DynamicPlantTest, InterfaceNamesColumnsAndSpan) {
  TeamMatrix p0(2, 2);
  p0 << 1.0, 2.0, -3.0, 4.0;
  DynamicPlant plant(Config("report-quad", "report", std::nullopt), p0);
  EXPECT_EQ(plant.name(), "dynamic");
  EXPECT_EQ(plant.vehicle_count(), 2);
  EXPECT_EQ(plant.positions_ne_m(), p0);
  EXPECT_DOUBLE_EQ(*plant.airframe_span_m(), 0.66);
  const std::vector<std::string> expected = {"alt_1",       "v_north_1",  "v_east_1",  "roll_deg_1",
                                             "pitch_deg_1", "alt_2",      "v_north_2", "v_east_2",
                                             "roll_deg_2",  "pitch_deg_2"};
  EXPECT_EQ(plant.ExtraColumnNames(), expected);
  std::vector<double> row;
  plant.AppendExtraColumns(row);
  ASSERT_EQ(row.size(), expected.size());
  EXPECT_DOUBLE_EQ(row[0], RestingHeightM(plant.config().airframe));
  EXPECT_THROW(plant.Step(TeamMatrix::Zero(2, 2), 0.003), std::invalid_argument);
}

TEST(DynamicPlantRollPitchTest, SignsFollowTheFluConvention) {
  // Pitch about body y (left) by +0.1 rad lowers the nose: x axis gets a negative z component.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(DynamicPlant::RollPitchDeg(R).y(), 0.1 * 180.0 / M_PI, 1e-12);
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(DynamicPlant::RollPitchDeg(Rx).x(), -0.2 * 180.0 / M_PI, 1e-12);
}

// Faults: not in the warning-checking fixture, because provoking MuJoCo's warnings is the point.
TEST(QuadrotorTeamHealthTest, ReportsFlipsGroundHitsNonFiniteStateAndWarnings) {
  // MuJoCo's default handler would append the expected warning to MUJOCO_LOG.TXT.
  struct SilenceWarnings {
    void (*previous)(const char*) = mju_user_warning;
    SilenceWarnings() {
      mju_user_warning = [](const char*) {};
    }
    ~SilenceWarnings() { mju_user_warning = previous; }
  } silence;
  const Airframe a;
  SceneOptions o;
  o.initial_positions_ne_m = TeamMatrix::Zero(2, 2);
  o.initial_positions_ne_m(1, 1) = 3.0;
  {
    QuadrotorTeam team(a, o);  // both resting on the ground
    EXPECT_FALSE(team.CheckHealth({false, false}).has_value());
    team.Step();
    const auto fault = team.CheckHealth({false, true});
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->vehicle, 1);
    EXPECT_NE(fault->message.find("vehicle 2 hit the ground"), std::string::npos) << fault->message;
  }
  {
    QuadrotorTeam team(a, o);
    team.data().qpos[7 + 3] = 0.0;  // vehicle 2 upside down: quaternion (0, 1, 0, 0)
    team.data().qpos[7 + 4] = 1.0;
    const auto fault = team.CheckHealth({false, false});
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->vehicle, 1);
    EXPECT_NE(fault->message.find("flipped"), std::string::npos) << fault->message;
  }
  {
    QuadrotorTeam team(a, o);
    team.data().qvel[0] = std::nan("");
    const auto fault = team.CheckHealth({false, false});
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->vehicle, 0);
    EXPECT_NE(fault->message.find("non-finite"), std::string::npos) << fault->message;
  }
  {
    QuadrotorTeam team(a, o);
    team.SetRotorCommands(0, Eigen::Vector4d::Constant(std::nan("")));
    team.Step();
    const auto fault = team.CheckHealth({false, false});
    ASSERT_TRUE(fault.has_value());
    EXPECT_NE(fault->message.find("mjWARN_BADCTRL"), std::string::npos) << fault->message;
  }
}

}  // namespace
}  // namespace formsim
