#include "formsim/mujoco/quadrotor_team.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "formsim/flight/aero.hpp"
#include "formsim/model/frames.hpp"

namespace formsim {
namespace {

int RequireId(const mjModel& m, int type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw std::runtime_error("generated model lacks \"" + name + "\"");
  return id;
}

std::string TimeText(double t_s) {
  std::ostringstream s;
  s.precision(6);
  s << t_s;
  return s.str();
}

}  // namespace

QuadrotorTeam::QuadrotorTeam(const Airframe& airframe, const SceneOptions& options,
                             int first_vehicle_index)
    : airframe_(airframe), first_vehicle_index_(first_vehicle_index) {
  if (options.vehicle_kind != VehicleBodyKind::kFree) {
    throw std::invalid_argument("QuadrotorTeam needs free-body vehicles");
  }
  if (first_vehicle_index < 0) {
    throw std::invalid_argument("first_vehicle_index: must be >= 0, got " +
                                std::to_string(first_vehicle_index));
  }
  xml_ = std::make_shared<const std::string>(BuildSceneXml(airframe, options));
  model_ = CompileMjcf(*xml_);
  data_ = MakeMjData(*model_);
  // All actuators have filter dynamics, so activation j belongs to actuator j (MuJoCo 2.2 stores
  // the activations of stateful actuators, which come last, in actuator order).
  if (model_->na != model_->nu) throw std::runtime_error("every rotor actuator must have motor dynamics");
  Index(static_cast<int>(options.initial_positions_ne_m.rows()));
}

QuadrotorTeam::QuadrotorTeam(const Airframe& airframe, std::shared_ptr<const MjcfAirframe> mjcf,
                             const SceneOptions& options,
                             std::optional<double> motor_time_constant_s, int first_vehicle_index)
    : airframe_(airframe), mjcf_(std::move(mjcf)), first_vehicle_index_(first_vehicle_index) {
  if (!mjcf_) throw std::invalid_argument("QuadrotorTeam: no MJCF airframe");
  if (options.vehicle_kind != VehicleBodyKind::kFree) {
    throw std::invalid_argument("QuadrotorTeam needs free-body vehicles");
  }
  if (first_vehicle_index < 0) {
    throw std::invalid_argument("first_vehicle_index: must be >= 0, got " +
                                std::to_string(first_vehicle_index));
  }
  xml_ = std::make_shared<const std::string>(
      BuildMjcfSceneXml(*mjcf_, options, motor_time_constant_s));
  model_ = CompileMjcf(*xml_);
  data_ = MakeMjData(*model_);
  // Either every actuator has a lag (activation j is actuator j's) or none has.
  if (model_->na != 0 && model_->na != model_->nu) {
    throw std::runtime_error("the actuators must all have a lag or none");
  }
  Index(static_cast<int>(options.initial_positions_ne_m.rows()));
}

void QuadrotorTeam::Index(int n) {
  const mjModel& m = *model_;
  vehicles_.resize(static_cast<size_t>(n));
  air_W_mps_.assign(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  vehicle_of_geom_.assign(static_cast<size_t>(m.ngeom), -1);
  for (int i = 0; i < n; ++i) {
    Vehicle& v = vehicles_[static_cast<size_t>(i)];
    v.body = RequireId(m, mjOBJ_BODY, VehicleBodyName(i));
    const int joint = RequireId(m, mjOBJ_JOINT, VehicleJointName(i));
    v.qpos = m.jnt_qposadr[joint];
    v.qvel = m.jnt_dofadr[joint];
    if (mjcf_) {
      const auto count = static_cast<int>(mjcf_->vehicle.actuator_ids.size());
      for (int k = 0; k < count; ++k) {
        v.actuators.push_back(RequireId(m, mjOBJ_ACTUATOR, MjcfActuatorName(*mjcf_, i, k)));
      }
    } else {
      for (int k = 0; k < 4; ++k) {
        v.actuators.push_back(RequireId(m, mjOBJ_ACTUATOR, MotorActuatorName(i, k)));
      }
    }
  }
  // Every body of a vehicle's subtree belongs to it (an MJCF airframe may have several).
  std::vector<int> vehicle_of_body(static_cast<size_t>(m.nbody), -1);
  for (int i = 0; i < n; ++i)
    vehicle_of_body[static_cast<size_t>(vehicles_[static_cast<size_t>(i)].body)] = i;
  for (int b = 1; b < m.nbody; ++b) {
    const auto parent = static_cast<size_t>(m.body_parentid[b]);
    if (vehicle_of_body[static_cast<size_t>(b)] < 0 && parent != 0) {
      vehicle_of_body[static_cast<size_t>(b)] = vehicle_of_body[parent];
    }
  }
  for (int g = 0; g < m.ngeom; ++g) {
    vehicle_of_geom_[static_cast<size_t>(g)] =
        vehicle_of_body[static_cast<size_t>(m.geom_bodyid[g])];
  }
  ground_geom_ = RequireId(m, mjOBJ_GEOM, kGroundGeomName);
  Settle();
}

QuadrotorTeam::QuadrotorTeam(const QuadrotorTeam& prototype,
                             const TeamMatrix& initial_positions_ne_m, int first_vehicle_index)
    : airframe_(prototype.airframe_),
      mjcf_(prototype.mjcf_),
      first_vehicle_index_(first_vehicle_index),
      xml_(prototype.xml_),
      model_(prototype.model_),
      data_(MakeMjData(*model_)),
      vehicles_(prototype.vehicles_),
      air_W_mps_(prototype.vehicles_.size(), Eigen::Vector3d::Zero()),
      vehicle_of_geom_(prototype.vehicle_of_geom_),
      ground_geom_(prototype.ground_geom_) {
  if (initial_positions_ne_m.rows() != vehicle_count() || initial_positions_ne_m.cols() != 2 ||
      !initial_positions_ne_m.allFinite()) {
    throw std::invalid_argument("initial_positions_ne_m: expected " +
                                std::to_string(vehicle_count()) + " finite rows of 2");
  }
  if (first_vehicle_index < 0) {
    throw std::invalid_argument("first_vehicle_index: must be >= 0, got " +
                                std::to_string(first_vehicle_index));
  }
  // mj_makeData started from qpos0: keep each vehicle's altitude and attitude, move it in x, y.
  for (int i = 0; i < vehicle_count(); ++i) {
    const Eigen::Vector3d p_W = EnuFromNe(initial_positions_ne_m.row(i).transpose(), 0.0);
    mjtNum* q = data_->qpos + vehicles_[static_cast<size_t>(i)].qpos;
    q[0] = p_W.x();
    q[1] = p_W.y();
  }
  Settle();
}

void QuadrotorTeam::Settle() {
  mj_forward(model_.get(), data_.get());
  for (int w = 0; w < mjNWARNING; ++w)
    warnings_at_start_[static_cast<size_t>(w)] = data_->warning[w].number;
}

VehicleState QuadrotorTeam::state(int i) const {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  const mjtNum* q = data_->qpos + v.qpos;
  const mjtNum* dq = data_->qvel + v.qvel;
  VehicleState s;
  s.p_W_m = Eigen::Vector3d(q[0], q[1], q[2]);
  // MuJoCo quaternions are (w, x, y, z) and need not be exactly unit after integration.
  s.R_WB = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  s.v_W_mps = Eigen::Vector3d(dq[0], dq[1], dq[2]);    // free joint: linear velocity in W
  s.w_B_radps = Eigen::Vector3d(dq[3], dq[4], dq[5]);  // ... and angular velocity in B
  return s;
}

void QuadrotorTeam::SetRotorCommands(int i, const Eigen::Vector4d& thrusts_n) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  for (int k = 0; k < 4; ++k) data_->ctrl[v.actuators[static_cast<size_t>(k)]] = thrusts_n[k];
}

void QuadrotorTeam::SetRotorThrusts(int i, const Eigen::Vector4d& thrusts_n) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  for (int k = 0; k < 4; ++k) data_->act[v.actuators[static_cast<size_t>(k)]] = thrusts_n[k];
  SetRotorCommands(i, thrusts_n);
}

