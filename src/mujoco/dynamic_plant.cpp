#include "formsim/mujoco/dynamic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "formsim/flight/aero.hpp"
#include "formsim/model/frames.hpp"

namespace formsim {

SceneOptions SceneOptionsOf(const DynamicPlantConfig& c, const TeamMatrix& p0_ne) {
  SceneOptions o;
  o.initial_positions_ne_m = p0_ne;
  o.initial_altitude_m = c.initial_altitude_m;
  o.vehicle_kind = VehicleBodyKind::kFree;
  o.vehicle_collisions = c.vehicle_collisions;
  o.timestep_s = c.physics_timestep_s;
  o.palette = c.palette;
  o.framing = c.framing;
  return o;
}

DynamicPlant::DynamicPlant(const DynamicPlantConfig& config,
                           const TeamMatrix& initial_positions_ne_m)
    : config_(config), vehicle_count_(static_cast<int>(initial_positions_ne_m.rows())) {
  if (!(std::isfinite(config.takeoff_altitude_m) && config.takeoff_altitude_m > 0.0)) {
    throw std::invalid_argument("dynamic.takeoff_altitude_m: must be a finite number > 0");
  }
  if (config.vehicles_per_shard < 1) {
    throw std::invalid_argument("vehicles_per_shard: must be >= 1, got " +
                                std::to_string(config.vehicles_per_shard));
  }
  if (config.threads < 0) {
    throw std::invalid_argument("threads: must be >= 0, got " + std::to_string(config.threads));
  }
  CheckDynamicTeamSize(vehicle_count_, config.vehicle_collisions);
  // The air effects model four rotor discs of the airframe's radius (flight/aero.hpp).
  if (config.mjcf && (config.ground_effect || config.downwash)) {
    throw std::invalid_argument(
        std::string(config.ground_effect ? "dynamic.ground_effect" : "dynamic.downwash") +
        ": modelled for the preset airframes' four rotors only, not for an MJCF airframe (" +
        config.mjcf->path + ")");
  }
  const int n = vehicle_count_;
  if (!config.altitudes_m.empty()) {
    if (static_cast<int>(config.altitudes_m.size()) != n) {
      throw std::invalid_argument("altitudes_m: expected one per vehicle (" + std::to_string(n) +
                                  "), got " + std::to_string(config.altitudes_m.size()));
    }
    for (size_t i = 0; i < config.altitudes_m.size(); ++i) {
      if (!(std::isfinite(config.altitudes_m[i]) && config.altitudes_m[i] > 0.0)) {
        throw std::invalid_argument("vehicles[" + std::to_string(i) +
                                    "].altitude_m: must be a finite number > 0");
      }
    }
  }
  const bool one_model = config.vehicle_collisions || n <= config.vehicles_per_shard;
  vehicles_per_shard_ = one_model ? std::max(n, 1) : config.vehicles_per_shard;
  const int shard_count = one_model ? 1 : (n + vehicles_per_shard_ - 1) / vehicles_per_shard_;
  const bool start_airborne = config.initial_altitude_m.has_value();
  const double h = config.physics_timestep_s;
  const double period_s = config.inner_loop.control_period_s;
  control_every_ = std::max(1L, std::lround(period_s / h));
  if (period_s > 0.0 &&
      std::abs(static_cast<double>(control_every_) * h - period_s) > 1e-9 * period_s) {
    throw std::invalid_argument("dynamic.control_period_s: must be 0 or a whole multiple of the "
                                "physics timestep (" + std::to_string(h) + " s), got " +
                                std::to_string(period_s));
  }
  InnerLoopParams loop_params = config.inner_loop;
  tan_max_tilt_ = std::tan(loop_params.max_tilt_deg * M_PI / 180.0);
  if (!config.aerodynamic_drag) loop_params.drag_compensation = false;  // nothing to compensate
  shards_.reserve(static_cast<size_t>(shard_count));
  for (int k = 0; k < shard_count; ++k) {
    const int first = k * vehicles_per_shard_;
    const int count = one_model ? n : std::min(vehicles_per_shard_, n - first);
    const TeamMatrix p0_ne = initial_positions_ne_m.middleRows(first, count);
    // Shards of the same size share shard 0's compiled model (compiling one costs milliseconds and
    // a temporary mjData); only a smaller last shard is compiled on its own.
    if (k > 0 && count == shards_.front()->team.vehicle_count()) {
      shards_.push_back(std::make_unique<Shard>(shards_.front()->team, p0_ne, first));
    } else if (config.mjcf) {
      shards_.push_back(std::make_unique<Shard>(config, SceneOptionsOf(config, p0_ne), first));
    } else {
      shards_.push_back(
          std::make_unique<Shard>(config.airframe, SceneOptionsOf(config, p0_ne), first));
    }
    Shard& shard = *shards_.back();
    QuadrotorTeam& team = shard.team;
    const double hover_thrust_n = config.airframe.mass_kg * team.gravity_mps2() / 4.0;
    shard.loops.reserve(static_cast<size_t>(count));
    shard.airborne.assign(static_cast<size_t>(count), start_airborne);
    shard.saturated.assign(static_cast<size_t>(count), 0);
    for (int j = 0; j < count; ++j) {
      const size_t i = static_cast<size_t>(first + j);
      if (start_airborne && !config.altitudes_m.empty() &&
          config.altitudes_m[i] != *config.initial_altitude_m) {
        team.SetAltitude(j, config.altitudes_m[i]);
      }
      if (config.mjcf) {
        const MjVehicle& v = config.mjcf->vehicle;
        shard.loops.emplace_back(config.airframe, v.inertia_B_kg_m2, v.Allocation(), loop_params,
                                 team.gravity_mps2());
        shard.loops.back().Reset(team.state(j).p_W_m.z(), start_airborne);
        if (start_airborne) team.SetControlStates(j, v.HoverControl());
        continue;
      }
      shard.loops.emplace_back(config.airframe, loop_params, team.gravity_mps2());
      shard.loops.back().Reset(team.state(j).p_W_m.z(), start_airborne);
      if (start_airborne) team.SetRotorThrusts(j, Eigen::Vector4d::Constant(hover_thrust_n));
    }
  }
  const int threads = std::min(ResolveThreadCount(config.threads), shard_count);
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads);
  p_ne_m_.resize(n, 2);
  UpdatePositions();
}

