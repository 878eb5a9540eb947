// Importing an MJCF airframe: the test files of tests/mujoco/data (an X2-style per-rotor frame
// with assetdir, classes and a mesh; a Crazyflie-style wrench frame with an explicit inertial and
// RK4), the rewrites, the team scene MuJoCo compiles from them, and the refusals.
#include "formsim/mujoco/mjcf_import.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "formsim/flight/inner_loop.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

class MjcfImportTest : public testing::MujocoTest {};

std::string DataFile(const std::string& name) {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/mujoco/data/" + name;
}

bool Contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const std::string& l : lines) {
    if (l.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST_F(MjcfImportTest, XStyleFileReadsItsVehicleAndListsItsRewrites) {
  const MjcfAirframe a = ImportMjcfAirframe(DataFile("x_style/quad.xml"));
  EXPECT_EQ(a.name, "x-style quad");
  // Mass from the geoms: the core box 0.5 kg and four rotor discs of 0.2 kg (the mesh and the
  // arms are massless by the class default).
  EXPECT_NEAR(a.vehicle.mass_kg, 1.3, 1e-12);
  EXPECT_EQ(a.vehicle.actuation, MjActuation::kPerRotor);
  EXPECT_EQ(a.vehicle.rotors.size(), 4U);
  EXPECT_TRUE(Contains(a.rewrites, "assetdir=\"meshes\""));
  EXPECT_TRUE(Contains(a.rewrites, "<sensor> not copied"));
  EXPECT_TRUE(Contains(a.rewrites, "<keyframe> not copied"));
  EXPECT_TRUE(Contains(a.rewrites, "timestep=\"0.01\""));
  EXPECT_TRUE(Contains(a.rewrites, "name=\"lamp\""));
  // Collision geoms: the core box (unnamed in the file: geom_4) and the four discs.
  ASSERT_EQ(a.collision_geoms.size(), 5U);
  EXPECT_EQ(a.collision_geoms[0], "geom_4");
  EXPECT_EQ(a.collision_geoms[1], "prop1");
  // Span: the discs' outer edges, rotor hub at (-0.15, -0.17) from a centre of mass at x = y = 0
  // (the layout is symmetric in x and y), radius 0.11.
  EXPECT_NEAR(a.span_m, 2.0 * (std::hypot(0.15, 0.17) + 0.11), 1e-4);
  // Resting: the lowest collision point is the core box's bottom, 0.04 - 0.03 = 0.01 above B.
  EXPECT_NEAR(a.resting_height_m, -0.01, 1e-12);
}

TEST_F(MjcfImportTest, TeamSceneCompilesWithPrefixedNames) {
  const MjcfAirframe a = ImportMjcfAirframe(DataFile("x_style/quad.xml"));
  SceneOptions o;
  o.initial_positions_ne_m = TeamMatrix::Zero(3, 2);
  o.initial_positions_ne_m << 0, 0, 2, 0, 0, 2;
  const std::string xml = BuildMjcfSceneXml(a, o);
  const MjModelPtr m = CompileMjcf(xml);
  EXPECT_EQ(m->nu, 12);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "quad_3"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_JOINT, "quad_3_joint"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, "quad_2_thrust4"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_ACTUATOR, MjcfActuatorName(a, 1, 3).c_str()), 0);
  EXPECT_EQ(m->npair, 15);
  EXPECT_EQ(m->nmesh, 1);
}


TEST_F(MjcfImportTest, WrenchStyleFileKeepsItsInertialAndNotesItsIntegrator) {
  const MjcfAirframe a = ImportMjcfAirframe(DataFile("wrench_style/micro.xml"));
  EXPECT_EQ(a.vehicle.actuation, MjActuation::kWrench);
  EXPECT_NEAR(a.vehicle.mass_kg, 0.03, 1e-15);
  EXPECT_NEAR(a.vehicle.inertia_B_kg_m2(0, 0), 1.6e-5, 1e-18);
  EXPECT_NEAR(a.vehicle.inertia_B_kg_m2(2, 2), 2.9e-5, 1e-18);
  EXPECT_NEAR(a.Summary().rotor_speed_max_rad_s * a.Summary().rotor_speed_max_rad_s * 4.0,
              a.vehicle.max_thrust_n, 1e-15);
  EXPECT_TRUE(Contains(a.rewrites, "integrator=\"RK4\"> replaced by the scenario's integrator"));
  // meshdir "../x_style/meshes", from the file's folder.
  EXPECT_TRUE(Contains(a.rewrites, "tests/mujoco/data/x_style/meshes/"));
  EXPECT_NEAR(a.Summary().span_m(), a.span_m, 1e-15);
}

