// Reading a vehicle from a compiled MJCF model: mass properties against their closed forms, the
// mixer against MuJoCo's own actuator forces, hover, and the refusals.
#include "formsim/mujoco/mj_vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "formsim/mujoco/mj_model.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

class MjVehicleTest : public testing::MujocoTest {};

constexpr double kG = 9.81;

// ---------------------------------------------------------------------------------------------
// An X2-style vehicle: a box core and four sphere pods, four rotor motors on sites at two
// heights (front pair higher than the rear pair), gear 0 0 1 0 0 +-0.0201, ctrlrange 0..13 N.
constexpr double kCoreMass = 1.005;
constexpr double kCoreHalf[3] = {0.10, 0.06, 0.04};
constexpr double kCorePos[3] = {0.01, 0.0, 0.02};
constexpr double kPodMass = 0.08;
constexpr double kPodRadius = 0.03;
// Rotor k's site, and its pod's centre (the same point). Front rotors at z = 0.06, rear at 0.09.
constexpr double kRotor[4][3] = {
    {-0.14, -0.18, 0.09}, {-0.14, 0.18, 0.09}, {0.15, 0.12, 0.06}, {0.15, -0.12, 0.06}};
constexpr double kYaw[4] = {-0.0201, 0.0201, -0.0201, 0.0201};

// With pods_as_bodies, each pod and its site sit in a child body turned 90 degrees about z, at
// 0.02 m along the child's x (so at the same point of B only if the rotation is composed).
std::string X2Style(double core_mass = kCoreMass, const std::string& extra_world = "",
                    bool pods_as_bodies = false) {
  std::string xml = R"(<mujoco model="x2_style">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <default>
    <default class="x2">
      <geom contype="0" conaffinity="0"/>
      <motor ctrllimited="true" ctrlrange="0 13"/>
    </default>
  </default>
  <worldbody>
    <body name="x2" pos="0 0 0.5" childclass="x2">
      <freejoint/>
      <geom name="core" type="box" size=")" +
                    std::to_string(kCoreHalf[0]) + " " + std::to_string(kCoreHalf[1]) + " " +
                    std::to_string(kCoreHalf[2]) + R"(" pos=")" + std::to_string(kCorePos[0]) +
                    " " + std::to_string(kCorePos[1]) + " " + std::to_string(kCorePos[2]) +
                    R"(" mass=")" + std::to_string(core_mass) + R"("/>
)";
  for (int k = 0; k < 4; ++k) {
    const std::string pos = std::to_string(kRotor[k][0]) + " " + std::to_string(kRotor[k][1]) +
                            " " + std::to_string(kRotor[k][2]);
    const std::string pod = "<geom type=\"sphere\" size=\"" + std::to_string(kPodRadius) +
                            "\" mass=\"" + std::to_string(kPodMass) + "\" pos=\"";
    const std::string site = "<site name=\"thrust" + std::to_string(k + 1) + "\" pos=\"";
    if (pods_as_bodies) {
      xml += "      <body euler=\"0 0 90\" pos=\"" + std::to_string(kRotor[k][0]) + " " +
             std::to_string(kRotor[k][1] - 0.02) + " " + std::to_string(kRotor[k][2]) + "\">" +
             pod + "0.02 0 0\"/>" + site + "0.02 0 0\"/></body>\n";
    } else {
      xml += "      " + pod + pos + "\"/>" + site + pos + "\"/>\n";
    }
  }
  xml += "    </body>\n" + extra_world + "  </worldbody>\n  <actuator>\n";
  for (int k = 0; k < 4; ++k) {
    xml += "    <motor class=\"x2\" name=\"thrust" + std::to_string(k + 1) + "\" site=\"thrust" +
           std::to_string(k + 1) + "\" gear=\"0 0 1 0 0 " + std::to_string(kYaw[k]) + "\"/>\n";
  }
  return xml + "  </actuator>\n</mujoco>\n";
}

// ---------------------------------------------------------------------------------------------
// A Crazyflie-style vehicle: an explicit inertial, one body-thrust motor and three moment motors
// on one site, RK4.
constexpr double kCfMass = 0.027;
constexpr double kCfInertia[3] = {2.3951e-5, 2.3951e-5, 3.2347e-5};
constexpr double kCfMomentGear = -1e-5;  // N m per ctrl unit, ctrlrange -1..1