void QuadrotorTeam::SetControls(int i, const Eigen::VectorXd& u) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  for (size_t k = 0; k < v.actuators.size(); ++k) {
    data_->ctrl[v.actuators[k]] = u[static_cast<Eigen::Index>(k)];
  }
}

void QuadrotorTeam::SetControlStates(int i, const Eigen::VectorXd& u) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  if (model_->na == model_->nu) {  // activation j is actuator j's (see the constructors)
    for (size_t k = 0; k < v.actuators.size(); ++k) {
      data_->act[v.actuators[k]] = u[static_cast<Eigen::Index>(k)];
    }
  }
  SetControls(i, u);
}

void QuadrotorTeam::SetAttitude(int i, const Eigen::Matrix3d& R_WB) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  const Eigen::Quaterniond q(R_WB);
  mjtNum* qpos = data_->qpos + v.qpos + 3;  // MuJoCo's (w, x, y, z)
  qpos[0] = q.w();
  qpos[1] = q.x();
  qpos[2] = q.y();
  qpos[3] = q.z();
  for (int a = 3; a < 6; ++a) data_->qvel[v.qvel + a] = 0.0;
}

void QuadrotorTeam::ClearAppliedForces(int i) {
  mjtNum* q = data_->qfrc_applied + vehicles_[static_cast<size_t>(i)].qvel;  // see ApplyDrag()
  for (int a = 0; a < 6; ++a) q[a] = 0.0;
}

