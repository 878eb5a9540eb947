// Tests of `formsim plot` and the comparison figures: the matplotlib scripts run on small
// synthetic run folders written here from the writers' contract, and on broken ones. The
// figures are read back (libpng) and checked for what they show: their size, the vehicles'
// colours of models/palette.json, and which figures change when which data changes.

#include "formsim/app/plot.hpp"

#include "cli/subprocess.hpp"
#include "formsim/io/palette_loader.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace formsim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kFigureWidthPx = 1500;
constexpr std::uint32_t kFigureHeightPx = 900;

const std::set<std::string> kRunFigures = {"trajectories.png", "bias_estimates.png",
                                           "bias_rate.png",    "side_lengths.png",
                                           "lyapunov.png",     "separation.png"};
const std::set<std::string> kCompareFigures = {
    "compare_trajectories.png", "compare_bias_estimates.png", "compare_side_lengths.png"};

/// A fresh folder under the test temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::path(::testing::TempDir()) / "plot_test_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// What the synthetic run looks like.
struct FakeRunSpec {
  int vehicles = 3;
  int rows = 50;
  double log_dt_s = 0.5;
  std::string plant = "kinematic";
  /// The report's model (one scalar bias for both axes) when true, else different N and E biases.
  bool shared_bias = true;
};

std::string Num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string Join(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
  return line;
}

/// A run folder's two files, as the writers would produce them; lines[0] is the CSV header.
struct FakeRun {
  std::vector<std::string> lines;
  std::string summary_json;
};