std::string CrazyflieStyle(const std::string& actuators = "") {
  const std::string default_actuators = R"(
    <motor name="body_thrust" site="actuation" ctrlrange="0 0.35" gear="0 0 1 0 0 0"/>
    <motor name="x_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 -1e-5 0 0"/>
    <motor name="y_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 0 -1e-5 0"/>
    <motor name="z_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 0 0 -1e-5"/>)";
  return R"(<mujoco model="cf_style">
  <compiler inertiafromgeom="false"/>
  <option timestep="0.004" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <motor ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="cf2" pos="0 0 0.1">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.027" diaginertia="2.3951e-5 2.3951e-5 3.2347e-5"/>
      <geom type="box" size="0.04 0.04 0.01" contype="0" conaffinity="0"/>
      <site name="actuation"/>
    </body>
  </worldbody>
  <actuator>)" +
         (actuators.empty() ? default_actuators : actuators) + R"(
  </actuator>
</mujoco>
)";
}

// X2-style mass properties in closed form: box I = m/3 (b^2 + c^2, ...), sphere I = 2/5 m r^2,
// each moved to the common centre of mass by the parallel-axis term m (|d|^2 1 - d d^T).
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

MassProperties X2ClosedForm() {
  MassProperties p;
  const Eigen::Vector3d core(kCorePos[0], kCorePos[1], kCorePos[2]);
  p.mass = kCoreMass + 4 * kPodMass;
  p.com = kCoreMass * core;
  for (const auto& r : kRotor) p.com += kPodMass * Eigen::Vector3d(r[0], r[1], r[2]);
  p.com /= p.mass;
  const double a2 = kCoreHalf[0] * kCoreHalf[0];
  const double b2 = kCoreHalf[1] * kCoreHalf[1];
  const double c2 = kCoreHalf[2] * kCoreHalf[2];
  auto shift = [&](double m, const Eigen::Vector3d& at) -> Eigen::Matrix3d {
    const Eigen::Vector3d d = at - p.com;
    return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  p.inertia = Eigen::Vector3d(b2 + c2, a2 + c2, a2 + b2).asDiagonal();
  p.inertia *= kCoreMass / 3.0;
  p.inertia += shift(kCoreMass, core);
  for (const auto& r : kRotor) {
    p.inertia += 0.4 * kPodMass * kPodRadius * kPodRadius * Eigen::Matrix3d::Identity() +
                 shift(kPodMass, Eigen::Vector3d(r[0], r[1], r[2]));
  }
  return p;
}

std::string RefusalOf(const std::string& xml) {
  const MjModelPtr model = CompileMjcf(xml);
  try {
    ReadMjVehicle(*model);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "ReadMjVehicle accepted the model:\n" << xml;
  return "";
}

// Commanded wrenches [T, M_B] around hover, within every test vehicle's ctrlrange.
Eigen::Vector4d Wrench(double weight_n, double moment_scale_n_m, int i) {
  const double s = moment_scale_n_m;
  const Eigen::Vector4d cases[] = {{weight_n, 0, 0, 0},
                                   {1.2 * weight_n, 0.3 * s, -0.2 * s, 0.1 * s},
                                   {0.8 * weight_n, -0.25 * s, 0.4 * s, -0.3 * s},
                                   {weight_n, 0, 0, 0.5 * s}};
  return cases[i];
}

// The wrench about the centre of mass, in B, that MuJoCo applies: for a free joint
// qfrc_actuator holds the world force (0..2) and the body-frame moment about the body's origin
// (3..5); so F_B = R_WB^T f_W and M_c = M_o - c x F_B.
Eigen::Vector4d MujocoWrench(const mjData& d, const Eigen::Matrix3d& R_WB,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d force_B = R_WB.transpose() * Eigen::Vector3d(d.qfrc_actuator);
  const Eigen::Vector3d moment_B = Eigen::Vector3d(d.qfrc_actuator + 3) - c.cross(force_B);
  // The thrust is along z_B only: the lateral force in B must vanish (checked by the caller).
  Eigen::Vector4d w;
  w << force_B.z(), moment_B;
  return w;
}

// Sets ctrl from the mixer for each commanded wrench on a tilted vehicle and compares what
// mj_fwdActuation makes of it with the command.
void ExpectMixerMatchesMujoco(const mjModel& model, const MjVehicle& v, double moment_scale_n_m) {
  const MjDataPtr data = MakeMjData(model);
  mjData& d = *data;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 3).normalized()));
  d.qpos[3] = q.w();
  d.qpos[4] = q.x();
  d.qpos[5] = q.y();
  d.qpos[6] = q.z();
  mj_forward(&model, &d);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector4d command = Wrench(v.weight_n(), moment_scale_n_m, i);
    const Eigen::VectorXd u = v.ControlFor(command[0], command.tail<3>());
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      // MuJoCo clamps ctrl to ctrlrange: a command outside it would not test the mixer.
      ASSERT_GE(u[j], v.ctrl_min[j]) << "case " << i << " actuator " << j;
      ASSERT_LE(u[j], v.ctrl_max[j]) << "case " << i << " actuator " << j;
      d.ctrl[v.actuator_ids[static_cast<size_t>(j)]] = u[j];
    }
    mj_fwdActuation(&model, &d);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d force_B = R.transpose() * Eigen::Vector3d(d.qfrc_actuator);
    const Eigen::Vector4d applied = MujocoWrench(d, R, v.com_B_m);
    // Observed residuals are rounding: up to 9e-16 N and 2e-15 N m for the X2 style, 3e-17 N
    // and 2e-21 N m for the Crazyflie style. 1e-12 of the thrust and 1e-10 of the moment scale
    // leave room; a lever arm wrong by 1 mm would be off by 1e-3 N m per newton of thrust.
    EXPECT_LT(force_B.head<2>().norm(), 1e-12 * command[0]) << "case " << i;
    EXPECT_NEAR(applied[0], command[0], 1e-12 * command[0]) << "case " << i;
    EXPECT_LT((applied.tail<3>() - command.tail<3>()).norm(), 1e-10 * moment_scale_n_m)
        << "case " << i << "\n applied " << applied.tail<3>().transpose() << "\n command "
        << command.tail<3>().transpose();
  }
}

