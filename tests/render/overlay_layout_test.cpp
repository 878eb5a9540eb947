// Where the video's text and plots go: over every layout the renderer makes for 1 to 12 vehicles
// (with and without contacts, safety rings, ghosts, per-axis biases), at three frame sizes, no
// caption, table, figure or legend box overlaps another or leaves the frame; and the live plots'
// axes carry nice-number ticks as drawn by mjr_figure.

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "formsim/io/airframe_loader.hpp"
#include "formsim/io/palette_loader.hpp"
#include "formsim/render/team_renderer.hpp"

namespace formsim {
namespace {

const std::string kModels = std::string(FORMSIM_SOURCE_DIR) + "/models";

// n vehicles on a circle of 2 m per vehicle, a ring graph; the report's scenario name length.
TeamRendererConfig RingConfig(int n, int width, int height, bool ghosts) {
  TeamRendererConfig c;
  c.airframe = LoadAirframe(kModels, "report-quad");
  c.palette = LoadPalette(kModels);
  c.initial_positions_ne_m.resize(n, 2);
  const double radius_m = 2.0 * n;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    c.initial_positions_ne_m.row(i) << radius_m * std::cos(a), radius_m * std::sin(a);
  }
  for (int i = 0; i + 1 < n; ++i) c.edges.push_back({i, i + 1});
  if (n > 2) c.edges.push_back({n - 1, 0});
  c.reference_positions_ne_m = c.initial_positions_ne_m;
  c.framing.center_ne_m = Vector2d(0.0, 0.0);
  c.framing.half_size_ne_m = Vector2d(radius_m + 2.0, radius_m + 2.0);
  c.width = width;
  c.height = height;
  c.duration_s = 400.0;
  // The longest caption the scenario library gives (scenario name, plant).
  c.caption = "report-triangle-uncompensated   dynamic plant";
  if (ghosts) {
    c.ghost_count = n;
    c.ghost_label = "kinematic run";
  }
  return c;
}

TeamFrame RingFrame(const TeamRendererConfig& c, double t_s, bool per_axis) {
  const int n = static_cast<int>(c.initial_positions_ne_m.rows());
  TeamFrame f;
  f.t_s = t_s;
  f.poses_W = LevelPoses(c.initial_positions_ne_m, c.nominal_altitude_m);
  f.bias_estimates_ne_mps = TeamMatrix::Constant(n, 2, -0.123);
  f.true_biases_ne_mps = TeamMatrix::Constant(n, 2, 0.1);
  if (per_axis) {
    for (int i = 0; i < n; ++i) {
      f.true_biases_ne_mps(i, 1) = -0.05 * i;
      f.bias_estimates_ne_mps(i, 1) = 0.456;
    }
  }
  f.edge_errors_ne_m = TeamMatrix::Zero(static_cast<Eigen::Index>(c.edges.size()), 2);
  f.phases.assign(static_cast<size_t>(n), VehiclePhase::kInFormation);
  if (!c.ghost_label.empty()) f.ghost_poses_W = f.poses_W;
  return f;
}

std::string Describe(const PixelRect& r) {
  std::ostringstream s;
  s << "(" << r.x << ", " << r.y << ") " << r.width << "x" << r.height;
  return s.str();
}

bool Empty(const PixelRect& r) { return r.width <= 0 || r.height <= 0; }

bool Overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

// Every box inside the frame, the text boxes inside the 3-D view, no two boxes sharing a pixel.
// Returns the first problem, or an empty string.
std::string LayoutProblem(const OverlayBoxes& b, const TeamRenderer& r) {
  const std::vector<std::pair<const char*, PixelRect>> boxes = {
      {"status", b.status}, {"caption", b.caption}, {"sides", b.sides},
      {"sides legend", b.sides_legend}, {"biases", b.biases}, {"biases legend", b.biases_legend}};
  const int w = r.config().width, h = r.config().height;
  for (const auto& [name, box] : boxes) {
    if (Empty(box)) continue;
    if (box.x < 0 || box.y < 0 || box.x + box.width > w || box.y + box.height > h) {
      return std::string(name) + " " + Describe(box) + " leaves the frame";
    }
  }
  for (const auto& [name, box] : {boxes[0], boxes[1]}) {
    if (box.x + box.width > r.scene_viewport().width) {
      return std::string(name) + " " + Describe(box) + " reaches the plot column";
    }
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      if (!Empty(boxes[i].second) && !Empty(boxes[j].second) && Overlap(boxes[i].second, boxes[j].second)) {
        return std::string(boxes[i].first) + " " + Describe(boxes[i].second) + " overlaps " +
               boxes[j].first + " " + Describe(boxes[j].second);
      }
    }
  }
  return "";
}

