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

// In moving air the ground velocity is the command plus the air's: p(k+1) = p + dt (v_ref + w).
// Each step adds dt (v_ref + w) to a position that starts at 0, so only the sum's rounding
// separates it from the closed form k dt (v_ref + w).
TEST(KinematicPlantTest, TheAirCarriesTheVehicle) {
  KinematicPlant plant(TeamMatrix::Zero(2, 2));
  TeamMatrix v(2, 2), w(2, 2);
  v << 0.1, 0.2, -0.3, 0.0;
  w << 0.05, -0.02, 0.0, 0.4;
  plant.SetAirVelocities(w);
  for (int k = 0; k < 100; ++k) plant.Step(v, 0.01);
  EXPECT_TRUE(MatricesNear(TeamMatrix((v + w) * 1.0), plant.positions_ne_m(), 1e-14));
  EXPECT_TRUE(MatricesNear(TeamMatrix(v + w), plant.velocities_ne_mps(), 0.0));
  // A steady wind w is the bias w: the same positions to the bit as a command v + w in still air.
  KinematicPlant biased(TeamMatrix::Zero(2, 2));
  for (int k = 0; k < 100; ++k) biased.Step(TeamMatrix(v + w), 0.01);
  EXPECT_TRUE(MatricesNear(biased.positions_ne_m(), plant.positions_ne_m(), 0.0));
  EXPECT_THROW(plant.SetAirVelocities(TeamMatrix::Zero(3, 2)), std::invalid_argument);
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
