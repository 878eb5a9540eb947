#include <algorithm>
#include <charconv>
#include <optional>
#include <string>
#include <vector>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "formsim/io/atomic_file.hpp"
#include "formsim/io/summary.hpp"
#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/plants/kinematic_plant.hpp"
#include "formsim/sim/run_statistics.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("formsim_outputs_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(AtomicFileTest, AppearsOnlyWhenCommitted) {
  const fs::path d = TempDir("atomic");
  {
    AtomicFile f((d / "a.txt").string());
    f.stream() << "hello";
    EXPECT_FALSE(fs::exists(d / "a.txt"));
    EXPECT_TRUE(fs::exists(d / "a.txt.partial"));
    f.Commit();
  }
  EXPECT_EQ(Slurp(d / "a.txt"), "hello");
  EXPECT_FALSE(fs::exists(d / "a.txt.partial"));
  {
    AtomicFile f((d / "b.txt").string());
    f.stream() << "never finished";
  }  // destroyed without Commit(): as if never started
  EXPECT_FALSE(fs::exists(d / "b.txt"));
  EXPECT_FALSE(fs::exists(d / "b.txt.partial"));
  EXPECT_THROW(AtomicFile("/nonexistent-dir/x.txt"), std::runtime_error);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string c;
  while (std::getline(s, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

TEST(TimeseriesRecorderTest, HeaderFollowsTheContractAndRowsAreComplete) {
  const fs::path d = TempDir("csv");
  Scenario s = ReportScenario();
  s.duration_s = 1.01;  // 101 steps: not a multiple of log_every
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  TimeseriesRecorder rec((d / "timeseries.csv").string(), s, sim.plant());
  sim.AddObserver(&rec);
  sim.Run();
  rec.Commit();
  std::ifstream in(d / "timeseries.csv");
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> h = SplitCsv(header);
  const std::vector<std::string> first = {"t_s", "p_north_1", "p_east_1", "bhat_north_1",
                                          "bhat_east_1", "u_north_1", "u_east_1", "engaged_1",
                                          "p_north_2"};
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(h[i], first[i]);
  EXPECT_EQ(h[22], "V");
  EXPECT_EQ(h[23], "d_1_2");
  EXPECT_EQ(h[24], "d_1_3");
  EXPECT_EQ(h[25], "d_2_3");
  EXPECT_EQ(h[26], "vref_north_1");
  EXPECT_EQ(h.back(), "enorm_2");
  std::string line, last;
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(SplitCsv(line).size(), h.size()) << "row " << rows + 2 << ": " << line;
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 12);  // t = 0, 0.1, ..., 1.0 and the last instant 1.01
  EXPECT_EQ(SplitCsv(last)[0], "1.01");
  EXPECT_EQ(rec.rows_written(), 12);
}

// Property: the writer thread's file equals the one made on the calling thread, byte for byte, and
// it is only "<path>.partial" until Commit(). 400 s of the report scenario hand over more blocks
// (about 200,000 doubles, 4,096 a block) than the ring holds (4), so the ring wraps.
TEST(TimeseriesRecorderTest, WriterThreadWritesTheSameBytes) {
  const fs::path d = TempDir("threaded");
  Scenario s = ReportScenario();
  s.duration_s = 400.0;
  std::string text[2];
  for (const bool threaded : {false, true}) {
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    const fs::path path = d / (threaded ? "threaded.csv" : "plain.csv");
    TimeseriesRecorder rec(path.string(), s, sim.plant(), threaded);
    EXPECT_EQ(rec.threaded(), threaded);
    sim.AddObserver(&rec);
    sim.Run();
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(path.string() + ".partial"));
    rec.Commit();
    EXPECT_EQ(rec.rows_written(), 4001);
    text[threaded ? 1 : 0] = Slurp(path);
  }
  EXPECT_EQ(std::count(text[0].begin(), text[0].end(), '\n'), 4002);  // header + rows
  EXPECT_TRUE(text[0] == text[1]);  // (not EXPECT_EQ: 3 MB of text on failure)
  {  // Destroyed without Commit() (a run that threw): the writer stops, no file is left.
    Scenario short_run = ReportScenario();
    short_run.duration_s = 50.0;
    Simulation sim(short_run, std::make_unique<KinematicPlant>(short_run.initial_positions_ne_m()));
    TimeseriesRecorder rec((d / "abandoned.csv").string(), short_run, sim.plant(), true);
    sim.AddObserver(&rec);
    sim.Run();
  }
  EXPECT_FALSE(fs::exists(d / "abandoned.csv"));
  EXPECT_FALSE(fs::exists(d / "abandoned.csv.partial"));
}

