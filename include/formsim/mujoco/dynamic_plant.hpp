#pragma once
/// @file
/// `--plant dynamic`: rigid-body quadrotors in MuJoCo, each flown by its inner loop, tracking the
/// biased horizontal velocity set-points v_ref = u_sent + b that the outer layer sends.
///
/// Frames (frames.hpp): MuJoCo's world is ENU (x East, y North, z Up), so p_ne = (y, x). All that
/// the plant reports uses North/East names.

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/flight/airframe.hpp"
#include "formsim/flight/inner_loop.hpp"
#include "formsim/mujoco/quadrotor_team.hpp"
#include "formsim/model/scene_xml.hpp"
#include "formsim/sim/worker_pool.hpp"
#include "formsim/sim/dynamic_plant_options.hpp"
#include "formsim/sim/plant.hpp"

namespace formsim {

/// Largest team that flies as one MuJoCo model with dynamic.vehicle_collisions, where every
/// vehicle may touch every other: mjData's dense njmax x njmax matrices take about 8 (32 N)^2
/// bytes, some 330 MB at this size.
inline constexpr int kMaxDynamicVehiclesWithCollisions = 200;

/// Vehicles per MuJoCo model when a team without vehicle collisions is split into shards
/// (DynamicPlant). Chosen by measurement (bench/dynamic_bench, BM_ShardSize): MuJoCo 2.2's cost per
/// vehicle grows with the model (dense njmax-sized buffers and actuator arrays), while each model
/// has a fixed cost of its own.
inline constexpr int kDefaultVehiclesPerShard = 4;

/// Everything a DynamicPlant is built from. The app resolves a Scenario's `dynamic:` section and
/// the model files into it (app/plant_factory.hpp, DynamicPlantConfigFor()); the plant never sees
/// the scenario or a file.
/// Its physics options (timestep, take-off altitude, collisions, the removable causes of the
/// inertia effect) are the DynamicPlantOptions base, whose defaults are the scenario's.
struct DynamicPlantConfig : DynamicPlantOptions {
  /// The airframe; for an MJCF one, mjcf->Summary().
  Airframe airframe;
  /// An airframe from an MJCF file (mjcf_import.hpp), or null for a built-in one: its vehicles,
  /// actuators and AllocationMixer replace the four rotors of `airframe`.
  std::shared_ptr<const MjcfAirframe> mjcf;
  /// Where the airframe comes from, for AirframeInfo::source (the app sets it).
  std::string airframe_source;
  InnerLoopParams inner_loop;
  /// Empty: vehicles start resting on the ground and take off. Set: they start level at this
  /// altitude, at rest, with the motors at hover thrust, the take-off done and the gravity
  /// estimate at g (the hover the climb ends in): `dynamic.start_airborne`.
  std::optional<double> initial_altitude_m;
  /// Vehicle i's altitude set-point (z of its centre of mass), m (finite, > 0): one per vehicle,
  /// or empty for takeoff_altitude_m for every vehicle. Given, a team that starts in the air
  /// (initial_altitude_m set) starts each vehicle at its own set-point instead.
  std::vector<double> altitudes_m;

