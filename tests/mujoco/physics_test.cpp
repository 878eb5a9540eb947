// Physics of the MuJoCo plant against closed forms: quadratic drag, the thrust of a
// hover, and the order of the integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/mujoco/quadrotor_team.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class PhysicsTest : public testing::MujocoTest {};

SceneOptions OneVehicleAloft(double timestep_s = 0.002) {
  SceneOptions o;
  o.initial_positions_ne_m = TeamMatrix::Zero(1, 2);
  o.initial_altitude_m = 10.0;
  o.timestep_s = timestep_s;
  return o;
}

std::string Text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.transpose();
  return s.str();
}

// A body moving at a known linear and angular velocity, motors off, tilted: after ApplyDrag,
// MuJoCo's accelerations must be those of Newton and Euler with the drag of airframe.hpp,
//   a_W = (-CDl v_W |v_W|) / m - g e_z,
//   dw_B/dt = I^-1 (-CDr w_B |w_B| - w_B x (I w_B)),
// (the free joint's translational dofs are the centre of mass in W, its rotational ones w_B, and
// the mass matrix is diag(m I3, I) since the centre of mass is the body's origin).
TEST_F(PhysicsTest, QuadraticDragGivesTheClosedFormAccelerations) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    Airframe a = LoadAirframe(ModelsDir(), name);
    // An airframe without drag (crazyflie2) gets some, of a size it can feel.
    if (a.linear_drag_coefficient_n_s2_per_m2 == 0.0) {
      a.linear_drag_coefficient_n_s2_per_m2 = 0.05 * a.mass_kg;
    }
    if (a.angular_drag_coefficient_n_m_s2 == 0.0) {
      a.angular_drag_coefficient_n_m_s2 = 0.1 * a.inertia_diag_kg_m2.minCoeff();
    }
    QuadrotorTeam team(a, OneVehicleAloft());
    team.SetRotorThrusts(0, Eigen::Vector4d::Zero());
    mjData& d = team.data();
    const mjModel& m = team.model();
    const Eigen::Quaterniond q_WB =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()));
    const Eigen::Vector3d v_W(3.0, -2.0, 1.5), w_B(0.7, -1.1, 2.0);
    d.qpos[3] = q_WB.w();
    d.qpos[4] = q_WB.x();
    d.qpos[5] = q_WB.y();
    d.qpos[6] = q_WB.z();
    for (int k = 0; k < 3; ++k) {
      d.qvel[k] = v_W[k];
      d.qvel[3 + k] = w_B[k];
    }
    team.ApplyDrag(0, team.state(0));
    mj_forward(&m, &d);
    const Eigen::Vector3d drag_W =
        -a.linear_drag_coefficient_n_s2_per_m2 * v_W.cwiseProduct(v_W.cwiseAbs());
    const Eigen::Vector3d drag_B =
        -a.angular_drag_coefficient_n_m_s2 * w_B.cwiseProduct(w_B.cwiseAbs());
    const Eigen::Matrix3d I = a.inertia_kg_m2();
    const Eigen::Vector3d a_W = drag_W / a.mass_kg - Eigen::Vector3d(0.0, 0.0, team.gravity_mps2());
    const Eigen::Vector3d alpha_B = I.inverse() * (drag_B - w_B.cross(I * w_B));
    const Eigen::Vector3d qacc_lin(d.qacc[0], d.qacc[1], d.qacc[2]);
    const Eigen::Vector3d qacc_rot(d.qacc[3], d.qacc[4], d.qacc[5]);
    // Observed relative differences at rounding level (below 4e-13); allow 1e-10, far
    // below the drag's own share (0.1 to 1 m/s^2 here).
    EXPECT_LT((qacc_lin - a_W).norm(), 1e-10 * a_W.norm())
        << name << "\nexpected " << Text(a_W) << "\nMuJoCo   " << Text(qacc_lin);
    EXPECT_LT((qacc_rot - alpha_B).norm(), 1e-10 * alpha_B.norm())
        << name << "\nexpected " << Text(alpha_B) << "\nMuJoCo   " << Text(qacc_rot);
    EXPECT_GT((drag_W / a.mass_kg).norm(), 0.05) << name << ": the test needs a visible drag";
    EXPECT_GT((I.inverse() * drag_B).norm(), 0.05) << name << ": the test needs a visible drag";
  }
}

