#include "formsim/render/team_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "formsim/model/frames.hpp"

namespace formsim {
namespace {

// Points kept per trail within its window. Every segment is one draw call for llvmpipe: at
// 640x480, 300 points a vehicle doubled the render thread's time per frame against 100
// (render_bench, BM_RenderOverlays/640/480/0); 120 over the default 100 s window is a point
// every 0.83 s, a few centimetres of the report's motion. Large teams get fewer.
int TrailPointsFor(int vehicles) { return std::clamp(6000 / std::max(1, vehicles), 8, 120); }
constexpr int kMaxTextRows = 12;    // vehicles listed in the text overlay
constexpr int kMaxPairVehicles = 5; // all pairs in the side-length plot up to this team size
constexpr int kMaxLegendRows = 3;   // the rest of a large team's legend is "+N more"
constexpr double kPlotPanelShare = 0.34;

Eigen::Vector3f Rgb(const Eigen::Vector3d& c) { return c.cast<float>(); }

SceneOptions SceneOptionsOf(const TeamRendererConfig& c) {
  SceneOptions o;
  o.initial_positions_ne_m = c.initial_positions_ne_m;
  o.initial_altitude_m = c.nominal_altitude_m;
  o.vehicle_kind = VehicleBodyKind::kMocap;
  o.ghost_count = c.ghost_count;
  o.ghost_alpha = 0.3;
  o.palette = c.palette;
  o.framing.center_ne_m = c.framing.center_ne_m;
  // The ground plane is 4 half extents wide: enough for a top view, too little for a
  // perspective one, which sees towards the horizon.
  o.framing.half_extent_m = c.framing.half_size_ne_m.maxCoeff() * (c.camera.kind == CameraChoice::Kind::kTop ? 1.0 : 4.0);
  o.model_name = "formsim_render";
  return o;
}

void StyleFigure(mjvFigure& f, const char* title, double duration_s) {
  mjv_defaultFigure(&f);
  f.flg_legend = 1;
  f.flg_ticklabel[0] = 1;
  f.flg_ticklabel[1] = 1;
  f.flg_extend = 0;
  f.linewidth = 2.5f;
  f.gridwidth = 1.0f;
  const float grid[3] = {0.34f, 0.36f, 0.4f};
  const float figure[4] = {0.09f, 0.1f, 0.12f, 1.0f};
  const float pane[4] = {0.13f, 0.14f, 0.17f, 1.0f};
  const float legend[4] = {0.09f, 0.1f, 0.12f, 0.75f};
  const float text[3] = {0.93f, 0.93f, 0.93f};
  std::memcpy(f.gridrgb, grid, sizeof(grid));
  std::memcpy(f.figurergba, figure, sizeof(figure));
  std::memcpy(f.panergba, pane, sizeof(pane));
  std::memcpy(f.legendrgba, legend, sizeof(legend));
  std::memcpy(f.textrgb, text, sizeof(text));
  SetFigureTicks(f, 0, NiceTicks(0.0, duration_s, 6));
  std::snprintf(f.minwidth, sizeof(f.minwidth), "-0.000");
  std::snprintf(f.title, sizeof(f.title), "%s", title);
  std::snprintf(f.xlabel, sizeof(f.xlabel), "t [s]");
}

Eigen::Vector3d Centroid(const std::vector<VehiclePose>& poses) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const VehiclePose& p : poses) c += p.p_W;
  return c / static_cast<double>(poses.size());
}

}  // namespace

const char* ToString(VehiclePhase phase) {
  switch (phase) {
    case VehiclePhase::kTakeOff: return "take-off";
    case VehiclePhase::kEstimating: return "estimating";
    case VehiclePhase::kInFormation: return "in formation";
  }
  return "?";
}

void TeamRendererConfig::Validate() const {
  const Eigen::Index n = initial_positions_ne_m.rows();
  if (n < 1) throw std::invalid_argument("initial_positions_ne_m: needs at least one vehicle");
  if (palette.empty()) throw std::invalid_argument("palette: must not be empty");
  if (reference_positions_ne_m.rows() != n) {
    throw std::invalid_argument("reference_positions_ne_m: needs one row per vehicle");
  }
  for (const Edge& e : edges) {
    if (e.tail < 0 || e.tail >= n || e.head < 0 || e.head >= n) {
      throw std::invalid_argument("edges: vertex out of range");
    }
  }
  if (!(std::isfinite(nominal_altitude_m) && nominal_altitude_m > 0.0)) {
    throw std::invalid_argument("nominal_altitude_m: must be > 0");
  }
  if (!(std::isfinite(duration_s) && duration_s > 0.0)) throw std::invalid_argument("duration_s: must be > 0");
  if (!(framing.half_size_ne_m.allFinite() && framing.half_size_ne_m.minCoeff() > 0.0 &&
        framing.center_ne_m.allFinite())) {
    throw std::invalid_argument("framing: needs a finite centre and half sizes > 0");
  }
  if (ghost_count < 0) throw std::invalid_argument("ghost_count: must be >= 0");
  if (!(trail_window_s > 0.0)) throw std::invalid_argument("trail_window_s: must be > 0");
  if (plot_every_frames < 1) throw std::invalid_argument("plot_every_frames: must be >= 1");
  if (wind && !(std::isfinite(wind_arrow_m_per_mps) && wind_arrow_m_per_mps > 0.0)) {
    throw std::invalid_argument("wind_arrow_m_per_mps: must be > 0");
  }
  if (wind && !(std::isfinite(gust_arrow_m_per_mps) && gust_arrow_m_per_mps > 0.0)) {
    throw std::invalid_argument("gust_arrow_m_per_mps: must be > 0");
  }
}

