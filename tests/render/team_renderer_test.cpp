// Real off-screen rendering (OSMesa + MuJoCo) of known team states: what appears where.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <vector>

#include "formsim/core/formation.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/model/frames.hpp"
#include "formsim/io/palette_loader.hpp"
#include "formsim/render/team_renderer.hpp"

namespace formsim {
namespace {

const std::string kModels = std::string(FORMSIM_SOURCE_DIR) + "/models";

// Three vehicles well apart, a triangle graph, drawn without text or plots so that only the
// scene is in the picture.
TeamRendererConfig KnownConfig(int width = 320, int height = 240) {
  TeamRendererConfig c;
  c.airframe = LoadAirframe(kModels, "report-quad");
  c.palette = LoadPalette(kModels);
  c.initial_positions_ne_m.resize(3, 2);
  c.initial_positions_ne_m << 2.0, -3.0,   // North, East
                              -2.5, 0.5,
                              1.0, 3.5;
  c.edges = {{0, 2}, {2, 1}};
  c.reference_positions_ne_m = c.initial_positions_ne_m;
  c.framing.center_ne_m = Vector2d(0.0, 0.0);
  c.framing.half_size_ne_m = Vector2d(4.0, 5.0);
  c.width = width;
  c.height = height;
  c.plots = false;
  c.text = false;
  return c;
}

TeamFrame FrameAt(const TeamRendererConfig& c, double t_s) {
  TeamFrame f;
  f.t_s = t_s;
  f.poses_W = LevelPoses(c.initial_positions_ne_m, c.nominal_altitude_m);
  f.bias_estimates_ne_mps = TeamMatrix::Constant(3, 2, 0.05);
  f.true_biases_ne_mps = TeamMatrix::Constant(3, 2, 0.1);
  f.edge_errors_ne_m = TeamMatrix::Zero(2, 2);
  f.phases.assign(3, VehiclePhase::kInFormation);
  return f;
}

// Hue (deg) and saturation of an RGB colour in [0, 1]: lighting changes a surface's brightness
// and, where a channel clips, a little of its hue, but not which palette colour it is.
std::pair<double, double> HueSaturation(const Eigen::Vector3d& rgb) {
  const double hi = rgb.maxCoeff(), lo = rgb.minCoeff(), d = hi - lo;
  if (d < 1e-9) return {0.0, 0.0};
  double h;
  if (hi == rgb.x()) {
    h = std::fmod((rgb.y() - rgb.z()) / d + 6.0, 6.0);
  } else if (hi == rgb.y()) {
    h = (rgb.z() - rgb.x()) / d + 2.0;
  } else {
    h = (rgb.x() - rgb.y()) / d + 4.0;
  }
  return {60.0 * h, d / hi};
}

// Index of the palette colour (of the first @p count) closest in hue to @p pixel (0..255), or -1
// if the pixel is greyish or more than 20 deg from all of them.
int ClosestPaletteColour(const std::vector<Eigen::Vector3d>& palette, int count, const Eigen::Vector3i& pixel) {
  const auto [h, sat] = HueSaturation(pixel.cast<double>() / 255.0);
  if (sat < 0.35) return -1;
  int best = -1;
  double best_d = 20.0;
  for (int i = 0; i < count; ++i) {
    const double hp = HueSaturation(palette[static_cast<size_t>(i)]).first;
    const double d = std::min(std::abs(h - hp), 360.0 - std::abs(h - hp));
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

TEST(TeamRendererTest, FrameIsNotBlankAndEachVehicleShowsItsColourWhereItProjects) {
  const TeamRendererConfig c = KnownConfig();
  TeamRenderer renderer(c);
  RgbImage image;
  renderer.Render(FrameAt(c, 0.0), image);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);

  std::set<int> distinct;
  for (size_t k = 0; k < image.rgb.size(); k += 3 * 7) {
    distinct.insert(image.rgb[k] << 16 | image.rgb[k + 1] << 8 | image.rgb[k + 2]);
  }
  EXPECT_GT(distinct.size(), 20u) << "the frame is (nearly) one colour";

  // Closed form for the top camera (cameras.hpp): the hull's top face centre, at
  // altitude + hull half height, seen straight down.
  const mjvCamera& cam = renderer.top_camera();
  const double t = std::tan(0.5 * renderer.fovy_deg() * M_PI / 180.0);
  const double hull_top_m = c.nominal_altitude_m + RestingHeightM(c.airframe);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p_W = EnuFromNe(c.initial_positions_ne_m.row(i).transpose(), hull_top_m);
    const double depth = cam.lookat[2] + cam.distance - p_W.z();
    const double x = 0.5 * c.width * (1.0 + (p_W.x() - cam.lookat[0]) / (depth * t * c.width / c.height));
    const double y = 0.5 * c.height * (1.0 - (p_W.y() - cam.lookat[1]) / (depth * t));
    const Eigen::Vector2d same = ProjectTopView(cam, p_W, c.width, c.height, renderer.fovy_deg());
    EXPECT_NEAR(same.x(), x, 1e-9);
    EXPECT_NEAR(same.y(), y, 1e-9);
    // The pixel containing the projection, and the palette colour it shows.
    const Eigen::Vector3i pixel = image.at(static_cast<int>(x), static_cast<int>(y));
    EXPECT_EQ(ClosestPaletteColour(c.palette, 3, pixel), i)
        << "vehicle " << i + 1 << " at pixel (" << x << ", " << y << ") shows RGB "
        << pixel.transpose() << ", palette " << (255.0 * c.palette[static_cast<size_t>(i)]).transpose();
  }
  // And North is up: vehicle 1 (2 m North) is drawn above vehicle 2 (2.5 m South).
  const double y1 = ProjectTopView(cam, EnuFromNe(c.initial_positions_ne_m.row(0).transpose(), 4.0),
                                   c.width, c.height, renderer.fovy_deg()).y();
  const double y2 = ProjectTopView(cam, EnuFromNe(c.initial_positions_ne_m.row(1).transpose(), 4.0),
                                   c.width, c.height, renderer.fovy_deg()).y();
  EXPECT_LT(y1, y2);
}

TEST(TeamRendererTest, SameStateTwiceGivesIdenticalPixels) {
  TeamRendererConfig c = KnownConfig(256, 192);
  c.plots = true;
  c.text = true;
  RgbImage first, again, fresh;
  {
    TeamRenderer renderer(c);
    renderer.Render(FrameAt(c, 1.0), first);
    renderer.Render(FrameAt(c, 1.0), again);
  }
  TeamRenderer other(c);
  other.Render(FrameAt(c, 1.0), fresh);
  ASSERT_EQ(first.rgb.size(), again.rgb.size());
  size_t differ = 0, differ_fresh = 0;
  for (size_t k = 0; k < first.rgb.size(); ++k) {
    differ += first.rgb[k] != again.rgb[k];
    differ_fresh += first.rgb[k] != fresh.rgb[k];
  }
  EXPECT_EQ(differ, 0u) << "bytes that changed between two renders of one state";
  EXPECT_EQ(differ_fresh, 0u) << "bytes that differ from a second renderer's frame";
}

// Distance (px) from @p p to the segment from @p a to @p b.
double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

// Vehicle 1 flies 3 m East over ten frames. Against the same final state rendered by a fresh
// renderer (no history), the frame differs only by vehicle 1's trail: every differing pixel lies
// within a few pixels of the projected path, and the path shows the trail along its length.
// Against the first frame ("before"), where vehicle 1 sat at the path's start, the trail keeps
// its colour there, and far from everything that moved the pixels are the same.
TEST(TeamRendererTest, OverlaysChangeTheFrameAndTrailsFollowTheVehicles) {
  TeamRendererConfig c = KnownConfig();
  TeamRenderer renderer(c);
  RgbImage before, after, final_only;
  TeamFrame f = FrameAt(c, 0.0);
  renderer.Render(f, before);
  for (int k = 1; k <= 10; ++k) {
    f.t_s = k;
    f.poses_W[0].p_W.x() += 0.3;
    renderer.Render(f, after);
  }
  {
    TeamRenderer fresh(c);
    fresh.Render(f, final_only);
  }
  const mjvCamera& cam = renderer.top_camera();
  auto project = [&](const Vector2d& p_ne) {
    return ProjectTopView(cam, EnuFromNe(p_ne, c.nominal_altitude_m), c.width, c.height, renderer.fovy_deg());
  };
  const Eigen::Vector2d start_px = project(Vector2d(2.0, -3.0));
  const Eigen::Vector2d end_px = project(Vector2d(2.0, 0.0));
  // Vehicle 1's place in the desired formation, drawn in its colour (translucent) about the
  // team's centroid, which moved 1 m East with it: at (2, -2).
  const Eigen::Vector2d desired_px = project(Vector2d(2.0, -2.0));
  // The trail is a line of max(2, 4 * 240 / 720) = 2 px, antialiased over about one more pixel
  // on each side, drawn at the vehicle's altitude (where the path is projected). The farthest
  // differing pixel was observed at 1.5 px from the path (264 pixels differ); 3 px is the bound.
  constexpr double kTrailHalfWidthPx = 3.0;
  int differ = 0, differ_off_path = 0;
  double farthest_px = 0.0;
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      if (after.at(x, y) == final_only.at(x, y)) continue;
      ++differ;
      const double d = DistanceToSegment(Eigen::Vector2d(x + 0.5, y + 0.5), start_px, end_px);
      farthest_px = std::max(farthest_px, d);
      differ_off_path += d > kTrailHalfWidthPx;
    }
  }
  EXPECT_EQ(differ_off_path, 0) << "pixels away from vehicle 1's path that its history changed; "
                                << "farthest " << farthest_px << " px";
  // Along the path, outside the final airframe's footprint and the desired position's sphere
  // (within a span of them), each sample point has a pixel of vehicle 1's colour across the
  // trail that the fresh frame lacks.
  const double span_px = (project(Vector2d(2.0, c.airframe.span_m())) - project(Vector2d(2.0, 0.0))).norm();
  int samples = 0;
  for (int k = 1; k <= 40; ++k) {
    const double s = k / 40.0;
    const Eigen::Vector2d p = start_px + s * (end_px - start_px);
    if ((p - end_px).norm() < span_px || (p - desired_px).norm() < span_px) continue;
    ++samples;
    int trail = 0, trail_fresh = 0;
    for (int dy = -2; dy <= 2; ++dy) {
      trail += ClosestPaletteColour(c.palette, 3, after.at(static_cast<int>(p.x()), static_cast<int>(p.y()) + dy)) == 0;
      trail_fresh += ClosestPaletteColour(c.palette, 3, final_only.at(static_cast<int>(p.x()), static_cast<int>(p.y()) + dy)) == 0;
    }
    EXPECT_GT(trail, 0) << "no trail at " << p.transpose() << " (" << s << " of the path)";
    EXPECT_EQ(trail_fresh, 0) << "vehicle 1's colour at " << p.transpose() << " without a history";
  }
  EXPECT_GE(samples, 10);
  EXPECT_GT(differ, 0);
  // Where vehicle 1 started: its colour before (the airframe) and after (the trail's start).
  const Eigen::Vector3i at_start_before = before.at(static_cast<int>(start_px.x()), static_cast<int>(start_px.y()));
  EXPECT_EQ(ClosestPaletteColour(c.palette, 3, at_start_before), 0) << at_start_before.transpose();
  // Where it ended: not its colour before (nothing was there), its airframe after.
  const Eigen::Vector3i at_end_before = before.at(static_cast<int>(end_px.x()), static_cast<int>(end_px.y()));
  const Eigen::Vector3i at_end_after = after.at(static_cast<int>(end_px.x()), static_cast<int>(end_px.y()));
  EXPECT_NE(ClosestPaletteColour(c.palette, 3, at_end_before), 0) << at_end_before.transpose();
  EXPECT_EQ(ClosestPaletteColour(c.palette, 3, at_end_after), 0) << at_end_after.transpose();
  // The bottom-left corner (South-West, 2 m and more from every vehicle, edge and desired
  // position before and after) is the same ground in both frames.
  int corner_differ = 0;
  for (int y = c.height - 20; y < c.height; ++y) {
    for (int x = 0; x < 20; ++x) corner_differ += before.at(x, y) != after.at(x, y);
  }
  EXPECT_EQ(corner_differ, 0);
}