  std::vector<Eigen::Vector3d> palette;  ///< vehicle colours (model/palette.hpp); empty: grey
  SceneFraming framing;
  /// Without vehicle_collisions, a team of more vehicles is split into shards of this many (the
  /// last one smaller), each its own MuJoCo model with its own ground plane. >= 1.
  int vehicles_per_shard = kDefaultVehiclesPerShard;
  /// Threads that step the shards (the caller included); 0: AvailableCpuCount() (the CPUs this
  /// process may run on).
  /// The trajectories are the same, bit for bit, for every count. >= 0.
  int threads = 0;
};

/// The team in closed loop with its inner loops. One Step(v_ref, dt) runs dt / physics_timestep_s
/// MuJoCo steps; before each, every vehicle's inner loop turns its state and set-point (v_ref_i
/// held over dt, altitude altitudes_m[i] or takeoff_altitude_m) into rotor thrust commands.
///
/// Air effects (docs/air.md), added to the drag before every MuJoCo step when switched on:
/// - ground_effect: each rotor delivers GroundEffectThrustFactor(z, R) times its motor's thrust
///   (QuadrotorTeam::AddGroundEffect).
/// - downwash: vehicle j is pushed down by F = CDl w^2, the quadratic drag of the airframe
///   (CDl = rho C_D A / 2, so DownwashOn()'s drag area is 2 CDl / rho) in the air's downward
///   velocity w = sum over the other vehicles i of DownwashVelocityMps(wake_i, d, r): d the
///   height of i's rotor-disc centre above j's, r their horizontal distance, wake_i i's actuator
///   disc (4 pi R^2) and its delivered thrust. The wakes are sampled at the start of each Step()
///   and held over dt (a wake needs about d / v_h to reach a vehicle below, 0.22 s per metre at
///   the report airframe's hover induced velocity of 4.55 m/s), so the result does not depend on
///   how the team is split into shards. Every pair is visited: O(N^2) per physics step.
///
/// In moving air (SetAirVelocities: w_i, held over each Step()) the drag acts on the velocity
/// through the air, v - w (QuadrotorTeam), and velocity_reference chooses what the inner loop
/// feeds back: ground, v (its drag compensation CDl v |v|, knowing no wind), or air, v - w (its
/// compensation CDl (v - w) |v - w|, the drag itself). docs/air.md has the steady states. A team
/// that starts airborne (initial_altitude_m) with the air reference starts in the hover that loop
/// holds, at rest in the air: the first SetAirVelocities() before the first Step() gives each
/// vehicle the velocity w_i(0) over the ground. With the ground reference it starts at rest over
/// the ground.
///
/// Faults (returned by Step(), and again by every later Step()): a vehicle upside down (tilt over
/// 90 deg), touching the ground after its take-off, non-finite state, or any MuJoCo warning.
///
/// Shards. Without vehicle collisions a vehicle interacts with the ground only, so a team of more
/// than s = vehicles_per_shard vehicles is split: vehicles s k .. s (k + 1) - 1 (0-based) form
/// shard k, a QuadrotorTeam of its own (shards of one size share one compiled model). Memory and
/// time then grow linearly with the team, where one model would grow with its square. Shards step
/// independently, on `threads` threads, each over the whole dt, so the result does not depend on
/// the thread count. In the air the result is that of one model of the whole team to the bit; in
/// contact with the ground it differs by rounding (MuJoCo solves all contacts of a model as one
/// problem). A fault names the team's vehicle; if several shards fault within one Step(), the
/// earliest physics step wins (the lowest shard on a tie), and the other shards may have run on
/// to the end of dt.
class DynamicPlant final : public Plant {
 public:
  /// @throws std::invalid_argument for invalid parameters, or more than
  ///         kMaxDynamicVehiclesWithCollisions vehicles with vehicle_collisions (checked before
  ///         anything is built); std::runtime_error if MuJoCo rejects the generated model.
  DynamicPlant(const DynamicPlantConfig& config, const TeamMatrix& initial_positions_ne_m);

  std::string name() const override { return "dynamic"; }
  int vehicle_count() const override { return vehicle_count_; }
  const TeamMatrix& positions_ne_m() const override { return p_ne_m_; }
  TeamMatrix velocities_ne_mps() const override;
  /// @throws std::invalid_argument if dt_s is not a whole multiple of the physics timestep.
  std::optional<PlantFault> Step(const TeamMatrix& v_ref_ne_mps, double dt_s) override;
  void SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) override;
  std::optional<double> airframe_span_m() const override { return config_.airframe.span_m(); }
  /// The airframe: the config's `airframe` and `airframe_source` (a preset: four rotors), or
  /// its MJCF airframe's vehicle.
  std::optional<AirframeInfo> airframe_info() const override;
  /// Whether vehicle @p i's inner loop, at one of its updates in the last Step(), asked for the
  /// tilt limit (InnerLoopParams::max_tilt_deg: the horizontal thrust cut back) or its mixer had
  /// to give (MixerOutput::saturated: a rotor at its thrust limit).
  bool saturated(int i) const override {
    const Shard& shard = *shards_[static_cast<size_t>(i / vehicles_per_shard_)];
    return shard.saturated[static_cast<size_t>(i % vehicles_per_shard_)] != 0;
  }
  bool any_saturated() const override { return any_saturated_; }
  /// With vehicle_collisions: the pairs MuJoCo has in contact (QuadrotorTeam::
  /// AppendVehicleContacts), sampled once per Step(), at its last physics step; else nullopt.
  std::optional<std::vector<std::pair<int, int>>> vehicle_contacts() const override;
  /// The free bodies' poses (qpos: centre of mass and attitude in W), for renderers.
  std::optional<std::vector<VehiclePose>> poses_W() const override;
  /// Per vehicle i = 1..N, in this order: alt_i (m), v_north_i, v_east_i (m/s, actual velocity),
  /// roll_deg_i, pitch_deg_i (RollPitchDeg()).
  std::vector<std::string> ExtraColumnNames() const override;
  void AppendExtraColumns(std::vector<double>& row) const override;