TeamRenderer::TeamRenderer(const TeamRendererConfig& config)
    : config_((config.Validate(), config)), scene_(config.airframe, SceneOptionsOf(config), config.mjcf) {
  const int n = scene_.vehicle_count();
  if (config_.camera.kind == CameraChoice::Kind::kModel && scene_.CameraId(config_.camera.name) < 0) {
    std::string names = "top, chase";
    for (const std::string& c : scene_.CameraNames()) {
      if (c != "top" && c != "chase") names += ", " + c;
    }
    throw std::invalid_argument("no camera '" + config_.camera.name + "' (cameras: " + names + ")");
  }
  const int max_geoms = 500 + scene_.model().ngeom + n * (TrailPointsFor(n) + 8) +
                        3 * static_cast<int>(config_.edges.size()) + (config_.wind ? 3 * n + 3 : 0);
  // Costs on llvmpipe at 1280x720 (measured): 4x multisampling doubles the time of a frame, the
  // ground's reflection adds a second pass, and a 4096^2 shadow map more again. A top view needs
  // none of them; perspective views keep shadows, which show the altitude.
  scene_.model().vis.quality.offsamples = config_.multisamples;
  // Spheres, capsules and cylinders are tessellated when the context is made; llvmpipe shades
  // their vertices on the render thread. MuJoCo's 28 slices and 16 stacks cost the top view half
  // of its draw time (render_bench: 3.9 ms against 2.0 ms a frame at 640x480); seen from above,
  // 20 slices keep the discs round and the stacks only shade, so 8 do. Perspective views, which
  // come close to the airframes, keep MuJoCo's.
  const bool top = config_.camera.kind == CameraChoice::Kind::kTop;
  if (top) {
    scene_.model().vis.quality.numslices = 20;
    scene_.model().vis.quality.numstacks = 8;
  }
  renderer_ = std::make_unique<OffscreenRenderer>(scene_.model(), config_.width, config_.height, max_geoms);
  renderer_->scene()->flags[mjRND_REFLECTION] = 0;
  renderer_->scene()->flags[mjRND_SHADOW] = top ? 0 : 1;
  renderer_->scene()->flags[mjRND_SKYBOX] = top ? 0 : 1;  // a top view never sees the sky
  if (config_.text) font_ = BitmapFont::Capture(*renderer_, mjFONT_NORMAL);

  const int scene_width = config_.plots
                              ? static_cast<int>(std::lround((1.0 - kPlotPanelShare) * config_.width))
                              : config_.width;
  scene_viewport_ = mjrRect{0, 0, scene_width, config_.height};
  const double aspect = static_cast<double>(scene_width) / config_.height;
  top_camera_ = TopCamera(config_.framing, config_.nominal_altitude_m, aspect, fovy_deg());
  mjv_defaultCamera(&camera_);
  if (config_.camera.kind == CameraChoice::Kind::kTop) {
    camera_ = top_camera_;
  } else if (config_.camera.kind == CameraChoice::Kind::kModel) {
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = scene_.CameraId(config_.camera.name);
  }

  trails_.assign(static_cast<size_t>(n), Trail(config_.trail_window_s, TrailPointsFor(n)));

  // Side lengths: every pair of a small team, else the graph's edges.
  if (n <= kMaxPairVehicles) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) pairs_.emplace_back(i, j);
    }
  } else {
    for (const Edge& e : config_.edges) pairs_.emplace_back(std::min(e.tail, e.head), std::max(e.tail, e.head));
  }
  const TeamMatrix& ref = config_.reference_positions_ne_m;
  auto colour = [&](int i) { return Rgb(config_.palette[static_cast<size_t>(i) % config_.palette.size()]); };
  std::vector<double> targets;
  for (const auto& [i, j] : pairs_) {
    if (sides_.line_count() >= mjMAXLINE - 3) break;
    pair_targets_m_.push_back((ref.row(i) - ref.row(j)).norm());
    sides_.AddLine(std::to_string(i + 1) + "-" + std::to_string(j + 1), 0.5f * (colour(i) + colour(j)));
  }
  pairs_.resize(static_cast<size_t>(sides_.line_count()));
  for (double target : pair_targets_m_) {
    const bool seen = std::any_of(targets.begin(), targets.end(),
                                  [&](double t) { return std::abs(t - target) < 1e-3; });
    if (!seen) targets.push_back(target);
  }
  for (double target : targets) {  // after the data: see UpdatePlots
    if (sides_.line_count() >= mjMAXLINE) break;
    char name[64];
    std::snprintf(name, sizeof(name), "target %.3g m", target);
    const int line = sides_.AddLine(name, Eigen::Vector3f(0.75f, 0.75f, 0.75f));
    sides_.SetConstant(line, 0.0, config_.duration_s, target);
  }
  sides_figure_ = std::make_unique<mjvFigure>();
  biases_figure_ = std::make_unique<mjvFigure>();
  StyleFigure(*sides_figure_, "Side lengths [m]", config_.duration_s);
  sides_.set_floor(0.0);  // a distance
  StyleFigure(*biases_figure_, "Bias estimates [m/s]", config_.duration_s);
  sides_legend_ = FittedLegend(sides_);
}