TEST(TeamRendererTest, SceneCameraProjectionAgreesWithTheTopViewsClosedForm) {
  const TeamRendererConfig c = KnownConfig();
  TeamRenderer renderer(c);
  RgbImage image;
  renderer.Render(FrameAt(c, 0.0), image);
  const mjrRect vp = renderer.scene_viewport();
  for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(0.0, 0.0, 4.0), Eigen::Vector3d(-3.0, 2.0, 4.2),
                                     Eigen::Vector3d(4.5, -3.5, 0.0), Eigen::Vector3d(1.0, 1.0, 7.5)}) {
    const std::optional<Eigen::Vector2d> px = ProjectToPixel(renderer.gl_camera(), vp, c.height, p_W);
    ASSERT_TRUE(px.has_value());
    const Eigen::Vector2d closed = ProjectTopView(renderer.top_camera(), p_W, vp.width, vp.height, renderer.fovy_deg());
    // The GL camera is single precision: some 1e-6 of the camera's height of 9 m.
    EXPECT_NEAR(px->x(), closed.x(), 1e-3) << p_W.transpose();
    EXPECT_NEAR(px->y(), closed.y(), 1e-3) << p_W.transpose();
  }
  // Above the camera is behind it.
  const mjvGLCamera& gl = renderer.gl_camera();
  EXPECT_FALSE(ProjectToPixel(gl, vp, c.height, Eigen::Vector3d(gl.pos[0], gl.pos[1], gl.pos[2] + 1.0)).has_value());
}

