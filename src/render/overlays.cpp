#include "formsim/render/overlays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

namespace formsim {

mjvGeom* AppendGeom(mjvScene& scene, int type, const Eigen::Vector3d& size, const Eigen::Vector3d& pos,
                    const Eigen::Vector4f& rgba) {
  if (scene.ngeom >= scene.maxgeom) return nullptr;
  mjvGeom* g = scene.geoms + scene.ngeom++;
  const mjtNum s[3] = {size.x(), size.y(), size.z()};
  const mjtNum p[3] = {pos.x(), pos.y(), pos.z()};
  const float c[4] = {rgba[0], rgba[1], rgba[2], rgba[3]};
  mjv_initGeom(g, type, s, p, nullptr, c);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->emission = 0.3f;
  g->specular = 0.1f;
  return g;
}

mjvGeom* AppendConnector(mjvScene& scene, int type, double radius, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector4f& rgba) {
  if ((b - a).norm() < 1e-9) return nullptr;
  mjvGeom* g = AppendGeom(scene, type, Eigen::Vector3d::Constant(radius), a, rgba);
  if (g != nullptr) mjv_makeConnector(g, type, radius, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  return g;
}

void SetFigureTicks(mjvFigure& f, int axis, const AxisTicks& ticks) {
  f.range[axis][0] = static_cast<float>(ticks.first);
  f.range[axis][1] = static_cast<float>(ticks.last());
  f.gridsize[axis] = ticks.count;
  char* format = axis == 0 ? f.xformat : f.yformat;
  std::snprintf(format, sizeof(f.xformat), "%%.%df", ticks.decimals);
  if (axis == 1) {
    std::string widest = "-0.000";
    for (int i = 0; i < ticks.count; ++i) {
      if (ticks.Label(i).size() > widest.size()) widest = ticks.Label(i);
    }
    std::snprintf(f.minwidth, sizeof(f.minwidth), "%s", widest.c_str());
  }
}

Eigen::Vector3f ErrorColour(double error_m, double red_at_m) {
  const float u = static_cast<float>(std::clamp(error_m / red_at_m, 0.0, 1.0));
  const Eigen::Vector3f green(0.15f, 0.8f, 0.25f), yellow(0.95f, 0.85f, 0.1f), red(0.9f, 0.12f, 0.1f);
  return u < 0.5f ? (green + 2.0f * u * (yellow - green)).eval()
                  : (yellow + (2.0f * u - 1.0f) * (red - yellow)).eval();
}

Trail::Trail(double window_s, int max_points)
    : window_s_(window_s), min_spacing_s_(window_s / std::max(2, max_points)) {}

void Trail::Add(double t_s, const Eigen::Vector3d& p_W) {
  // The newest point always follows the vehicle; it becomes a kept point once it is
  // min_spacing_s_ past the one before it.
  const size_t n = points_.size();
  if (n >= 2 && t_s - points_[n - 2].t_s < min_spacing_s_) {
    points_.back() = {t_s, p_W};
  } else {
    points_.push_back({t_s, p_W});
  }
  while (!points_.empty() && t_s - points_.front().t_s > window_s_) points_.pop_front();
}

namespace {

// Distance of p from the segment a-b.
double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

}  // namespace

std::vector<size_t> Trail::Simplified(double tolerance_m) const {
  // Greedy: from each kept point, reach as far as the tolerance and the span allow.
  std::vector<size_t> keep;
  if (points_.empty()) return keep;
  const double max_span_s = 0.15 * window_s_;
  size_t i = 0;
  keep.push_back(0);
  while (i + 1 < points_.size()) {
    size_t j = i + 1;
    while (j + 1 < points_.size() && tolerance_m > 0.0 &&
           points_[j + 1].t_s - points_[i].t_s <= max_span_s) {
      bool straight = true;
      for (size_t k = i + 1; k <= j && straight; ++k) {
        straight = DistanceToSegment(points_[k].p_W, points_[i].p_W, points_[j + 1].p_W) <= tolerance_m;
      }
      if (!straight) break;
      ++j;
    }
    keep.push_back(j);
    i = j;
  }
  return keep;
}

std::vector<Eigen::Vector3d> Trail::DrawnPoints(double tolerance_m) const {
  std::vector<Eigen::Vector3d> out;
  for (size_t k : Simplified(tolerance_m)) out.push_back(points_[k].p_W);
  return out;
}

void Trail::Draw(mjvScene& scene, const Eigen::Vector3f& rgb, double width_px, double now_s,
                 double tolerance_m) const {
  const std::vector<size_t> keep = Simplified(tolerance_m);
  for (size_t k = 1; k < keep.size(); ++k) {
    const Point& a = points_[keep[k - 1]];
    const Point& b = points_[keep[k]];
    const double age = now_s - b.t_s;
    const float alpha = static_cast<float>(std::clamp(1.0 - age / window_s_, 0.0, 1.0));
    if (alpha <= 0.02f) continue;
    AppendConnector(scene, mjGEOM_LINE, width_px, a.p_W, b.p_W,
                    Eigen::Vector4f(rgb[0], rgb[1], rgb[2], 0.9f * alpha));
  }
}

int PlotSeries::AddLine(const std::string& name, const Eigen::Vector3f& rgb) {
  if (lines_.size() >= static_cast<size_t>(mjMAXLINE)) return -1;
  lines_.push_back({name, rgb, {}});
  return static_cast<int>(lines_.size()) - 1;
}

void PlotSeries::Add(int line, double x, double y) {
  if (line < 0 || !std::isfinite(y)) return;
  std::vector<float>& xy = lines_[static_cast<size_t>(line)].xy;
  if (xy.size() >= 2 * static_cast<size_t>(mjMAXLINEPNT)) {
    // Thin to half: keep points 0, 2, 4, ...
    size_t w = 0;
    for (size_t r = 0; r < xy.size(); r += 4, w += 2) {
      xy[w] = xy[r];
      xy[w + 1] = xy[r + 1];
    }
    xy.resize(w);
  }
  xy.push_back(static_cast<float>(x));
  xy.push_back(static_cast<float>(y));
}

void PlotSeries::SetConstant(int line, double x0, double x1, double y) {
  if (line < 0) return;
  lines_[static_cast<size_t>(line)].xy = {static_cast<float>(x0), static_cast<float>(y),
                                          static_cast<float>(x1), static_cast<float>(y)};
}

void PlotSeries::Fill(mjvFigure& f) const {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (size_t i = 0; i < lines_.size(); ++i) {
    const Line& l = lines_[i];
    const int n = static_cast<int>(l.xy.size() / 2);
    f.linepnt[i] = n;
    std::memcpy(f.linedata[i], l.xy.data(), l.xy.size() * sizeof(float));
    for (int c = 0; c < 3; ++c) f.linergb[i][c] = l.rgb[c];
    std::snprintf(f.linename[i], sizeof(f.linename[i]), "%s", l.name.c_str());
    for (int k = 0; k < n; ++k) {
      lo = std::min(lo, l.xy[2 * k + 1]);
      hi = std::max(hi, l.xy[2 * k + 1]);
    }
  }
  for (size_t i = lines_.size(); i < static_cast<size_t>(mjMAXLINE); ++i) f.linepnt[i] = 0;
  if (lo <= hi) {
    if (hi - lo < min_span_) {
      const float mid = 0.5f * (lo + hi);
      lo = mid - 0.5f * min_span_;
      hi = mid + 0.5f * min_span_;
    }
    const float pad = std::max(0.08f * (hi - lo), 1e-3f);
    lo = std::max(lo - pad, floor_);
    hi = hi + pad;
  } else {  // no data yet: mjv_defaultFigure's range, if it has one
    lo = f.range[1][0] < f.range[1][1] ? f.range[1][0] : 0.0f;
    hi = f.range[1][0] < f.range[1][1] ? f.range[1][1] : 1.0f;
  }
  SetFigureTicks(f, 1, NiceTicks(lo, hi, max_ticks_));
}

}  // namespace formsim