TeamRenderer::~TeamRenderer() = default;

double TeamRenderer::fovy_deg() const { return scene_.model().vis.global.fovy; }

void TeamRenderer::Render(const TeamFrame& frame, RgbImage& out) {
  const int n = scene_.vehicle_count();
  if (static_cast<int>(frame.poses_W.size()) != n || frame.bias_estimates_ne_mps.rows() != n ||
      static_cast<int>(frame.phases.size()) != n) {
    throw std::invalid_argument("TeamRenderer::Render: the frame's team size differs");
  }
  scene_.SetPoses(frame.poses_W, frame.ghost_poses_W);
  for (int i = 0; i < n; ++i) trails_[static_cast<size_t>(i)].Add(frame.t_s, frame.poses_W[static_cast<size_t>(i)].p_W);
  if (config_.camera.kind == CameraChoice::Kind::kChase) {
    const Eigen::Vector3d c = Centroid(frame.poses_W);
    double spread = 0.0;
    for (const VehiclePose& p : frame.poses_W) spread = std::max(spread, (p.p_W - c).norm());
    chase_.Update(c, spread);
    camera_ = chase_.camera();
  }

  renderer_->BeginFrame(scene_.data(), camera_);
  gl_camera_ = mjv_averageCamera(&renderer_->scene()->camera[0], &renderer_->scene()->camera[1]);
  AddOverlayGeoms(frame);
  // The two figures cost more than the 3-D view on llvmpipe (text and lines drawn by the CPU):
  // they are redrawn every plot_every_frames frames and copied from the last drawing between.
  const bool draw_plots = config_.plots && (panel_cache_.rgb.empty() || ++frames_since_plot_ >= config_.plot_every_frames);
  if (draw_plots) {  // the panel's background; between redraws the copy covers all of it
    mjr_rectangle(mjrRect{scene_viewport_.width, 0, config_.width - scene_viewport_.width, config_.height},
                  0.09f, 0.1f, 0.12f, 1.0f);
  }
  renderer_->DrawScene(scene_viewport_);
  if (config_.plots) UpdatePlots(frame);
  if (draw_plots) {
    DrawPlots();
    frames_since_plot_ = 0;
  }
  renderer_->ReadPixels(out);
  if (config_.plots) {
    CopyPanel(out, /*to_cache=*/draw_plots);
    DrawLegends(out);
  }
  if (config_.text) DrawText(frame, out);
}

void TeamRenderer::CopyPanel(RgbImage& image, bool to_cache) {
  const int x0 = scene_viewport_.width;
  const size_t row_bytes = static_cast<size_t>(config_.width - x0) * 3;
  if (to_cache) panel_cache_.Resize(config_.width - x0, config_.height);
  for (int y = 0; y < config_.height; ++y) {
    std::uint8_t* frame_row = image.rgb.data() + (static_cast<size_t>(y) * config_.width + x0) * 3;
    std::uint8_t* cache_row = panel_cache_.rgb.data() + static_cast<size_t>(y) * row_bytes;
    if (to_cache) {
      std::memcpy(cache_row, frame_row, row_bytes);
    } else {
      std::memcpy(frame_row, cache_row, row_bytes);
    }
  }
}

namespace {

// Half the team's size: the largest horizontal distance of a vehicle from the centroid, at least
// the airframe's span.
double TeamRadiusM(const std::vector<VehiclePose>& poses, const Eigen::Vector3d& centroid, double span_m) {
  double r = span_m;
  for (const VehiclePose& p : poses) r = std::max(r, (p.p_W - centroid).head<2>().norm());
  return r;
}

}  // namespace

Eigen::Vector3d TeamRenderer::WindArrowTail(const TeamFrame& frame) const {
  const double up_m = 2.0 * RestingHeightM(config_.airframe);
  if (config_.camera.kind != CameraChoice::Kind::kTop) {
    // Seen in perspective the framing's corner may be far off screen: the arrow starts at the
    // team's centroid, a span above the airframes.
    return Centroid(frame.poses_W) + Eigen::Vector3d(0.0, 0.0, up_m + config_.airframe.span_m());
  }
  const GroundBox& box = config_.framing;
  const Vector2d corner_ne = box.center_ne_m + 0.62 * box.half_size_ne_m;
  return EnuFromNe(corner_ne, config_.nominal_altitude_m + up_m);
}

double TeamRenderer::WindArrowShrink(const TeamFrame& frame) const {
  if (config_.camera.kind == CameraChoice::Kind::kTop) return 1.0;
  const double extent_m = config_.framing.half_size_ne_m.minCoeff();
  const double radius_m = TeamRadiusM(frame.poses_W, Centroid(frame.poses_W), config_.airframe.span_m());
  return std::min(1.0, radius_m / extent_m);
}