TEST(TeamRendererTest, ChaseViewShowsEachVehiclesColourWhereTheSceneCameraProjectsIt) {
  TeamRendererConfig c = KnownConfig(480, 360);
  c.camera = CameraChoice::Parse("chase");
  TeamRenderer renderer(c);
  RgbImage image;
  const TeamFrame f = FrameAt(c, 0.0);
  renderer.Render(f, image);
  const mjrRect vp = renderer.scene_viewport();
  // The chase camera looks at the team's centroid: the middle of the view.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const VehiclePose& p : f.poses_W) centroid += p.p_W / 3.0;
  const std::optional<Eigen::Vector2d> mid = ProjectToPixel(renderer.gl_camera(), vp, c.height, centroid);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x(), 0.5 * vp.width, 1e-2);
  EXPECT_NEAR(mid->y(), 0.5 * vp.height, 1e-2);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d hull_top = f.poses_W[static_cast<size_t>(i)].p_W + Eigen::Vector3d(0.0, 0.0, RestingHeightM(c.airframe));
    const std::optional<Eigen::Vector2d> px = ProjectToPixel(renderer.gl_camera(), vp, c.height, hull_top);
    ASSERT_TRUE(px.has_value());
    const Eigen::Vector3i pixel = image.at(static_cast<int>(px->x()), static_cast<int>(px->y()));
    EXPECT_EQ(ClosestPaletteColour(c.palette, 3, pixel), i)
        << "vehicle " << i + 1 << " at pixel " << px->transpose() << " shows RGB " << pixel.transpose();
  }
}