// The recorder reuses a number's text when the number comes again (in its column's previous row,
// or earlier in the row). Every cell of the columns below must still be the shortest text of the
// value the team held at that step, taken here from the simulation itself and formatted with
// std::to_chars, whichever texts were reused.
class LoggedValues final : public StepObserver {
 public:
  explicit LoggedValues(int log_every) : log_every_(log_every) {}
  void OnStep(const StepView& v) override {
    if (v.step % log_every_ != 0) return;
    std::vector<std::string> row;
    for (int i = 0; i < v.team.vehicle_count(); ++i) {
      row.push_back(Text(v.plant.positions_ne_m()(i, 0)));
      row.push_back(Text(v.team.bias_estimates_ne_mps()(i, 0)));
      row.push_back(Text(v.team.bias_estimates_ne_mps()(i, 1)));
      row.push_back(Text(v.team.u_sent_ne_mps()(i, 1)));
      const std::optional<double> rate = v.team.bias_rate_mps2(i);
      row.push_back(rate ? Text(*rate) : "");
    }
    rows.push_back(row);
  }
  static std::string Text(double x) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof(buf), x).ptr);
  }
  std::vector<std::vector<std::string>> rows;

 private:
  int log_every_;
};

TEST(TimeseriesRecorderTest, ReusedTextsAreThoseOfTheirValues) {
  const fs::path d = TempDir("reuse");
  const Scenario s = ReportScenario();
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  TimeseriesRecorder rec((d / "timeseries.csv").string(), s, sim.plant());
  LoggedValues truth(s.output.log_every);
  sim.AddObserver(&rec);
  sim.AddObserver(&truth);
  sim.Run();
  rec.Commit();
  std::ifstream in(d / "timeseries.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> h = SplitCsv(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return static_cast<size_t>(it - h.begin());
  };
  std::vector<size_t> columns;
  for (int i = 1; i <= 3; ++i) {
    const std::string id = std::to_string(i);
    for (const char* name : {"p_north_", "bhat_north_", "bhat_east_", "u_east_", "bias_rate_"}) {
      columns.push_back(column(name + id));
    }
  }
  size_t row = 0, equal_in_row = 0;
  while (std::getline(in, line) && row < truth.rows.size()) {
    const std::vector<std::string> cells = SplitCsv(line);
    for (size_t c = 0; c < columns.size(); ++c) {
      ASSERT_EQ(cells[columns[c]], truth.rows[row][c]) << "row " << row + 2 << ", " << h[columns[c]];
    }
    equal_in_row += cells[columns[1]] == cells[columns[2]] ? 1 : 0;
    ++row;
  }
  EXPECT_EQ(row, truth.rows.size());
  EXPECT_EQ(row, 4001u);
  EXPECT_EQ(equal_in_row, row);  // the shared-bias model: b_hat North = East, texts reused
}