// ---------------------------------------------------------------------------------------------

// The X2 style twice: one body with five geoms (MuJoCo combines them into one inertial frame),
// and its pods in child bodies (ReadMjVehicle combines the subtree's bodies).
class X2StyleTest : public MjVehicleTest, public ::testing::WithParamInterface<bool> {};
INSTANTIATE_TEST_SUITE_P(OneBodyAndPodBodies, X2StyleTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "PodsInChildBodies" : "OneBody");
                         });

TEST_P(X2StyleTest, MassAndInertiaAreTheClosedFormOfItsGeoms) {
  const MjModelPtr model = CompileMjcf(X2Style(kCoreMass, "", GetParam()));
  const MjVehicle v = ReadMjVehicle(*model);
  ASSERT_EQ(model->nbody, GetParam() ? 6 : 2);
  const MassProperties p = X2ClosedForm();
  EXPECT_EQ(v.body_name, "'x2'");
  // MJCF numbers pass through text with 6 decimals (std::to_string): exact for these values.
  EXPECT_NEAR(v.mass_kg, p.mass, 1e-12);
  EXPECT_NEAR(v.mass_kg, model->body_subtreemass[v.body_id], 1e-15);
  EXPECT_LT((v.com_B_m - p.com).norm(), 1e-12) << v.com_B_m.transpose() << "\n"
                                               << p.com.transpose();
  // The two rotor heights give a product of inertia J_xz: the full tensor, not a diagonal.
  EXPECT_FALSE(v.inertia_is_diagonal);
  EXPECT_GT(std::abs(p.inertia(0, 2)), 1e-4);
  // Observed difference 1e-17 kg m^2 (MuJoCo stores principal moments and a quaternion); the
  // tolerance is 1e-12 of the largest entry.
  EXPECT_LT((v.inertia_B_kg_m2 - p.inertia).cwiseAbs().maxCoeff(), 1e-12 * p.inertia.maxCoeff())
      << "read\n"
      << v.inertia_B_kg_m2 << "\nclosed form\n"
      << p.inertia;
}