const InnerLoop& DynamicPlant::inner_loop(int i) const {
  const Shard& shard = *shards_[static_cast<size_t>(i / vehicles_per_shard_)];
  return shard.loops[static_cast<size_t>(i % vehicles_per_shard_)];
}

VehicleState DynamicPlant::vehicle_state(int i) const {
  return shards_[static_cast<size_t>(i / vehicles_per_shard_)]->team.state(i % vehicles_per_shard_);
}

void DynamicPlant::UpdatePositions() {
  for (int i = 0; i < vehicle_count(); ++i)
    p_ne_m_.row(i) = NeFromEnu(vehicle_state(i).p_W_m).transpose();
}

TeamMatrix DynamicPlant::velocities_ne_mps() const {
  TeamMatrix v(vehicle_count(), 2);
  for (int i = 0; i < vehicle_count(); ++i)
    v.row(i) = NeFromEnu(vehicle_state(i).v_W_mps).transpose();
  return v;
}

void DynamicPlant::StepShard(Shard& shard, const TeamMatrix& v_ref_ne_mps, long substeps) const {
  QuadrotorTeam& team = shard.team;
  const int first = team.first_vehicle_index();
  InnerLoopSetpoint setpoint;
  const double h = team.timestep_s();
  const bool air_referenced = config_.velocity_reference == VelocityReference::kAir;
  std::fill(shard.saturated.begin(), shard.saturated.end(), 0);
  for (long k = 0; k < substeps; ++k) {
    // The inner loop runs every control_every_ physics steps and its commands are held between
    // (a flight controller's rate); drag is physics, applied at every step.
    const bool control_step = shard.physics_steps++ % control_every_ == 0;
    for (int j = 0; j < team.vehicle_count(); ++j) {
      if (control_step) {
        VehicleState state = team.state(j);
        // An air-referenced loop measures its velocity through the air.
        if (air_referenced) state.v_W_mps -= team.air_velocity_W_mps(j);
        setpoint.v_ref_W_xy_mps = XyFromNe(v_ref_ne_mps.row(first + j).transpose());
        setpoint.altitude_m = altitude_m(first + j);
        InnerLoop& loop = shard.loops[static_cast<size_t>(j)];
        const InnerLoopOutput out =
            loop.Update(state, setpoint, h * static_cast<double>(control_every_));
        shard.airborne[static_cast<size_t>(j)] = loop.lifted_off();
        // At the tilt limit the loop scaled the horizontal thrust to exactly F_z tan(max tilt)
        // (the relative margin only absorbs the rounding of that scaling).
        const Eigen::Vector3d F = out.a_des_W_mps2 + Eigen::Vector3d(0.0, 0.0, team.gravity_mps2());
        const bool at_tilt_limit =
            F.head<2>().squaredNorm() >= (1.0 - 1e-9) * (F.z() * tan_max_tilt_) * (F.z() * tan_max_tilt_) &&
            F.head<2>().squaredNorm() > 0.0;
        if (at_tilt_limit || out.mix.saturated) shard.saturated[static_cast<size_t>(j)] = 1;
        if (config_.mjcf) {
          ApplyControls(team, j, out);
        } else {
          ApplyRotorThrusts(team, j, out);
        }
      }  // ideal motors stay at their command in between: MuJoCo's filter has act = ctrl
      if (config_.aerodynamic_drag) {
        team.ApplyDrag(j);
      } else {
        team.ClearAppliedForces(j);
      }
      if (config_.ground_effect || config_.downwash) AddAirEffects(team, j);
    }
    team.StepPhysics();
    if ((shard.fault = team.CheckHealth(shard.airborne))) {
      shard.fault_substep = k;
      return;
    }
  }
}