TEST(TeamRendererTest, EachVehiclesNumberIsDrawnOverItInWhite) {
  TeamRendererConfig c = KnownConfig(480, 360);
  c.text = true;
  TeamRenderer renderer(c);
  RgbImage image;
  TeamFrame f = FrameAt(c, 0.0);
  // Vehicle 1 would sit under the text box at the top left: below it, the box covers no number.
  f.poses_W[0].p_W = EnuFromNe(Vector2d(-1.0, -3.0), c.nominal_altitude_m);
  renderer.Render(f, image);
  c.text = false;
  TeamRenderer plain(c);
  RgbImage without;
  plain.Render(f, without);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d above = f.poses_W[static_cast<size_t>(i)].p_W + Eigen::Vector3d(0.0, 0.0, 0.6 * c.airframe.span_m());
    const std::optional<Eigen::Vector2d> px = ProjectToPixel(renderer.gl_camera(), renderer.scene_viewport(), c.height, above);
    ASSERT_TRUE(px.has_value());
    // White ink (and its dark outline) within the glyph's box around that point, only with text on.
    int white = 0, white_without = 0, dark = 0;
    for (int dy = -8; dy <= 8; ++dy) {
      for (int dx = -6; dx <= 6; ++dx) {
        const int x = static_cast<int>(px->x()) + dx, y = static_cast<int>(px->y()) + dy;
        white += image.at(x, y).minCoeff() > 235;
        white_without += without.at(x, y).minCoeff() > 235;
        dark += image.at(x, y).maxCoeff() < 40;
      }
    }
    EXPECT_GT(white, 6) << "vehicle " << i + 1;
    EXPECT_GT(dark, 6) << "vehicle " << i + 1;
    EXPECT_EQ(white_without, 0) << "vehicle " << i + 1;
  }
}