/// Vehicles on a circle of radius 1 m converge exponentially onto a circle of radius 3 m along
/// a path graph 1-2-...-N; the bias estimates rise to the true biases; the bias rate is unknown
/// (empty) for the first two rows; vehicle i engages at 10 + i s.
FakeRun MakeFakeRun(const FakeRunSpec& spec) {
  const int n = spec.vehicles;
  const bool all_pairs = n <= 10;
  std::vector<std::pair<int, int>> edges;  // 1-based, tail-head
  for (int i = 1; i < n; ++i) edges.emplace_back(i + 1, i);
  std::vector<std::pair<int, int>> pairs;  // smaller id first
  if (all_pairs) {
    for (int i = 1; i <= n; ++i) {
      for (int j = i + 1; j <= n; ++j) pairs.emplace_back(i, j);
    }
  } else {
    for (const auto& [tail, head] : edges) {
      pairs.emplace_back(std::min(tail, head), std::max(tail, head));
    }
  }
  auto angle = [n](int i) { return 2.0 * kPi * (i - 1) / n; };
  auto start = [&](int i, int axis) { return axis == 0 ? std::cos(angle(i)) : std::sin(angle(i)); };
  auto target = [&](int i, int axis) { return 3.0 * start(i, axis); };
  auto bias = [&](int i, int axis) {
    return spec.shared_bias ? 0.1 : (axis == 0 ? 0.1 : -0.05 * i);
  };
  const double shrink_per_s = spec.plant == "dynamic" ? 0.15 : 0.2;
  auto pos = [&](int i, int axis, double t) {
    const double te = 10.0 + i;
    const double s = t < te ? 1.0 : std::exp(-shrink_per_s * (t - te));
    return target(i, axis) + (start(i, axis) - target(i, axis)) * s + 0.01 * t;
  };
  auto engage_time = [](int i) { return 10.0 + i; };

  FakeRun run;
  std::vector<std::string> header = {"t_s"};
  for (int i = 1; i <= n; ++i) {
    for (const char* c : {"p_north_", "p_east_", "bhat_north_", "bhat_east_", "u_north_",
                          "u_east_", "engaged_"}) {
      header.push_back(c + std::to_string(i));
    }
  }
  header.push_back("V");
  for (const auto& [a, b] : pairs) {
    header.push_back("d_" + std::to_string(a) + "_" + std::to_string(b));
  }
  for (int i = 1; i <= n; ++i) {
    for (const char* c : {"vref_north_", "vref_east_", "bias_rate_", "b_north_", "b_east_"}) {
      header.push_back(c + std::to_string(i));
    }
  }
  if (all_pairs) {
    for (size_t j = 1; j <= edges.size(); ++j) header.push_back("enorm_" + std::to_string(j));
  }
  if (spec.plant != "kinematic") {
    for (int i = 1; i <= n; ++i) {
      header.push_back("v_north_" + std::to_string(i));
      header.push_back("v_east_" + std::to_string(i));
    }
  }
  if (spec.plant == "dynamic") {
    for (int i = 1; i <= n; ++i) {
      for (const char* c : {"alt_", "roll_deg_", "pitch_deg_"}) {
        header.push_back(c + std::to_string(i));
      }
    }
  }
  run.lines.push_back(Join(header));

  for (int r = 0; r < spec.rows; ++r) {
    const double t = r * spec.log_dt_s;
    std::vector<std::string> row = {Num(t)};
    for (int i = 1; i <= n; ++i) {
      for (int axis = 0; axis < 2; ++axis) row.push_back(Num(pos(i, axis, t)));
      for (int axis = 0; axis < 2; ++axis) {
        row.push_back(Num(bias(i, axis) * (1.0 - std::exp(-t / (3.0 + i)))));
      }
      row.push_back("0.01");
      row.push_back("-0.02");
      row.push_back(t >= engage_time(i) ? "1" : "0");
    }
    std::vector<double> enorm;
    for (const auto& [tail, head] : edges) {
      double sq = 0.0;
      for (int axis = 0; axis < 2; ++axis) {
        const double e = (pos(head, axis, t) - pos(tail, axis, t)) -
                         (target(head, axis) - target(tail, axis));
        sq += e * e;
      }
      enorm.push_back(std::sqrt(sq));
    }
    double v = 0.0;
    for (double e : enorm) v += 0.5 * e * e;
    row.push_back(Num(v));
    for (const auto& [a, b] : pairs) {
      row.push_back(Num(std::hypot(pos(a, 0, t) - pos(b, 0, t), pos(a, 1, t) - pos(b, 1, t))));
    }
    for (int i = 1; i <= n; ++i) {
      row.push_back("0.11");
      row.push_back("0.08");
      row.push_back(r < 2 ? "" : Num(0.05 * std::exp(-t / (3.0 + i)) / (3.0 + i)));
      row.push_back(Num(bias(i, 0)));
      row.push_back(Num(bias(i, 1)));
    }
    if (all_pairs) {
      for (double e : enorm) row.push_back(Num(e));
    }
    if (spec.plant != "kinematic") {
      for (int i = 1; i <= n; ++i) {
        row.push_back("0.1");
        row.push_back("0.1");
      }
    }
    if (spec.plant == "dynamic") {
      for (int i = 1; i <= n; ++i) {
        row.push_back("4");
        row.push_back("0.5");
        row.push_back("-0.5");
      }
    }
    run.lines.push_back(Join(row));
  }

  const double t_end = (spec.rows - 1) * spec.log_dt_s;
  std::ostringstream s;
  s << "{\n  \"status\": \"completed\",\n  \"plant\": \"" << spec.plant << "\",\n"
    << "  \"scenario\": \"synthetic\",\n  \"sim_time_s\": " << t_end << ",\n"
    << "  \"wall_time_s\": 0.1,\n  \"dt_s\": 0.01,\n  \"duration_s\": " << t_end << ",\n"
    << "  \"vehicles\": [";
  for (int i = 1; i <= n; ++i) {
    s << (i > 1 ? "," : "") << "\n    {\"id\": " << i << ", \"engage_time_s\": " << engage_time(i)
      << ", \"bias_true_ne_mps\": [" << bias(i, 0) << ", " << bias(i, 1) << "]"
      << ", \"bias_estimate_final_ne_mps\": [0.1, 0.1]"
      << ", \"final_position_ne_m\": [" << Num(pos(i, 0, t_end)) << ", " << Num(pos(i, 1, t_end))
      << "], \"fusions_rejected\": 0}";
  }
  s << "\n  ],\n";
  std::string distances;
  std::string targets;
  for (const auto& [a, b] : pairs) {
    const std::string key = "\"" + std::to_string(a) + "-" + std::to_string(b) + "\": ";
    distances += (distances.empty() ? "" : ", ") + key + "1.0";
    targets += (targets.empty() ? "" : ", ") + key +
               Num(std::hypot(target(a, 0) - target(b, 0), target(a, 1) - target(b, 1)));
  }
  s << "  \"pair_distances_final_m\": {" << distances << "},\n"
    << "  \"target_distances_m\": {" << targets << "},\n"
    << "  \"edge_errors_final_m\": [],\n"
    << "  \"min_separation_m\": 0.8, \"min_separation_time_s\": 3.0,\n"
    << "  \"min_separation_pair\": \"1-2\",\n"
    << "  \"graph\": {\"edges\": [";
  for (size_t k = 0; k < edges.size(); ++k) {
    s << (k ? ", " : "") << "[" << edges[k].first << ", " << edges[k].second << "]";
  }
  s << "], \"algebraic_connectivity\": 0.5},\n"
    << "  \"controller_gain_per_s\": 0.1, \"predicted_decay_rate_per_s\": 0.05,\n"
    << "  \"engagement\": {\"min_time_s\": 10.0, \"bias_rate_threshold_mps2\": 0.0001},\n"
    << "  \"airframe_span_m\": " << (spec.plant == "dynamic" ? "0.62" : "null") << "\n}\n";
  run.summary_json = s.str();
  return run;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  ASSERT_TRUE(f.good()) << path;
}

