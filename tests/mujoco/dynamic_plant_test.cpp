// The closed loop of one vehicle: hover, velocity tracking, a biased set-point, and the plant's
// interface (frames, columns, faults).
#include "formsim/mujoco/dynamic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include <unsupported/Eigen/MatrixFunctions>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/plants/lagged_plant.hpp"
#include "formsim/sim/inertia_budget.hpp"
#include "formsim/sim/simulation.hpp"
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

// The report preset's altitude loop against its closed form. Started hovering 1 m below the
// set-point (g_hat = g, thrust m g, level, at rest) without drag, the vertical motion is linear in
// x = [y, v, gh, aT] (y = z - z_ref, gh = g_hat - g, aT = T / m - g, the vehicle's acceleration):
//   y' = v,  v' = aT,  gh' = -k_gv v - k_ge y,  aT' = (gh - k_alt y - k_vz v - aT) / tau_m
// (the inner loop's command a = gh + k_alt (z_ref - z) - k_vz v, through the rotors' first-order
// lag tau_m; tilt, drag and saturation play no part). So y(t) = [1 0 0 0] exp(A t) x(0).
TEST_F(DynamicPlantTest, ReportAltitudeLoopFollowsItsClosedForm) {
  DynamicPlantConfig c = Config("report-quad", "report", 3.0);
  c.takeoff_altitude_m = 4.0;
  c.aerodynamic_drag = false;
  DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
  const InnerLoopParams& p = c.inner_loop;
  ASSERT_TRUE(p.gravity_estimate.enabled);
  const double tau_m = c.airframe.motor_time_constant_s;
  Eigen::Matrix4d A;
  A << 0, 1, 0, 0,  //
      0, 0, 0, 1,   //
      -p.gravity_estimate.altitude_gain_per_s3, -p.gravity_estimate.climb_rate_gain_per_s2, 0, 0,
      -p.altitude_gain_per_s2 / tau_m, -p.vertical_damping_per_s / tau_m, 1.0 / tau_m, -1.0 / tau_m;
  const Eigen::Vector4d x0(-1.0, 0.0, 0.0, 0.0);
  double worst_m = 0.0;
  double peak_m = 0.0;
  for (int second = 1; second <= 150; ++second) {
    Fly(plant, TeamMatrix::Zero(1, 2), 1.0);
    const double expected_m = 4.0 + (A * second).exp().row(0).dot(x0);
    worst_m = std::max(worst_m, std::abs(plant.vehicle_state(0).p_W_m.z() - expected_m));
    peak_m = std::max(peak_m, expected_m);
  }
  std::printf("[ residual ] altitude against the closed form: %.3g m (peak %.4f m)\n", worst_m,
              peak_m);
  EXPECT_GT(peak_m, 4.0) << "the integral term overshoots";
  // Observed: 1.8e-4 m over 150 s (the inner loop's commands held for 0.01 s, its control
  // period, and the explicit steps of MuJoCo and of g_hat, against a continuous solution), on a
  // climb of 1 m that overshoots by 1.9 cm; 2 mm is about 10x.
  EXPECT_LT(worst_m, 2e-3);
}

// Removing every cause of the inertia effect at once leaves the horizontal velocity loop alone:
// the rigid body then flies like the lagged plant, v' = (v_ref - v) / tau_v (exactly discretised
// there, 2 ms explicit steps here), on the report's scenario.
TEST_F(DynamicPlantTest, WithEveryCauseRemovedTheRigidBodyFliesLikeTheLaggedPlant) {
  Scenario s = ReportScenario();
  s.duration_s = 100.0;
  for (const InertiaCause& cause : InertiaCauses()) {
    if (cause.name == "all") cause.remove(s.dynamic);
  }
  Simulation dynamic(s, MakeDynamicPlant(s, ModelsDir()));
  Simulation lagged(s, std::make_unique<LaggedPlant>(
                             s.initial_positions_ne_m(),
                             LaggedParams{InnerLoopPreset("report").velocity_time_constant_s}));
  ASSERT_EQ(dynamic.Run().status, RunStatus::kCompleted);
  ASSERT_EQ(lagged.Run().status, RunStatus::kCompleted);
  const double gap_m = (dynamic.plant().positions_ne_m() - lagged.plant().positions_ne_m())
                           .cwiseAbs().maxCoeff();
  std::printf("[ residual ] rigid body without its causes vs lagged plant at 100 s: %.3g m\n",
              gap_m);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(dynamic.team().engage_time_s(i).has_value());
    EXPECT_NEAR(*dynamic.team().engage_time_s(i), *lagged.team().engage_time_s(i), 0.1 + 1e-9)
        << "vehicle " << i + 1;
  }
  // Observed: 1.3e-3 m after 100 s, 60 of them in formation (the report preset's 0.01 s control
  // period holds the set-point the lagged plant follows continuously); 1.3 cm is about 10x.
  EXPECT_LT(gap_m, 1.3e-2);
}