void DynamicPlant::SampleWakes() {
  wakes_.resize(static_cast<size_t>(vehicle_count()));
  for (const auto& shard : shards_) {
    const QuadrotorTeam& team = shard->team;
    for (int j = 0; j < team.vehicle_count(); ++j) {
      const VehicleState s = team.state(j);
      const std::array<Eigen::Vector3d, 4> discs = team.rotor_discs_W_m(j, s);
      Eigen::Vector4d thrusts_n = team.rotor_thrusts_n(j);
      if (config_.ground_effect) thrusts_n = thrusts_n.cwiseProduct(team.ground_effect_factors(j, s));
      WakeSource& w = wakes_[static_cast<size_t>(team.first_vehicle_index() + j)];
      w.disc_W_m = 0.25 * (discs[0] + discs[1] + discs[2] + discs[3]);
      w.thrust_n = std::max(0.0, thrusts_n.sum());
    }
  }
}

void DynamicPlant::AddAirEffects(QuadrotorTeam& team, int j) const {
  const VehicleState s = team.state(j);
  if (config_.ground_effect) team.AddGroundEffect(j, s);
  if (!config_.downwash) return;
  const Airframe& a = config_.airframe;
  const std::array<Eigen::Vector3d, 4> discs = team.rotor_discs_W_m(j, s);
  const Eigen::Vector3d disc_W = 0.25 * (discs[0] + discs[1] + discs[2] + discs[3]);
  const int self = team.first_vehicle_index() + j;
  RotorWakeParams wake;
  wake.disk_area_m2 = 4.0 * M_PI * a.rotor_radius_m * a.rotor_radius_m;
  double w_mps = 0.0;  // the wakes' downward velocities add
  for (int i = 0; i < vehicle_count_; ++i) {
    const WakeSource& source = wakes_[static_cast<size_t>(i)];
    const double below_m = source.disc_W_m.z() - disc_W.z();
    if (i == self || below_m <= 0.0) continue;
    wake.thrust_n = source.thrust_n;
    w_mps += DownwashVelocityMps(wake, below_m, (source.disc_W_m - disc_W).head<2>().norm());
  }
  // DownwashOn()'s F = rho C_D A_v w^2 / 2 with the airframe's C_D A_v = 2 CDl / rho.
  const double force_n = a.linear_drag_coefficient_n_s2_per_m2 * w_mps * w_mps;
  if (force_n > 0.0) team.AddForce(j, Eigen::Vector3d(0.0, 0.0, -force_n));
}