std::array<Eigen::Vector3d, 4> QuadrotorTeam::rotor_discs_W_m(int i, const VehicleState& s) const {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  std::array<Eigen::Vector3d, 4> discs;
  for (int k = 0; k < 4; ++k) {
    const int site = model_->actuator_trnid[2 * v.actuators[static_cast<size_t>(k)]];
    const Eigen::Vector3d r_B(model_->site_pos[3 * site], model_->site_pos[3 * site + 1],
                              model_->site_pos[3 * site + 2]);
    discs[static_cast<size_t>(k)] = s.p_W_m + s.R_WB * r_B;
  }
  return discs;
}

Eigen::Vector4d QuadrotorTeam::ground_effect_factors(int i, const VehicleState& s) const {
  const std::array<Eigen::Vector3d, 4> discs = rotor_discs_W_m(i, s);
  Eigen::Vector4d factors;
  for (int k = 0; k < 4; ++k) {
    factors[k] = GroundEffectThrustFactor(discs[static_cast<size_t>(k)].z(), airframe_.rotor_radius_m);
  }
  return factors;
}

void QuadrotorTeam::AddGroundEffect(int i, const VehicleState& s) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  const Eigen::Vector4d factors = ground_effect_factors(i, s);
  Eigen::Vector3d F_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d M_B = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const int actuator = v.actuators[static_cast<size_t>(k)];
    const int site = model_->actuator_trnid[2 * actuator];
    const Eigen::Vector3d r_B(model_->site_pos[3 * site], model_->site_pos[3 * site + 1],
                              model_->site_pos[3 * site + 2]);
    // The actuator's force axis: its gear's force part, in the site's frame, rotated into B.
    const mjtNum* q = model_->site_quat + 4 * site;  // MuJoCo's (w, x, y, z)
    const mjtNum* gear = model_->actuator_gear + 6 * actuator;
    const Eigen::Vector3d axis_B =
        Eigen::Quaterniond(q[0], q[1], q[2], q[3]) * Eigen::Vector3d(gear[0], gear[1], gear[2]);
    const Eigen::Vector3d dF_B = (factors[k] - 1.0) * data_->act[actuator] * axis_B;
    F_B += dF_B;
    M_B += r_B.cross(dF_B);
  }
  const Eigen::Vector3d F_W = s.R_WB * F_B;
  mjtNum* q = data_->qfrc_applied + v.qvel;  // F_W and M_B as they are (see ApplyDrag())
  for (int a = 0; a < 3; ++a) {
    q[a] += F_W[a];
    q[3 + a] += M_B[a];
  }
}

void QuadrotorTeam::AddForce(int i, const Eigen::Vector3d& F_W) {
  mjtNum* q = data_->qfrc_applied + vehicles_[static_cast<size_t>(i)].qvel;
  for (int a = 0; a < 3; ++a) q[a] += F_W[a];
}

void QuadrotorTeam::SetAltitude(int i, double z_m) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  data_->qpos[v.qpos + 2] = z_m;
  for (int a = 0; a < 6; ++a) data_->qvel[v.qvel + a] = 0.0;
  Settle();
}

void QuadrotorTeam::SetVelocity(int i, const Eigen::Vector3d& v_W_mps) {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  for (int a = 0; a < 3; ++a) data_->qvel[v.qvel + a] = v_W_mps[a];
  Settle();
}

Eigen::Vector4d QuadrotorTeam::rotor_thrusts_n(int i) const {
  const Vehicle& v = vehicles_[static_cast<size_t>(i)];
  Eigen::Vector4d f;
  for (int k = 0; k < 4; ++k) f[k] = data_->act[v.actuators[static_cast<size_t>(k)]];
  return f;
}

void QuadrotorTeam::ApplyDrag(int i, const VehicleState& s) {
  const double cd_linear = airframe_.linear_drag_coefficient_n_s2_per_m2;
  const double cd_angular = airframe_.angular_drag_coefficient_n_m_s2;
  // The free joint's generalised forces: a world force at the body's origin, which is its centre
  // of mass (the <inertial> sits at 0), then a moment in B. So qfrc_applied takes F_W and M_B as
  // they are: the same forces as xfrc_applied (F_W, R_WB M_B) at the centre of mass, without the
  // Jacobians MuJoCo would compute for every body with a non-zero xfrc_applied.
  const Eigen::Vector3d v_air_W = s.v_W_mps - air_W_mps_[static_cast<size_t>(i)];  // through the air
  const Eigen::Vector3d F_W = -cd_linear * v_air_W.cwiseProduct(v_air_W.cwiseAbs());
  const Eigen::Vector3d M_B = -cd_angular * s.w_B_radps.cwiseProduct(s.w_B_radps.cwiseAbs());
  mjtNum* q = data_->qfrc_applied + vehicles_[static_cast<size_t>(i)].qvel;
  for (int a = 0; a < 3; ++a) {
    q[a] = F_W[a];
    q[3 + a] = M_B[a];
  }
}