// A pair in contact is ringed in red: points of the ring (half their distance plus 0.8 span
// around their midpoint, 0.12 m above) project onto red pixels, which the same frame without the
// contact does not have there.
TEST(TeamRendererTest, APairInContactIsRingedInRed) {
  TeamRendererConfig c = KnownConfig(480, 360);
  TeamRenderer renderer(c);
  TeamFrame f = FrameAt(c, 0.0);
  f.poses_W[2].p_W = f.poses_W[0].p_W + Eigen::Vector3d(0.05, 0.0, 0.0);  // vehicle 3 beside 1
  RgbImage without;
  renderer.Render(f, without);
  f.contacts = {{0.05, 0, 2}};
  TeamRenderer ringed(c);
  RgbImage image;
  ringed.Render(f, image);
  const Eigen::Vector3d centre = 0.5 * (f.poses_W[0].p_W + f.poses_W[2].p_W) + Eigen::Vector3d(0.0, 0.0, 0.12);
  const double radius_m = 0.025 + 0.8 * c.airframe.span_m();
  auto red = [](const Eigen::Vector3i& p) { return p.x() > 180 && p.y() < 90 && p.z() < 90; };
  for (int k = 0; k < 8; ++k) {
    const double angle = 2.0 * M_PI * (k + 0.5) / 8.0;
    const Eigen::Vector3d on_ring = centre + radius_m * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    const std::optional<Eigen::Vector2d> px = ProjectToPixel(ringed.gl_camera(), ringed.scene_viewport(), c.height, on_ring);
    ASSERT_TRUE(px.has_value());
    // Within 2 px of the projection: the ring is drawn as 48 chords, at most a few pixels wide.
    int red_with = 0, red_without = 0;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int x = static_cast<int>(px->x()) + dx, y = static_cast<int>(px->y()) + dy;
        red_with += red(image.at(x, y));
        red_without += red(without.at(x, y));
      }
    }
    EXPECT_GT(red_with, 0) << "no red at angle " << angle << ", pixel " << px->transpose();
    EXPECT_EQ(red_without, 0) << "red without a contact at angle " << angle;
  }
}

// A link that is down (network out of range) is drawn faded and grey: around the
// middle of edge 1 the frame with the link up shows the edge's error colour (saturated), the one
// with it down does not, and the rest of the picture is the same.
TEST(TeamRendererTest, ALinkThatIsDownIsDrawnFadedAndGrey) {
  const TeamRendererConfig c = KnownConfig(480, 360);
  TeamFrame f = FrameAt(c, 0.0);
  TeamRenderer up_renderer(c);
  RgbImage up;
  up_renderer.Render(f, up);
  f.links_down = {1, 0};
  TeamRenderer down_renderer(c);
  RgbImage down;
  down_renderer.Render(f, down);
  const Eigen::Vector3d middle = 0.5 * (f.poses_W[0].p_W + f.poses_W[2].p_W);
  const std::optional<Eigen::Vector2d> px =
      ProjectToPixel(up_renderer.gl_camera(), up_renderer.scene_viewport(), c.height, middle);
  ASSERT_TRUE(px.has_value());
  int saturated_up = 0, saturated_down = 0;
  for (int dy = -4; dy <= 4; ++dy) {
    for (int dx = -4; dx <= 4; ++dx) {
      const int x = static_cast<int>(px->x()) + dx, y = static_cast<int>(px->y()) + dy;
      saturated_up += HueSaturation(up.at(x, y).cast<double>() / 255.0).second > 0.35;
      saturated_down += HueSaturation(down.at(x, y).cast<double>() / 255.0).second > 0.35;
    }
  }
  EXPECT_GT(saturated_up, 0) << "the edge is not drawn in its colour at " << px->transpose();
  EXPECT_EQ(saturated_down, 0) << "the edge that is down is still coloured at " << px->transpose();
  EXPECT_NE(up.rgb, down.rgb);
}

