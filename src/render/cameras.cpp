#include "formsim/render/cameras.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

CameraChoice CameraChoice::Parse(const std::string& text) {
  CameraChoice c;
  c.name = text;
  c.kind = text == "top" ? Kind::kTop : text == "chase" ? Kind::kChase : Kind::kModel;
  return c;
}

GroundBox GroundBox::Around(const TeamMatrix& points, double margin_m) {
  GroundBox b;
  const Vector2d lo = points.colwise().minCoeff().transpose();
  const Vector2d hi = points.colwise().maxCoeff().transpose();
  b.center_ne_m = 0.5 * (lo + hi);
  b.half_size_ne_m = 0.5 * (hi - lo) + Vector2d::Constant(margin_m);
  return b;
}

GroundBox GroundBox::United(const GroundBox& o) const {
  const Vector2d lo = (center_ne_m - half_size_ne_m).cwiseMin(o.center_ne_m - o.half_size_ne_m);
  const Vector2d hi = (center_ne_m + half_size_ne_m).cwiseMax(o.center_ne_m + o.half_size_ne_m);
  GroundBox b;
  b.center_ne_m = 0.5 * (lo + hi);
  b.half_size_ne_m = 0.5 * (hi - lo);
  return b;
}

mjvCamera TopCamera(const GroundBox& box, double plane_up_m, double aspect, double fovy_deg) {
  mjvCamera c;
  mjv_defaultCamera(&c);
  c.type = mjCAMERA_FREE;
  c.lookat[0] = box.center_ne_m.y();  // East
  c.lookat[1] = box.center_ne_m.x();  // North
  c.lookat[2] = plane_up_m;
  c.azimuth = 90.0;
  c.elevation = -90.0;
  const double half_height_m = std::max(box.half_size_ne_m.x(), box.half_size_ne_m.y() / aspect);
  c.distance = half_height_m / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  return c;
}

Eigen::Vector2d ProjectTopView(const mjvCamera& c, const Eigen::Vector3d& p_W, int width, int height,
                               double fovy_deg) {
  const double aspect = static_cast<double>(width) / height;
  const double t = std::tan(0.5 * fovy_deg * M_PI / 180.0);
  const double depth = c.lookat[2] + c.distance - p_W.z();
  const double x_ndc = (p_W.x() - c.lookat[0]) / (depth * t * aspect);
  const double y_ndc = (p_W.y() - c.lookat[1]) / (depth * t);
  return Eigen::Vector2d(0.5 * width * (1.0 + x_ndc), 0.5 * height * (1.0 - y_ndc));
}

std::optional<Eigen::Vector2d> ProjectToPixel(const mjvGLCamera& c, const mjrRect& viewport, int frame_height,
                                              const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]);
  const Eigen::Vector3d forward(c.forward[0], c.forward[1], c.forward[2]);
  const Eigen::Vector3d up(c.up[0], c.up[1], c.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d v = p_W - pos;
  const double z = v.dot(forward);
  if (!(z > c.frustum_near) || viewport.width <= 0 || viewport.height <= 0) return std::nullopt;
  const double x_near = v.dot(right) * c.frustum_near / z;
  const double y_near = v.dot(up) * c.frustum_near / z;
  const double span = static_cast<double>(c.frustum_top) - c.frustum_bottom;
  const double half_width = 0.5 * span * viewport.width / viewport.height;
  const double column = viewport.left + viewport.width * (x_near - (c.frustum_center - half_width)) / (2.0 * half_width);
  const double row_up = viewport.bottom + viewport.height * (y_near - c.frustum_bottom) / span;
  return Eigen::Vector2d(column, frame_height - row_up);
}

ChaseCamera::ChaseCamera(double azimuth_deg, double elevation_deg) {
  mjv_defaultCamera(&camera_);
  camera_.type = mjCAMERA_FREE;
  camera_.azimuth = azimuth_deg;
  camera_.elevation = elevation_deg;
}

void ChaseCamera::Update(const Eigen::Vector3d& centroid_W, double spread_m) {
  const double distance = std::max(6.0, 3.0 * spread_m + 4.0);
  const double a = started_ ? 0.15 : 1.0;  // about 6 frames to follow a step
  for (int k = 0; k < 3; ++k) camera_.lookat[k] += a * (centroid_W[k] - camera_.lookat[k]);
  camera_.distance += a * (distance - camera_.distance);
  started_ = true;
}

}  // namespace formsim