double DynamicPlant::TakeDesiredAttitude(QuadrotorTeam& team, int j,
                                         const InnerLoopOutput& out) const {
  team.SetAttitude(j, out.R_WD);
  return config_.airframe.mass_kg *
         (out.a_des_W_mps2 + Eigen::Vector3d(0.0, 0.0, team.gravity_mps2())).norm();
}

void DynamicPlant::ApplyRotorThrusts(QuadrotorTeam& team, int j,
                                     const InnerLoopOutput& out) const {
  Eigen::Vector4d thrusts_n = out.rotor_thrusts_n;
  // ideal_attitude: the collective split evenly (no moment is needed).
  if (config_.ideal_attitude) thrusts_n.setConstant(TakeDesiredAttitude(team, j, out) / 4.0);
  if (config_.ideal_motors) {
    team.SetRotorThrusts(j, thrusts_n);
  } else {
    team.SetRotorCommands(j, thrusts_n);
  }
}

void DynamicPlant::ApplyControls(QuadrotorTeam& team, int j, const InnerLoopOutput& out) const {
  const MjVehicle& v = config_.mjcf->vehicle;
  Eigen::VectorXd u = out.controls;
  if (config_.ideal_attitude) {
    // ideal_attitude: the collective and no moment, within ctrlrange.
    u = v.ControlFor(TakeDesiredAttitude(team, j, out), Eigen::Vector3d::Zero())
            .cwiseMax(v.ctrl_min)
            .cwiseMin(v.ctrl_max);
  }
  if (config_.ideal_motors) {
    team.SetControlStates(j, u);
  } else {
    team.SetControls(j, u);
  }
}

std::optional<PlantFault> DynamicPlant::Step(const TeamMatrix& v_ref_ne_mps, double dt_s) {
  if (fault_) return fault_;
  stepped_ = true;
  const double h = shards_.front()->team.timestep_s();
  const long substeps = std::lround(dt_s / h);
  if (substeps < 1 || std::abs(static_cast<double>(substeps) * h - dt_s) > 1e-9 * dt_s) {
    throw std::invalid_argument("dt_s (" + std::to_string(dt_s) +
                                " s) must be a whole multiple of the physics timestep (" +
                                std::to_string(h) + " s)");
  }
  if (v_ref_ne_mps.rows() != vehicle_count() || v_ref_ne_mps.cols() != 2) {
    throw std::invalid_argument("v_ref_ne_mps: expected " + std::to_string(vehicle_count()) +
                                " x 2, got " + std::to_string(v_ref_ne_mps.rows()) + " x " +
                                std::to_string(v_ref_ne_mps.cols()));
  }
  if (config_.downwash) SampleWakes();
  // Each call touches its own shard only and reads v_ref, config_ and wakes_, which nothing writes.
  auto step_shard = [&](int k) {
    StepShard(*shards_[static_cast<size_t>(k)], v_ref_ne_mps, substeps);
  };
  if (pool_) {
    pool_->ParallelFor(shard_count(), step_shard);
  } else {
    for (int k = 0; k < shard_count(); ++k) step_shard(k);
  }
  any_saturated_ = false;
  for (const auto& shard : shards_) {
    for (const unsigned char s : shard->saturated) any_saturated_ = any_saturated_ || s != 0;
  }
  const Shard* first_fault = nullptr;
  for (const auto& shard : shards_) {
    if (shard->fault && (!first_fault || shard->fault_substep < first_fault->fault_substep)) {
      first_fault = shard.get();
    }
  }
  if (first_fault) {
    fault_ = first_fault->fault;
    if (shard_count() > 1 && !fault_->vehicle) {  // a MuJoCo warning: say which model
      const QuadrotorTeam& team = first_fault->team;
      fault_->message += " (in the model of vehicles " +
                         std::to_string(team.first_vehicle_index() + 1) + " to " +
                         std::to_string(team.first_vehicle_index() + team.vehicle_count()) + ")";
    }
  }
  UpdatePositions();
  return fault_;
}

