// Rotor actuators: force and yaw torque of one rotor (closed form), and the motor lag.
#include <gtest/gtest.h>

#include <cmath>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/quadrotor_team.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class RotorTest : public testing::MujocoTest {};

SceneOptions OneVehicleInTheAir() {
  SceneOptions o;
  o.initial_altitude_m = 2.0;
  return o;
}

// For thrust f on rotor k at r_k (in B), the free joint's generalised force is the world force
// R_WB f e_z and the body-frame moment about the centre of mass r_k x f e_z + s_k (km/kt) f e_z.
TEST_F(RotorTest, OneRotorGivesItsForceAndYawTorque) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    QuadrotorTeam team(a, OneVehicleInTheAir());
    mjData& d = team.data();
    // Tilt the vehicle so the world force is not just along z.
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
    d.qpos[3] = q.w();
    d.qpos[4] = q.x();
    d.qpos[5] = q.y();
    d.qpos[6] = q.z();
    const double f = 0.5 * a.max_thrust_per_rotor_n();
    const auto rotors = a.rotor_positions_B_m();
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d thrusts = Eigen::Vector4d::Zero();
      thrusts[k] = f;
      team.SetRotorThrusts(0, thrusts);
      mj_forward(&team.model(), &d);
      const Eigen::Vector3d force_W(d.qfrc_actuator[0], d.qfrc_actuator[1], d.qfrc_actuator[2]);
      const Eigen::Vector3d moment_B(d.qfrc_actuator[3], d.qfrc_actuator[4], d.qfrc_actuator[5]);
      const Eigen::Vector3d expected_force_W = q.toRotationMatrix() * Eigen::Vector3d(0, 0, f);
      const Eigen::Vector3d r = rotors[static_cast<size_t>(k)];
      const Eigen::Vector3d expected_moment_B =
          Eigen::Vector3d(r.y() * f, -r.x() * f, 0.0) +
          Eigen::Vector3d(
              0, 0,
              Airframe::kRotorYawSigns[static_cast<size_t>(k)] * a.yaw_moment_per_thrust_m() * f);
      // Observed differences are at rounding level (1e-17 N); 1e-12 relative leaves room.
      EXPECT_LT((force_W - expected_force_W).norm(), 1e-12 * f)
          << name << " rotor " << k + 1 << "\n force " << force_W.transpose() << "\n expected "
          << expected_force_W.transpose();
      EXPECT_LT((moment_B - expected_moment_B).norm(), 1e-12 * f)
          << name << " rotor " << k + 1 << "\n moment " << moment_B.transpose() << "\n expected "
          << expected_moment_B.transpose();
    }
  }
}

// A step of the thrust command reaches 1 - 1/e of the step after one motor time constant.
TEST_F(RotorTest, MotorLagStepResponseMatchesItsTimeConstant) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    QuadrotorTeam team(a, OneVehicleInTheAir());
    const double f = a.max_thrust_per_rotor_n();
    team.SetRotorThrusts(0, Eigen::Vector4d::Zero());
    team.SetRotorCommands(0, Eigen::Vector4d::Constant(f));
    const double h = team.timestep_s();
    double previous = 0.0;
    double t63 = -1.0;
    for (int s = 1; s <= static_cast<int>(5.0 * a.motor_time_constant_s / h); ++s) {
      team.Step();
      const double now = team.rotor_thrusts_n(0)[0];
      const double target = (1.0 - std::exp(-1.0)) * f;
      if (t63 < 0.0 && now >= target) {
        t63 = (s - 1 + (target - previous) / (now - previous)) * h;  // linear interpolation
      }
      previous = now;
    }
    // Euler integration of the filter makes t63 = -h / ln(1 - h/tau) ~ tau - h/2: 0.6% off at most.
    EXPECT_NEAR(t63, a.motor_time_constant_s, 0.05 * a.motor_time_constant_s) << name;
    EXPECT_NEAR(team.rotor_thrusts_n(0)[0], f, 0.01 * f) << name << " after 5 time constants";
  }
}

}  // namespace
}  // namespace formsim
