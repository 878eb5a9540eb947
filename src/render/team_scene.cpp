#include "formsim/render/team_scene.hpp"

#include <stdexcept>

#include "formsim/model/frames.hpp"

namespace formsim {

TeamScene::TeamScene(const Airframe& airframe, SceneOptions options,
                     const std::shared_ptr<const MjcfAirframe>& mjcf) {
  options.vehicle_kind = VehicleBodyKind::kMocap;
  model_ = CompileMjcf(mjcf ? BuildMjcfSceneXml(*mjcf, options) : BuildSceneXml(airframe, options));
  data_ = MakeMjData(*model_);
  auto mocap_of = [&](const std::string& body) {
    const int id = mj_name2id(model_.get(), mjOBJ_BODY, body.c_str());
    if (id < 0 || model_->body_mocapid[id] < 0) throw std::runtime_error("scene lacks mocap body " + body);
    return model_->body_mocapid[id];
  };
  const int n = static_cast<int>(options.initial_positions_ne_m.rows());
  for (int i = 0; i < n; ++i) vehicle_mocap_.push_back(mocap_of(VehicleBodyName(i)));
  for (int i = 0; i < options.ghost_count; ++i) ghost_mocap_.push_back(mocap_of(GhostBodyName(i)));
  mj_forward(model_.get(), data_.get());
}

void TeamScene::SetMocap(int mocap_id, const VehiclePose& pose) {
  mjtNum* p = data_->mocap_pos + 3 * mocap_id;
  mjtNum* q = data_->mocap_quat + 4 * mocap_id;
  for (int k = 0; k < 3; ++k) p[k] = pose.p_W[k];
  const Eigen::Quaterniond u = pose.q_WB.normalized();
  q[0] = u.w();
  q[1] = u.x();
  q[2] = u.y();
  q[3] = u.z();
}

void TeamScene::SetPoses(const std::vector<VehiclePose>& vehicles_W,
                         const std::vector<VehiclePose>& ghosts_W) {
  if (static_cast<int>(vehicles_W.size()) != vehicle_count()) {
    throw std::invalid_argument("TeamScene::SetPoses: " + std::to_string(vehicles_W.size()) +
                                " vehicle poses for " + std::to_string(vehicle_count()) + " vehicles");
  }
  if (!ghosts_W.empty() && static_cast<int>(ghosts_W.size()) != ghost_count()) {
    throw std::invalid_argument("TeamScene::SetPoses: " + std::to_string(ghosts_W.size()) +
                                " ghost poses for " + std::to_string(ghost_count()) + " ghosts");
  }
  for (int i = 0; i < vehicle_count(); ++i) SetMocap(vehicle_mocap_[static_cast<size_t>(i)], vehicles_W[static_cast<size_t>(i)]);
  for (int i = 0; i < ghost_count(); ++i) {
    VehiclePose hidden;
    hidden.p_W = Eigen::Vector3d(0.0, 0.0, -100.0);
    SetMocap(ghost_mocap_[static_cast<size_t>(i)], ghosts_W.empty() ? hidden : ghosts_W[static_cast<size_t>(i)]);
  }
  // Mocap bodies only: positions and camera/light frames are all a frame needs.
  mj_kinematics(model_.get(), data_.get());
  mj_camlight(model_.get(), data_.get());
}

int TeamScene::CameraId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_CAMERA, name.c_str());
}

std::vector<std::string> TeamScene::CameraNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < model_->ncam; ++i) names.emplace_back(mj_id2name(model_.get(), mjOBJ_CAMERA, i));
  return names;
}

std::vector<VehiclePose> LevelPoses(const TeamMatrix& positions_ne_m, double altitude_m) {
  std::vector<VehiclePose> poses(static_cast<size_t>(positions_ne_m.rows()));
  for (Eigen::Index i = 0; i < positions_ne_m.rows(); ++i) {
    poses[static_cast<size_t>(i)].p_W = EnuFromNe(positions_ne_m.row(i).transpose(), altitude_m);
  }
  return poses;
}

}  // namespace formsim
