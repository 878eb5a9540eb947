// The dynamic plant split into shards (any number of vehicles on both plants): shards fly
// as one model of the whole team would, the thread count changes no bit, a team of 1200 builds and
// flies in bounded memory, faults name the team's vehicle, and with vehicle collisions the team
// stays one model with its limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "mujoco/mujoco_test_support.hpp"

namespace formsim {
namespace {

using testing::ModelsDir;

class ShardedPlantTest : public testing::MujocoTest {};

DynamicPlantConfig TunedConfig(int vehicles_per_shard, int threads = 1,
                               const std::string& inner_loop = "tuned") {
  DynamicPlantConfig c;
  c.airframe = LoadAirframe(ModelsDir(), "report-quad");
  c.inner_loop = InnerLoopPreset(inner_loop);
  c.vehicles_per_shard = vehicles_per_shard;
  c.threads = threads;
  return c;
}

// n vehicles on a circle, 2 m apart (the report airframe spans 0.66 m).
TeamMatrix Ring(int n) {
  TeamMatrix p(n, 2);
  const double radius_m = 1.0 / std::sin(M_PI / std::max(n, 3));
  for (int i = 0; i < n; ++i) {
    p(i, 0) = radius_m * std::cos(2.0 * M_PI * i / n);
    p(i, 1) = radius_m * std::sin(2.0 * M_PI * i / n);
  }
  return p;
}

// A different, constant set-point per vehicle (0.2 m/s in direction i rad).
TeamMatrix Headings(int n) {
  TeamMatrix v(n, 2);
  for (int i = 0; i < n; ++i) v.row(i) << 0.2 * std::cos(i), 0.2 * std::sin(i);
  return v;
}

// Everything the plant reports about its state: positions, then the extra columns (altitude,
// velocity, roll and pitch of every vehicle).
std::vector<double> Snapshot(const DynamicPlant& plant) {
  const TeamMatrix& p = plant.positions_ne_m();
  std::vector<double> s(p.data(), p.data() + p.size());
  plant.AppendExtraColumns(s);
  return s;
}

double LargestDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  return worst;
}

bool AnyContact(const DynamicPlant& plant) {
  for (int k = 0; k < plant.shard_count(); ++k) {
    if (plant.shard(k).data().ncon > 0) return true;
  }
  return false;
}

struct ShardResidual {
  double on_ground = 0.0;  // largest difference while any vehicle touches the ground
  double after = 0.0;      // ... and after the last contact
  int contact_steps = 0;
};

// Twelve vehicles as one model and as three shards of four, from rest on the ground through the
// report loop's slow lift-off (about 1 s in contact) to 8 s, each vehicle on its own heading.
ShardResidual OneModelAgainstShards(double takeoff_clearance_m) {
  const int n = 12;
  DynamicPlantConfig one_config = TunedConfig(n, 1, "report");
  DynamicPlantConfig shard_config = TunedConfig(4, 1, "report");
  one_config.inner_loop.takeoff_clearance_m = shard_config.inner_loop.takeoff_clearance_m =
      takeoff_clearance_m;
  DynamicPlant one(one_config, Ring(n));
  DynamicPlant sharded(shard_config, Ring(n));
  EXPECT_EQ(one.shard_count(), 1);
  EXPECT_EQ(sharded.shard_count(), 3);
  EXPECT_EQ(sharded.shard(2).first_vehicle_index(), 8);
  const TeamMatrix v_ref = Headings(n);
  ShardResidual r;
  for (int k = 0; k < 800; ++k) {
    const auto fault_one = one.Step(v_ref, 0.01);
    const auto fault_sharded = sharded.Step(v_ref, 0.01);
    if (fault_one || fault_sharded) {
      ADD_FAILURE() << (fault_one ? fault_one->message : fault_sharded->message);
      break;
    }
    const double d = LargestDifference(Snapshot(one), Snapshot(sharded));
    if (AnyContact(one)) {
      ++r.contact_steps;
      r.on_ground = std::max(r.on_ground, d);
    } else {
      r.after = std::max(r.after, d);
    }
  }
  EXPECT_GT(r.contact_steps, 0) << "the vehicles start on the ground";
  EXPECT_EQ(one.positions_ne_m().rows(), n);
  std::printf("[ residual ] clearance %.2f m: one model vs shards: %.3g on the ground (%d steps), "
              "%.3g after\n",
              takeoff_clearance_m, r.on_ground, r.contact_steps, r.after);
  return r;
}

// With a take-off gate the vehicles press on the ground with normal forces only. Observed (MuJoCo
// 2.2.2): 7.5e-16 in contact (100 steps), 4.2e-13 at most by 8 s; tolerances about 10x. Not
// zero, because MuJoCo solves all contacts of a model as one problem: the solver's iterations and
// its convergence test see every vehicle of the model, so the rounding of a shard's solution
// differs from the whole team's in the last bits. In the air nothing couples the vehicles (next
// test); the difference left by the contacts grows in flight.
TEST_F(ShardedPlantTest, ShardsFlyAsOneModelOfTheWholeTeam) {
  const ShardResidual r = OneModelAgainstShards(0.05);
  EXPECT_LE(r.on_ground, 1e-14);
  EXPECT_LE(r.after, 5e-12);
}

// The report preset has no gate (as the report's program): its horizontal loop tilts the vehicles
// while they still sit on the ground, so friction acts too. Observed: 1.4e-16 on the ground,
// 7.2e-13 by 8 s, rounding as above; the same tolerances.
TEST_F(ShardedPlantTest, WithFrictionOnTheGroundShardsAgreeToRounding) {
  const ShardResidual r = OneModelAgainstShards(0.0);
  EXPECT_LE(r.on_ground, 1e-14);
  EXPECT_LE(r.after, 5e-12);
}

// In the air nothing couples the vehicles of one model: shards agree with it to the last bit.
TEST_F(ShardedPlantTest, InTheAirShardsAgreeToTheBit) {
  const int n = 10;
  DynamicPlantConfig one_config = TunedConfig(n);
  DynamicPlantConfig shard_config = TunedConfig(3);  // shards of 3, 3, 3 and 1
  one_config.initial_altitude_m = shard_config.initial_altitude_m = 4.0;
  DynamicPlant one(one_config, Ring(n));
  DynamicPlant sharded(shard_config, Ring(n));
  ASSERT_EQ(sharded.shard_count(), 4);
  const TeamMatrix v_ref = Headings(n);
  for (int k = 0; k < 200; ++k) {
    ASSERT_FALSE(one.Step(v_ref, 0.01).has_value());
    ASSERT_FALSE(sharded.Step(v_ref, 0.01).has_value());
  }
  const std::vector<double> a = Snapshot(one);
  const std::vector<double> b = Snapshot(sharded);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
      << "largest difference " << LargestDifference(a, b);
  EXPECT_GT((one.positions_ne_m() - Ring(n)).norm(), 0.5) << "the vehicles moved";
}

// Shards are independent: the worker threads change which thread steps which shard, not a bit of
// the result. Forty vehicles in ten shards, from the ground, 1 s.
TEST_F(ShardedPlantTest, ThreadCountChangesNoBit) {
  const int n = 40;
  DynamicPlant serial(TunedConfig(4, 1), Ring(n));
  DynamicPlant parallel(TunedConfig(4, 2), Ring(n));
  ASSERT_EQ(serial.thread_count(), 1);
  ASSERT_EQ(parallel.thread_count(), 2);
  const TeamMatrix v_ref = Headings(n);
  for (int k = 0; k < 100; ++k) {
    ASSERT_FALSE(serial.Step(v_ref, 0.01).has_value());
    ASSERT_FALSE(parallel.Step(v_ref, 0.01).has_value());
    const std::vector<double> a = Snapshot(serial);
    const std::vector<double> b = Snapshot(parallel);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
        << "step " << k << ": largest difference " << LargestDifference(a, b);
  }
}

// Resident memory of this process, bytes (Linux).
double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// 1200 vehicles, far beyond one model's reach (its njmax x njmax matrix would take 12 GB), in
// the default shards: they build, rest and start their take-off (0.1 s), and the memory grows
// linearly with the team.
TEST_F(ShardedPlantTest, ThousandsOfVehiclesBuildAndFlyInBoundedMemory) {
  const int n = 1200;
  TeamMatrix p0(n, 2);
  for (int i = 0; i < n; ++i) p0.row(i) << 2.0 * (i % 35), 2.0 * (i / 35);  // a 35-wide grid
  const double before = ResidentBytes();
  DynamicPlantConfig config = TunedConfig(kDefaultVehiclesPerShard, 0);
  DynamicPlant plant(config, p0);
  EXPECT_EQ(plant.shard_count(), (n + kDefaultVehiclesPerShard - 1) / kDefaultVehiclesPerShard);
  const TeamMatrix v_ref = TeamMatrix::Constant(n, 2, 0.1);
  for (int k = 0; k < 10; ++k) {
    const auto fault = plant.Step(v_ref, 0.01);
    ASSERT_FALSE(fault.has_value()) << fault->message;
  }
  const double per_vehicle_kb = (ResidentBytes() - before) / n / 1024.0;
  std::printf("[ memory   ] %d vehicles in %d shards: %.0f KB per vehicle\n", n,
              plant.shard_count(), per_vehicle_kb);
  EXPECT_TRUE(plant.positions_ne_m().allFinite());
  EXPECT_TRUE(plant.velocities_ne_mps().allFinite());
  // Observed 172 to 184 KB per vehicle in shards of 4 (the mjData of a 4-vehicle model).
  EXPECT_LT(per_vehicle_kb, 400.0);
  EXPECT_EQ(plant.ExtraColumnNames().back(), "pitch_deg_1200");
}

// A fault names the team's vehicle, not the shard's: vehicle 7 (shard 1's third) gets a
// non-finite set-point, MuJoCo rejects the rotor commands it turns into, and the message names
// the model of vehicles 5 to 8.
TEST(ShardedPlantFaultTest, FaultsNameTheTeamsVehicles) {
  struct SilenceWarnings {  // MuJoCo's default handler would write MUJOCO_LOG.TXT
    void (*previous)(const char*) = mju_user_warning;
    SilenceWarnings() {
      mju_user_warning = [](const char*) {};
    }
    ~SilenceWarnings() { mju_user_warning = previous; }
  } silence;
  {
    DynamicPlantConfig c = TunedConfig(4, 2);
    c.initial_altitude_m = 4.0;
    DynamicPlant plant(c, Ring(12));
    TeamMatrix v_ref = TeamMatrix::Zero(12, 2);
    v_ref(6, 0) = std::nan("");
    const auto fault = plant.Step(v_ref, 0.01);
    ASSERT_TRUE(fault.has_value());
    EXPECT_NE(fault->message.find("mjWARN_BADCTRL"), std::string::npos) << fault->message;
    EXPECT_NE(fault->message.find("in the model of vehicles 5 to 8"), std::string::npos)
        << fault->message;
    EXPECT_EQ(plant.Step(v_ref, 0.01)->message, fault->message) << "faults are kept";
  }
  {
    // A shard's team (shard 0's model at other positions, vehicles 9 to 12 of the team): its
    // second vehicle upside down is the team's vehicle 10.
    const Airframe a;
    SceneOptions o;
    o.initial_positions_ne_m = Ring(4);
    const QuadrotorTeam prototype(a, o);
    QuadrotorTeam shard(prototype, Ring(4) * 2.0, 8);
    EXPECT_EQ(&shard.model(), &prototype.model()) << "the model is shared";
    EXPECT_DOUBLE_EQ(shard.state(3).p_W_m.y(), 2.0 * Ring(4)(3, 0));  // North is y
    EXPECT_FALSE(shard.CheckHealth({false, false, false, false}).has_value());
    shard.data().qpos[7 + 3] = 0.0;  // quaternion (0, 1, 0, 0)
    shard.data().qpos[7 + 4] = 1.0;
    const auto fault = shard.CheckHealth({false, false, false, false});
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->vehicle, 9);
    EXPECT_EQ(fault->message.rfind("vehicle 10 flipped", 0), 0u) << fault->message;
  }
}

// With vehicle collisions every vehicle may touch every other: one model, and its limit, which
// names the setting. Checked before anything is built.
TEST(ShardedPlantLimitTest, CollisionsKeepOneModelAndItsLimit) {
  EXPECT_NO_THROW(CheckDynamicTeamSize(kMaxDynamicVehiclesWithCollisions, true));
  EXPECT_NO_THROW(CheckDynamicTeamSize(10000, false));
  DynamicPlantConfig c = TunedConfig(4);
  c.vehicle_collisions = true;
  const int n = kMaxDynamicVehiclesWithCollisions + 1;
  try {
    DynamicPlant plant(c, Ring(n));
    ADD_FAILURE() << "built " << n << " colliding vehicles";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("dynamic.vehicle_collisions: ", 0), 0u) << message;
    EXPECT_NE(message.find("at most 200 vehicles"), std::string::npos) << message;
    EXPECT_NE(message.find("the team has 201"), std::string::npos) << message;
  }
  EXPECT_EQ(DynamicPlant(c, Ring(12)).shard_count(), 1) << "colliding vehicles are never split";
  DynamicPlantConfig bad = TunedConfig(0);
  EXPECT_THROW(DynamicPlant(bad, Ring(3)), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