void WriteRun(const fs::path& dir, const FakeRun& run) {
  fs::create_directories(dir);
  std::string csv;
  for (const std::string& line : run.lines) csv += line + "\n";
  WriteText(dir / "timeseries.csv", csv);
  WriteText(dir / "summary.json", run.summary_json);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// Checks the PNG signature and the IHDR chunk's size; returns "" or what is wrong.
std::string PngProblem(const fs::path& path, std::uint32_t width, std::uint32_t height) {
  std::ifstream f(path, std::ios::binary);
  const std::string head((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (head.size() < 33) return "only " + std::to_string(head.size()) + " bytes";
  if (head.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return "no PNG signature";
  if (head.compare(12, 4, "IHDR") != 0) return "first chunk is not IHDR";
  auto be32 = [&head](size_t at) {
    std::uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(head[at + k]);
    return v;
  };
  if (be32(16) != width || be32(20) != height) {
    return "size " + std::to_string(be32(16)) + "x" + std::to_string(be32(20)) + ", expected " +
           std::to_string(width) + "x" + std::to_string(height);
  }
  return "";
}

std::set<std::string> FileNames(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

/// A PNG's pixels as 8-bit RGB, rows top-down (empty if it cannot be read: see @p problem).
struct Pixels {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;
  std::string problem;
};

Pixels ReadPng(const fs::path& path) {
  Pixels out;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    out.problem = image.message;
    return out;
  }
  image.format = PNG_FORMAT_RGB;  // the figures are opaque (a white face)
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) == 0) {
    out.problem = image.message;
    out.rgb.clear();
    return out;
  }
  out.width = image.width;
  out.height = image.height;
  return out;
}

/// Pixels within @p tolerance (per channel, 0..255) of @p colour (components in [0, 1]).
long CountColour(const Pixels& p, const Eigen::Vector3d& colour, int tolerance = 4) {
  const Eigen::Vector3i c = (255.0 * colour).array().round().cast<int>();
  long count = 0;
  for (size_t k = 0; k + 2 < p.rgb.size(); k += 3) {
    count += std::abs(p.rgb[k] - c.x()) <= tolerance && std::abs(p.rgb[k + 1] - c.y()) <= tolerance &&
             std::abs(p.rgb[k + 2] - c.z()) <= tolerance;
  }
  return count;
}

/// Share of pixels that are not white: the axes, the text and the data.
double InkShare(const Pixels& p) {
  long ink = 0;
  for (size_t k = 0; k + 2 < p.rgb.size(); k += 3) {
    ink += std::min({p.rgb[k], p.rgb[k + 1], p.rgb[k + 2]}) < 250;
  }
  return p.rgb.empty() ? 0.0 : static_cast<double>(ink) / static_cast<double>(p.rgb.size() / 3);
}

const Palette& VehiclePalette() {
  static const Palette palette = LoadPalette(std::string(FORMSIM_SOURCE_DIR) + "/models");
  return palette;
}

/// Every figure exists, is a PNG of the documented size whose pixels read back, carries ink
/// beyond an empty frame, and nothing else was left behind. An empty figure of the house style
/// (axes, grid and title, no data) has about 1% of its pixels inked; every real figure here
/// has 3% or more.
void ExpectFigures(const fs::path& dir, const std::set<std::string>& figures,
                   const std::set<std::string>& inputs) {
  std::set<std::string> expected = figures;
  expected.insert(inputs.begin(), inputs.end());
  EXPECT_EQ(FileNames(dir), expected) << "in " << dir;
  for (const std::string& name : figures) {
    EXPECT_EQ(PngProblem(dir / name, kFigureWidthPx, kFigureHeightPx), "") << name;
    const Pixels p = ReadPng(dir / name);
    EXPECT_EQ(p.problem, "") << name;
    EXPECT_EQ(p.width, kFigureWidthPx) << name;
    EXPECT_EQ(p.height, kFigureHeightPx) << name;
    EXPECT_GT(InkShare(p), 0.02) << name << ": (nearly) blank";
  }
}

/// Figure @p name draws curves in the palette's colours @p first .. @p first + @p count - 1:
/// each shows on at least @p min_pixels pixels. A legend entry alone has 123 pixels of its
/// colour, so the bounds below (500, against 930 to 6700 observed per colour on the runs here;
/// 300 for the 12-vehicle team's shorter curves, 566 and more observed) need the curve itself.
void ExpectColours(const fs::path& path, int first, int count, long min_pixels) {
  const Pixels p = ReadPng(path);
  ASSERT_EQ(p.problem, "") << path;
  for (int k = first; k < first + count; ++k) {
    const Eigen::Vector3d& c = VehiclePalette()[static_cast<size_t>(k) % VehiclePalette().size()];
    EXPECT_GE(CountColour(p, c), min_pixels)
        << path.filename() << ": palette colour " << k << " (" << (255.0 * c).transpose() << ")";
  }
}

/// Figure @p name shows nothing of the palette's colours @p first .. @p first + @p count - 1.
void ExpectNoColours(const fs::path& path, int first, int count) {
  const Pixels p = ReadPng(path);
  ASSERT_EQ(p.problem, "") << path;
  for (int k = first; k < first + count; ++k) {
    EXPECT_EQ(CountColour(p, VehiclePalette()[static_cast<size_t>(k)]), 0) << path.filename() << ": colour " << k;
  }
}

std::string FileBytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Runs PlotRun, which must throw; returns the message.
std::string PlotRunError(const fs::path& dir) {
  try {
    PlotRun(dir.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "PlotRun(" << dir << ") did not throw";
  return "";
}

void ExpectNoFigureLeft(const fs::path& dir) {
  EXPECT_EQ(FileNames(dir), (std::set<std::string>{"summary.json", "timeseries.csv"})) << dir;
}

std::string WithoutNewline(std::string message) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  return message;
}

class PlotRunTest : public ::testing::Test {
 protected:
  TempDir temp_;
  fs::path dir_ = temp_.path() / "run";
  std::string csv_ = (dir_ / "timeseries.csv").string();
};

TEST_F(PlotRunTest, WritesEveryFigureAtTheDocumentedSize) {
  WriteRun(dir_, MakeFakeRun({}));
  const std::vector<std::string> written = PlotRun(dir_.string());
  std::set<std::string> names;
  for (const std::string& path : written) names.insert(fs::path(path).filename().string());
  EXPECT_EQ(names, kRunFigures);
  EXPECT_EQ(written.size(), kRunFigures.size());
  ExpectFigures(dir_, kRunFigures, {"summary.json", "timeseries.csv"});
  // Three vehicles, three pairs and two edges (path graph), in the palette's first colours.
  ExpectColours(dir_ / "trajectories.png", 0, 3, 500);
  ExpectColours(dir_ / "bias_estimates.png", 0, 3, 500);
  ExpectColours(dir_ / "bias_rate.png", 0, 3, 500);
  ExpectColours(dir_ / "side_lengths.png", 0, 3, 500);
  ExpectColours(dir_ / "lyapunov.png", 0, 2, 500);
  ExpectNoColours(dir_ / "lyapunov.png", 2, 1);  // no third edge
  ExpectNoColours(dir_ / "separation.png", 0, 3);  // one black curve: the minimum over pairs
}

// A figure is drawn from its data only: the same folder plotted twice gives the same bytes, and
// moving vehicle 2 (its p_north_2 column, 0.5 m North in every row) changes the two figures
// drawn from positions (trajectories, separation) and none of the others, which read other
// columns (bias estimates and rates, d_i_j, enorm_j).
TEST_F(PlotRunTest, AFigureChangesWithItsDataAndOnlyWithIt) {
  const FakeRun run = MakeFakeRun({});
  WriteRun(dir_, run);
  PlotRun(dir_.string());
  const fs::path same = temp_.path() / "same";
  WriteRun(same, run);
  PlotRun(same.string());
  FakeRun moved = run;
  const std::vector<std::string> header = Split(moved.lines[0]);
  const size_t column = static_cast<size_t>(std::find(header.begin(), header.end(), "p_north_2") - header.begin());
  ASSERT_LT(column, header.size());
  for (size_t r = 1; r < moved.lines.size(); ++r) {
    std::vector<std::string> cells = Split(moved.lines[r]);
    cells[column] = Num(std::stod(cells[column]) + 0.5);
    moved.lines[r] = Join(cells);
  }
  const fs::path other = temp_.path() / "moved";
  WriteRun(other, moved);
  PlotRun(other.string());
  const std::set<std::string> from_positions = {"trajectories.png", "separation.png"};
  for (const std::string& name : kRunFigures) {
    const std::string bytes = FileBytes(dir_ / name);
    EXPECT_EQ(FileBytes(same / name), bytes) << name << ": the same data drawn differently";
    if (from_positions.count(name) != 0) {
      EXPECT_NE(FileBytes(other / name), bytes) << name << ": vehicle 2 moved, the figure did not";
    } else {
      EXPECT_EQ(FileBytes(other / name), bytes) << name << ": changed, but its data did not";
    }
  }
  // What moved in trajectories.png is vehicle 2's curve (palette colour 1): its pixels are not
  // where they were. Vehicles 1 and 3 kept theirs (counts within the few pixels that vehicle
  // 2's curve now covers or uncovers where the curves cross).
  const Pixels before = ReadPng(dir_ / "trajectories.png");
  const Pixels after = ReadPng(other / "trajectories.png");
  long v2_moved = 0;
  const Eigen::Vector3i v2 = (255.0 * VehiclePalette()[1]).array().round().cast<int>();
  for (size_t k = 0; k + 2 < before.rgb.size(); k += 3) {
    const bool was = std::abs(before.rgb[k] - v2.x()) <= 4 && std::abs(before.rgb[k + 1] - v2.y()) <= 4 &&
                     std::abs(before.rgb[k + 2] - v2.z()) <= 4;
    const bool is = std::abs(after.rgb[k] - v2.x()) <= 4 && std::abs(after.rgb[k + 1] - v2.y()) <= 4 &&
                    std::abs(after.rgb[k + 2] - v2.z()) <= 4;
    v2_moved += was != is;
  }
  EXPECT_GT(v2_moved, 500) << "vehicle 2's curve stayed in place";
}

TEST_F(PlotRunTest, DynamicRunWithPerAxisBiasesAndExtraColumns) {
  FakeRunSpec spec;
  spec.plant = "dynamic";
  spec.shared_bias = false;
  WriteRun(dir_, MakeFakeRun(spec));
  PlotRun(dir_.string());
  ExpectFigures(dir_, kRunFigures, {"summary.json", "timeseries.csv"});
  ExpectColours(dir_ / "bias_estimates.png", 0, 3, 500);  // North and East panels
  ExpectColours(dir_ / "trajectories.png", 0, 3, 500);
}

TEST_F(PlotRunTest, LargeTeamPlotsFromTheEdgeDistances) {
  FakeRunSpec spec;
  spec.vehicles = 12;  // beyond 10: d_i_j for graph edges only, no enorm_j
  spec.rows = 30;
  const FakeRun run = MakeFakeRun(spec);
  ASSERT_EQ(run.lines[0].find("enorm_"), std::string::npos);
  ASSERT_EQ(run.lines[0].find("d_1_3"), std::string::npos);
  WriteRun(dir_, run);
  PlotRun(dir_.string());
  ExpectFigures(dir_, kRunFigures, {"summary.json", "timeseries.csv"});
  // Twelve vehicles: the palette's first ten colours (its last two, grey and black, are also
  // the figures' inks; the shortest curve showed 566 pixels). The side lengths are not checked
  // by colour: the synthetic team is a symmetric ring, so the 11 edges' curves lie on one another.
  ExpectColours(dir_ / "trajectories.png", 0, 10, 300);
}

TEST_F(PlotRunTest, RowWithTooFewCellsNamesFileAndLine) {
  FakeRun run = MakeFakeRun({});
  const size_t cells = Split(run.lines[0]).size();
  run.lines[20] = run.lines[20].substr(0, run.lines[20].size() / 3);  // line 21 of the file
  const size_t left = Split(run.lines[20]).size();
  WriteRun(dir_, run);
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + csv_ + ":21: expected " + std::to_string(cells) + " cells, got " +
                std::to_string(left));
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, FileCutInTheMiddleOfTheLastRowNamesFileAndLine) {
  FakeRun run = MakeFakeRun({});
  std::string csv;
  for (const std::string& line : run.lines) csv += line + "\n";
  csv.resize(csv.size() - run.lines.back().size() / 2 - 1);  // the writer died mid-row
  WriteRun(dir_, run);
  WriteText(dir_ / "timeseries.csv", csv);
  const std::string message = WithoutNewline(PlotRunError(dir_));
  EXPECT_EQ(message.rfind("formsim plot: " + csv_ + ":" + std::to_string(run.lines.size()) + ": ",
                          0),
            0u)
      << message;
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, NonNumericCellNamesFileLineAndColumn) {
  FakeRun run = MakeFakeRun({});
  std::vector<std::string> header = Split(run.lines[0]);
  std::vector<std::string> row = Split(run.lines[9]);  // line 10 of the file
  size_t column = 0;
  while (header[column] != "p_east_2") ++column;
  row[column] = "1.5x";
  run.lines[9] = Join(row);
  WriteRun(dir_, run);
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + csv_ + ":10: column 'p_east_2': expected a number, got '1.5x'");
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, EmptyCellWhereANumberMustBeIsAnError) {
  FakeRun run = MakeFakeRun({});
  std::vector<std::string> header = Split(run.lines[0]);
  std::vector<std::string> row = Split(run.lines[30]);
  size_t column = 0;
  while (header[column] != "V") ++column;
  row[column] = "";
  run.lines[30] = Join(row);
  WriteRun(dir_, run);
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + csv_ + ":31: column 'V': empty cell");
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, MissingColumnNamesFileAndHeaderLine) {
  FakeRun run = MakeFakeRun({});
  const std::vector<std::string> header = Split(run.lines[0]);
  size_t column = 0;
  while (header[column] != "V") ++column;
  for (std::string& line : run.lines) {
    std::vector<std::string> cells = Split(line);
    cells.erase(cells.begin() + static_cast<long>(column));
    line = Join(cells);
  }
  WriteRun(dir_, run);
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + csv_ + ":1: missing column V");
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, MissingSummaryNamesTheFile) {
  WriteRun(dir_, MakeFakeRun({}));
  fs::remove(dir_ / "summary.json");
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + (dir_ / "summary.json").string() + ": No such file or directory");
  EXPECT_EQ(FileNames(dir_), (std::set<std::string>{"timeseries.csv"}));
}