  const DynamicPlantConfig& config() const { return config_; }
  /// Vehicle i's altitude set-point, m (DynamicPlantConfig::altitudes_m).
  double altitude_m(int i) const {
    return config_.altitudes_m.empty() ? config_.takeoff_altitude_m
                                       : config_.altitudes_m[static_cast<size_t>(i)];
  }
  /// Number of MuJoCo models: 1 for a team of at most vehicles_per_shard vehicles or with
  /// vehicle_collisions, else ceil(N / vehicles_per_shard).
  int shard_count() const { return static_cast<int>(shards_.size()); }
  /// Shard k (0 .. shard_count() - 1): its model and data; its vehicle j is the team's vehicle
  /// shard(k).first_vehicle_index() + j.
  const QuadrotorTeam& shard(int k) const { return shards_[static_cast<size_t>(k)]->team; }
  /// Threads that step the shards (1 when there is one shard).
  int thread_count() const { return pool_ ? pool_->thread_count() : 1; }
  /// The team's vehicle i (0-based): its inner loop and its state.
  const InnerLoop& inner_loop(int i) const;
  VehicleState vehicle_state(int i) const;

  /// ZYX Euler roll and pitch of the FLU body in ENU, deg: roll about the body x axis (positive
  /// lowers the right side), pitch about the body y axis (positive lowers the nose).
  static Eigen::Vector2d RollPitchDeg(const Eigen::Matrix3d& R_WB);

 private:
  /// One MuJoCo model and the inner loops of its vehicles; stepped by one thread at a time.
  struct Shard {
    Shard(const Airframe& airframe, const SceneOptions& options, int first_vehicle_index)
        : team(airframe, options, first_vehicle_index) {}
    Shard(const DynamicPlantConfig& config, const SceneOptions& options, int first_vehicle_index)
        : team(config.airframe, config.mjcf, options, config.motor_time_constant_s,
               first_vehicle_index) {}
    Shard(const QuadrotorTeam& prototype, const TeamMatrix& p0_ne_m, int first_vehicle_index)
        : team(prototype, p0_ne_m, first_vehicle_index) {}
    QuadrotorTeam team;
    std::vector<InnerLoop> loops;
    std::vector<bool> airborne;
    std::vector<unsigned char> saturated;  ///< per vehicle, over the last Step()
    std::optional<PlantFault> fault;
    long fault_substep = 0;  ///< the physics step within Step() after which `fault` was found
    long physics_steps = 0;  ///< physics steps taken so far (the inner loop's clock)
  };

  /// Runs @p substeps physics steps of shard k with the set-points of its rows of @p v_ref.
  void StepShard(Shard& shard, const TeamMatrix& v_ref_ne_mps, long substeps) const;
  /// The air effects on shard vehicle @p j (ground effect, downwash), added to its applied forces.
  void AddAirEffects(QuadrotorTeam& team, int j) const;
  /// Samples every vehicle's wake (wakes_) for downwash.
  void SampleWakes();

  /// A vehicle's rotor wake as the vehicles below it feel it.
  struct WakeSource {
    Eigen::Vector3d disc_W_m = Eigen::Vector3d::Zero();  ///< centre of its rotor discs in W
    double thrust_n = 0.0;                               ///< delivered thrust, N
  };
  /// Vehicle j's rotor thrusts from the inner loop's output (a built-in airframe).
  void ApplyRotorThrusts(QuadrotorTeam& team, int j, const InnerLoopOutput& out) const;
  /// dynamic.ideal_attitude: vehicle j takes the desired attitude R_WD now (angular velocity
  /// zero); returns the collective the loop asked for along it, |F| = m |a_des + g e_z|, N.
  double TakeDesiredAttitude(QuadrotorTeam& team, int j, const InnerLoopOutput& out) const;
  /// Vehicle j's actuator controls from the inner loop's output (an MJCF airframe).
  void ApplyControls(QuadrotorTeam& team, int j, const InnerLoopOutput& out) const;
  void UpdatePositions();

  DynamicPlantConfig config_;
  long control_every_ = 1;  ///< physics steps per inner-loop update
  double tan_max_tilt_ = 0.0;  ///< tan(max_tilt_deg) of the inner loop, for saturated()
  int vehicle_count_ = 0;
  int vehicles_per_shard_ = 0;  ///< vehicles in every shard but perhaps the last
  std::vector<std::unique_ptr<Shard>> shards_;
  std::unique_ptr<WorkerPool> pool_;  ///< empty: the shards step on the caller's thread
  TeamMatrix p_ne_m_;
  std::optional<PlantFault> fault_;
  bool any_saturated_ = false;  ///< saturated(i) for some i, over the last Step()
  bool stepped_ = false;        ///< Step() has run
  std::vector<WakeSource> wakes_;  ///< with downwash: every vehicle's, at the start of Step()
};

/// The scene of the team a DynamicPlant with @p config builds at @p p0_ne_m (N x 2): free bodies,
/// the config's timestep, collisions, palette and framing. export-model writes the same scene.
SceneOptions SceneOptionsOf(const DynamicPlantConfig& config, const TeamMatrix& p0_ne_m);

/// @throws std::invalid_argument naming dynamic.vehicle_collisions if @p vehicle_collisions and
///         @p vehicle_count > kMaxDynamicVehiclesWithCollisions.
void CheckDynamicTeamSize(int vehicle_count, bool vehicle_collisions);

}  // namespace formsim