// The pixels a frame with the air drawn has that the same frame without it lacks: changed by
// more than 60 in a channel and light (every channel above 150: the arrows are white and pale
// blue, the ground and the airframes' discs darker or saturated).
std::vector<Eigen::Vector2d> ArrowPixels(const RgbImage& with, const RgbImage& without) {
  std::vector<Eigen::Vector2d> out;
  for (int y = 0; y < with.height; ++y) {
    for (int x = 0; x < with.width; ++x) {
      const Eigen::Vector3i a = with.at(x, y), b = without.at(x, y);
      if ((a - b).cwiseAbs().maxCoeff() > 60 && a.minCoeff() > 150) out.emplace_back(x + 0.5, y + 0.5);
    }
  }
  return out;
}

double AngleBetweenDeg(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v))) * 180.0 / M_PI;
}

// The steady wind's arrow points along the wind: in the top view North is up and East right, so
// a wind of bearing a (from North towards East) is drawn along (sin a, -cos a) in pixels, from
// WindArrowTail(frame)'s projection, wind_arrow_m_per_mps |w| long (about 40 px). Checked at twelve
// bearings: the arrow's farthest pixel from the tail lies along that direction within 4 deg and
// at the projected length within 2 px, and the centroid of its pixels within 2 deg (the barbs
// pull it back along the shaft, not across it). Observed: at most 1.26 deg, 0.56 px and 0.41 deg
// (a pixel's width is 1.4 deg at 40 px).
TEST(TeamRendererTest, TheWindArrowPointsAlongTheWind) {
  TeamRendererConfig c = KnownConfig(480, 360);
  TeamRendererConfig calm = c;
  c.wind = true;
  c.wind_arrow_m_per_mps = 6.0;  // 0.2 m/s: 1.2 m, about 40 px here
  TeamRenderer without(calm);
  RgbImage still;
  without.Render(FrameAt(calm, 0.0), still);
  for (int k = 0; k < 12; ++k) {
    const double bearing = 2.0 * M_PI * k / 12.0 + 0.2;
    TeamFrame f = FrameAt(c, 0.0);
    f.steady_wind_ne_mps = 0.2 * Vector2d(std::cos(bearing), std::sin(bearing));
    f.wind_ne_mps = f.steady_wind_ne_mps.transpose().replicate(3, 1);  // no gusts
    TeamRenderer renderer(c);
    RgbImage image;
    renderer.Render(f, image);
    const std::vector<Eigen::Vector2d> pixels = ArrowPixels(image, still);
    ASSERT_GT(pixels.size(), 40u) << "no arrow at bearing " << bearing;
    const Eigen::Vector3d tail_W = renderer.WindArrowTail(f);
    ASSERT_EQ(renderer.WindArrowMPerMps(f), 6.0);  // the top view: the config's scale
    const Eigen::Vector3d head_W = tail_W + 6.0 * EnuFromNe(f.steady_wind_ne_mps, 0.0);
    const Eigen::Vector2d tail = *ProjectToPixel(renderer.gl_camera(), renderer.scene_viewport(), c.height, tail_W);
    const Eigen::Vector2d head = *ProjectToPixel(renderer.gl_camera(), renderer.scene_viewport(), c.height, head_W);
    const Eigen::Vector2d expected(std::sin(bearing), -std::cos(bearing));  // closed form of the top view
    EXPECT_LT(AngleBetweenDeg(head - tail, expected), 0.5) << "the projection itself, bearing " << bearing;
    Eigen::Vector2d farthest = tail, sum = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : pixels) {
      if ((p - tail).norm() > (farthest - tail).norm()) farthest = p;
      sum += p;
    }
    const Eigen::Vector2d centroid = sum / static_cast<double>(pixels.size());
    EXPECT_LT(AngleBetweenDeg(farthest - tail, expected), 4.0) << "bearing " << bearing;
    EXPECT_NEAR((farthest - tail).norm(), (head - tail).norm(), 2.0) << "bearing " << bearing;
    EXPECT_LT(AngleBetweenDeg(centroid - tail, expected), 2.0) << "bearing " << bearing;
  }
}