TEST_F(PlotRunTest, ReadsTheDraftSummaryWhileTheRunHasNotWrittenItsOwn) {
  WriteRun(dir_, MakeFakeRun({}));
  fs::rename(dir_ / "summary.json", dir_ / "summary.draft.json");
  PlotRun(dir_.string());
  ExpectFigures(dir_, kRunFigures, {"summary.draft.json", "timeseries.csv"});
}

TEST_F(PlotRunTest, SummaryWithoutAVehicleKeyNamesTheKey) {
  FakeRun run = MakeFakeRun({});
  const std::string key = "\"bias_true_ne_mps\"";
  run.summary_json.replace(run.summary_json.find(key), key.size(), "\"bias_true\"");
  WriteRun(dir_, run);
  EXPECT_EQ(WithoutNewline(PlotRunError(dir_)),
            "formsim plot: " + (dir_ / "summary.json").string() +
                ": missing key 'vehicles[0].bias_true_ne_mps'");
  ExpectNoFigureLeft(dir_);
}

TEST_F(PlotRunTest, MissingRunFolderNamesTheFile) {
  const std::string message = WithoutNewline(PlotRunError(temp_.path() / "nowhere"));
  EXPECT_NE(message.find((temp_.path() / "nowhere").string()), std::string::npos) << message;
}