// The mixer against MuJoCo's actuator forces: a commanded wrench in, the controls A^+ w out,
// MuJoCo's qfrc_actuator on the free joint (a world force at B's origin and a moment about it in
// B) turned into thrust and moment about the centre of mass, back to the same wrench. At hover,
// the controls hold the weight: zero linear and angular acceleration. Tolerances: rounding of
// sums of a few terms of size 10 (N), observed below 1e-14; allow 1e-10.
TEST_F(MjcfImportTest, MixerGivesTheCommandedWrenchThroughMujocosActuatorForces) {
  for (const char* file : {"x_style/quad.xml", "wrench_style/micro.xml"}) {
    const MjcfAirframe a = ImportMjcfAirframe(DataFile(file));
    const MjVehicle& v = a.vehicle;
    const MjModelPtr m = CompileMjcf(a.vehicle_xml);
    MjDataPtr d = MakeMjData(*m);
    const int dof = m->jnt_dofadr[m->body_jntadr[v.body_id]];
    const double g = v.weight_n();
    const double arm = v.actuation == MjActuation::kPerRotor ? 0.1 : 1e-3;  // moments in range
    for (const Eigen::Vector4d& w : {Eigen::Vector4d(g, 0, 0, 0), Eigen::Vector4d(1.2 * g, 0.01 * g * arm, -0.02 * g * arm, 0.001 * g * arm),
                                    Eigen::Vector4d(0.8 * g, -0.03 * g * arm, 0.0, -0.002 * g * arm)}) {
      const Eigen::VectorXd u = v.ControlFor(w[0], w.tail<3>());
      for (Eigen::Index k = 0; k < u.size(); ++k) {
        ASSERT_GE(u[k], v.ctrl_min[k]) << file;
        ASSERT_LE(u[k], v.ctrl_max[k]) << file;
        d->ctrl[v.actuator_ids[static_cast<size_t>(k)]] = u[k];
      }
      mj_forward(m.get(), d.get());
      const Eigen::Matrix3d R_WB =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * v.body_id);
      const Eigen::Vector3d F_B = R_WB.transpose() * Eigen::Vector3d(d->qfrc_actuator + dof);
      const Eigen::Vector3d M_origin_B(d->qfrc_actuator + dof + 3);
      const Eigen::Vector3d M_com_B = M_origin_B - v.com_B_m.cross(F_B);
      const double scale = std::max(1.0, g);
      EXPECT_NEAR(F_B.x(), 0.0, 1e-10 * scale) << file;
      EXPECT_NEAR(F_B.y(), 0.0, 1e-10 * scale) << file;
      EXPECT_NEAR(F_B.z(), w[0], 1e-10 * scale) << file;
      EXPECT_LT((M_com_B - w.tail<3>()).norm(), 1e-10 * scale)
          << file << ": commanded " << w.tail<3>().transpose() << ", MuJoCo " << M_com_B.transpose();
      if (w[1] == 0.0 && w[0] == g) {
        // Hover: T = m g and no moment, so MuJoCo accelerates the body neither way.
        for (int k = 0; k < 6; ++k) EXPECT_NEAR(d->qacc[dof + k], 0.0, 1e-9) << file << " dof " << k;
      }
    }
  }
}