TEST(SummaryTest, CarriesTheContractKeys) {
  Scenario s = ReportScenario();
  s.duration_s = 20.0;
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  RunStatistics stats;
  sim.AddObserver(&stats);
  const RunOutcome o = sim.Run();
  const nlohmann::json j = MakeSummary(sim, o, stats);
  for (const char* key : {"status", "plant", "scenario", "sim_time_s", "wall_time_s", "vehicles",
                          "pair_distances_final_m", "edge_errors_final_m", "min_separation_m",
                          "min_separation_time_s", "min_separation_pair"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["plant"], "kinematic");
  EXPECT_EQ(j["scenario"], "report-triangle");
  ASSERT_EQ(j["vehicles"].size(), 3u);
  for (const char* key : {"id", "engage_time_s", "bias_true_ne_mps", "bias_estimate_final_ne_mps",
                          "final_position_ne_m", "fusions_rejected"}) {
    EXPECT_TRUE(j["vehicles"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["vehicles"][2]["id"], 3);
  EXPECT_EQ(j["pair_distances_final_m"].size(), 3u);
  EXPECT_TRUE(j["pair_distances_final_m"].contains("1-3"));
  EXPECT_EQ(j["edge_errors_final_m"].size(), 2u);
  EXPECT_EQ(j["min_separation_pair"], "2-3");
}

// Two vehicles flying at their biases (gain 0, no compensation: u_sent = 0, so the kinematic
// plant moves each at exactly b): vehicle 1 from (0, 0) at (0.1, 0) m/s, vehicle 2 from
// (10, 0.2) at (-0.1, 0) m/s. Their North gap 10 - 0.2 t closes at 50 s with the East gap 0.2 m
// left, so the centre distance sqrt((10 - 0.2 t)^2 + 0.04) is below the span s = 0.66 m for
// |t - 50| < sqrt(s^2 - 0.04) / 0.2 = 3.1448 s: samples 46.86 .. 53.14 s (dt 0.01 s).
Scenario CrossingPair(double duration_s) {
  Scenario s = ReportScenario();
  s.name = "crossing";
  s.duration_s = duration_s;
  s.vehicles.resize(2);
  s.vehicles[0].initial_position_ne_m = Vector2d(0.0, 0.0);
  s.vehicles[0].bias.initial_ne_mps = Vector2d(0.1, 0.0);
  s.vehicles[1].initial_position_ne_m = Vector2d(10.0, 0.2);
  s.vehicles[1].bias.initial_ne_mps = Vector2d(-0.1, 0.0);
  s.edges = {{1, 2}};
  s.displacements_ne_m = TeamMatrix(1, 2);
  s.displacements_ne_m << 4.0, 0.0;
  s.team.controller.gain_per_s = 0.0;
  s.team.compensate = false;
  return s;
}

// A kinematic plant with a touch model of its own: vehicles "touch" below 0.3 m, so that the
// summary's mujoco_contacts can be checked without MuJoCo (the real one: tests/mujoco).
class TouchingPlant final : public Plant {
 public:
  explicit TouchingPlant(const TeamMatrix& p0) : inner_(p0) {}
  std::string name() const override { return "touching"; }
  int vehicle_count() const override { return inner_.vehicle_count(); }
  const TeamMatrix& positions_ne_m() const override { return inner_.positions_ne_m(); }
  TeamMatrix velocities_ne_mps() const override { return inner_.velocities_ne_mps(); }
  std::optional<PlantFault> Step(const TeamMatrix& v, double dt) override { return inner_.Step(v, dt); }
  std::optional<std::vector<std::pair<int, int>>> vehicle_contacts() const override {
    const TeamMatrix& p = positions_ne_m();
    if ((p.row(0) - p.row(1)).norm() < 0.3) return std::vector<std::pair<int, int>>{{0, 1}};
    return std::vector<std::pair<int, int>>{};
  }

 private:
  KinematicPlant inner_;
};

TEST(SummaryTest, AirframeContactsListEachIntervalBelowTheSpan) {
  const Scenario s = CrossingPair(100.0);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  RunStatistics stats(0.66);
  sim.AddObserver(&stats);
  const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
  EXPECT_DOUBLE_EQ(j["airframe_span_m"].get<double>(), 0.66);
  EXPECT_TRUE(j["mujoco_contacts"].is_null());  // a kinematic plant has no contact model
  ASSERT_TRUE(j["airframe_contacts"].is_array());
  ASSERT_EQ(j["airframe_contacts"].size(), 1u) << j["airframe_contacts"].dump();
  const nlohmann::json& c = j["airframe_contacts"][0];
  EXPECT_EQ(c["pair"], "1-2");
  // Sample times are the loop's k dt; positions are sums of 0.001 m steps (rounding 1e-13 m).
  EXPECT_NEAR(c["start_s"].get<double>(), 46.86, 1e-9);
  EXPECT_NEAR(c["end_s"].get<double>(), 53.14, 1e-9);
  EXPECT_NEAR(c["min_separation_m"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(c["min_separation_time_s"].get<double>(), 50.0, 1e-9);
  EXPECT_EQ(AirframeContactWarning(stats.airframe_contacts()),
            std::string("1 airframe contact (closest 0.200 m, pair 1-2 at 50.00 s)"));
}

TEST(SummaryTest, AContactOpenAtTheEndEndsAtTheLastInstantAndNoneIsAnEmptyList) {
  {
    const Scenario s = CrossingPair(50.0);  // ends at the closest approach
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    RunStatistics stats(0.66);
    sim.AddObserver(&stats);
    const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
    ASSERT_EQ(j["airframe_contacts"].size(), 1u);
    EXPECT_NEAR(j["airframe_contacts"][0]["start_s"].get<double>(), 46.86, 1e-9);
    EXPECT_NEAR(j["airframe_contacts"][0]["end_s"].get<double>(), 50.0, 1e-9);
  }
  {
    const Scenario s = CrossingPair(40.0);  // ends before the pair comes within the span
    Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
    RunStatistics stats(0.66);
    sim.AddObserver(&stats);
    const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
    EXPECT_TRUE(j["airframe_contacts"].is_array());
    EXPECT_TRUE(j["airframe_contacts"].empty());
    EXPECT_FALSE(AirframeContactWarning(stats.airframe_contacts()).has_value());
  }
}

TEST(SummaryTest, PlantContactsBecomeMujocoContacts) {
  const Scenario s = CrossingPair(100.0);
  Simulation sim(s, std::make_unique<TouchingPlant>(s.initial_positions_ne_m()));
  RunStatistics stats(0.66);
  sim.AddObserver(&stats);
  const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
  // Below 0.3 m: |10 - 0.2 t| < sqrt(0.09 - 0.04) / 0.2 = 1.118 s around 50 s.
  ASSERT_TRUE(j["mujoco_contacts"].is_array());
  ASSERT_EQ(j["mujoco_contacts"].size(), 1u) << j["mujoco_contacts"].dump();
  const nlohmann::json& c = j["mujoco_contacts"][0];
  EXPECT_EQ(c["pair"], "1-2");
  EXPECT_NEAR(c["start_s"].get<double>(), 48.89, 1e-9);
  EXPECT_NEAR(c["end_s"].get<double>(), 51.11, 1e-9);
  EXPECT_NEAR(c["min_separation_m"].get<double>(), 0.2, 1e-9);
  EXPECT_EQ(j["airframe_contacts"].size(), 1u);
}

TEST(SummaryTest, WithoutASpanAirframeContactsIsNull) {
  const Scenario s = CrossingPair(60.0);
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  RunStatistics stats;
  sim.AddObserver(&stats);
  const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
  EXPECT_TRUE(j["airframe_contacts"].is_null());
  EXPECT_TRUE(j["airframe_span_m"].is_null());
  EXPECT_NEAR(j["min_separation_m"].get<double>(), 0.2, 1e-9);
}

TEST(SummaryTest, NeverEngagedIsNull) {
  Scenario s = ReportScenario();
  s.duration_s = 5.0;  // ends before min_time_s
  Simulation sim(s, std::make_unique<KinematicPlant>(s.initial_positions_ne_m()));
  RunStatistics stats;
  sim.AddObserver(&stats);
  const nlohmann::json j = MakeSummary(sim, sim.Run(), stats);
  EXPECT_TRUE(j["vehicles"][0]["engage_time_s"].is_null());
}

}  // namespace
}  // namespace formsim
