#include "formsim/plants/kinematic_plant.hpp"

#include <limits>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

TEST(KinematicPlantTest, VelocityEqualsTheSetPoint) {
  KinematicPlant plant(TeamMatrix::Zero(1, 2));
  TeamMatrix v(1, 2);
  v << 0.1, 0.2;
  plant.Step(v, 0.5);
  EXPECT_TRUE(MatricesNear(TeamMatrix(v * 0.5), plant.positions_ne_m(), 1e-15));
}

TEST(KinematicPlantTest, NonFinitePositionIsAFault) {
  KinematicPlant plant(TeamMatrix::Zero(2, 2));
  TeamMatrix v = TeamMatrix::Zero(2, 2);
  EXPECT_FALSE(plant.Step(v, 0.1).has_value());
  v(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(plant.Step(v, 0.1).has_value());
}

}  // namespace
}  // namespace formsim