double TeamRenderer::WindArrowMPerMps(const TeamFrame& frame) const {
  return config_.wind_arrow_m_per_mps * WindArrowShrink(frame);
}

Eigen::Vector3d TeamRenderer::GustArrowTail(const Eigen::Vector3d& p_W) const {
  return p_W + Eigen::Vector3d(0.0, 0.0, 2.0 * RestingHeightM(config_.airframe) + 0.05);
}

namespace {

// An arrow of lines from @p tail to @p head: the shaft and two barbs of a third of its length
// (at least @p min_barb_m), 25 degrees off the shaft. Nothing for an arrow shorter than 1 um.
void AppendArrow(mjvScene& scene, const Eigen::Vector3d& tail, const Eigen::Vector3d& head, double width_px,
                 double min_barb_m, const Eigen::Vector4f& rgba) {
  const Eigen::Vector3d along = head - tail;
  const double length = along.norm();
  if (length < 1e-6) return;
  AppendConnector(scene, mjGEOM_LINE, width_px, tail, head, rgba);
  const Eigen::Vector3d back = -along / length * std::max(length / 3.0, min_barb_m);
  const double c = std::cos(25.0 * M_PI / 180.0), s = std::sin(25.0 * M_PI / 180.0);
  for (const double side : {1.0, -1.0}) {  // turned about the vertical
    const Eigen::Vector3d barb(c * back.x() - side * s * back.y(), side * s * back.x() + c * back.y(), back.z());
    AppendConnector(scene, mjGEOM_LINE, width_px, head, head + barb, rgba);
  }
}

}  // namespace

void TeamRenderer::AddWindGeoms(const TeamFrame& frame) {
  mjvScene& scn = *renderer_->scene();
  const double line_px = std::max(2.0, 4.0 * config_.height / 720.0);
  const double extent_m = config_.framing.half_size_ne_m.maxCoeff();
  const Eigen::Vector3d tail = WindArrowTail(frame);
  const Vector2d& w = frame.steady_wind_ne_mps;
  AppendArrow(scn, tail, tail + WindArrowMPerMps(frame) * EnuFromNe(w, 0.0), 1.5 * line_px,
              0.03 * extent_m * WindArrowShrink(frame),
              Eigen::Vector4f(1.0f, 1.0f, 1.0f, 1.0f));
  if (frame.wind_ne_mps.rows() != static_cast<Eigen::Index>(frame.poses_W.size())) return;
  const Eigen::Vector4f gust_blue(0.7f, 0.88f, 1.0f, 1.0f);
  const double gust_m_per_mps = config_.gust_arrow_m_per_mps * WindArrowShrink(frame);
  for (size_t i = 0; i < frame.poses_W.size(); ++i) {
    const Vector2d gust = frame.wind_ne_mps.row(static_cast<Eigen::Index>(i)).transpose() - w;
    const Eigen::Vector3d from = GustArrowTail(frame.poses_W[i].p_W);
    AppendArrow(scn, from, from + gust_m_per_mps * EnuFromNe(gust, 0.0), line_px, 0.01 * extent_m * WindArrowShrink(frame),
                gust_blue);
  }
}

void TeamRenderer::DrawWindLabel(const TeamFrame& frame, RgbImage& image) const {
  // "wind 0.14 m/s" under the arrow's tail (where the camera of the 3-D view sees it), white on
  // a dark outline, when it fits inside the view and clear of the text boxes.
  const std::optional<Eigen::Vector2d> px = ProjectToPixel(gl_camera_, scene_viewport_, config_.height, WindArrowTail(frame));
  if (!px) return;
  char text[64];
  std::snprintf(text, sizeof(text), "wind %.2f m/s", frame.steady_wind_ne_mps.norm());
  const int width = font_->width_px(text);
  const int x = static_cast<int>(std::lround(px->x() - 0.5 * width));
  const int baseline = static_cast<int>(std::lround(px->y())) + 2 * font_->ascent_px();
  const int top_row = config_.height - scene_viewport_.bottom - scene_viewport_.height;
  if (x < scene_viewport_.left + 1 || x + width + 1 > scene_viewport_.left + scene_viewport_.width ||
      baseline - font_->ascent_px() - 1 < top_row || baseline + font_->descent_px() + 1 > top_row + scene_viewport_.height) {
    return;
  }
  // Not under the status table or the caption (a small frame of a large team has no room).
  const PixelRect box{x - 1, baseline - font_->ascent_px() - 1, width + 2, font_->ascent_px() + font_->descent_px() + 2};
  const TextLayout layout = LayOutText(frame);
  for (const PixelRect& r : {layout.status_box, layout.caption_box}) {
    if (box.x < r.x + r.width && r.x < box.x + box.width && box.y < r.y + r.height && r.y < box.y + box.height) return;
  }
  const Eigen::Vector3f white(1.0f, 1.0f, 1.0f), dark(0.05f, 0.05f, 0.06f);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx != 0 || dy != 0) font_->DrawLine(image, x + dx, baseline + dy, text, dark);
    }
  }
  font_->DrawLine(image, x, baseline, text, white);
}

