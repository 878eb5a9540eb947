#include "formsim/render/team_scene.hpp"

#include <gtest/gtest.h>

#include "formsim/io/airframe_loader.hpp"

namespace formsim {
namespace {

// The renderer's mocap scene has no contacts to allocate room for: a team of thousands builds
// (it overflowed MuJoCo's stack at 3000 before collision detection was switched off there).
TEST(TeamSceneTest, ThousandsOfMocapVehiclesBuild) {
  SceneOptions o;
  const int n = 3000;
  o.initial_positions_ne_m.resize(n, 2);
  for (int i = 0; i < n; ++i) o.initial_positions_ne_m.row(i) << 2.0 * (i / 55), 2.0 * (i % 55);
  o.framing.center_ne_m = Vector2d(55.0, 55.0);
  o.framing.half_extent_m = 60.0;
  TeamScene scene(LoadAirframe(std::string(FORMSIM_SOURCE_DIR) + "/models", "report-quad"), o);
  EXPECT_EQ(scene.vehicle_count(), n);
  EXPECT_EQ(scene.model().nconmax, 20);
  scene.SetPoses(LevelPoses(o.initial_positions_ne_m, 4.0), {});
  EXPECT_NEAR(scene.data().xpos[3 * scene.model().nbody - 1], 4.0, 0.5);  // the last body, aloft
}

}  // namespace
}  // namespace formsim