// Each vehicle's gust (its air velocity minus the steady wind) is a small arrow from the vehicle:
// vehicle 1 in a gust towards the East, 0.1 m/s at 10 m per m/s, the others in the steady wind.
// The pixels that gust adds lie East of vehicle 1 (their centroid in pixel direction (1, 0)
// within 2 deg), reach 1 m from it (its projection, about 45 px, within 2 px), and none are near
// the other two. Observed: 0.24 deg and 0.65 px.
TEST(TeamRendererTest, AVehiclesGustIsAnArrowFromItAlongTheGust) {
  TeamRendererConfig c = KnownConfig(480, 360);
  c.wind = true;
  c.wind_arrow_m_per_mps = 6.0;
  c.gust_arrow_m_per_mps = 10.0;
  TeamFrame f = FrameAt(c, 0.0);
  f.steady_wind_ne_mps = Vector2d(0.1, 0.0);
  f.wind_ne_mps = f.steady_wind_ne_mps.transpose().replicate(3, 1);
  TeamRenderer steady(c);
  RgbImage without;
  steady.Render(f, without);
  f.wind_ne_mps.row(0) += Eigen::RowVector2d(0.0, 0.1);
  TeamRenderer gusty(c);
  RgbImage image;
  gusty.Render(f, image);
  const std::vector<Eigen::Vector2d> pixels = ArrowPixels(image, without);
  ASSERT_GT(pixels.size(), 20u);
  auto at = [&](int i) {
    return *ProjectToPixel(gusty.gl_camera(), gusty.scene_viewport(), c.height,
                           gusty.GustArrowTail(f.poses_W[static_cast<size_t>(i)].p_W));
  };
  const Eigen::Vector2d head = *ProjectToPixel(gusty.gl_camera(), gusty.scene_viewport(), c.height,
                                               gusty.GustArrowTail(f.poses_W[0].p_W) + Eigen::Vector3d(1.0, 0.0, 0.0));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double reach = 0.0;
  for (const Eigen::Vector2d& p : pixels) {
    sum += p;
    reach = std::max(reach, (p - at(0)).norm());
    EXPECT_GT((p - at(1)).norm(), 20.0) << "a gust pixel at vehicle 2";
    EXPECT_GT((p - at(2)).norm(), 20.0) << "a gust pixel at vehicle 3";
  }
  const Eigen::Vector2d centroid = sum / static_cast<double>(pixels.size());
  EXPECT_LT(AngleBetweenDeg(centroid - at(0), Eigen::Vector2d(1.0, 0.0)), 2.0) << centroid.transpose();
  EXPECT_NEAR(reach, (head - at(0)).norm(), 2.0);
}

// Two vehicles at one spot: the later number is not printed over the earlier one. Vehicle 1
// flies to vehicle 3's spot (clear of the text box); the white ink there must be what vehicle 1's
// number leaves when vehicle 3 is elsewhere.
TEST(TeamRendererTest, NumbersThatWouldOverlapAreLeftOut) {
  TeamRendererConfig c = KnownConfig(480, 360);
  c.text = true;
  auto white_near_vehicle_1 = [&](const TeamFrame& f) {
    TeamRenderer renderer(c);
    RgbImage image;
    renderer.Render(f, image);
    const Eigen::Vector3d above = f.poses_W[0].p_W + Eigen::Vector3d(0.0, 0.0, 0.6 * c.airframe.span_m());
    const Eigen::Vector2d px = *ProjectToPixel(renderer.gl_camera(), renderer.scene_viewport(), c.height, above);
    int white = 0;
    for (int dy = -10; dy <= 10; ++dy) {
      for (int dx = -10; dx <= 10; ++dx) {
        white += image.at(static_cast<int>(px.x()) + dx, static_cast<int>(px.y()) + dy).minCoeff() > 235;
      }
    }
    return white;
  };
  TeamFrame alone = FrameAt(c, 0.0);
  std::swap(alone.poses_W[0], alone.poses_W[2]);
  TeamFrame together = alone;
  together.poses_W[2] = together.poses_W[0];
  const int one = white_near_vehicle_1(alone);
  EXPECT_GT(one, 6);
  EXPECT_EQ(white_near_vehicle_1(together), one);
}