TEST(OverlayLayoutTest, NoBoxOverlapsAnotherOrLeavesTheFrameForOneToTwelveVehicles) {
  // Each renderer costs about 0.35 s of CPU to build (scene, GL context, font), so not every
  // combination gets its own: at 640x360 (the smallest font scale) and 1280x720 (the default)
  // every team size from 1 to 12, with ghosts and per-axis biases (two bias lines a vehicle: the
  // longest legend and status rows) for odd sizes, without for even ones, and both for 1 and 12;
  // at 1920x1080, 1, 6 and 12 vehicles both ways. Every frame then with 0, 1 and 6 pairs in
  // contact (6: more than the table lists), with and without every safety ring.
  struct Setup {
    int width, height, n;
    bool variant;
  };
  std::vector<Setup> setups;
  for (const auto& [width, height] : std::vector<std::pair<int, int>>{{640, 360}, {1280, 720}}) {
    for (int n = 1; n <= 12; ++n) {
      setups.push_back({width, height, n, n % 2 == 1});
      if (n == 1 || n == 12) setups.push_back({width, height, n, n % 2 == 0});
    }
  }
  for (const int n : {1, 6, 12}) {
    for (const bool variant : {false, true}) setups.push_back({1920, 1080, n, variant});
  }
  int failures = 0, layouts = 0;
  for (const Setup& setup : setups) {
    const TeamRendererConfig c = RingConfig(setup.n, setup.width, setup.height, setup.variant);
    TeamRenderer renderer(c);
    RgbImage image;
    renderer.Render(RingFrame(c, 0.0, setup.variant), image);  // the legends are fitted then
    for (const int contact_pairs : {0, 1, 6}) {
      for (const bool safety : {false, true}) {
        TeamFrame f = RingFrame(c, 123.4, setup.variant);
        for (int k = 0; k < contact_pairs; ++k) {
          f.contacts.push_back({0.1234, k % setup.n, std::min(setup.n - 1, k % setup.n + 1)});
        }
        if (safety) f.safety_active.assign(static_cast<size_t>(setup.n), 1);
        const std::string problem = LayoutProblem(renderer.Boxes(f), renderer);
        ++layouts;
        if (!problem.empty() && ++failures <= 5) {
          ADD_FAILURE() << setup.width << "x" << setup.height << ", " << setup.n << " vehicles, "
                        << (setup.variant ? "ghosts and per-axis biases, " : "") << contact_pairs
                        << " contacts" << (safety ? ", safety rings" : "") << ": " << problem;
        }
      }
    }
  }
  EXPECT_EQ(layouts, 6 * (2 * 14 + 6));
}

TEST(OverlayLayoutTest, TheCaptionWrapsWithinTheViewAndTheTableGivesUpRowsBeforeMeetingIt) {
  // The report's run at 1280x720 with ghosts: with a contact and safety rings as well, the marks
  // would make one line wider than the 3-D view (845 px); they wrap to more lines instead.
  TeamRendererConfig c = RingConfig(3, 1280, 720, true);
  TeamRenderer renderer(c);
  RgbImage image;
  TeamFrame quiet = RingFrame(c, 60.0, false);
  renderer.Render(quiet, image);
  TeamFrame busy = quiet;
  busy.contacts.push_back({0.1, 0, 1});
  busy.safety_active.assign(3, 1);
  const OverlayBoxes q = renderer.Boxes(quiet), b = renderer.Boxes(busy);
  EXPECT_EQ(LayoutProblem(b, renderer), "");
  EXPECT_GT(b.caption.height, q.caption.height) << Describe(q.caption) << " -> " << Describe(b.caption);
  EXPECT_EQ(b.caption.y + b.caption.height, q.caption.y + q.caption.height);  // grows upwards
  // At 640x360, twelve vehicles and six contacts want 17 rows: the table ends above the caption.
  TeamRendererConfig small = RingConfig(12, 640, 360, true);
  TeamRenderer small_renderer(small);
  TeamFrame g = RingFrame(small, 60.0, true);
  for (int k = 0; k < 6; ++k) g.contacts.push_back({0.1, k, k + 1});
  small_renderer.Render(g, image);
  const OverlayBoxes s = small_renderer.Boxes(g);
  EXPECT_LT(s.status.y + s.status.height, s.caption.y) << Describe(s.status) << " " << Describe(s.caption);
}