void TeamRenderer::AddOverlayGeoms(const TeamFrame& frame) {
  mjvScene& scn = *renderer_->scene();
  const int n = scene_.vehicle_count();
  const double extent_m = config_.framing.half_size_ne_m.maxCoeff();
  const double trail_radius_m = std::max(0.02, 0.0035 * extent_m);
  auto colour = [&](int i) { return Rgb(config_.palette[static_cast<size_t>(i) % config_.palette.size()]); };

  // Edges first: they matter most when the scene runs short of room. Lines, not capsules: on
  // llvmpipe the report's four capsules (edges and the desired formation's) cost the render
  // thread about 6% of a 640x480 frame (render_bench, BM_PipelineShare without the encoder),
  // lines next to nothing, and seen from above the two look alike.
  const double line_px = std::max(2.0, 4.0 * config_.height / 720.0);
  const TeamMatrix& ref = config_.reference_positions_ne_m;
  for (size_t j = 0; j < config_.edges.size(); ++j) {
    const Edge& e = config_.edges[j];
    const double length_m = (ref.row(e.head) - ref.row(e.tail)).norm();
    const double error_m = j < static_cast<size_t>(frame.edge_errors_ne_m.rows())
                               ? frame.edge_errors_ne_m.row(static_cast<Eigen::Index>(j)).norm()
                               : 0.0;
    const Eigen::Vector3f c = ErrorColour(error_m, std::max(0.5 * length_m, 0.1));
    // A link that is down (network out of range) is drawn faded, thin and grey.
    const bool link_down = j < frame.links_down.size() && frame.links_down[j] != 0;
    const Eigen::Vector4f rgba = link_down ? Eigen::Vector4f(0.6f, 0.6f, 0.6f, 0.3f)
                                           : Eigen::Vector4f(c[0], c[1], c[2], 0.95f);
    // Just below the airframes, which then hide the edges' ends.
    const Eigen::Vector3d down(0.0, 0.0, 2.0 * RestingHeightM(config_.airframe) + 1.6 * trail_radius_m);
    AppendConnector(scn, mjGEOM_LINE, link_down ? 0.5 * line_px : line_px,
                    frame.poses_W[static_cast<size_t>(e.tail)].p_W - down,
                    frame.poses_W[static_cast<size_t>(e.head)].p_W - down, rgba);
  }

  // The desired formation, centred on the team's centroid, at the team's mean altitude.
  const Eigen::Vector3d centroid = Centroid(frame.poses_W);
  const Vector2d ref_mean = ref.colwise().mean().transpose();
  std::vector<Eigen::Vector3d> desired(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vector2d d_ne = ref.row(i).transpose() - ref_mean;
    desired[static_cast<size_t>(i)] = centroid + EnuFromNe(d_ne, 0.0);
    const Eigen::Vector3f c = colour(i);
    AppendGeom(scn, mjGEOM_SPHERE, Eigen::Vector3d::Constant(0.5 * config_.airframe.span_m()),
               desired[static_cast<size_t>(i)], Eigen::Vector4f(c[0], c[1], c[2], 0.22f));
  }
  for (const Edge& e : config_.edges) {
    AppendConnector(scn, mjGEOM_LINE, 0.4 * line_px, desired[static_cast<size_t>(e.tail)],
                    desired[static_cast<size_t>(e.head)], Eigen::Vector4f(1.0f, 1.0f, 1.0f, 0.3f));
  }

  // A disc in the vehicle's colour under each airframe (small at a whole-run framing), then the
  // trails (the most geoms). The vehicles' numbers are drawn on the read-back frame (DrawLabels).
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f c = colour(i);
    const Eigen::Vector3d below = frame.poses_W[static_cast<size_t>(i)].p_W - Eigen::Vector3d(0.0, 0.0, 0.05);
    AppendGeom(scn, mjGEOM_CYLINDER, Eigen::Vector3d(0.7 * config_.airframe.span_m(), 0.0, 0.005), below,
               Eigen::Vector4f(c[0], c[1], c[2], 0.55f));
  }
  // Pairs in contact: a red ring around both airframes, outside their colour discs (radius:
  // half their distance plus 0.8 span), drawn twice a few pixels apart (llvmpipe draws lines at
  // most 3 px wide). A ring, not a line between the centres: the pair is centimetres apart, and
  // the edges are already lines coloured up to red. 96 lines, only while a pair is in contact.
  const Eigen::Vector4f contact_red(0.95f, 0.08f, 0.06f, 1.0f);
  const double px_m = 2.2 * extent_m / config_.height;  // about one pixel of the top view
  for (const ClosestPair& c : frame.contacts) {
    const Eigen::Vector3d a = frame.poses_W[static_cast<size_t>(c.first)].p_W;
    const Eigen::Vector3d b = frame.poses_W[static_cast<size_t>(c.second)].p_W;
    const Eigen::Vector3d centre = 0.5 * (a + b) + Eigen::Vector3d(0.0, 0.0, 0.12);
    const double radius_m = 0.5 * (b - a).head<2>().norm() + 0.8 * config_.airframe.span_m();
    constexpr int kSegments = 48;
    for (const double r : {radius_m, radius_m + 2.5 * px_m}) {
      for (int k = 0; k < kSegments; ++k) {
        const double t0 = 2.0 * M_PI * k / kSegments, t1 = 2.0 * M_PI * (k + 1) / kSegments;
        AppendConnector(scn, mjGEOM_LINE, 1.5 * line_px,
                        centre + r * Eigen::Vector3d(std::cos(t0), std::sin(t0), 0.0),
                        centre + r * Eigen::Vector3d(std::cos(t1), std::sin(t1), 0.0), contact_red);
      }
    }
  }
  // Straight runs become one line when they stay within about a third of a pixel of the top
  // view (the top camera sees some 2.2 half extents across the frame's height).
  const double tolerance_m = 0.35 * 2.2 * extent_m / config_.height;
  for (int i = 0; i < n; ++i) {
    trails_[static_cast<size_t>(i)].Draw(scn, colour(i), line_px, frame.t_s, tolerance_m);
  }
  if (config_.wind) AddWindGeoms(frame);
  // Vehicles whose safety constraint is active: an amber ring of radius one span around the
  // airframe (inside a contact's red ring, outside the colour disc). Last, so that a full scene
  // drops these before the trails.
  const Eigen::Vector4f safety_amber(1.0f, 0.68f, 0.0f, 1.0f);
  for (size_t i = 0; i < frame.safety_active.size() && i < frame.poses_W.size(); ++i) {
    if (frame.safety_active[i] == 0) continue;
    const Eigen::Vector3d centre = frame.poses_W[i].p_W + Eigen::Vector3d(0.0, 0.0, 0.1);
    const double r = config_.airframe.span_m();
    constexpr int kSegments = 32;
    for (int k = 0; k < kSegments; ++k) {
      const double t0 = 2.0 * M_PI * k / kSegments, t1 = 2.0 * M_PI * (k + 1) / kSegments;
      AppendConnector(scn, mjGEOM_LINE, 1.5 * line_px,
                      centre + r * Eigen::Vector3d(std::cos(t0), std::sin(t0), 0.0),
                      centre + r * Eigen::Vector3d(std::cos(t1), std::sin(t1), 0.0), safety_amber);
    }
  }
}