TEST(TeamRendererTest, UnknownCameraIsAnErrorListingTheCameras) {
  TeamRendererConfig c = KnownConfig();
  c.camera = CameraChoice::Parse("nadir");
  try {
    TeamRenderer renderer(c);
    FAIL() << "no error for an unknown camera";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nadir'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("top, chase"), std::string::npos) << e.what();
  }
}

// The chase camera and a camera of the MuJoCo scene (the model's own "top") each draw every
// vehicle's colour where that camera's geometry (the GL camera it drew with) projects the
// vehicle's hull top; the chase view looks at the team's centroid from 28 deg above the horizon
// and is not the top view; and a chase view drawn after the model
// camera's is the same as the first (a camera leaves nothing behind in the renderer). No graph
// edges: seen from the model's camera, 9 m up, an airframe is a few pixels across and the
// edges' lines (2 px, whatever the distance) would cover its hull top.
TEST(TeamRendererTest, ChaseAndModelCamerasRender) {
  auto config = [] {
    TeamRendererConfig c = KnownConfig(320, 240);
    c.edges.clear();
    return c;
  };
  const TeamRendererConfig top = config();
  RgbImage top_image;
  TeamRenderer(top).Render(FrameAt(top, 0.0), top_image);
  std::vector<RgbImage> images;
  for (const char* name : {"chase", "top", "chase"}) {
    TeamRendererConfig c = config();
    c.camera = CameraChoice::Parse(name);
    if (std::string(name) == "top") c.camera.kind = CameraChoice::Kind::kModel;  // the model's own
    TeamRenderer renderer(c);
    RgbImage image;
    const TeamFrame f = FrameAt(c, 0.0);
    renderer.Render(f, image);
    const mjrRect vp = renderer.scene_viewport();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d hull_top =
          f.poses_W[static_cast<size_t>(i)].p_W + Eigen::Vector3d(0.0, 0.0, RestingHeightM(c.airframe));
      const std::optional<Eigen::Vector2d> px = ProjectToPixel(renderer.gl_camera(), vp, c.height, hull_top);
      ASSERT_TRUE(px.has_value()) << name << ": vehicle " << i + 1 << " behind the camera";
      ASSERT_TRUE(px->x() >= 0 && px->x() < c.width && px->y() >= 0 && px->y() < c.height)
          << name << ": vehicle " << i + 1 << " out of the picture at " << px->transpose();
      const Eigen::Vector3i pixel = image.at(static_cast<int>(px->x()), static_cast<int>(px->y()));
      EXPECT_EQ(ClosestPaletteColour(c.palette, 3, pixel), i)
          << name << ": vehicle " << i + 1 << " at pixel " << px->transpose() << " shows RGB " << pixel.transpose();
    }
    if (c.camera.kind == CameraChoice::Kind::kChase) {
      // ChaseCamera's default elevation of -28 deg: the view looks down at the team at that
      // angle (the GL camera's forward vector, single precision), not straight down as the top
      // view does, and its centre is the team's centroid.
      const mjvGLCamera& gl = renderer.gl_camera();
      EXPECT_NEAR(std::asin(gl.forward[2]) * 180.0 / M_PI, -28.0, 1e-3) << name;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const VehiclePose& p : f.poses_W) centroid += p.p_W / 3.0;
      const std::optional<Eigen::Vector2d> mid = ProjectToPixel(gl, vp, c.height, centroid);
      ASSERT_TRUE(mid.has_value());
      EXPECT_NEAR(mid->x(), 0.5 * vp.width, 1e-2) << name;
      EXPECT_NEAR(mid->y(), 0.5 * vp.height, 1e-2) << name;
    }
    images.push_back(std::move(image));
  }
  EXPECT_NE(images[0].rgb, top_image.rgb) << "the chase view is the top view";
  EXPECT_NE(images[1].rgb, images[0].rgb) << "the model's camera draws the chase view";
  EXPECT_EQ(images[2].rgb, images[0].rgb) << "the chase view changed after another camera's";
}

TEST(TeamRendererTest, ResolutionBeyondTheScenesBufferIsARenderError) {
  TeamRendererConfig c = KnownConfig(2560, 1440);
  EXPECT_THROW(TeamRenderer renderer(c), RenderError);
}

}  // namespace
}  // namespace formsim
