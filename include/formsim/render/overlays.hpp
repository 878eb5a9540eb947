#pragma once
/// @file
/// What is drawn on top of the airframes: fading trails, graph edges coloured by their error, the
/// desired formation as a ghost, and the series behind the live plots. Geoms are appended to an
/// mjvScene after mjv_updateScene (mjv_initGeom / mjv_makeConnector).

#include <deque>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "formsim/core/axis_ticks.hpp"

namespace formsim {

/// Appends a geom to @p scene; returns it, or nullptr when the scene is full (then nothing more
/// is drawn: a frame with fewer overlays beats a failed run).
mjvGeom* AppendGeom(mjvScene& scene, int type, const Eigen::Vector3d& size,
                    const Eigen::Vector3d& pos, const Eigen::Vector4f& rgba);
/// A capsule (or other connector type) of @p radius from @p a to @p b.
mjvGeom* AppendConnector(mjvScene& scene, int type, double radius, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector4f& rgba);

/// Sets axis @p axis (0: x, 1: y) of @p figure to @p ticks: the range from the first tick to the
/// last, a grid line at each tick, labels with the ticks' decimals. mjr_figure (flg_extend 0)
/// draws gridsize[axis] grid lines evenly from range[axis][0] to range[axis][1] and labels each
/// with its value, so the lines and labels drawn are the ticks. For the y axis, minwidth (the
/// room mjr_figure keeps for a label) grows to the longest label.
void SetFigureTicks(mjvFigure& figure, int axis, const AxisTicks& ticks);

/// Green (no error) through yellow to red (error >= @p red_at_m).
Eigen::Vector3f ErrorColour(double error_m, double red_at_m);

/// One vehicle's recent path, sampled at frame times, forgetting points older than a window.
class Trail {
 public:
  /// @param window_s how long a point stays; @param max_points the most kept (older thinned).
  Trail(double window_s, int max_points);
  void Add(double t_s, const Eigen::Vector3d& p_W);
  /// Lines (mjGEOM_LINE, @p width_px wide: far cheaper than capsules on a software rasteriser)
  /// along the points, opacity falling linearly from 1 (newest) to 0 at the window's end.
  /// Each line is a draw call, so runs of points that stay within @p tolerance_m of the line
  /// joining their ends are drawn as one line, as long as it spans at most 15% of the window
  /// (so the fade keeps its steps small). tolerance_m = 0 draws every segment.
  void Draw(mjvScene& scene, const Eigen::Vector3f& rgb, double width_px, double now_s,
            double tolerance_m = 0.0) const;
  /// The points Draw() would join with lines (the simplified path, oldest first).
  std::vector<Eigen::Vector3d> DrawnPoints(double tolerance_m) const;
  size_t size() const { return points_.size(); }

 private:
  struct Point {
    double t_s;
    Eigen::Vector3d p_W;
  };
  /// Indices of the points joined by lines (first and last always).
  std::vector<size_t> Simplified(double tolerance_m) const;
  double window_s_;
  double min_spacing_s_;
  std::deque<Point> points_;
};

/// Lines of one live plot (an mjvFigure): named, coloured series of (t, value) pairs. When a
/// series would exceed mjMAXLINEPNT points every other point is dropped, so a plot of any length
/// fits.
class PlotSeries {
 public:
  struct Line {
    std::string name;
    Eigen::Vector3f rgb;
    std::vector<float> xy;  ///< x0, y0, x1, y1, ...
  };
  /// Adds a line; returns its index. At most mjMAXLINE lines.
  int AddLine(const std::string& name, const Eigen::Vector3f& rgb);
  void Add(int line, double x, double y);
  /// A constant line from x0 to x1 (a target, say).
  void SetConstant(int line, double x0, double x1, double y);
  /// Copies the lines into @p figure (linepnt, linedata, linergb, linename) and sets its y axis
  /// to the nice ticks (at most max_ticks()) that enclose the data's range with 8% margin.
  void Fill(mjvFigure& figure) const;
  int line_count() const { return static_cast<int>(lines_.size()); }
  const std::vector<Line>& lines() const { return lines_; }
  /// The y range never goes below @p y (e.g. 0 for distances).
  void set_floor(double y) { floor_ = static_cast<float>(y); }
  /// The y range spans at least @p span (so that a flat start does not magnify noise).
  void set_min_span(double span) { min_span_ = static_cast<float>(span); }
  /// The most ticks on the y axis (>= 3).
  void set_max_ticks(int ticks) { max_ticks_ = ticks < 3 ? 3 : ticks; }
  int max_ticks() const { return max_ticks_; }

 private:
  std::vector<Line> lines_;
  float floor_ = -std::numeric_limits<float>::infinity();
  float min_span_ = 0.0f;
  int max_ticks_ = 6;
};

}  // namespace formsim
