#pragma once
/// @file
/// The views a video can use: `top` (straight down, North up, East right, a fixed framing of the
/// whole run), `chase` (perspective, following the team's centroid) or a camera of the model.
///
/// Both built-in views are MuJoCo free cameras (mjCAMERA_FREE) with the model's vis.global.fovy.
/// A free camera at azimuth a and elevation e looks along f = (cos e cos a, cos e sin a, sin e)
/// from lookat - distance f; at e = -90 deg its image "up" is (cos a, sin a, 0), so a = 90 deg
/// puts North (W +y) up and East (W +x) to the right.

#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "formsim/core/types.hpp"

namespace formsim {

/// Which view, as `--camera` names it.
struct CameraChoice {
  enum class Kind { kTop, kChase, kModel };
  Kind kind = Kind::kTop;
  std::string name = "top";  ///< "top", "chase" or the model camera's name

  /// "top", "chase", or anything else as a model camera (checked against the model later).
  static CameraChoice Parse(const std::string& text);
};

/// A North/East rectangle the top view must show: centre and half sizes (m).
struct GroundBox {
  Vector2d center_ne_m = Vector2d::Zero();
  Vector2d half_size_ne_m = Vector2d::Constant(5.0);

  /// The smallest box holding every row of @p points_ne_m (N x 2), widened by @p margin_m.
  static GroundBox Around(const TeamMatrix& points_ne_m, double margin_m);
  /// This box grown to hold @p other too.
  GroundBox United(const GroundBox& other) const;
};

/// The top view of @p box at height @p plane_up_m (the vehicles' altitude), in a viewport of
/// @p aspect = width / height, with vertical field of view @p fovy_deg: the box exactly fits the
/// image at that height (North up). Camera height above the plane: max(half_N, half_E / aspect) /
/// tan(fovy / 2).
mjvCamera TopCamera(const GroundBox& box, double plane_up_m, double aspect, double fovy_deg);

/// Pixel (column, row from the top; continuous, pixel centres at +0.5) at which the free camera
/// @p camera looking straight down (elevation -90 deg, azimuth 90 deg) sees the world point
/// @p p_W, in a width x height viewport with vertical field of view @p fovy_deg. Closed form:
///   depth = z_cam - z, x_px = W/2 + (W/2) (x - x_c) / (depth tan(fovy/2) aspect),
///   y_px = H/2 - (H/2) (y - y_c) / (depth tan(fovy/2)),  z_cam = lookat_z + distance.
Eigen::Vector2d ProjectTopView(const mjvCamera& camera, const Eigen::Vector3d& p_W, int width,
                               int height, double fovy_deg);

/// Pixel (column, row from the top of a frame @p frame_height rows tall; continuous, pixel centres
/// at +0.5) at which the GL camera @p camera, as mjv_updateScene leaves it in mjvScene::camera,
/// sees @p p_W inside @p viewport (MuJoCo's rectangle, rows from the bottom). Empty for a point
/// not in front of the near plane. The projection is mjr_render's: with r = forward x up and
/// v = p - pos at depth z = v . forward, the near-plane point (v . r, v . up) near / z maps
/// [center - w/2, center + w/2] x [bottom, top] onto the viewport, w = aspect (top - bottom).
std::optional<Eigen::Vector2d> ProjectToPixel(const mjvGLCamera& camera, const mjrRect& viewport,
                                              int frame_height, const Eigen::Vector3d& p_W);

/// A chase camera that follows a point smoothly: each Update() moves its look-at point and
/// distance a fraction of the way to the new target (first call: all the way).
class ChaseCamera {
 public:
  /// @param azimuth_deg, elevation_deg the fixed viewing direction (MuJoCo's convention).
  ChaseCamera(double azimuth_deg = 55.0, double elevation_deg = -28.0);
  /// @param centroid_W the team's centroid; @param spread_m the team's largest distance from it.
  void Update(const Eigen::Vector3d& centroid_W, double spread_m);
  const mjvCamera& camera() const { return camera_; }

 private:
  mjvCamera camera_;
  bool started_ = false;
};

}  // namespace formsim