void TeamRenderer::DrawLabels(const TeamFrame& frame, RgbImage& image) const {
  // Each vehicle's number, white on a dark outline, centred over its airframe where the camera
  // of the 3-D view sees that point, when all of it falls inside the view and it overlaps no
  // number drawn before it (a large team shows what can be read). (MuJoCo's 3-D labels
  // cost about a twentieth of a 640x480 frame on llvmpipe; these, a few hundred pixels each.)
  const int top_row = config_.height - scene_viewport_.bottom - scene_viewport_.height;
  const Eigen::Vector3f white(1.0f, 1.0f, 1.0f), dark(0.05f, 0.05f, 0.06f);
  std::vector<PixelRect> drawn;
  for (int i = 0; i < scene_.vehicle_count(); ++i) {
    const Eigen::Vector3d above = frame.poses_W[static_cast<size_t>(i)].p_W +
                                  Eigen::Vector3d(0.0, 0.0, 0.6 * config_.airframe.span_m());
    const std::optional<Eigen::Vector2d> px = ProjectToPixel(gl_camera_, scene_viewport_, config_.height, above);
    if (!px) continue;
    const std::string text = std::to_string(i + 1);
    const int width = font_->width_px(text);
    const int x = static_cast<int>(std::lround(px->x() - 0.5 * width));
    const int baseline = static_cast<int>(std::lround(px->y() + 0.5 * (font_->ascent_px() - font_->descent_px())));
    // The ink with its one-pixel outline.
    const PixelRect box{x - 1, baseline - font_->ascent_px() - 1, width + 2, font_->ascent_px() + font_->descent_px() + 2};
    if (box.x < scene_viewport_.left || box.x + box.width > scene_viewport_.left + scene_viewport_.width ||
        box.y < top_row || box.y + box.height > top_row + scene_viewport_.height) {
      continue;
    }
    const bool overlaps = std::any_of(drawn.begin(), drawn.end(), [&](const PixelRect& d) {
      return box.x < d.x + d.width && d.x < box.x + box.width && box.y < d.y + d.height && d.y < box.y + box.height;
    });
    if (overlaps) continue;
    drawn.push_back(box);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx != 0 || dy != 0) font_->DrawLine(image, x + dx, baseline + dy, text, dark);
      }
    }
    font_->DrawLine(image, x, baseline, text, white);
  }
}