// Each ablation does what its key says, and only that.
TEST_F(DynamicPlantTest, IdealMotorsAndIdealAttitudeActAtOnce) {
  DynamicPlantConfig c = Config("report-quad", "report", 4.0);
  c.ideal_motors = true;
  DynamicPlant motors(c, TeamMatrix::Zero(1, 2));
  TeamMatrix v_ref = TeamMatrix::Zero(1, 2);
  v_ref(0, 0) = 0.5;
  Fly(motors, v_ref, 2.0);
  const QuadrotorTeam& team = motors.shard(0);
  for (int k = 0; k < 4; ++k) {
    const int a = mj_name2id(&team.model(), mjOBJ_ACTUATOR, MotorActuatorName(0, k).c_str());
    EXPECT_EQ(team.data().act[a], team.data().ctrl[a]) << "rotor " << k << ": no lag";
  }
  c.ideal_motors = false;
  c.ideal_attitude = true;
  DynamicPlant attitude(c, TeamMatrix::Zero(1, 2));
  Fly(attitude, v_ref, 2.0);
  // The tilt is what the horizontal loop asks for (a = (v_ref - v) / tau_v, tilt atan(a / g)),
  // at once: compare the body's tilt with the commanded acceleration of the same step.
  const VehicleState st = attitude.vehicle_state(0);
  const double a_mps2 = (0.5 - attitude.velocities_ne_mps()(0, 0)) / 10.0;
  const double tilt = std::acos(st.R_WB(2, 2));
  EXPECT_NEAR(tilt, std::atan(a_mps2 / 9.81), 2e-4) << "tilt " << tilt;
  EXPECT_LT(st.w_B_radps.norm(), 1e-9);
}

// A take-off gate of any height, zero included, never stops a vehicle still on the ground from
// taking off: the crash check (touching the ground after lift-off) is armed by the climb itself.
TEST_F(DynamicPlantTest, NoTakeOffClearanceKeepsTheVehicleFromFlying) {
  for (const std::string& preset : InnerLoopPresetNames()) {
    for (double clearance_m : {0.0, 0.05, 0.5}) {
      DynamicPlantConfig c = Config("report-quad", preset, std::nullopt);
      c.inner_loop.takeoff_clearance_m = clearance_m;
      DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
      TeamMatrix v_ref = TeamMatrix::Zero(1, 2);
      v_ref(0, 0) = 0.1;
      Fly(plant, v_ref, preset == "report" ? 30.0 : 10.0);
      EXPECT_TRUE(plant.inner_loop(0).lifted_off()) << preset << " clearance " << clearance_m;
      EXPECT_GT(plant.vehicle_state(0).p_W_m.z(), 0.5) << preset << " clearance " << clearance_m;
      EXPECT_GT(plant.velocities_ne_mps()(0, 0), 0.01) << preset << " clearance " << clearance_m;
    }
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

// Vehicles 2 and 3 (indices 1, 2) fly head on at 2 m; vehicle 1 hovers 20 m away. With
// vehicle_collisions, MuJoCo's contact between their bodies is reported as the pair (1, 2) once
// their airframes overlap (centre distance below the span, plus what they close in the one
// physics step the contacts lag), and never before; without collisions there is no contact model.
TEST_F(DynamicPlantTest, VehicleContactsAreMujocosContactsBetweenVehicles) {
  TeamMatrix p0(3, 2);
  p0 << 20.0, 0.0, -1.5, 0.0, 1.5, 0.05;
  TeamMatrix v_ref(3, 2);
  v_ref << 0.0, 0.0, 0.5, 0.0, -0.5, 0.0;
  for (bool collide : {false, true}) {
    DynamicPlantConfig c = Config("report-quad", "tuned", 2.0);
    c.vehicle_collisions = collide;
    DynamicPlant plant(c, p0);
    if (!collide) {
      EXPECT_FALSE(plant.vehicle_contacts().has_value());
      continue;
    }
    const double span_m = *plant.airframe_span_m();
    ASSERT_TRUE(plant.vehicle_contacts().has_value());
    std::optional<double> touched_at_m;
    for (int k = 0; k < 800 && !touched_at_m; ++k) {
      ASSERT_FALSE(plant.Step(v_ref, 0.01).has_value());
      const auto pairs = *plant.vehicle_contacts();
      const double d = (plant.positions_ne_m().row(1) - plant.positions_ne_m().row(2)).norm();
      if (pairs.empty()) continue;
      ASSERT_EQ(pairs.size(), 1u);
      EXPECT_EQ(pairs[0], std::make_pair(1, 2));
      touched_at_m = d;
    }
    ASSERT_TRUE(touched_at_m.has_value()) << "no contact while flying head on";
    // They close at about 1 m/s, 2 mm a physics step; the envelope of the rotor discs is the span.
    EXPECT_LT(*touched_at_m, span_m + 0.01);
    EXPECT_GT(*touched_at_m, 0.5 * span_m);  // the first contact is at the rim, not deep inside
  }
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
