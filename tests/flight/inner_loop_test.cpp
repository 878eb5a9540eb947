#include "formsim/flight/inner_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace formsim {
namespace {

TEST(InnerLoopTest, PresetsAndTheirTimeConstants) {
  EXPECT_DOUBLE_EQ(InnerLoopPresetVelocityTimeConstant("report"), 10.0);  // k_v = 0.1 1/s
  EXPECT_DOUBLE_EQ(InnerLoopPresetVelocityTimeConstant("tuned"), 1.0);
  for (const std::string& name : InnerLoopPresetNames())
    EXPECT_NO_THROW(InnerLoopPreset(name).Validate());
  try {
    InnerLoopPreset("aggressive");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dynamic.inner_loop"), std::string::npos) << m;
    EXPECT_NE(m.find("report, tuned"), std::string::npos) << m;
  }
}

TEST(InnerLoopTest, ValidateNamesTheScenarioKey) {
  InnerLoopParams p;
  p.velocity_time_constant_s = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("dynamic.velocity_time_constant_s:", 0), 0u) << e.what();
  }
  p = InnerLoopParams();
  p.max_tilt_deg = 90.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(InnerLoopTest, LevelHoverAtTheSetPointAsksForTheWeightOnEveryRotor) {
  for (RotorLayout layout : {RotorLayout::kPlus, RotorLayout::kX}) {
    Airframe a;
    a.layout = layout;
    InnerLoop loop(a, InnerLoopPreset("tuned"), 9.81);
    loop.Reset(4.0, /*airborne=*/true);
    VehicleState s;
    s.p_W_m = Eigen::Vector3d(1.0, 2.0, 4.0);
    InnerLoopSetpoint sp;
    sp.altitude_m = 4.0;
    const InnerLoopOutput out = loop.Update(s, sp, 0.002);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(out.rotor_thrusts_n[k], a.mass_kg * 9.81 / 4.0, 1e-12);
  }
}

TEST(InnerLoopTest, HorizontalLoopWaitsForTakeOffAndTiltIsLimited) {
  const Airframe a;
  InnerLoopParams p = InnerLoopPreset("tuned");
  p.max_tilt_deg = 20.0;
  InnerLoop loop(a, p, 9.81);
  loop.Reset(0.02);
  VehicleState s;
  s.p_W_m.z() = 0.02;
  InnerLoopSetpoint sp;
  sp.altitude_m = 4.0;
  sp.v_ref_W_xy_mps = Eigen::Vector2d(50.0, 0.0);  // would need a huge tilt
  InnerLoopOutput out = loop.Update(s, sp, 0.002);
  EXPECT_FALSE(loop.airborne());
  EXPECT_EQ(out.a_des_W_mps2.head<2>(), Eigen::Vector2d::Zero());
  s.p_W_m.z() = 0.02 + p.takeoff_clearance_m;
  out = loop.Update(s, sp, 0.002);
  EXPECT_TRUE(loop.airborne());
  EXPECT_GT(out.a_des_W_mps2.x(), 0.0);
  const double tilt_deg = std::acos(out.R_WD(2, 2)) * 180.0 / M_PI;
  EXPECT_NEAR(tilt_deg, 20.0, 1e-9);
  // East is W x: the desired body z leans towards +x.
  EXPECT_GT(out.R_WD(0, 2), 0.0);
}

}  // namespace
}  // namespace formsim