// The contract checked against the real writers: a short run of the report's scenario on each
// plant the binary offers without MuJoCo, plotted, and the two compared.
TEST_F(PlotRunTest, PlotsRealShortRunsOfTheBinaryAndComparesThem) {
  std::vector<std::pair<std::string, std::string>> runs;
  for (const char* plant : {"kinematic", "lagged"}) {
    const fs::path dir = temp_.path() / plant;
    const reliability::ProcessResult r = reliability::RunFormsim(
        {"run", "--plant", plant, "--out", dir.string(), "--set", "duration_s=60", "--no-plots"},
        temp_.path().string());
    ASSERT_EQ(r.exit_status, 0) << plant << ": " << r.err;
    PlotRun(dir.string());
    ExpectFigures(dir, kRunFigures, {"scenario.resolved.yaml", "summary.json", "timeseries.csv"});
    ExpectColours(dir / "trajectories.png", 0, 3, 500);
    ExpectColours(dir / "side_lengths.png", 0, 3, 500);
    runs.emplace_back(plant, dir.string());
  }
  // The lagged plant flies other paths: its trajectories are not the kinematic run's.
  EXPECT_NE(FileBytes(temp_.path() / "kinematic" / "trajectories.png"),
            FileBytes(temp_.path() / "lagged" / "trajectories.png"));
  PlotComparison((temp_.path() / "comparison").string(), runs);
  ExpectFigures(temp_.path() / "comparison", kCompareFigures, {});
  ExpectColours(temp_.path() / "comparison" / "compare_trajectories.png", 0, 3, 500);
}

