#include "formsim/flight/inner_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "formsim/core/format.hpp"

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

TEST(InnerLoopTest, ValidateNamesTheField) {
  InnerLoopParams p;
  p.velocity_time_constant_s = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("inner loop velocity_time_constant_s: must be in (0, 100], got 0", 0), 0u) << e.what();
  }
  p = InnerLoopParams();
  p.max_tilt_deg = 90.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

// Every number of InnerLoopParams is a row of its field table (the table is how Validate reaches
// it), so the loop covers them all; the one bool is checked by hand.
TEST(InnerLoopTest, DefaultsAreTheReportPresetFieldByField) {
  InnerLoopParams defaults;
  InnerLoopParams report = InnerLoopPreset("report");
  for (const InnerLoopField& f : InnerLoopFieldTable()) {
    EXPECT_EQ(f.field(defaults), f.field(report)) << f.name;
  }
  EXPECT_EQ(defaults.drag_compensation, report.drag_compensation);
  EXPECT_EQ(defaults.gravity_estimate.enabled, report.gravity_estimate.enabled);
  EXPECT_EQ(defaults.gravity_estimate.initial_mps2, report.gravity_estimate.initial_mps2);
  EXPECT_EQ(defaults.gravity_estimate.climb_rate_gain_per_s2,
            report.gravity_estimate.climb_rate_gain_per_s2);
  EXPECT_EQ(defaults.gravity_estimate.altitude_gain_per_s3,
            report.gravity_estimate.altitude_gain_per_s3);
}

// The report preset's attitude gains are the reference program's k_R = 5e-3 N m and k_w = 1e-2
// N m s over its inertia, J_xx = 7.5e-3 and J_zz = 1.3e-2 kg m^2 (reference-implementation.md).
// 5e-3, 7.5e-3 and 1.3e-2 are not exact in binary: the quotients are within an ulp or two
// (2.2e-16 here) of the exact fractions, hence 1e-15.
TEST(InnerLoopTest, ReportAttitudeGainsAreTheReferenceGainsOverItsInertia) {
  const AttitudeGains g = InnerLoopPreset("report").attitude;
  EXPECT_NEAR(g.roll_pitch_gain_per_s2, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(g.roll_pitch_rate_gain_per_s, 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(g.yaw_gain_per_s2, 5.0 / 13.0, 1e-15);
  EXPECT_NEAR(g.yaw_rate_gain_per_s, 10.0 / 13.0, 1e-15);
}

// Validate applies the range of each row to its field: just outside is refused naming the field,
// the end itself when closed is accepted.
TEST(InnerLoopTest, ValidateUsesTheRangeOfEveryOverridingKey) {
  for (const InnerLoopField& row : InnerLoopFieldTable()) {
    const std::string key = std::string("inner loop ") + row.name;
    for (const double end : {row.range.lo, row.range.hi}) {
      if (!std::isfinite(end)) continue;
      const bool open = end == row.range.lo ? row.range.lo_open : row.range.hi_open;
      const double outside = end == row.range.lo ? std::nextafter(end, -1e300)
                                                 : std::nextafter(end, 1e300);
      InnerLoopParams p = InnerLoopPreset("tuned");
      row.field(p) = end;
      if (open) {
        EXPECT_THROW(p.Validate(), std::invalid_argument) << key << " = " << end;
      } else {
        EXPECT_NO_THROW(p.Validate()) << key << " = " << end;
      }
      row.field(p) = outside;
      try {
        p.Validate();
        ADD_FAILURE() << key << " = " << outside << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
      }
    }
  }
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
