// The air effects on the MuJoCo plant (dynamic.ground_effect, dynamic.downwash, per-vehicle
// altitudes) against the closed forms of flight/aero.hpp, measured on the real physics: the thrust
// the motors settle at in a hover, and the rotor disc heights from MuJoCo's own kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "formsim/flight/aero.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/model/scene_xml.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class AirEffectsTest : public testing::MujocoTest {};

// The tuned loop with an integral term on the altitude error (its gravity estimate, with a gain
// that settles in tens of seconds instead of the report preset's minutes), so that a vehicle
// holds its set-point exactly under a steady extra force: s^3 + k_vz s^2 + (k_alt + k_gv) s + k_ge
// with 4, 4 + 0.1 and 2 has its slowest poles at -0.63 +- 0.58i 1/s. Starts in the air, level.
DynamicPlantConfig HoverConfig(double altitude_m) {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), "report-quad");
  c.inner_loop = InnerLoopPreset("tuned");
  c.inner_loop.gravity_estimate.enabled = true;
  c.inner_loop.gravity_estimate.initial_mps2 = 9.81;
  c.inner_loop.gravity_estimate.altitude_gain_per_s3 = 2.0;
  c.takeoff_altitude_m = altitude_m;
  c.initial_altitude_m = altitude_m;
  return c;
}

void Hold(DynamicPlant& plant, double duration_s) {
  const TeamMatrix zero = TeamMatrix::Zero(plant.vehicle_count(), 2);
  for (long k = 0; k < std::lround(duration_s / 0.01); ++k) {
    const auto fault = plant.Step(zero, 0.01);
    ASSERT_FALSE(fault.has_value()) << fault->message;
  }
}

// The centre of vehicle i's rotor discs in W as MuJoCo's kinematics place its actuators' sites
// (site_xpos, from the last step; the hover is still to well below a micrometre).
Eigen::Vector3d DiscCentreW(const QuadrotorTeam& team, int i) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const int site = mj_name2id(&team.model(), mjOBJ_SITE, RotorSiteName(i, k).c_str());
    EXPECT_GE(site, 0);
    sum += Eigen::Vector3d(team.data().site_xpos + 3 * site);
  }
  return 0.25 * sum;
}

// In ground effect a hovering vehicle's motors settle at T_inf = m g / factor(z) in all
// (HoverThrustOutOfGroundEffect), z its rotor discs' height: the rotors deliver factor(z) T_inf =
// m g. From 7 cm (factor 1.14) up to 1 m (factor 1.0006).
TEST_F(AirEffectsTest, HoverThrustInGroundEffectIsTheWeightOverTheFactor) {
  for (const double altitude_m : {0.05, 0.1, 0.3, 1.0}) {
    DynamicPlantConfig c = HoverConfig(altitude_m);
    c.ground_effect = true;
    DynamicPlant plant(c, TeamMatrix::Zero(1, 2));
    Hold(plant, 150.0);
    const QuadrotorTeam& team = plant.shard(0);
    const double weight_n = c.airframe.mass_kg * team.gravity_mps2();
    const double disc_z_m = DiscCentreW(team, 0).z();
    const double R = c.airframe.rotor_radius_m;
    const double expected_n = HoverThrustOutOfGroundEffect(weight_n, disc_z_m, R);
    const Eigen::Vector4d thrusts_n = team.rotor_thrusts_n(0);
    std::printf("[ residual ] set-point %.2f m, discs at %.4f m: factor %.5f, thrust %.9f N, "
                "closed form %.9f N, weight %.6f N\n",
                altitude_m, disc_z_m, GroundEffectThrustFactor(disc_z_m, R), thrusts_n.sum(),
                expected_n, weight_n);
    // Near the ground the factor's slope slows the integral term's last approach (3e-5 m left
    // after 120 s at 5 cm, 2e-9 m at 10 cm); the thrust follows the height it is at.
    EXPECT_NEAR(plant.vehicle_state(0).p_W_m.z(), altitude_m, 1e-4) << "the loop holds its set-point";
    // Observed after 150 s: 6e-9 N at 5 cm, below 1e-9 N above; 1e-7 N is 15x the largest, and
    // 1e-4 of the smallest effect tested (m g - T_inf = 3.8e-3 N at 1 m).
    EXPECT_NEAR(thrusts_n.sum(), expected_n, 1e-7) << "set-point " << altitude_m << " m";
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(thrusts_n[k], expected_n / 4.0, 1e-7) << "rotor " << k + 1;
    EXPECT_GT(weight_n - thrusts_n.sum(), 1e3 * 1e-7) << "the ground effect is visible";
  }
}