// The step between an axis' grid lines, when range and grid lines put them on nice numbers:
// the step 1, 2, 2.5 or 5 x 10^k and both ends multiples of it. Else a message.
std::string TickProblem(const mjvFigure& f, int axis) {
  const double lo = f.range[axis][0], hi = f.range[axis][1];
  const int lines = f.gridsize[axis];
  std::ostringstream where;
  where << (axis == 0 ? "x" : "y") << " axis " << lo << " .. " << hi << " in " << lines << " lines: ";
  if (lines < 3 || !(hi > lo)) return where.str() + "fewer than 3 ticks";
  const double step = (hi - lo) / (lines - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-6));
  bool nice = false;
  // The range is stored as float: each end is off by half a float ulp of its magnitude, so the
  // step by up to one ulp of the larger end (8 of them allowed) over the number of lines.
  const double tolerance = 1e-6 + 8.0 * FLT_EPSILON * std::max(std::abs(lo), std::abs(hi)) / step;
  for (const double m : {1.0, 2.0, 2.5, 5.0}) nice = nice || std::abs(step / decade - m) < tolerance * m;
  if (!nice) return where.str() + "step " + std::to_string(step) + " is not nice";
  if (std::abs(lo / step - std::round(lo / step)) > tolerance * std::max(1.0, std::abs(lo / step))) {
    return where.str() + "first tick off the step";
  }
  // mjr_figure drew the axis over that very range (it reports the range it used).
  const float* drawn = axis == 0 ? f.xaxisdata : f.yaxisdata;
  if (drawn[0] != f.range[axis][0] || drawn[1] != f.range[axis][1]) {
    return where.str() + "mjr_figure drew " + std::to_string(drawn[0]) + " .. " + std::to_string(drawn[1]);
  }
  return "";
}

TEST(OverlayLayoutTest, EveryLivePlotAxisHasNiceTicksThatEncloseItsData) {
  // Side lengths near 4.4 m, bias estimates from -0.01 to 0.12 m/s, a run of 45 s: the ranges
  // whose evenly split axes read 0, 1.1, 2.2 and 0, 11, 22, 34, 45.
  for (const double duration_s : {45.0, 130.0, 400.0}) {
    TeamRendererConfig c = RingConfig(3, 1280, 720, false);
    c.duration_s = duration_s;
    c.plot_every_frames = 1;
    TeamRenderer renderer(c);
    RgbImage image;
    for (int k = 0; k <= 10; ++k) {
      TeamFrame f = RingFrame(c, 0.1 * k * duration_s, false);
      f.bias_estimates_ne_mps.setConstant(-0.01 + 0.013 * k);
      renderer.Render(f, image);
    }
    for (const mjvFigure* f : {&renderer.sides_figure(), &renderer.biases_figure()}) {
      for (int axis = 0; axis < 2; ++axis) EXPECT_EQ(TickProblem(*f, axis), "") << f->title;
      // The data inside the y range, and the x range from 0 to the first tick at or past the end.
      for (int line = 0; line < mjMAXLINE; ++line) {
        for (int p = 0; p < f->linepnt[line]; ++p) {
          const float y = f->linedata[line][2 * p + 1];
          EXPECT_TRUE(f->range[1][0] <= y && y <= f->range[1][1]) << f->title << ": " << y;
        }
      }
      EXPECT_EQ(f->range[0][0], 0.0f);
      const double step = (f->range[0][1] - f->range[0][0]) / (f->gridsize[0] - 1);
      EXPECT_GE(f->range[0][1], duration_s);
      EXPECT_LT(f->range[0][1] - step, duration_s) << f->title;
    }
  }
}

}  // namespace
}  // namespace formsim
