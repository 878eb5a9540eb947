#pragma once
/// @file
/// Draws one frame of a formation run: the team's airframes (TeamScene), overlays that explain
/// the run (trails, edges coloured by their error, the desired formation as a ghost at the
/// team's centroid, text with time, phases and bias estimates, live plots of the side lengths and
/// the bias estimates; with wind, the steady wind's arrow and each vehicle's gust), read back as
/// an RgbImage.
///
/// Layout: the 3-D view fills the left part of the frame; with plots on, the right 34% holds the
/// two figures, one above the other, each with its legend below it. The text overlay stays in the
/// 3-D view: the status table at its top left gives up vehicle rows rather than reach the
/// caption, and the caption at its bottom left wraps rather than reach the plot column
/// (Boxes(); tests/render/overlay_layout_test.cpp checks them over team sizes and marks). Each
/// plot axis has nice-number ticks (NiceTicks).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formsim/core/graph.hpp"
#include "formsim/core/separation.hpp"
#include "formsim/flight/airframe.hpp"
#include "formsim/mujoco/mjcf_import.hpp"
#include "formsim/render/bitmap_font.hpp"
#include "formsim/render/cameras.hpp"
#include "formsim/render/image.hpp"
#include "formsim/render/offscreen.hpp"
#include "formsim/render/overlays.hpp"
#include "formsim/render/team_scene.hpp"
#include "formsim/sim/plant.hpp"

namespace formsim {

/// What a vehicle is doing (shown in the text overlay).
enum class VehiclePhase {
  kTakeOff,      ///< before engagement.min_time_s
  kEstimating,   ///< after it, formation control not engaged yet
  kInFormation,  ///< engaged
};
const char* ToString(VehiclePhase phase);

/// Everything about a run that does not change between frames.
struct TeamRendererConfig {
  Airframe airframe;
  /// An MJCF airframe (its geoms, meshes and materials drawn), or null: the built-in primitives.
  std::shared_ptr<const MjcfAirframe> mjcf;
  std::vector<Eigen::Vector3d> palette;  ///< vehicle i: palette[i % size]; non-empty
  TeamMatrix initial_positions_ne_m;     ///< N x 2 (also the team size)
  std::vector<Edge> edges;               ///< the graph (0-based)
  TeamMatrix reference_positions_ne_m;   ///< a desired formation (N x 2), any offset
  double nominal_altitude_m = 4.0;       ///< where planar plants' vehicles are drawn, m
  double duration_s = 400.0;             ///< x range of the plots, s
  GroundBox framing;                     ///< what the top view shows
  CameraChoice camera;
  int width = 1280;
  int height = 720;
  int ghost_count = 0;                   ///< translucent second team (e.g. a kinematic run)
  std::string ghost_label;               ///< what the ghosts are, for the caption
  std::string caption;                   ///< bottom-left line (scenario, plant)
  double trail_window_s = 100.0;         ///< how long a trail point stays visible, s
  bool plots = true;
  bool text = true;                      ///< the text overlay and the vehicles' number labels
  /// Off-screen MSAA samples (vis.quality.offsamples). 0: on llvmpipe even 2 samples double the
  /// time of a frame (measured: 1280x720, 62 -> 135 ms a frame on a loaded 2-core machine).
  int multisamples = 0;
  /// The plots are redrawn every this many frames (>= 1) and copied in between: drawing them
  /// costs about as much as the 3-D view on llvmpipe.
  int plot_every_frames = 3;
  /// Draw the air: the steady wind as one white arrow (from TeamRenderer::WindArrowTail(),
  /// labelled with its speed), and each vehicle's gust (its air velocity
  /// minus the steady wind) as a small pale blue arrow from the vehicle. Frames then carry
  /// TeamFrame::wind_ne_mps and steady_wind_ne_mps.
  bool wind = false;
  /// Metres of the steady wind's arrow per m/s of wind (> 0 with wind).
  double wind_arrow_m_per_mps = 1.0;
  /// Metres of a gust's arrow per m/s of gust (> 0 with wind).
  double gust_arrow_m_per_mps = 1.0;

  /// @throws std::invalid_argument naming the field.
  void Validate() const;
};

/// One instant of the run, as the renderer needs it.
struct TeamFrame {
  double t_s = 0.0;
  std::vector<VehiclePose> poses_W;        ///< N
  std::vector<VehiclePose> ghost_poses_W;  ///< ghost_count, or empty (ghosts hidden)
  TeamMatrix bias_estimates_ne_mps;        ///< N x 2
  TeamMatrix true_biases_ne_mps;           ///< N x 2
  TeamMatrix edge_errors_ne_m;             ///< M x 2 (report eq. 16)
  /// Per edge, 1 where the network's link is down (out of range), drawn faded and thin
  /// in grey instead of coloured by its error. Empty: every link up (no network block).
  std::vector<char> links_down;
  std::vector<VehiclePhase> phases;        ///< N
  /// Pairs whose airframes touch now (horizontal centre distance below the airframe's span, as
  /// summary.json's airframe_contacts counts them), each drawn ringed in red with its distance
  /// in the text overlay. Empty: none.
  std::vector<ClosestPair> contacts;
  /// Per vehicle, 1 while the safety filter's barrier is active for it, drawn as an
  /// amber ring around the airframe (red rings are contacts). Empty: no safety filter.
  std::vector<unsigned char> safety_active;
  /// With config.wind: the air's velocity at each vehicle (N x 2, m/s), and the steady wind
  /// (mean + sinusoid, m/s) the gusts are measured from. Ignored without config.wind.
  TeamMatrix wind_ne_mps;
  Vector2d steady_wind_ne_mps = Vector2d::Zero();
};

/// Where a frame's text and plots sit (rows from the top; an empty rectangle for a part that is
/// not drawn): the status table at the top left of the 3-D view, the caption at its bottom left
/// (wrapped to the view's width), and the plot column's two figures, each with its legend below.
struct OverlayBoxes {
  PixelRect status;
  PixelRect caption;
  PixelRect sides;
  PixelRect sides_legend;
  PixelRect biases;
  PixelRect biases_legend;
};

class TeamRenderer {
 public:
  /// Builds the scene, the GL context and checks the camera.
  /// @throws std::invalid_argument for a bad config or an unknown model camera (the message lists
  ///         the model's cameras); RenderError if off-screen rendering cannot start.
  explicit TeamRenderer(const TeamRendererConfig& config);
  ~TeamRenderer();