// A per-rotor X vehicle of mass m, everything scaled with it: arm L = 0.17 (m / 1.5)^(1/3) m, an
// explicit inertial (J = m L^2 (0.25, 0.25, 0.45)), rotors of 0.6 m g each (thrust-to-weight
// 2.4), yaw moment 0.1 L per newton.
std::string ScaledQuad(double m) {
  const double L = 0.17 * std::cbrt(m / 1.5);
  const double J = m * L * L;
  const double f = 0.6 * m * 9.81;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"scaled\">\n  <compiler autolimits=\"true\"/>\n  <worldbody>\n"
    << "    <body name=\"v\" pos=\"0 0 0.1\">\n      <freejoint/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << m << "\" diaginertia=\"" << 0.25 * J << " "
    << 0.25 * J << " " << 0.45 * J << "\"/>\n"
    << "      <geom type=\"box\" size=\"" << 0.3 * L << " " << 0.3 * L << " " << 0.1 * L
    << "\" mass=\"0\"/>\n";
  const double s[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (int k = 0; k < 4; ++k) {
    x << "      <site name=\"r" << k << "\" pos=\"" << s[k][0] * L / std::sqrt(2.0) << " "
      << s[k][1] * L / std::sqrt(2.0) << " 0\"/>\n";
  }
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  for (int k = 0; k < 4; ++k) {
    x << "    <motor site=\"r" << k << "\" gear=\"0 0 1 0 0 " << (k % 2 == 0 ? 0.1 : -0.1) * L
      << "\" ctrlrange=\"0 " << f << "\"/>\n";
  }
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

// Time for a response starting at @p from to cover 63.2% of its way to @p to (linear
// interpolation between samples), s.
double RiseTime(const std::vector<double>& t, const std::vector<double>& y, double from,
                double to) {
  const double target = from + (1.0 - std::exp(-1.0)) * (to - from);
  for (size_t k = 1; k < y.size(); ++k) {
    if ((y[k] - target) * (to - from) >= 0.0) {
      const double f = (target - y[k - 1]) / (y[k] - y[k - 1]);
      return t[k - 1] + f * (t[k] - t[k - 1]);
    }
  }
  return NAN;
}

// The "tuned" preset's closed loop is the same for a 30 g and a 1.5 kg vehicle: the velocity
// step's 63% time (first order, tau_v = 1 s) and the altitude step's (critically damped at
// 2 rad/s: 1 - (1 + w t) e^(-w t) = 1 - 1/e at w t = 2.146, t = 1.073 s) agree within 5%.
TEST_F(MjcfImportTest, TunedPresetGivesTheSameTimeConstantsAtAnyMass) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "formsim_mjcf_scaling_test";
  std::filesystem::create_directories(dir);
  std::vector<double> velocity_tau;
  std::vector<double> altitude_tau;
  for (const double mass : {0.03, 1.5}) {
    const std::string path = (dir / ("quad_" + std::to_string(mass) + ".xml")).string();
    std::ofstream(path) << ScaledQuad(mass);
    const auto a = std::make_shared<const MjcfAirframe>(ImportMjcfAirframe(path));
    ASSERT_NEAR(a->vehicle.mass_kg, mass, 1e-15);
    DynamicPlantConfig c;
    c.airframe = a->Summary();
    c.mjcf = a;
    c.inner_loop = InnerLoopPreset("tuned");
    c.initial_altitude_m = 3.5;  // hovering, 0.5 m below the set-point
    c.takeoff_altitude_m = 4.0;
    DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
    const double speed = 0.5;
    TeamMatrix v_ref(1, 2);
    v_ref << speed, 0.0;  // north
    std::vector<double> t{0.0};
    std::vector<double> v_north{0.0};
    std::vector<double> z{3.5};
    for (int k = 1; k <= 500; ++k) {
      ASSERT_FALSE(plant.Step(v_ref, 0.01)) << "mass " << mass;
      t.push_back(0.01 * k);
      v_north.push_back(plant.velocities_ne_mps()(0, 0));
      z.push_back(plant.vehicle_state(0).p_W_m.z());
    }
    velocity_tau.push_back(RiseTime(t, v_north, 0.0, speed));
    altitude_tau.push_back(RiseTime(t, z, 3.5, 4.0));
  }
  std::cout << "63% times: velocity " << velocity_tau[0] << " s, " << velocity_tau[1]
            << " s; altitude " << altitude_tau[0] << " s, " << altitude_tau[1] << " s\n";
  EXPECT_NEAR(velocity_tau[0] / velocity_tau[1], 1.0, 0.05);
  EXPECT_NEAR(altitude_tau[0] / altitude_tau[1], 1.0, 0.05);
  // And both near the preset's own: the attitude loop's lag (the tilt comes before the
  // acceleration) adds to tau_v, observed 0.113 s at both masses; allow 0.15 s.
  EXPECT_NEAR(velocity_tau[1], 1.0, 0.15);
  EXPECT_NEAR(altitude_tau[1], 1.073, 0.05);
  std::filesystem::remove_all(dir);
}

// dynamic.motor_time_constant_s: every actuator of the team scene a <general> filter with that
// lag (an activation each), the same gain; the hover control still holds the weight.
TEST_F(MjcfImportTest, MotorLagMakesFilteredActuatorsOfTheSameGain) {
  const MjcfAirframe a = ImportMjcfAirframe(DataFile("x_style/quad.xml"));
  SceneOptions o;
  o.initial_positions_ne_m = TeamMatrix::Zero(2, 2);
  o.initial_positions_ne_m << 0, 0, 3, 0;
  const MjModelPtr m = CompileMjcf(BuildMjcfSceneXml(a, o, 0.05));
  ASSERT_EQ(m->nu, 8);
  EXPECT_EQ(m->na, 8);
  for (int k = 0; k < m->nu; ++k) {
    EXPECT_EQ(m->actuator_dyntype[k], mjDYN_FILTER);
    EXPECT_DOUBLE_EQ(m->actuator_dynprm[k * mjNDYN], 0.05);
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[k * mjNGAIN], 1.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * k + 1], 13.0);  // from the class default
  }
}

}  // namespace
}  // namespace formsim