TeamRenderer::TextLayout TeamRenderer::LayOutText(const TeamFrame& frame) const {
  TextLayout out;
  if (!font_) return out;
  const int n = scene_.vehicle_count();
  const PixelRect area{0, 0, scene_viewport_.width, scene_viewport_.height};
  // The caption (bottom left): the run, then what the marks mean, wrapped to the 3-D view's
  // width so that no line reaches the plot column.
  const int room = TextLineRoomPx(*font_, area.width);
  std::vector<std::string> caption = {config_.caption};
  if (config_.camera.kind == CameraChoice::Kind::kTop) caption.push_back("North up");
  if (config_.caption.empty()) caption.erase(caption.begin());
  std::vector<std::string> legend = {"spheres: desired formation at the centroid"};
  if (config_.ghost_count > 0 && !config_.ghost_label.empty()) {
    legend.push_back("faint airframes: " + config_.ghost_label);
  }
  if (config_.wind) {
    bool gusts = false;
    for (Eigen::Index i = 0; i < frame.wind_ne_mps.rows(); ++i) {
      gusts = gusts || frame.wind_ne_mps.row(i) != frame.steady_wind_ne_mps.transpose();
    }
    legend.push_back(gusts ? "white arrow: steady wind   pale blue arrows: gusts" : "white arrow: wind");
  }
  if (!frame.contacts.empty()) legend.push_back("red ring: airframes touching");
  if (std::any_of(frame.safety_active.begin(), frame.safety_active.end(),
                  [](unsigned char a) { return a != 0; })) {
    legend.push_back("amber ring: safety filter active");
  }
  for (const std::vector<std::string>& items : {caption, legend}) {
    for (const std::string& line : WrapItems(*font_, items, "   ", room)) out.caption.push_back({line});
  }
  out.caption_box = TextTableBox(*font_, TextCorner::kBottomLeft, area, out.caption);

  // The status table (top left): time, a row per vehicle, the pairs in contact. Vehicle rows
  // that would reach the caption are left out ("... N more").
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%.1f s of %.0f s", frame.t_s, config_.duration_s);
  const std::vector<std::string> time_row = {"time", buf};
  bool axes_equal = true;
  for (int i = 0; i < n; ++i) {
    axes_equal = axes_equal && std::abs(frame.bias_estimates_ne_mps(i, 0) - frame.bias_estimates_ne_mps(i, 1)) < 5e-4;
  }
  TextTable vehicle_rows;
  for (int i = 0; i < std::min(n, kMaxTextRows); ++i) {
    const double bn = frame.bias_estimates_ne_mps(i, 0), be = frame.bias_estimates_ne_mps(i, 1);
    if (axes_equal) {
      std::snprintf(buf, sizeof(buf), "est. bias %+.3f m/s (N = E)", bn);
    } else {
      std::snprintf(buf, sizeof(buf), "est. bias N %+.3f, E %+.3f m/s", bn, be);
    }
    vehicle_rows.push_back({"Q" + std::to_string(i + 1), ToString(frame.phases[static_cast<size_t>(i)]), buf});
  }
  // Pairs in contact, closest first (at most three rows; the rings show every pair).
  std::vector<ClosestPair> contacts = frame.contacts;
  std::sort(contacts.begin(), contacts.end(),
            [](const ClosestPair& x, const ClosestPair& y) { return x.distance_m < y.distance_m; });
  TextTable contact_rows;
  // The pair where the vehicles' numbers are, the distance in the bias column: no column grows
  // much wider than the vehicles' rows make it (the table must stay inside the 3-D view).
  for (size_t k = 0; k < std::min<size_t>(contacts.size(), 3); ++k) {
    std::snprintf(buf, sizeof(buf), "%.3f m apart < span %.2f m", contacts[k].distance_m,
                  config_.airframe.span_m());
    contact_rows.push_back({std::to_string(contacts[k].first + 1) + "-" + std::to_string(contacts[k].second + 1),
                            "CONTACT", buf});
  }
  if (contacts.size() > 3) contact_rows.push_back({"...", "CONTACT", std::to_string(contacts.size() - 3) + " more pairs"});
  const int gap = TextBoxMarginPx(*font_);
  for (int shown = static_cast<int>(vehicle_rows.size());; --shown) {
    out.status = {time_row};
    out.status.insert(out.status.end(), vehicle_rows.begin(), vehicle_rows.begin() + shown);
    if (n > shown) out.status.push_back({"...", std::to_string(n - shown) + " more"});
    out.status.insert(out.status.end(), contact_rows.begin(), contact_rows.end());
    out.status_box = TextTableBox(*font_, TextCorner::kTopLeft, area, out.status);
    if (shown == 0 || out.status_box.y + out.status_box.height + gap <= out.caption_box.y) break;
  }
  return out;
}

void TeamRenderer::DrawText(const TeamFrame& frame, RgbImage& image) {
  DrawLabels(frame, image);
  if (config_.wind) DrawWindLabel(frame, image);
  const TextLayout text = LayOutText(frame);
  // MuJoCo's font, drawn on the CPU (bitmap_font.hpp: mjr_overlay costs a fifth of a frame).
  const PixelRect area{0, 0, scene_viewport_.width, scene_viewport_.height};
  DrawTextTable(image, *font_, TextCorner::kTopLeft, area, text.status);
  DrawTextTable(image, *font_, TextCorner::kBottomLeft, area, text.caption);
}

OverlayBoxes TeamRenderer::Boxes(const TeamFrame& frame) const {
  OverlayBoxes b;
  if (config_.text) {
    const TextLayout text = LayOutText(frame);
    b.status = text.status_box;
    b.caption = text.caption_box;
  }
  if (config_.plots) {
    const PlotLayout l = Layout();
    b.sides = l.sides;
    b.sides_legend = l.sides_legend;
    b.biases = l.biases;
    b.biases_legend = l.biases_legend;
  }
  return b;
}

