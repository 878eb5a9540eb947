// `formsim export-model` writes a scene that MuJoCo itself loads from disk without a warning.

#include <array>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "cli/subprocess.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

TEST(ExportModelTest, MujocoLoadsTheExportedSceneWithoutWarnings) {
  const fs::path dir = fs::temp_directory_path() / "formsim_export_model_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path xml = dir / "scene.xml";
  const reliability::ProcessResult r = reliability::RunFormsim(
      {"export-model", std::string(FORMSIM_SOURCE_DIR) + "/scenarios/hexagon-cycle.yaml", "--out",
       xml.string()},
      dir.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::array<char, 1024> error{};
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  ASSERT_NE(m, nullptr) << error.data();
  EXPECT_STREQ(error.data(), "") << "MuJoCo warned while compiling the exported scene";
  EXPECT_EQ(m->nu, 6 * 4);  // six quadrotors, four rotor actuators each
  mjData* d = mj_makeData(m);
  for (int k = 0; k < 100; ++k) mj_step(m, d);
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
  mj_deleteData(d);
  mj_deleteModel(m);
  EXPECT_FALSE(fs::exists(xml.string() + ".partial"));
}

// ring-3000 as one model is too large for MuJoCo 2.2: the error says so and names the team's
// size, and no file (nor a partial one) is left behind.
TEST(ExportModelTest, ATeamTooLargeForOneModelIsAClearErrorAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "formsim_export_model_large_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path xml = dir / "scene.xml";
  const reliability::ProcessResult r = reliability::RunFormsim(
      {"export-model", std::string(FORMSIM_SOURCE_DIR) + "/scenarios/ring-3000.yaml", "--out",
       xml.string()},
      dir.string());
  EXPECT_NE(r.exit_status, 0);
  EXPECT_EQ(r.term_signal, 0);
  const std::string& message = r.err;
  EXPECT_NE(message.find("export-model"), std::string::npos) << message;
  EXPECT_NE(message.find("3000 vehicles"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(xml));
  EXPECT_FALSE(fs::exists(xml.string() + ".partial"));
}

}  // namespace
}  // namespace formsim
