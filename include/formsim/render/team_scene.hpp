#pragma once
/// @file
/// The renderer's own MuJoCo scene: the team's airframes as mocap bodies (scene_xml.hpp,
/// VehicleBodyKind::kMocap), whose poses are set from outside before each frame. Every plant is
/// drawn through it (one data path): a dynamic plant's full poses, or a planar plant's positions
/// at a nominal altitude, level. Optional translucent ghosts (ghost_<i>) draw a second team.

#include <memory>
#include <string>
#include <vector>

#include "formsim/flight/airframe.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/mujoco/mjcf_import.hpp"
#include "formsim/model/scene_xml.hpp"
#include "formsim/sim/plant.hpp"

namespace formsim {

class TeamScene {
 public:
  /// @param options vehicle_kind is forced to kMocap.
  /// @param mjcf an MJCF airframe (BuildMjcfSceneXml: its own geoms), or null (BuildSceneXml).
  /// @throws std::invalid_argument for bad options; std::runtime_error if MuJoCo rejects the model.
  TeamScene(const Airframe& airframe, SceneOptions options,
            const std::shared_ptr<const MjcfAirframe>& mjcf = nullptr);

  int vehicle_count() const { return static_cast<int>(vehicle_mocap_.size()); }
  int ghost_count() const { return static_cast<int>(ghost_mocap_.size()); }
  mjModel& model() { return *model_; }
  const mjModel& model() const { return *model_; }
  mjData& data() { return *data_; }

  /// Poses of the vehicles (size vehicle_count()) and of the ghosts (size ghost_count(), or empty
  /// to hide them below the ground); then the model's kinematics are updated for drawing.
  /// @throws std::invalid_argument for a wrong count.
  void SetPoses(const std::vector<VehiclePose>& vehicles_W, const std::vector<VehiclePose>& ghosts_W);

  /// Id of the camera called @p name in the model, or -1.
  int CameraId(const std::string& name) const;
  /// Names of the model's cameras.
  std::vector<std::string> CameraNames() const;

 private:
  void SetMocap(int mocap_id, const VehiclePose& pose);

  MjModelPtr model_;
  MjDataPtr data_;
  std::vector<int> vehicle_mocap_;
  std::vector<int> ghost_mocap_;
};

/// Level poses at @p altitude_m for planar positions (N x 2, North/East).
std::vector<VehiclePose> LevelPoses(const TeamMatrix& positions_ne_m, double altitude_m);

}  // namespace formsim
