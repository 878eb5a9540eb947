#include <cmath>

#include "formsim/plants/lagged_plant.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

TEST(LaggedPlantTest, StepResponseIsTheFirstOrderClosedForm) {
  const double tau = 2.0, dt = 0.01;
  LaggedPlant plant(TeamMatrix::Zero(1, 2), LaggedParams{tau});
  TeamMatrix v_ref(1, 2);
  v_ref << 0.3, -0.1;
  for (int k = 0; k < 500; ++k) plant.Step(v_ref, dt);
  const double t = 5.0, a = std::exp(-t / tau);
  const TeamMatrix v_expected = v_ref * (1.0 - a);
  const TeamMatrix p_expected = v_ref * (t - tau * (1.0 - a));
  // Exact discretisation: only rounding separates the two.
  EXPECT_TRUE(MatricesNear(v_expected, plant.velocities_ne_mps(), 1e-12));
  EXPECT_TRUE(MatricesNear(p_expected, plant.positions_ne_m(), 1e-12));
}

TEST(LaggedPlantTest, ExtraColumnsNameEveryVehiclesVelocity) {
  LaggedPlant plant(TeamMatrix::Zero(2, 2), LaggedParams{1.0});
  const std::vector<std::string> names = plant.ExtraColumnNames();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "v_north_1");
  EXPECT_EQ(names[3], "v_east_2");
  std::vector<double> row;
  plant.AppendExtraColumns(row);
  EXPECT_EQ(row.size(), names.size());
}

TEST(LaggedPlantTest, RejectsANonPositiveTimeConstant) {
  EXPECT_THROW(LaggedPlant(TeamMatrix::Zero(1, 2), LaggedParams{0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