void QuadrotorTeam::ApplyDrag(int i) {
  const mjtNum* dq = data_->qvel + vehicles_[static_cast<size_t>(i)].qvel;
  VehicleState s;
  s.v_W_mps = Eigen::Vector3d(dq[0], dq[1], dq[2]);
  s.w_B_radps = Eigen::Vector3d(dq[3], dq[4], dq[5]);
  ApplyDrag(i, s);  // uses the two velocities only
}

void QuadrotorTeam::Step() {
  for (int i = 0; i < vehicle_count(); ++i) ApplyDrag(i, state(i));
  StepPhysics();
}

std::optional<PlantFault> QuadrotorTeam::CheckHealth(const std::vector<bool>& airborne) const {
  const double t = data_->time;
  const std::string warnings = NewMujocoWarnings(*data_, warnings_at_start_.data());
  if (!warnings.empty()) {
    return PlantFault{"MuJoCo warning at t = " + TimeText(t) + " s: " + warnings, std::nullopt,
                      "MuJoCo warning"};
  }
  for (int i = 0; i < vehicle_count(); ++i) {
    const Vehicle& v = vehicles_[static_cast<size_t>(i)];
    bool finite = true;
    for (int a = 0; a < 7; ++a) finite = finite && std::isfinite(data_->qpos[v.qpos + a]);
    for (int a = 0; a < 6; ++a) finite = finite && std::isfinite(data_->qvel[v.qvel + a]);
    const int team_index = first_vehicle_index_ + i;
    const std::string who = "vehicle " + std::to_string(team_index + 1);
    if (!finite) {
      return PlantFault{who + ": non-finite state at t = " + TimeText(t) + " s", team_index,
                        "state"};
    }
    const mjtNum* v_W = data_->qvel + v.qvel;
    const double speed2 = v_W[0] * v_W[0] + v_W[1] * v_W[1] + v_W[2] * v_W[2];
    if (speed2 > HealthBounds::kSpeed_mps * HealthBounds::kSpeed_mps) {
      return PlantFault{who + ": speed " + TimeText(std::sqrt(speed2)) + " m/s beyond the bound " +
                            TimeText(HealthBounds::kSpeed_mps) + " m/s at t = " + TimeText(t) + " s",
                        team_index, "velocity", std::sqrt(speed2), HealthBounds::kSpeed_mps};
    }
    // R_WB(2, 2) = 1 - 2 (x^2 + y^2) / |q|^2, the cosine of the tilt, straight from the quaternion.
    const mjtNum* q = data_->qpos + v.qpos + 3;
    const double cos_tilt = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]) /
                                      (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (cos_tilt < 0.0) {
      const double tilt_deg = std::acos(std::max(-1.0, cos_tilt)) * 180.0 / M_PI;
      return PlantFault{
          who + " flipped (tilt " + TimeText(tilt_deg) + " deg) at t = " + TimeText(t) + " s",
          team_index, "tilt", tilt_deg, 90.0};
    }
  }
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    int other = -1;
    if (contact.geom1 == ground_geom_) other = contact.geom2;
    if (contact.geom2 == ground_geom_) other = contact.geom1;
    if (other < 0) continue;
    const int i = vehicle_of_geom_[static_cast<size_t>(other)];
    if (i >= 0 && airborne[static_cast<size_t>(i)]) {
      const int team_index = first_vehicle_index_ + i;
      return PlantFault{"vehicle " + std::to_string(team_index + 1) +
                            " hit the ground after take-off at t = " + TimeText(t) + " s",
                        team_index, "ground contact"};
    }
  }
  return std::nullopt;
}

void QuadrotorTeam::AppendVehicleContacts(std::vector<std::pair<int, int>>& pairs) const {
  const size_t begin = pairs.size();
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    const int a = vehicle_of_geom_[static_cast<size_t>(contact.geom1)];
    const int b = vehicle_of_geom_[static_cast<size_t>(contact.geom2)];
    if (a < 0 || b < 0 || a == b) continue;
    const std::pair<int, int> pair(first_vehicle_index_ + std::min(a, b),
                                   first_vehicle_index_ + std::max(a, b));
    if (std::find(pairs.begin() + static_cast<std::ptrdiff_t>(begin), pairs.end(), pair) ==
        pairs.end()) {
      pairs.push_back(pair);
    }
  }
}

}  // namespace formsim
