#include "formsim/flight/mixer.hpp"

#include <gtest/gtest.h>

namespace formsim {
namespace {

Eigen::Vector4d Wrench(const Mixer& mixer, const Eigen::Vector4d& f) {
  return mixer.allocation() * f;
}

TEST(MixerTest, InvertsTheAllocationWhenNothingSaturates) {
  for (RotorLayout layout : {RotorLayout::kPlus, RotorLayout::kX}) {
    Airframe a;
    a.layout = layout;
    const Mixer mixer(a);
    const double T = a.mass_kg * 9.81;
    // Every sign combination of small moments (well within the rotor range).
    for (int bits = 0; bits < 8; ++bits) {
      const Eigen::Vector3d M((bits & 1 ? 1 : -1) * 0.05, (bits & 2 ? 1 : -1) * 0.03,
                              (bits & 4 ? 1 : -1) * 0.004);
      const MixerOutput out = mixer.Mix(T, M);
      EXPECT_FALSE(out.saturated) << "layout " << ToString(layout) << " bits " << bits;
      const Eigen::Vector4d w = Wrench(mixer, out.rotor_thrusts_n);
      EXPECT_NEAR(w[0], T, 1e-12);
      EXPECT_LT((w.tail<3>() - M).norm(), 1e-12) << "layout " << ToString(layout);
    }
  }
}

TEST(MixerTest, ClosedFormForThePlusLayout) {
  const Airframe a;  // plus, L = 0.23 m, c = km/kt
  const Mixer mixer(a);
  const double c = a.yaw_moment_per_thrust_m();
  // Rotor 1 (front, +x, yaw sign +1): moment about y is -L f, about z is +c f.
  const Eigen::Vector4d w = Wrench(mixer, Eigen::Vector4d(1.0, 0, 0, 0));
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[2], -0.23);
  EXPECT_DOUBLE_EQ(w[3], c);
}

TEST(MixerTest, YawGivesWayFirst) {
  const Airframe a;
  const Mixer mixer(a);
  const double T = a.mass_kg * 9.81;
  const double f_max = a.max_thrust_per_rotor_n();
  // A yaw moment far beyond what the rotors can give alongside hover thrust.
  const MixerOutput out =
      mixer.Mix(T, Eigen::Vector3d(0.0, 0.0, 10.0 * f_max * a.yaw_moment_per_thrust_m()));
  const Eigen::Vector4d w = Wrench(mixer, out.rotor_thrusts_n);
  EXPECT_TRUE(out.saturated);
  EXPECT_LT(out.yaw_scale, 1.0);
  EXPECT_NEAR(w[0], T, 1e-9);  // thrust kept
  EXPECT_GT(w[3], 0.0);        // yaw kept in direction
  EXPECT_GE(out.rotor_thrusts_n.minCoeff(), a.min_thrust_per_rotor_n());
  EXPECT_LE(out.rotor_thrusts_n.maxCoeff(), f_max);
}

TEST(MixerTest, RollPitchKeptAtTheCostOfThrust) {
  const Airframe a;
  const Mixer mixer(a);
  const double f_max = a.max_thrust_per_rotor_n();
  // Near-full thrust with a roll moment: the collective shifts down, the roll moment stays.
  const double T = 3.9 * f_max;
  const Eigen::Vector3d M(0.2, 0.0, 0.0);  // needs +-0.43 N on rotors 2 and 4
  const MixerOutput out = mixer.Mix(T, M);
  const Eigen::Vector4d w = Wrench(mixer, out.rotor_thrusts_n);
  EXPECT_TRUE(out.saturated);
  EXPECT_DOUBLE_EQ(out.roll_pitch_scale, 1.0);
  EXPECT_NEAR(w[1], 0.2, 1e-12);
  EXPECT_LT(w[0], T);
  EXPECT_NEAR(out.rotor_thrusts_n.maxCoeff(), f_max, 1e-12);
  // A roll moment whose spread alone exceeds the range is scaled down, direction kept.
  const MixerOutput big = mixer.Mix(2.0 * f_max, Eigen::Vector3d(10.0, 0.0, 0.0));
  EXPECT_LT(big.roll_pitch_scale, 1.0);
  EXPECT_GT(Wrench(mixer, big.rotor_thrusts_n)[1], 0.0);
  EXPECT_NEAR(big.rotor_thrusts_n.maxCoeff() - big.rotor_thrusts_n.minCoeff(), f_max, 1e-12);
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// The four-rotor Mixer's allocation and thrust range as an ActuatorAllocation.
ActuatorAllocation AllocationOf(const Airframe& a) {
  const Mixer mixer(a);
  ActuatorAllocation alloc;
  alloc.allocation = mixer.allocation();
  alloc.u_min = Eigen::Vector4d::Constant(a.min_thrust_per_rotor_n());
  alloc.u_max = Eigen::Vector4d::Constant(a.max_thrust_per_rotor_n());
  return alloc;
}

// The allocation mixer gives way as Mixer does, on a grid of thrusts and moments from well
// inside the rotor range to far beyond it (every saturation step taken): the same rotor thrusts,
// scales and flags. Tolerance: the two compute the same sums in another order (A^+ from an SVD,
// A^-1 from an LU), whose rounding stays below 1e-12 N here.
TEST(AllocationMixerTest, GivesWayAsTheFourRotorMixerDoes) {
  for (RotorLayout layout : {RotorLayout::kPlus, RotorLayout::kX}) {
    Airframe a;
    a.layout = layout;
    a.rotor_speed_min_rad_s = 100.0;  // a lower thrust limit above zero, so both ends matter
    const Mixer mixer(a);
    const AllocationMixer general(AllocationOf(a));
    const double f_max = a.max_thrust_per_rotor_n();
    const double L = a.arm_length_m;
    const double c = a.yaw_moment_per_thrust_m();
    int saturated = 0;
    for (double t : {0.0, 0.3, 1.0, 2.5, 4.5}) {
      for (double mx : {0.0, 0.2, -1.5}) {
        for (double my : {0.0, -0.4, 2.0}) {
          for (double mz : {0.0, 0.3, -3.0}) {
            const double T = t * f_max;
            const Eigen::Vector3d M(mx * f_max * L, my * f_max * L, mz * f_max * c);
            const MixerOutput expected = mixer.Mix(T, M);
            const AllocationMixerOutput got = general.Mix(T, M);
            ASSERT_EQ(got.controls.size(), 4);
            EXPECT_LT((got.controls - expected.rotor_thrusts_n).cwiseAbs().maxCoeff(), 1e-12)
                << ToString(layout) << " T " << T << " M " << M.transpose() << "\n  expected "
                << expected.rotor_thrusts_n.transpose() << "\n  got      "
                << got.controls.transpose();
            EXPECT_EQ(got.saturated, expected.saturated) << "T " << T << " M " << M.transpose();
            EXPECT_NEAR(got.roll_pitch_scale, expected.roll_pitch_scale, 1e-12);
            EXPECT_NEAR(got.yaw_scale, expected.yaw_scale, 1e-12);
            saturated += expected.saturated ? 1 : 0;
          }
        }
      }
    }
    EXPECT_GT(saturated, 20);  // the grid reaches every limit
  }
}

// A wrench allocation (a thrust actuator, three moment actuators: diagonal A): each part of the
// wrench is its own control, clamped to its own range, roll and pitch scaled together, yaw first.
TEST(AllocationMixerTest, WrenchAllocationClampsEachPartInItsOrder) {
  ActuatorAllocation alloc;
  alloc.allocation = Eigen::Matrix4d(Eigen::Vector4d(1.0, -1.0, -1.0, -1.0).asDiagonal());
  alloc.u_min = Eigen::Vector4d(0.0, -0.01, -0.01, -0.02);
  alloc.u_max = Eigen::Vector4d(0.6, 0.01, 0.01, 0.02);
  const AllocationMixer mixer(alloc);
  EXPECT_DOUBLE_EQ(mixer.min_thrust_n(), 0.0);
  EXPECT_DOUBLE_EQ(mixer.max_thrust_n(), 0.6);
  // Within range: u = A^-1 w exactly (the moment actuators' gear is -1).
  AllocationMixerOutput out = mixer.Mix(0.3, Eigen::Vector3d(0.005, -0.002, 0.01));
  EXPECT_FALSE(out.saturated);
  EXPECT_LT((out.controls - Eigen::Vector4d(0.3, -0.005, 0.002, -0.01)).norm(), 1e-15);
  // Roll beyond its range: roll and pitch scaled by the same factor 0.01 / 0.04.
  out = mixer.Mix(0.3, Eigen::Vector3d(0.04, 0.008, 0.0));
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.roll_pitch_scale, 0.25, 1e-15);
  EXPECT_LT((out.controls - Eigen::Vector4d(0.3, -0.01, -0.002, 0.0)).norm(), 1e-15);
  // Yaw beyond its range: only yaw gives (0.02 of 0.05); thrust beyond: clamped to 0.6.
  out = mixer.Mix(0.9, Eigen::Vector3d(0.0, 0.0, 0.05));
  EXPECT_NEAR(out.yaw_scale, 0.4, 1e-15);
  EXPECT_NEAR(out.controls[0], 0.6, 1e-15);
  EXPECT_NEAR(out.controls[3], -0.02, 1e-15);
}

TEST(AllocationMixerTest, RefusesAnAllocationWithoutFullRowRank) {
  ActuatorAllocation alloc;
  alloc.allocation = Eigen::Matrix4d::Identity();
  alloc.allocation(3, 3) = 0.0;  // no yaw
  alloc.u_min = Eigen::Vector4d::Constant(-1.0);
  alloc.u_max = Eigen::Vector4d::Constant(1.0);
  EXPECT_THROW(AllocationMixer{alloc}, std::invalid_argument);
}

}  // namespace
}  // namespace formsim
