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

// The wind enters after the lag: p_dot = v + w with v_dot = (v_ref - v) / tau. From rest in a
// steady wind, v(t) = v_ref (1 - e^(-t/tau)) and p(t) = v_ref (t - tau (1 - e^(-t/tau))) + w t:
// the ground velocity v + w is w at once, where a bias w (inside v_ref) would take tau to build up.
TEST(LaggedPlantTest, TheWindIsAddedAfterTheLag) {
  const double tau = 2.0, dt = 0.01;
  LaggedPlant plant(TeamMatrix::Zero(1, 2), LaggedParams{tau});
  TeamMatrix v_ref(1, 2), w(1, 2);
  v_ref << 0.3, -0.1;
  w << 0.1, 0.05;
  plant.SetAirVelocities(w);
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(1, 2), plant.positions_ne_m(), 0.0));
  plant.Step(v_ref, dt);
  const double a1 = std::exp(-dt / tau);
  EXPECT_TRUE(MatricesNear(TeamMatrix(v_ref * (1.0 - a1) + w), plant.velocities_ne_mps(), 1e-15));
  for (int k = 1; k < 500; ++k) plant.Step(v_ref, dt);
  const double t = 5.0, a = std::exp(-t / tau);
  const TeamMatrix v_expected = v_ref * (1.0 - a) + w;
  const TeamMatrix p_expected = v_ref * (t - tau * (1.0 - a)) + w * t;
  // Exact discretisation: only rounding separates the two, as in the still-air test.
  EXPECT_TRUE(MatricesNear(v_expected, plant.velocities_ne_mps(), 1e-12));
  EXPECT_TRUE(MatricesNear(p_expected, plant.positions_ne_m(), 1e-12));
  // The extra columns are the velocity through the air, v.
  std::vector<double> row;
  plant.AppendExtraColumns(row);
  EXPECT_NEAR(row[0], v_expected(0, 0) - w(0, 0), 1e-12);
  EXPECT_NEAR(row[1], v_expected(0, 1) - w(0, 1), 1e-12);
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