class PlotComparisonTest : public ::testing::Test {
 protected:
  TempDir temp_;
};

TEST_F(PlotComparisonTest, WritesItsThreeFigures) {
  std::vector<std::pair<std::string, std::string>> runs;
  for (const char* plant : {"kinematic", "lagged", "dynamic"}) {
    FakeRunSpec spec;
    spec.plant = plant;
    WriteRun(temp_.path() / plant, MakeFakeRun(spec));
    runs.emplace_back(plant, (temp_.path() / plant).string());
  }
  const fs::path out = temp_.path() / "comparison";
  PlotComparison(out.string(), runs);
  ExpectFigures(out, kCompareFigures, {});
  ExpectColours(out / "compare_trajectories.png", 0, 3, 500);
  ExpectColours(out / "compare_bias_estimates.png", 0, 3, 500);
  ExpectColours(out / "compare_side_lengths.png", 0, 3, 500);
}

TEST_F(PlotComparisonTest, PerAxisBiasesGetTwoPanels) {
  std::vector<std::pair<std::string, std::string>> runs;
  for (const char* plant : {"kinematic", "dynamic"}) {
    FakeRunSpec spec;
    spec.plant = plant;
    spec.shared_bias = false;
    WriteRun(temp_.path() / plant, MakeFakeRun(spec));
    runs.emplace_back(std::string("on ") + plant, (temp_.path() / plant).string());
  }
  const fs::path out = temp_.path() / "comparison";
  PlotComparison(out.string(), runs);
  ExpectFigures(out, kCompareFigures, {});
}

