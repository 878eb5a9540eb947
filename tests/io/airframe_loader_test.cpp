#include "formsim/io/airframe_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "test_util.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

std::string Valid() {
  return "source: test\nmass_kg: 0.65\narm_length_m: 0.23\nlayout: plus\n"
         "inertia_diag_kg_m2: [7.5e-3, 7.5e-3, 1.3e-2]\nthrust_coefficient_n_s2: 3.13e-5\n"
         "torque_coefficient_n_m_s2: 7.5e-7\nrotor_speed_min_rad_s: 0\nrotor_speed_max_rad_s: 500\n"
         "motor_time_constant_s: 0.18\nrotor_radius_m: 0.1\n"
         "linear_drag_coefficient_n_s2_per_m2: 9e-3\nangular_drag_coefficient_n_m_s2: 9e-4\n";
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseAirframe(text, "t", "t.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AirframeLoaderTest, EveryPresetLoadsAndValidates) {
  const auto names = AirframeNames(ModelsDir());
  for (const char* expected : {"report-quad", "crazyflie2"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const std::string& name : names) {
    const Airframe a = LoadAirframe(ModelsDir(), name);
    EXPECT_EQ(a.name, name);
    EXPECT_FALSE(a.source.empty()) << name << " must name its source";
    EXPECT_NO_THROW(a.Validate()) << name;
  }
}

TEST(AirframeLoaderTest, ReportQuadIsTheReferenceVehicle) {
  const Airframe a = LoadAirframe(ModelsDir(), "report-quad");
  EXPECT_EQ(a.mass_kg, 0.65);
  EXPECT_EQ(a.arm_length_m, 0.23);
  EXPECT_EQ(a.layout, RotorLayout::kPlus);
  EXPECT_EQ(a.inertia_diag_kg_m2, Eigen::Vector3d(7.5e-3, 7.5e-3, 1.3e-2));
  EXPECT_EQ(a.thrust_coefficient_n_s2, 3.13e-5);
  EXPECT_EQ(a.torque_coefficient_n_m_s2, 7.5e-7);
  EXPECT_EQ(a.rotor_speed_max_rad_s, 500.0);
  EXPECT_EQ(a.motor_time_constant_s, 0.18);
  EXPECT_EQ(a.linear_drag_coefficient_n_s2_per_m2, 9e-3);
  EXPECT_EQ(a.angular_drag_coefficient_n_m_s2, 9e-4);
  const Airframe cf = LoadAirframe(ModelsDir(), "crazyflie2");
  EXPECT_EQ(cf.mass_kg, 0.027);
  EXPECT_EQ(cf.layout, RotorLayout::kX);
  EXPECT_NEAR(cf.max_thrust_per_rotor_n(), 0.1597, 1e-4);  // Förster's fit at full command
}

TEST(AirframeLoaderTest, UnknownNameListsThePresets) {
  try {
    LoadAirframe(ModelsDir(), "hexacopter");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dynamic.airframe"), std::string::npos) << m;
    EXPECT_NE(m.find("crazyflie2"), std::string::npos) << m;
    EXPECT_NE(m.find("report-quad"), std::string::npos) << m;
  }
}

TEST(AirframeLoaderTest, ErrorsNameTheKey) {
  EXPECT_NO_THROW(ParseAirframe(Valid(), "t", "t.yaml"));
  std::string text = Valid();
  text.replace(text.find("mass_kg: 0.65"), 13, "mass_kg: -1");
  EXPECT_NE(ErrorOf(text).find("mass_kg"), std::string::npos) << ErrorOf(text);
  text = Valid() + "colour: red\n";
  EXPECT_NE(ErrorOf(text).find("colour: unknown airframe key"), std::string::npos) << ErrorOf(text);
  text = Valid();
  text.replace(text.find("layout: plus"), 12, "layout: H");
  EXPECT_NE(ErrorOf(text).find("layout"), std::string::npos) << ErrorOf(text);
  text = Valid();
  text.erase(text.find("rotor_radius_m"), std::string("rotor_radius_m: 0.1\n").size());
  EXPECT_NE(ErrorOf(text).find("rotor_radius_m: missing"), std::string::npos) << ErrorOf(text);
  text = Valid();
  text.replace(text.find("[7.5e-3, 7.5e-3, 1.3e-2]"), 24, "[1, 2]");
  EXPECT_NE(ErrorOf(text).find("inertia_diag_kg_m2"), std::string::npos) << ErrorOf(text);
  EXPECT_EQ(ErrorOf(Valid()).size(), 0u);
  EXPECT_EQ(ErrorOf(text).rfind("t.yaml:", 0), 0u) << "messages start with the file";
}

}  // namespace
}  // namespace formsim
