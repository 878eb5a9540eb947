#include "formsim/mujoco/mj_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim {
namespace {

// A direction counts as along an axis if its components off that axis are at most this fraction
// of its length: far above the rounding that an orientation written as euler or axisangle picks
// up on its way to the compiled quaternion, far below any tilt meant in a model (1 degree is
// 1.7e-2).
constexpr double kAlignTolerance = 1e-9;

std::string Name(const mjModel& m, int type, int id, const char* what) {
  const char* name = mj_id2name(&m, type, id);
  if (name != nullptr && name[0] != '\0') return std::string("'") + name + "'";
  return std::string("unnamed ") + what + " #" + std::to_string(id);
}

std::string Vec(const double* v, int n) {
  std::ostringstream out;
  out.precision(6);
  for (int i = 0; i < n; ++i) out << (i > 0 ? " " : "") << v[i];
  return out.str();
}

Eigen::Matrix3d Rotation(const mjtNum* quat_wxyz) {
  return Eigen::Quaterniond(quat_wxyz[0], quat_wxyz[1], quat_wxyz[2], quat_wxyz[3])
      .normalized()
      .toRotationMatrix();
}

[[noreturn]] void Refuse(const std::string& message) {
  throw std::invalid_argument("airframe model: " + message);
}

int FindFreeBody(const mjModel& m) {
  std::vector<int> bodies;
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] == mjJNT_FREE) bodies.push_back(m.jnt_bodyid[j]);
  }
  if (bodies.size() == 1) return bodies.front();
  if (bodies.empty()) {
    Refuse("no body has a free joint; expected exactly one free body, the vehicle");
  }
  std::string names;
  for (const int b : bodies) names += (names.empty() ? "" : ", ") + Name(m, mjOBJ_BODY, b, "body");
  Refuse(std::to_string(bodies.size()) + " bodies have a free joint (" + names +
         "); expected exactly one free body, the vehicle");
}

// Poses in B of the free body's subtree: in_subtree[b], p_B[b], R_B[b] (the qpos0 configuration).
struct SubtreePoses {
  std::vector<bool> in_subtree;
  std::vector<Eigen::Vector3d> p_B;
  std::vector<Eigen::Matrix3d> R_B;
};

SubtreePoses PosesInB(const mjModel& m, int root) {
  SubtreePoses s;
  s.in_subtree.assign(static_cast<size_t>(m.nbody), false);
  s.p_B.assign(static_cast<size_t>(m.nbody), Eigen::Vector3d::Zero());
  s.R_B.assign(static_cast<size_t>(m.nbody), Eigen::Matrix3d::Identity());
  s.in_subtree[static_cast<size_t>(root)] = true;
  // MuJoCo numbers a body after its parent, so one pass in id order composes every chain.
  for (int b = root + 1; b < m.nbody; ++b) {
    const auto parent = static_cast<size_t>(m.body_parentid[b]);
    if (!s.in_subtree[parent]) continue;
    const auto i = static_cast<size_t>(b);
    s.in_subtree[i] = true;
    s.p_B[i] = s.p_B[parent] + s.R_B[parent] * Eigen::Vector3d(m.body_pos + 3 * b);
    s.R_B[i] = s.R_B[parent] * Rotation(m.body_quat + 4 * b);
  }
  return s;
}

// One actuator's wrench in B per unit ctrl: its force, applied at the site, and the gear's moment.
struct ActuatorWrench {
  int id = -1;
  int site = -1;
  Eigen::Vector3d site_B_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();   // N per ctrl unit
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  // N m per ctrl unit (the gear's moment)
  double gear_force_z = 0.0;                           // gear[2]
};

bool AlongZ(const Eigen::Vector3d& v) { return v.head<2>().norm() <= kAlignTolerance * v.norm(); }

// The axis (0, 1, 2) that @p v lies along, or -1.
int AxisOf(const Eigen::Vector3d& v) {
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d off_axis = v;
    off_axis[a] = 0.0;
    if (v.norm() > 0.0 && off_axis.norm() <= kAlignTolerance * v.norm()) return a;
  }
  return -1;
}