TEST_F(PlotComparisonTest, BadRunNamesItsFileAndWritesNothing) {
  FakeRun broken = MakeFakeRun({});
  broken.lines[5] += ",1";
  WriteRun(temp_.path() / "a", MakeFakeRun({}));
  WriteRun(temp_.path() / "b", broken);
  const fs::path out = temp_.path() / "comparison";
  try {
    PlotComparison(out.string(), {{"a", (temp_.path() / "a").string()},
                                  {"b", (temp_.path() / "b").string()}});
    ADD_FAILURE() << "PlotComparison did not throw";
  } catch (const std::runtime_error& e) {
    const std::string expected = (temp_.path() / "b" / "timeseries.csv").string() + ":6: ";
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotComparisonTest, RejectsLabelsThatCannotBePassedOn) {
  EXPECT_THROW(PlotComparison(temp_.path().string(), {}), std::invalid_argument);
  EXPECT_THROW(PlotComparison(temp_.path().string(), {{"a=b", "x"}}), std::invalid_argument);
  EXPECT_THROW(PlotComparison(temp_.path().string(), {{"", "x"}}), std::invalid_argument);
}

// A run with a network block gets network.png besides the six, from the real binary:
// scenarios/hexagon-cycle.yaml with a range below the hexagon's side, so links go down (the
// figures then draw them faded).
TEST(PlotNetworkRunTest, ARunWithANetworkGetsTheNetworkFigure) {
  TempDir temp;
  const fs::path dir = temp.path() / "run";
  const reliability::ProcessResult r = reliability::RunFormsim(
      {"run", std::string(FORMSIM_SOURCE_DIR) + "/scenarios/hexagon-cycle.yaml", "--out", dir.string(),
       "--set", "duration_s=100", "--set", "network.range_m=3.9"},
      temp.path().string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::set<std::string> expected = kRunFigures;
  expected.insert("network.png");
  ExpectFigures(dir, expected, {"summary.json", "timeseries.csv", "scenario.resolved.yaml"});
  ExpectColours(dir / "trajectories.png", 0, 6, 500);  // the hexagon's six vehicles
}

// A run with a wind block gets wind.png besides the six, from the real binary: gusty-hexagon.yaml
// for 20 s on the kinematic plant. Its curves are the six vehicles' air velocities, in their
// palette colours (tests/scripts/formsim_plots/figure_test.py checks that the curves are the
// CSV's columns); without the wind block the same run has no wind.png.
TEST(PlotWindRunTest, ARunWithWindGetsTheWindFigureInTheVehiclesColours) {
  TempDir temp;
  const std::string scenario = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/gusty-hexagon.yaml";
  const fs::path dir = temp.path() / "run";
  const reliability::ProcessResult r = reliability::RunFormsim(
      {"run", scenario, "--out", dir.string(), "--set", "duration_s=20"}, temp.path().string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::set<std::string> expected = kRunFigures;
  expected.insert("wind.png");
  ExpectFigures(dir, expected, {"summary.json", "timeseries.csv", "scenario.resolved.yaml"});
  ExpectColours(dir / "wind.png", 0, 6, 500);

  const fs::path still = temp.path() / "still";
  const reliability::ProcessResult calm = reliability::RunFormsim(
      {"run", scenario, "--out", still.string(), "--set", "duration_s=20", "--set", "wind=null"},
      temp.path().string());
  ASSERT_EQ(calm.exit_status, 0) << calm.err;
  EXPECT_TRUE(fs::exists(still / "trajectories.png"));
  EXPECT_FALSE(fs::exists(still / "wind.png"));
}

}  // namespace
}  // namespace formsim