// Switched off, the same hover needs the whole weight, at every height.
TEST_F(AirEffectsTest, WithoutGroundEffectTheHoverThrustIsTheWeight) {
  for (const double altitude_m : {0.05, 1.0}) {
    DynamicPlant plant(HoverConfig(altitude_m), TeamMatrix::Zero(1, 2));
    Hold(plant, 60.0);
    const QuadrotorTeam& team = plant.shard(0);
    const double weight_n = plant.config().airframe.mass_kg * team.gravity_mps2();
    // Observed: below 1e-9 N (as above).
    EXPECT_NEAR(team.rotor_thrusts_n(0).sum(), weight_n, 1e-7) << "set-point " << altitude_m;
  }
}

struct StackedHover {
  double upper_thrust_n = 0.0;
  double lower_thrust_n = 0.0;
  double expected_force_n = 0.0;  ///< the model's downwash force on the lower vehicle
  double weight_n = 0.0;
};

// Vehicle 1 hovers at 6 m, vehicle 2 at 4 m, @p lateral_m to the East, for 60 s; the model's
// force from the discs' measured positions and the upper vehicle's measured thrust.
StackedHover FlyStackedPair(double lateral_m, int vehicles_per_shard = 4) {
  DynamicPlantConfig c = HoverConfig(4.0);
  c.altitudes_m = {6.0, 4.0};
  c.downwash = true;
  c.vehicles_per_shard = vehicles_per_shard;
  TeamMatrix p0(2, 2);
  p0 << 0.0, 0.0, 0.0, lateral_m;
  DynamicPlant plant(c, p0);
  Hold(plant, 60.0);
  StackedHover h;
  h.weight_n = c.airframe.mass_kg * plant.shard(0).gravity_mps2();
  const QuadrotorTeam& upper_team = plant.shard(0);
  const QuadrotorTeam& lower_team = plant.shard(plant.shard_count() - 1);
  const int lower = lower_team.vehicle_count() - 1;
  EXPECT_NEAR(plant.vehicle_state(0).p_W_m.z(), 6.0, 1e-6);
  EXPECT_NEAR(plant.vehicle_state(1).p_W_m.z(), 4.0, 1e-6);
  h.upper_thrust_n = upper_team.rotor_thrusts_n(0).sum();
  h.lower_thrust_n = lower_team.rotor_thrusts_n(lower).sum();
  const Eigen::Vector3d upper_W = DiscCentreW(upper_team, 0);
  const Eigen::Vector3d lower_W = DiscCentreW(lower_team, lower);
  RotorWakeParams wake;
  wake.thrust_n = h.upper_thrust_n;
  const double R = c.airframe.rotor_radius_m;
  wake.disk_area_m2 = 4.0 * 3.14159265358979323846 * R * R;
  // The airframe's quadratic drag F = CDl w^2 is rho C_D A w^2 / 2: C_D A = 2 CDl / rho.
  const double drag_area_m2 = 2.0 * c.airframe.linear_drag_coefficient_n_s2_per_m2 /
                              wake.air_density_kgpm3;
  h.expected_force_n = DownwashOn(wake, drag_area_m2, upper_W.z() - lower_W.z(),
                                  (upper_W - lower_W).head<2>().norm())
                           .force_n;
  return h;
}

// In a stacked pair the lower vehicle needs more thrust than the upper one by the downwash force
// of the model, CDl w(d, r)^2; the upper one needs its weight.
TEST_F(AirEffectsTest, TheLowerVehicleOfAStackedPairCarriesTheUpperOnesDownwash) {
  for (const double lateral_m : {0.0, 0.3}) {
    const StackedHover h = FlyStackedPair(lateral_m);
    std::printf("[ residual ] lateral %.1f m: lower - upper %.9f N, model %.9f N, upper - weight "
                "%.3g N\n",
                lateral_m, h.lower_thrust_n - h.upper_thrust_n, h.expected_force_n,
                h.upper_thrust_n - h.weight_n);
    // Observed: below 1e-9 N after 60 s; 1e-7 N is about 100x, and 1e-5 of the force (0.076 N on
    // the axis, 2 m below).
    EXPECT_NEAR(h.upper_thrust_n, h.weight_n, 1e-7) << "nothing is above the upper vehicle";
    EXPECT_NEAR(h.lower_thrust_n - h.upper_thrust_n, h.expected_force_n, 1e-7)
        << "lateral " << lateral_m << " m";
    EXPECT_GT(h.expected_force_n, 1e-2) << "the downwash is visible";
  }
  // The wake's Gaussian profile: 0.3 m off its axis the force is smaller.
  EXPECT_LT(FlyStackedPair(0.3).expected_force_n, FlyStackedPair(0.0).expected_force_n);
}