ActuatorWrench ReadActuator(const mjModel& m, int a, const SubtreePoses& poses) {
  const std::string name = Name(m, mjOBJ_ACTUATOR, a, "actuator");
  if (m.actuator_trntype[a] != mjTRN_SITE) {
    Refuse("actuator " + name + " does not act on a site (trntype " +
           std::to_string(m.actuator_trntype[a]) +
           "); expected every actuator to be a motor on a site of the free body");
  }
  const int site = m.actuator_trnid[2 * a];
  const int body = m.site_bodyid[site];
  if (!poses.in_subtree[static_cast<size_t>(body)]) {
    Refuse("actuator " + name + " acts on site " + Name(m, mjOBJ_SITE, site, "site") + " of body " +
           Name(m, mjOBJ_BODY, body, "body") +
           ", outside the free body's subtree; expected every actuator on the vehicle");
  }
  if (m.actuator_gaintype[a] != mjGAIN_FIXED || m.actuator_biastype[a] != mjBIAS_NONE ||
      m.actuator_dyntype[a] != mjDYN_NONE) {
    Refuse("actuator " + name + " has gaintype " + std::to_string(m.actuator_gaintype[a]) +
           ", biastype " + std::to_string(m.actuator_biastype[a]) + ", dyntype " +
           std::to_string(m.actuator_dyntype[a]) +
           "; expected a <motor> (fixed gain, no bias, no activation dynamics)");
  }
  if (m.actuator_ctrllimited[a] == 0) {
    Refuse("actuator " + name +
           " has no ctrlrange (ctrllimited is false); expected ctrllimited=\"true\" and a "
           "ctrlrange that bounds its thrust or moment");
  }
  const double gain = m.actuator_gainprm[a * mjNGAIN];
  const auto i = static_cast<size_t>(body);
  const Eigen::Matrix3d R_BS = poses.R_B[i] * Rotation(m.site_quat + 4 * site);
  const mjtNum* gear = m.actuator_gear + 6 * a;
  ActuatorWrench w;
  w.id = a;
  w.site = site;
  w.site_B_m = poses.p_B[i] + poses.R_B[i] * Eigen::Vector3d(m.site_pos + 3 * site);
  w.force_B = gain * R_BS * Eigen::Vector3d(gear[0], gear[1], gear[2]);
  w.torque_B = gain * R_BS * Eigen::Vector3d(gear[3], gear[4], gear[5]);
  w.gear_force_z = gear[2];
  return w;
}

std::string Names(const mjModel& m, const std::vector<ActuatorWrench>& ws) {
  std::string out;
  for (const ActuatorWrench& w : ws) {
    out += (out.empty() ? "" : ", ") + Name(m, mjOBJ_ACTUATOR, w.id, "actuator");
  }
  return out.empty() ? "none" : out;
}

constexpr const char* kExpected =
    "expected either three or more rotor motors on sites (gear=\"0 0 1 0 0 c\", a force along "
    "the body's z axis and a yaw moment c per newton) or one thrust motor along the body's z axis "
    "and three moment motors (gear=\"0 0 0 1 0 0\", \"0 0 0 0 1 0\", \"0 0 0 0 0 1\") on one site";

}  // namespace

const char* MjActuationName(MjActuation actuation) {
  return actuation == MjActuation::kPerRotor ? "per_rotor" : "wrench";
}

Eigen::VectorXd MjVehicle::ControlFor(double thrust_n, const Eigen::Vector3d& moment_B_n_m) const {
  Eigen::Vector4d wrench;
  wrench << thrust_n, moment_B_n_m;
  return mixer * wrench;
}

Eigen::VectorXd MjVehicle::HoverControl() const {
  return ControlFor(weight_n(), Eigen::Vector3d::Zero());
}