void DynamicPlant::SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) {
  if (air_velocity_ne_mps.rows() != vehicle_count() || air_velocity_ne_mps.cols() != 2) {
    throw std::invalid_argument("air_velocity_ne_mps: expected " + std::to_string(vehicle_count()) +
                                " x 2");
  }
  const bool start_in_air_hover = !stepped_ && config_.initial_altitude_m.has_value() &&
                                  config_.velocity_reference == VelocityReference::kAir;
  for (auto& shard : shards_) {
    QuadrotorTeam& team = shard->team;
    for (int j = 0; j < team.vehicle_count(); ++j) {
      const int i = team.first_vehicle_index() + j;
      const Eigen::Vector3d w_W = EnuFromNe(air_velocity_ne_mps.row(i).transpose(), 0.0);
      team.SetAirVelocity(j, w_W);
      // An air-referenced loop's hover is at rest in the air: a vehicle starting in it moves with
      // the air over the ground.
      if (start_in_air_hover) team.SetVelocity(j, w_W);
    }
  }
}

std::optional<std::vector<std::pair<int, int>>> DynamicPlant::vehicle_contacts() const {
  if (!config_.vehicle_collisions) return std::nullopt;
  std::vector<std::pair<int, int>> pairs;
  for (const auto& shard : shards_) shard->team.AppendVehicleContacts(pairs);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::optional<AirframeInfo> DynamicPlant::airframe_info() const {
  AirframeInfo info;
  info.name = config_.airframe.name;
  info.source = config_.airframe_source;
  info.mass_kg = config_.airframe.mass_kg;
  info.inertia_diag_kg_m2 = config_.airframe.inertia_diag_kg_m2;
  info.actuation = MjActuationName(MjActuation::kPerRotor);
  info.rotor_count = 4;
  info.span_m = config_.airframe.span_m();
  if (config_.mjcf) {
    const MjVehicle& v = config_.mjcf->vehicle;
    info.actuation = MjActuationName(v.actuation);
    info.rotor_count = static_cast<int>(v.rotors.size());
    info.rewrites = config_.mjcf->rewrites;
  }
  return info;
}

std::optional<std::vector<VehiclePose>> DynamicPlant::poses_W() const {
  std::vector<VehiclePose> poses(static_cast<size_t>(vehicle_count()));
  for (int i = 0; i < vehicle_count(); ++i) {
    const VehicleState s = vehicle_state(i);
    poses[static_cast<size_t>(i)].p_W = s.p_W_m;
    poses[static_cast<size_t>(i)].q_WB = Eigen::Quaterniond(s.R_WB);
  }
  return poses;
}

Eigen::Vector2d DynamicPlant::RollPitchDeg(const Eigen::Matrix3d& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return Eigen::Vector2d(roll, pitch) * 180.0 / M_PI;
}

std::vector<std::string> DynamicPlant::ExtraColumnNames() const {
  std::vector<std::string> names;
  for (int i = 1; i <= vehicle_count(); ++i) {
    const std::string s = std::to_string(i);
    for (const char* base : {"alt_", "v_north_", "v_east_", "roll_deg_", "pitch_deg_"}) {
      names.push_back(base + s);
    }
  }
  return names;
}

void DynamicPlant::AppendExtraColumns(std::vector<double>& row) const {
  for (int i = 0; i < vehicle_count(); ++i) {
    const VehicleState s = vehicle_state(i);
    const Vector2d v_ne = NeFromEnu(s.v_W_mps);
    const Eigen::Vector2d rp = RollPitchDeg(s.R_WB);
    row.push_back(s.p_W_m.z());
    row.push_back(v_ne.x());
    row.push_back(v_ne.y());
    row.push_back(rp.x());
    row.push_back(rp.y());
  }
}

void CheckDynamicTeamSize(int vehicle_count, bool vehicle_collisions) {
  if (vehicle_collisions && vehicle_count > kMaxDynamicVehiclesWithCollisions) {
    throw std::invalid_argument(
        "dynamic.vehicle_collisions: with collisions between vehicles the dynamic plant flies at "
        "most " + std::to_string(kMaxDynamicVehiclesWithCollisions) +
        " vehicles (one MuJoCo model, whose dense constraint matrices grow with the square of the "
        "team); the team has " + std::to_string(vehicle_count) +
        "; without collisions any number flies");
  }
}

}  // namespace formsim