// The wakes are sampled at the start of each Step() for the whole team, so a pair split into two
// MuJoCo models (one vehicle each) flies as one model of both, to the bit.
TEST_F(AirEffectsTest, DownwashDoesNotDependOnTheShards) {
  const StackedHover one = FlyStackedPair(0.3, 4);
  const StackedHover two = FlyStackedPair(0.3, 1);
  EXPECT_EQ(one.lower_thrust_n, two.lower_thrust_n);
  EXPECT_EQ(one.upper_thrust_n, two.upper_thrust_n);
}

// Switches that change nothing give the same flight to the bit: per-vehicle altitudes equal to
// the take-off altitude, and downwash on a lone vehicle (no wake above it).
TEST_F(AirEffectsTest, SwitchesThatChangeNothingChangeNoBit) {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), "report-quad");
  c.inner_loop = InnerLoopPreset("report");
  TeamMatrix p0(2, 2);
  p0 << 0.0, 0.0, 3.0, 1.0;
  TeamMatrix v_ref(2, 2);
  v_ref << 0.1, 0.05, -0.1, 0.1;
  DynamicPlant plain(c, p0);
  DynamicPlantConfig altitudes = c;
  altitudes.altitudes_m = {c.takeoff_altitude_m, c.takeoff_altitude_m};
  DynamicPlant with_altitudes(altitudes, p0);
  DynamicPlantConfig lone = c;
  lone.downwash = true;
  DynamicPlant lone_plain(c, p0.topRows(1));
  DynamicPlant lone_downwash(lone, p0.topRows(1));
  for (int k = 0; k < 500; ++k) {
    ASSERT_FALSE(plain.Step(v_ref, 0.01));
    ASSERT_FALSE(with_altitudes.Step(v_ref, 0.01));
    ASSERT_FALSE(lone_plain.Step(v_ref.topRows(1), 0.01));
    ASSERT_FALSE(lone_downwash.Step(v_ref.topRows(1), 0.01));
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(plain.vehicle_state(i).p_W_m, with_altitudes.vehicle_state(i).p_W_m) << i;
    EXPECT_EQ(plain.vehicle_state(i).v_W_mps, with_altitudes.vehicle_state(i).v_W_mps) << i;
  }
  EXPECT_EQ(lone_plain.vehicle_state(0).p_W_m, lone_downwash.vehicle_state(0).p_W_m);
  EXPECT_GT(plain.vehicle_state(0).p_W_m.z(), 0.1) << "the vehicles took off";
}

// Each vehicle holds its own altitude set-point; started in the air, each starts at its own.
TEST_F(AirEffectsTest, EachVehicleHoldsItsOwnAltitude) {
  DynamicPlantConfig c = HoverConfig(4.0);
  c.altitudes_m = {2.5, 4.0, 7.0};
  TeamMatrix p0(3, 2);
  p0 << 0.0, 0.0, 3.0, 0.0, 0.0, 3.0;
  DynamicPlant plant(c, p0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(plant.vehicle_state(i).p_W_m.z(), c.altitudes_m[static_cast<size_t>(i)]) << i;
  }
  Hold(plant, 5.0);
  for (int i = 0; i < 3; ++i) {
    // Observed: below 1e-6 m (no disturbance: the start is the hover).
    EXPECT_NEAR(plant.vehicle_state(i).p_W_m.z(), c.altitudes_m[static_cast<size_t>(i)], 1e-4) << i;
  }
  DynamicPlantConfig bad = c;
  bad.altitudes_m = {2.5, 4.0};
  EXPECT_THROW(DynamicPlant(bad, p0), std::invalid_argument);
  bad.altitudes_m = {2.5, 0.0, 3.0};
  EXPECT_THROW(DynamicPlant(bad, p0), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