MjVehicle ReadMjVehicle(const mjModel& m) {
  MjVehicle v;
  v.body_id = FindFreeBody(m);
  v.body_name = Name(m, mjOBJ_BODY, v.body_id, "body");
  const SubtreePoses poses = PosesInB(m, v.body_id);

  // Mass properties of the subtree, from each body's inertial frame.
  v.mass_kg = m.body_subtreemass[v.body_id];
  if (!(v.mass_kg > 0.0)) {
    Refuse("the free body " + v.body_name +
           " and its subtree have no mass; expected a vehicle "
           "with mass (geoms with density or mass, or an <inertial>)");
  }
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int b = v.body_id; b < m.nbody; ++b) {
    const auto i = static_cast<size_t>(b);
    if (!poses.in_subtree[i]) continue;
    moment += m.body_mass[b] * (poses.p_B[i] + poses.R_B[i] * Eigen::Vector3d(m.body_ipos + 3 * b));
  }
  v.com_B_m = moment / v.mass_kg;
  for (int b = v.body_id; b < m.nbody; ++b) {
    const auto i = static_cast<size_t>(b);
    if (!poses.in_subtree[i]) continue;
    const Eigen::Matrix3d R = poses.R_B[i] * Rotation(m.body_iquat + 4 * b);
    const Eigen::Vector3d d =
        poses.p_B[i] + poses.R_B[i] * Eigen::Vector3d(m.body_ipos + 3 * b) - v.com_B_m;
    v.inertia_B_kg_m2 +=
        R * Eigen::Vector3d(m.body_inertia + 3 * b).asDiagonal() * R.transpose() +
        m.body_mass[b] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  const Eigen::Matrix3d& J = v.inertia_B_kg_m2;
  const double off = std::max({std::abs(J(0, 1)), std::abs(J(0, 2)), std::abs(J(1, 2))});
  v.inertia_is_diagonal = off <= 1e-9 * J.diagonal().maxCoeff();
  v.gravity_m_s2 = Eigen::Vector3d(m.opt.gravity).norm();

  // Actuators: each one's unit-ctrl wrench in B, sorted into thrusts and pure moments.
  std::vector<ActuatorWrench> thrusts;
  std::vector<ActuatorWrench> moments;
  for (int a = 0; a < m.nu; ++a) {
    const ActuatorWrench w = ReadActuator(m, a, poses);
    const std::string name = Name(m, mjOBJ_ACTUATOR, a, "actuator");
    const std::string gear = " (gear " + Vec(m.actuator_gear + 6 * a, 6) + " on site " +
                             Name(m, mjOBJ_SITE, w.site, "site") + ")";
    if (w.force_B.norm() > 0.0) {
      if (!AlongZ(w.force_B) || w.force_B.z() <= 0.0) {
        Refuse("actuator " + name + gear + " has a force along (" +
               Vec(w.force_B.normalized().data(), 3) +
               ") in the body frame; expected a force along the body's +z axis. " + kExpected);
      }
      if (w.torque_B.norm() > 0.0 && !AlongZ(w.torque_B)) {
        Refuse("actuator " + name + gear + " has a moment along (" +
               Vec(w.torque_B.normalized().data(), 3) +
               ") in the body frame besides its thrust; expected only a yaw moment (about z). " +
               kExpected);
      }
      thrusts.push_back(w);
    } else if (w.torque_B.norm() > 0.0 && AxisOf(w.torque_B) >= 0) {
      moments.push_back(w);
    } else {
      Refuse("actuator " + name + gear +
             " is neither a thrust along the body's z axis nor a moment about one body axis; " +
             kExpected);
    }
  }
  const std::string found =
      "found " + std::to_string(m.nu) + " actuators: " + std::to_string(thrusts.size()) +
      " with a force along z (" + Names(m, thrusts) + "), " + std::to_string(moments.size()) +
      " pure moments (" + Names(m, moments) + ")";
  std::vector<ActuatorWrench> used;
  if (thrusts.empty()) {
    Refuse("no thrust actuator: " + found + "; " + kExpected);
  } else if (moments.empty() && thrusts.size() >= 3) {
    v.actuation = MjActuation::kPerRotor;
    used = thrusts;
  } else if (thrusts.size() == 1 && moments.size() == 3) {
    bool axes[3] = {false, false, false};
    for (const ActuatorWrench& w : moments) axes[AxisOf(w.torque_B)] = true;
    bool one_site = true;
    for (const ActuatorWrench& w : moments) one_site = one_site && w.site == thrusts[0].site;
    if (!(axes[0] && axes[1] && axes[2]) || !one_site) {
      Refuse(
          found +
          (one_site ? ", about fewer than three distinct axes" : ", not all on the thrust's site") +
          "; " + kExpected);
    }
    v.actuation = MjActuation::kWrench;
    used = thrusts;
    used.insert(used.end(), moments.begin(), moments.end());
  } else {
    Refuse(found + "; " + kExpected);
  }

  // Allocation: thrust and moment about the centre of mass per unit ctrl, one column each.
  const auto n = static_cast<Eigen::Index>(used.size());
  v.allocation.resize(4, n);
  v.ctrl_min.resize(n);
  v.ctrl_max.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const ActuatorWrench& w = used[static_cast<size_t>(j)];
    const Eigen::Vector3d moment_B = (w.site_B_m - v.com_B_m).cross(w.force_B) + w.torque_B;
    v.allocation.col(j) << w.force_B.z(), moment_B;
    v.actuator_ids.push_back(w.id);
    v.actuator_names.push_back(Name(m, mjOBJ_ACTUATOR, w.id, "actuator"));
    v.actuator_gains.push_back(m.actuator_gainprm[w.id * mjNGAIN]);
    v.ctrl_min[j] = m.actuator_ctrlrange[2 * w.id];
    v.ctrl_max[j] = m.actuator_ctrlrange[2 * w.id + 1];
    v.max_thrust_n += std::max(w.force_B.z() * v.ctrl_min[j], w.force_B.z() * v.ctrl_max[j]);
    if (v.actuation == MjActuation::kPerRotor) {
      MjRotor r;
      r.actuator_name = v.actuator_names.back();
      r.actuator_id = w.id;
      r.position_B_m = w.site_B_m;
      r.thrust_per_ctrl_n = w.force_B.z();
      r.yaw_moment_per_thrust_m = w.torque_B.z() / w.force_B.z();
      r.min_thrust_n = w.force_B.z() * v.ctrl_min[j];
      r.max_thrust_n = w.force_B.z() * v.ctrl_max[j];
      v.rotors.push_back(r);
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(v.allocation,
                                              Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  if (sigma.size() < 4 || !(sigma[3] > 1e-9 * sigma[0])) {
    std::ostringstream s;
    s << "the allocation matrix of " << Names(m, used) << " (thrust and moments about the centre "
      << "of mass per unit ctrl) has singular values " << sigma.transpose()
      << ": its actuators cannot make every thrust and moment; expected rotors spread around the "
      << "centre of mass with yaw moments of both signs, or a thrust with three independent "
         "moments";
    Refuse(s.str());
  }
  v.mixer = svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();

  // Hover.
  if (!(v.max_thrust_n > v.weight_n())) {
    std::ostringstream s;
    s << "the vehicle " << v.body_name << " cannot hover: its actuators' largest total thrust "
      << "within ctrlrange is " << v.max_thrust_n << " N, its weight m g = " << v.mass_kg
      << " kg x " << v.gravity_m_s2 << " m/s^2 = " << v.weight_n()
      << " N; expected a largest thrust above the weight";
    Refuse(s.str());
  }
  const Eigen::VectorXd hover = v.HoverControl();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double slack = 1e-9 * std::max(1.0, std::abs(hover[j]));
    if (hover[j] < v.ctrl_min[j] - slack || hover[j] > v.ctrl_max[j] + slack) {
      std::ostringstream s;
      s << "the vehicle " << v.body_name << " cannot hover: actuator "
        << v.actuator_names[static_cast<size_t>(j)] << " needs ctrl " << hover[j]
        << " to hold its weight " << v.weight_n() << " N level, outside its ctrlrange ["
        << v.ctrl_min[j] << ", " << v.ctrl_max[j] << "]; expected a hover control within ctrlrange";
      Refuse(s.str());
    }
  }
  return v;
}

}  // namespace formsim
