// The two MJCF airframes of tests/mujoco/data fly the report's triangle through the real formsim
// binary with the "tuned" inner loop: formed within 5 cm, their mass and actuation in
// summary.json, the file's rewrites on stderr.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

struct Case {
  const char* scenario;  // under tests/mujoco/data
  double mass_kg;        // from the file: the geoms' masses, or its <inertial>
  const char* actuation;
  int rotor_count;
  const char* rewrite;   // a rewrite the file needs, printed on stderr
};

TEST(AirframeRunTest, MjcfAirframesFlyTheReportTriangleWithTheTunedLoop) {
  for (const Case& c : {Case{"x-style-triangle.yaml", 1.3, "per_rotor", 4, "assetdir=\"meshes\""},
                        Case{"wrench-style-triangle.yaml", 0.03, "wrench", 0, "integrator=\"RK4\""}}) {
    TempDir tmp("airframe-run");
    const std::string out = tmp / "out";
    const ProcessResult r = RunFormsim({"run", std::string(FORMSIM_SOURCE_DIR) + "/tests/mujoco/data/" + c.scenario,
                                        "--plant", "dynamic", "--out", out, "--no-plots"},
                                       tmp.path().string());
    ASSERT_EQ(r.exit_status, 0) << c.scenario << ": " << r.err;
    EXPECT_NE(r.err.find(c.rewrite), std::string::npos) << c.scenario << ": " << r.err;
    const nlohmann::json s = nlohmann::json::parse(ReadText(out + "/summary.json"));
    EXPECT_EQ(s["status"], "completed") << c.scenario;
    for (const auto& e : s["edge_errors_final_m"]) EXPECT_LT(e.get<double>(), 0.05) << c.scenario;
    const nlohmann::json& a = s["airframe"];
    EXPECT_NEAR(a["mass_kg"].get<double>(), c.mass_kg, 1e-12) << c.scenario;
    EXPECT_EQ(a["actuation"], c.actuation) << c.scenario;
    EXPECT_EQ(a["rotor_count"], c.rotor_count) << c.scenario;
    EXPECT_GT(a["span_m"].get<double>(), 0.0);
    EXPECT_EQ(a["span_m"], s["airframe_span_m"]);
    // The resolved copy names the file by its absolute path, with its hash.
    const std::string resolved = ReadText(out + "/scenario.resolved.yaml");
    EXPECT_NE(resolved.find("airframe: " + std::string(FORMSIM_SOURCE_DIR)), std::string::npos);
    EXPECT_NE(resolved.find("airframe_fnv1a64: "), std::string::npos);
  }
}

}  // namespace
}  // namespace formsim::reliability