TEST_P(X2StyleTest, RotorsAreReadFromTheirSitesAndGears) {
  const MjModelPtr model = CompileMjcf(X2Style(kCoreMass, "", GetParam()));
  const MjVehicle v = ReadMjVehicle(*model);
  EXPECT_EQ(v.actuation, MjActuation::kPerRotor);
  EXPECT_STREQ(MjActuationName(v.actuation), "per_rotor");
  ASSERT_EQ(v.rotors.size(), 4U);
  for (size_t k = 0; k < 4; ++k) {
    const MjRotor& r = v.rotors[k];
    EXPECT_EQ(r.actuator_name, "'thrust" + std::to_string(k + 1) + "'");
    EXPECT_LT((r.position_B_m - Eigen::Vector3d(kRotor[k][0], kRotor[k][1], kRotor[k][2])).norm(),
              1e-15);
    EXPECT_DOUBLE_EQ(r.yaw_moment_per_thrust_m, kYaw[k]);
    EXPECT_DOUBLE_EQ(r.thrust_per_ctrl_n, 1.0);
    EXPECT_DOUBLE_EQ(r.min_thrust_n, 0.0);
    EXPECT_DOUBLE_EQ(r.max_thrust_n, 13.0);
  }
  EXPECT_DOUBLE_EQ(v.max_thrust_n, 52.0);
  EXPECT_NEAR(v.thrust_to_weight(), 52.0 / (1.325 * kG), 1e-12);
  // Column k of A is [1, y_k - c_y, -(x_k - c_x), s_k]: the lever arm from the centre of mass.
  const Eigen::Vector3d c = X2ClosedForm().com;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector4d expected(1.0, kRotor[k][1] - c.y(), -(kRotor[k][0] - c.x()), kYaw[k]);
    EXPECT_LT((v.allocation.col(k) - expected).norm(), 1e-12) << "rotor " << k + 1;
  }
  EXPECT_LT((v.allocation * v.mixer - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST_P(X2StyleTest, MixerGivesTheCommandedWrenchInMujoco) {
  const MjModelPtr model = CompileMjcf(X2Style(kCoreMass, "", GetParam()));
  const MjVehicle v = ReadMjVehicle(*model);
  ExpectMixerMatchesMujoco(*model, v, 0.2);
}

TEST_F(MjVehicleTest, CrazyflieStyleMassInertiaAndWrenchActuation) {
  const MjModelPtr model = CompileMjcf(CrazyflieStyle());
  const MjVehicle v = ReadMjVehicle(*model);
  EXPECT_EQ(v.body_name, "'cf2'");
  EXPECT_DOUBLE_EQ(v.mass_kg, kCfMass);
  EXPECT_LT(v.com_B_m.norm(), 1e-15);
  EXPECT_TRUE(v.inertia_is_diagonal);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(v.inertia_B_kg_m2(i, i), kCfInertia[i], 1e-12 * kCfInertia[i]) << "axis " << i;
  }
  EXPECT_EQ(v.actuation, MjActuation::kWrench);
  EXPECT_STREQ(MjActuationName(v.actuation), "wrench");
  EXPECT_TRUE(v.rotors.empty());
  ASSERT_EQ(v.actuator_names.size(), 4U);
  EXPECT_EQ(v.actuator_names[0], "'body_thrust'");
  EXPECT_DOUBLE_EQ(v.ctrl_max[0], 0.35);
  EXPECT_DOUBLE_EQ(v.ctrl_min[1], -1.0);
  EXPECT_DOUBLE_EQ(v.max_thrust_n, 0.35);
  // A = diag(1, g, g, g) with g the moment gear: thrust and moments at one point, the centre of
  // mass.
  Eigen::Matrix4d expected =
      Eigen::Vector4d(1.0, kCfMomentGear, kCfMomentGear, kCfMomentGear).asDiagonal();
  EXPECT_LT((v.allocation - expected).norm(), 1e-20);
  ExpectMixerMatchesMujoco(*model, v, 1e-5);
}

// Hover control: the thrust along z_B is m g and, level, MuJoCo's acceleration is zero.
TEST_F(MjVehicleTest, HoverControlHoldsTheWeight) {
  for (const std::string& xml : {X2Style(), CrazyflieStyle()}) {
    const MjModelPtr model = CompileMjcf(xml);
    const MjVehicle v = ReadMjVehicle(*model);
    const MjDataPtr data = MakeMjData(*model);
    const Eigen::VectorXd u = v.HoverControl();
    for (Eigen::Index j = 0; j < u.size(); ++j)
      data->ctrl[v.actuator_ids[static_cast<size_t>(j)]] = u[j];
    mj_forward(model.get(), data.get());
    EXPECT_NEAR(data->qfrc_actuator[2], v.mass_kg * kG, 1e-12 * v.mass_kg * kG) << v.body_name;
    // qacc: gravity cancelled and no moment about the centre of mass. Observed up to 1.3e-13;
    // a lever arm wrong by 1 mm would give more than 1 rad/s^2 on either vehicle.
    for (int i = 0; i < 6; ++i)
      EXPECT_LT(std::abs(data->qacc[i]), 1e-9) << v.body_name << " dof " << i;
  }
}

TEST_F(MjVehicleTest, RefusesAModelWithoutAFreeBody) {
  std::string xml = X2Style();
  xml.replace(xml.find("<freejoint/>"), 12, "");
  const std::string why = RefusalOf(xml);
  EXPECT_NE(why.find("no body has a free joint"), std::string::npos) << why;
  EXPECT_NE(why.find("expected exactly one free body"), std::string::npos) << why;
}

TEST_F(MjVehicleTest, RefusesTwoFreeBodiesAndNamesThem) {
  const std::string why = RefusalOf(X2Style(
      kCoreMass,
      "    <body name=\"payload\" pos=\"1 0 0\"><freejoint/><geom size=\"0.1\"/></body>\n"));
  EXPECT_NE(why.find("2 bodies have a free joint ('x2', 'payload')"), std::string::npos) << why;
}

TEST_F(MjVehicleTest, RefusesAVehicleWithoutAThrustActuator) {
  const std::string why = RefusalOf(CrazyflieStyle(R"(
    <motor name="x_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 1 0 0"/>
    <motor name="y_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 0 1 0"/>
    <motor name="z_moment" site="actuation" ctrlrange="-1 1" gear="0 0 0 0 0 1"/>)"));
  EXPECT_NE(why.find("no thrust actuator"), std::string::npos) << why;
  EXPECT_NE(why.find("3 pure moments ('x_moment', 'y_moment', 'z_moment')"), std::string::npos)
      << why;
  EXPECT_NE(why.find("expected either three or more rotor motors"), std::string::npos) << why;
}

TEST_F(MjVehicleTest, RefusesAVehicleTooHeavyToHover) {
  // 4 x 13 N = 52 N of thrust against (6 + 0.32) kg x 9.81 m/s^2 = 62 N.
  const std::string why = RefusalOf(X2Style(6.0));
  EXPECT_NE(why.find("cannot hover"), std::string::npos) << why;
  EXPECT_NE(why.find("52 N"), std::string::npos) << why;
}

TEST_F(MjVehicleTest, RefusesARotorWhoseForceIsNotAlongBodyZ) {
  std::string xml = X2Style();
  const std::string site = "<site name=\"thrust1\" pos=";
  xml.replace(xml.find(site), site.size(), "<site name=\"thrust1\" euler=\"10 0 0\" pos=");
  const std::string why = RefusalOf(xml);
  EXPECT_NE(why.find("actuator 'thrust1'"), std::string::npos) << why;
  EXPECT_NE(why.find("expected a force along the body's +z axis"), std::string::npos) << why;
}

// The centre of mass 1 cm off the thrust's line: holding the vehicle level takes a pitch moment
// of m g x 0.01 m = 2.6e-3 N m, beyond the moment motor's 1e-5 N m, though 0.35 N of thrust lifts
// 0.265 N.
TEST_F(MjVehicleTest, RefusesAHoverThatNeedsAControlOutsideItsRange) {
  std::string xml = CrazyflieStyle();
  const std::string inertial = "<inertial pos=\"0 0 0\"";
  xml.replace(xml.find(inertial), inertial.size(), "<inertial pos=\"0.01 0 0\"");
  const std::string why = RefusalOf(xml);
  EXPECT_NE(why.find("cannot hover: actuator 'y_moment' needs ctrl"), std::string::npos) << why;
  EXPECT_NE(why.find("outside its ctrlrange [-1, 1]"), std::string::npos) << why;
}

}  // namespace
}  // namespace formsim