  /// Draws @p frame into @p out (resized to width x height). Frames must come in time order:
  /// trails and plots accumulate.
  void Render(const TeamFrame& frame, RgbImage& out);

  const TeamRendererConfig& config() const { return config_; }
  /// The boxes Render() would draw @p frame's text and plots in.
  OverlayBoxes Boxes(const TeamFrame& frame) const;
  /// The live plots as last drawn (their data, ranges and ticks once a frame has been drawn).
  const mjvFigure& sides_figure() const { return *sides_figure_; }
  const mjvFigure& biases_figure() const { return *biases_figure_; }
  /// Where the steady wind's arrow starts for @p frame (world frame, m): in the top view inside
  /// the North-East corner of the framing, a little above the nominal altitude; in other views a
  /// span above the team's centroid. The arrow goes from there to
  /// tail + WindArrowMPerMps(frame) (w_E, w_N, 0).
  Eigen::Vector3d WindArrowTail(const TeamFrame& frame) const;
  /// How much smaller the air's arrows are drawn than the config's scales say: 1 in the top view;
  /// in other views, which come close to the team, the team's radius (at least a span) over the
  /// framing's smaller half size, at most 1.
  double WindArrowShrink(const TeamFrame& frame) const;
  /// Metres of the steady wind's arrow per m/s: config.wind_arrow_m_per_mps x WindArrowShrink.
  double WindArrowMPerMps(const TeamFrame& frame) const;
  /// Where vehicle @p i's gust arrow is drawn from, for a vehicle at @p p_W: above its airframe.
  Eigen::Vector3d GustArrowTail(const Eigen::Vector3d& p_W) const;
  /// The free camera of the top view (for tests projecting positions).
  const mjvCamera& top_camera() const { return top_camera_; }
  /// The GL camera the last frame's 3-D view was drawn with (for ProjectToPixel).
  const mjvGLCamera& gl_camera() const { return gl_camera_; }
  /// Viewport of the 3-D view (MuJoCo's: from the bottom left).
  mjrRect scene_viewport() const { return scene_viewport_; }
  double fovy_deg() const;
  std::string gl_renderer() const { return renderer_->gl().renderer(); }
  OffscreenRenderer& offscreen() { return *renderer_; }
  TeamScene& scene() { return scene_; }

 private:
  void AddOverlayGeoms(const TeamFrame& frame);
  /// The text overlay's tables and boxes for @p frame (empty without a font).
  struct TextLayout {
    TextTable status, caption;
    PixelRect status_box, caption_box;
  };
  TextLayout LayOutText(const TeamFrame& frame) const;
  void DrawText(const TeamFrame& frame, RgbImage& image);
  void DrawLabels(const TeamFrame& frame, RgbImage& image) const;
  void AddWindGeoms(const TeamFrame& frame);
  void DrawWindLabel(const TeamFrame& frame, RgbImage& image) const;
  void UpdatePlots(const TeamFrame& frame);
  struct PlotLayout {
    PixelRect sides, sides_legend, biases, biases_legend;
  };
  /// The series' legend, cut to what fits below its figure (empty without a font).
  std::vector<LegendEntry> FittedLegend(const PlotSeries& series) const;
  PlotLayout Layout() const;
  void DrawPlots();
  void DrawLegends(RgbImage& image) const;
  void CopyPanel(RgbImage& image, bool to_cache);

  TeamRendererConfig config_;
  TeamScene scene_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::optional<BitmapFont> font_;  ///< the text overlay's font, when text is on
  mjrRect scene_viewport_{};
  mjvCamera top_camera_{};
  mjvCamera camera_{};
  mjvGLCamera gl_camera_{};
  ChaseCamera chase_;
  std::vector<Trail> trails_;
  std::vector<std::pair<int, int>> pairs_;  ///< vehicle pairs of the side-length plot
  std::vector<double> pair_targets_m_;
  PlotSeries sides_;
  PlotSeries biases_;
  std::vector<int> bias_lines_;  ///< first line of vehicle i in biases_
  int truth_line_ = -1;          ///< the shared true bias, if the team shares one
  bool bias_axes_equal_ = true;
  std::vector<LegendEntry> sides_legend_;   ///< as drawn (FittedLegend), set once the lines are
  std::vector<LegendEntry> biases_legend_;
  std::unique_ptr<mjvFigure> sides_figure_;
  std::unique_ptr<mjvFigure> biases_figure_;
  double last_plot_t_s_ = -1.0;
  RgbImage panel_cache_;       ///< the plot panel as last drawn
  int frames_since_plot_ = 0;
};

}  // namespace formsim