// In a steady hover (no drag at rest, level) the rotors' thrusts, as MuJoCo applies them
// (actuator_force: the activation times gain 1, along the rotor axis), sum to m g / cos(tilt) = m g.
// The hover is reached by the inner loop, not set: the tuned loop takes off from the ground (20 s
// to settle, dynamic_plant_test.cpp) and hovers 20 s more. (The report loop's 10 s velocity loop
// is still closing its last micrometres minutes later: observed 1.6e-6 m g off after 120 s.)
TEST_F(PhysicsTest, InHoverTheRotorThrustsSumToMassTimesGravity) {
  for (const std::string& name : AirframeNames(ModelsDir())) {
    for (const char* preset : {"tuned"}) {
      DynamicPlantConfig c;
      c.airframe = LoadAirframe(ModelsDir(), name);
      c.inner_loop = InnerLoopPreset(preset);
      DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
      for (int k = 0; k < 4000; ++k) {
        const auto fault = plant.Step(TeamMatrix::Zero(1, 2), 0.01);
        ASSERT_FALSE(fault) << fault->message;
      }
      const QuadrotorTeam& team = plant.shard(0);
      const mjData& d = team.data();
      double thrust_n = 0.0;
      for (int k = 0; k < 4; ++k) {
        const int u = mj_name2id(&team.model(), mjOBJ_ACTUATOR, MotorActuatorName(0, k).c_str());
        thrust_n += d.actuator_force[u];
      }
      const double weight_n = c.airframe.mass_kg * team.gravity_mps2();
      // Observed |sum - m g| / (m g) at rounding level (below 3e-16) after 40 s; allow 1e-9.
      EXPECT_NEAR(thrust_n, weight_n, 1e-9 * weight_n) << name << " " << preset;
    }
  }
}

// End position and velocity of an open-loop flight of @p duration_s at timestep h from hover
// thrust: unequal rotor commands (the vehicle climbs, tilts and turns) and motor lag; with drag
// (the plant's Step: drag from the state at the start of each step, held over it) or without.
Eigen::Matrix<double, 6, 1> OpenLoopFlight(const Airframe& a, double h, double duration_s,
                                           bool drag) {
  QuadrotorTeam team(a, OneVehicleAloft(h));
  EXPECT_EQ(team.model().opt.integrator, mjINT_EULER);
  const double hover_n = a.mass_kg * team.gravity_mps2() / 4.0;
  team.SetRotorThrusts(0, Eigen::Vector4d::Constant(hover_n));
  team.SetRotorCommands(0, hover_n * Eigen::Vector4d(1.10, 1.02, 1.06, 0.98));
  for (long k = 0; k < std::lround(duration_s / h); ++k) {
    if (drag) {
      team.Step();
    } else {
      team.StepPhysics();
    }
  }
  const VehicleState s = team.state(0);
  Eigen::Matrix<double, 6, 1> x;
  x << s.p_W_m, s.v_W_mps;
  return x;
}

// MuJoCo's "Euler" integrator (the scene's) is semi-implicit Euler: v += h a(q, v), then
// q += h v with the new v; the motor filters are integrated the same way. Its global error is
// first order: e(h) = C h + O(h^2), so trajectories at h, h/2, h/4 differ by C h/2 and C h/4: the
// ratio of successive differences is 2 (order p = log2 of it = 1). MuJoCo alone shows the
// integrator's order; the plant's drag, held over each step, is a first-order hold, so with it the
// order stays 1.
TEST_F(PhysicsTest, HalvingTheTimestepChangesATrajectoryAtFirstOrder) {
  const Airframe a = LoadAirframe(ModelsDir(), "report-quad");
  const double duration_s = 1.0;
  const std::vector<double> steps_s = {0.004, 0.002, 0.001, 0.0005};
  for (bool drag : {false, true}) {
    std::vector<Eigen::Matrix<double, 6, 1>> end;
    for (double h : steps_s) end.push_back(OpenLoopFlight(a, h, duration_s, drag));
    const Eigen::Vector3d travel = end.back().head<3>() - Eigen::Vector3d(0.0, 0.0, 10.0);
    // A small change: the default 2 ms against 1 ms moves the end point by under 1% of its travel
    // (observed 0.13%).
    EXPECT_LT((end[1] - end[2]).head<3>().norm(), 0.01 * travel.norm()) << "drag " << drag;
    std::vector<double> differences;
    for (size_t k = 0; k + 1 < end.size(); ++k) differences.push_back((end[k] - end[k + 1]).norm());
    for (size_t k = 0; k + 1 < differences.size(); ++k) {
      const double order = std::log2(differences[k] / differences[k + 1]);
      // Observed orders 1.00 to 1.01; a second-order method would give 2. Allow 0.9 to 1.1.
      EXPECT_NEAR(order, 1.0, 0.1) << "drag " << drag << ", h = " << steps_s[k]
                                   << " s: differences " << differences[k] << ", "
                                   << differences[k + 1];
    }
  }
}

}  // namespace
}  // namespace formsim
