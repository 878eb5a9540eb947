// `formsim export-model` writes a scene that MuJoCo itself loads from disk without a warning.

#include <array>
#include <cstdlib>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace fs = std::filesystem;

namespace formsim {
namespace {

TEST(ExportModelTest, MujocoLoadsTheExportedSceneWithoutWarnings) {
  const fs::path dir = fs::temp_directory_path() / "formsim_export_model_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path xml = dir / "scene.xml";
  const std::string cmd = std::string("'") + FORMSIM_BINARY + "' export-model '" + FORMSIM_SOURCE_DIR +
                          "/scenarios/hexagon-cycle.yaml' --out '" + xml.string() + "' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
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
  const fs::path xml = dir / "scene.xml", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + FORMSIM_BINARY + "' export-model '" + FORMSIM_SOURCE_DIR +
                          "/scenarios/ring-3000.yaml' --out '" + xml.string() + "' > /dev/null 2> '" +
                          err.string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream in(err);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("export-model"), std::string::npos) << message;
  EXPECT_NE(message.find("3000 vehicles"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(xml));
  EXPECT_FALSE(fs::exists(xml.string() + ".partial"));
}

}  // namespace
}  // namespace formsim