void TeamRenderer::UpdatePlots(const TeamFrame& frame) {
  const int n = scene_.vehicle_count();
  auto colour = [&](int i) { return Rgb(config_.palette[static_cast<size_t>(i) % config_.palette.size()]); };
  if (bias_lines_.empty()) {
    // One line per vehicle when the estimates' axes agree (the report's b_N = b_E), else two.
    for (int i = 0; i < n; ++i) {
      bias_axes_equal_ = bias_axes_equal_ && frame.true_biases_ne_mps(i, 0) == frame.true_biases_ne_mps(i, 1);
    }
    // The true bias as a grey reference when the whole team shares it (the report's case).
    bool shared_truth = true;
    for (int i = 1; i < n; ++i) shared_truth = shared_truth && frame.true_biases_ne_mps.row(i) == frame.true_biases_ne_mps.row(0);
    biases_.set_min_span(0.05);
    const int per_vehicle = bias_axes_equal_ ? 1 : 2;
    for (int i = 0; i < n && biases_.line_count() + per_vehicle <= mjMAXLINE - 1; ++i) {
      const std::string id = std::to_string(i + 1);
      bias_lines_.push_back(biases_.AddLine(bias_axes_equal_ ? id : id + " N", colour(i)));
      if (!bias_axes_equal_) {
        biases_.AddLine(id + " E", 0.55f * colour(i) + 0.45f * Eigen::Vector3f::Ones());
      }
    }
    // Last: mjr_figure draws line 0 on top, so references lie under the data they are met by.
    if (shared_truth) truth_line_ = biases_.AddLine("true b", Eigen::Vector3f(0.75f, 0.75f, 0.75f));
    biases_legend_ = FittedLegend(biases_);
  }
  if (frame.t_s <= last_plot_t_s_) return;
  last_plot_t_s_ = frame.t_s;
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const auto [i, j] = pairs_[k];
    const Eigen::Vector3d d = frame.poses_W[static_cast<size_t>(i)].p_W - frame.poses_W[static_cast<size_t>(j)].p_W;
    sides_.Add(static_cast<int>(k), frame.t_s, d.head<2>().norm());  // horizontal distance
  }
  if (truth_line_ >= 0) biases_.Add(truth_line_, frame.t_s, frame.true_biases_ne_mps(0, 0));
  for (size_t i = 0; i < bias_lines_.size(); ++i) {
    const Eigen::Index v = static_cast<Eigen::Index>(i);
    biases_.Add(bias_lines_[i], frame.t_s, frame.bias_estimates_ne_mps(v, 0));
    if (!bias_axes_equal_) biases_.Add(bias_lines_[i] + 1, frame.t_s, frame.bias_estimates_ne_mps(v, 1));
  }
}

std::vector<LegendEntry> TeamRenderer::FittedLegend(const PlotSeries& series) const {
  if (!font_) return {};
  std::vector<LegendEntry> entries;
  for (const PlotSeries::Line& l : series.lines()) entries.push_back({l.name, l.rgb});
  return FitLegend(*font_, config_.width - scene_viewport_.width, std::move(entries), kMaxLegendRows);
}

TeamRenderer::PlotLayout TeamRenderer::Layout() const {
  // Top-down pixel rows: the side lengths over the bias estimates, each figure with its legend
  // below it (drawn on the CPU, off the data, when there is a font; else MuJoCo's legend).
  PlotLayout l;
  const int x0 = scene_viewport_.width;
  const int w = config_.width - x0;
  const int h = config_.height / 2;
  const int sides_legend = font_ ? LegendHeightPx(*font_, w, sides_legend_) : 0;
  const int biases_legend = font_ ? LegendHeightPx(*font_, w, biases_legend_) : 0;
  l.sides = PixelRect{x0, 0, w, h - sides_legend};
  l.sides_legend = PixelRect{x0, h - sides_legend, w, sides_legend};
  l.biases = PixelRect{x0, h, w, config_.height - h - biases_legend};
  l.biases_legend = PixelRect{x0, config_.height - biases_legend, w, biases_legend};
  return l;
}

void TeamRenderer::DrawPlots() {
  mjrContext* con = renderer_->context();
  const PlotLayout l = Layout();
  auto gl_rect = [&](const PixelRect& r) {  // MuJoCo counts rows from the bottom
    return mjrRect{r.x, config_.height - r.y - r.height, r.width, r.height};
  };
  // Tick labels need room: fewer of them on a narrow or short figure.
  const int x_ticks = l.sides.width < 320 ? 4 : 6;
  for (mjvFigure* f : {sides_figure_.get(), biases_figure_.get()}) {
    f->flg_legend = font_ ? 0 : 1;
    SetFigureTicks(*f, 0, NiceTicks(0.0, config_.duration_s, x_ticks));
  }
  sides_.set_max_ticks(l.sides.height < 200 ? 4 : 6);
  biases_.set_max_ticks(l.biases.height < 200 ? 4 : 6);
  sides_.Fill(*sides_figure_);
  biases_.Fill(*biases_figure_);
  mjr_figure(gl_rect(l.sides), sides_figure_.get(), con);
  mjr_figure(gl_rect(l.biases), biases_figure_.get(), con);
}

void TeamRenderer::DrawLegends(RgbImage& image) const {
  if (!font_) return;
  const PlotLayout l = Layout();
  DrawLegend(image, *font_, l.sides_legend, sides_legend_);
  DrawLegend(image, *font_, l.biases_legend, biases_legend_);
}

}  // namespace formsim
