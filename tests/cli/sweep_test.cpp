// `formsim sweep` as a user and a cluster run it: the real binary, real files.

#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "subprocess.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

using reliability::ProcessResult;
using reliability::ReadText;
using reliability::Subprocess;
using reliability::TempDir;
using reliability::WriteText;

ProcessResult Formsim(const std::vector<std::string>& args) {
  static const TempDir capture("sweep-test");
  return reliability::RunFormsim(args, capture.path().string());
}

using Row = std::map<std::string, std::string>;

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// runs.csv as rows keyed by column name (the test studies' cells hold no commas).
std::vector<Row> ReadRows(const std::string& path, std::vector<std::string>* header = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> columns = SplitLine(line);
  if (header) *header = columns;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitLine(line);
    EXPECT_EQ(cells.size(), columns.size()) << line;
    Row row;
    for (size_t c = 0; c < columns.size() && c < cells.size(); ++c) row[columns[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

/// The rows without wall_time_s, the one column that differs between two flights of a run.
std::vector<Row> WithoutWallTime(std::vector<Row> rows) {
  for (Row& r : rows) r.erase("wall_time_s");
  return rows;
}

double Number(const std::string& cell) { return std::stod(cell); }

std::optional<double> MaybeNumber(const nlohmann::json& j) {
  return j.is_number() ? std::optional<double>(j.get<double>()) : std::nullopt;
}

/// A metric cell against a summary value: empty for null, else the same double.
::testing::AssertionResult CellIs(const std::string& cell, const std::optional<double>& expected) {
  if (!expected) {
    return cell.empty() ? ::testing::AssertionSuccess()
                        : ::testing::AssertionFailure() << "expected an empty cell, got " << cell;
  }
  if (cell.empty()) return ::testing::AssertionFailure() << "empty cell, expected " << *expected;
  if (Number(cell) == *expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "cell " << cell << " != " << *expected << " (difference "
                                       << Number(cell) - *expected << ")";
}

const char* const kGridStudy =
    "name: grid-3x2\n"
    "plants: [kinematic, lagged]\n"
    "set:\n"
    "  duration_s: 60\n"
    "grid:\n"
    "  controller.gain: [0.01, 0.015, 0.03]\n"
    "  lagged.velocity_time_constant_s: [1, 3]\n"
    "keep: summary\n";

// Every row equals `formsim run` of its resolved scenario on its plant, value for value: the row's
// metrics are recomputed here from that run's own summary.json by their definitions in docs/studies.md.
TEST(SweepTest, GridOverTwoPlantsWritesOneRowPerRunEqualToFormsimRun) {
  const TempDir dir("sweep-grid");
  WriteText(dir / "study.yaml", kGridStudy);
  const ProcessResult r = Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--jobs", "2",
                                   "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::vector<std::string> header;
  const std::vector<Row> rows = ReadRows(dir / "out/runs.csv", &header);
  EXPECT_EQ(header, (std::vector<std::string>{
                        "run_id", "plant", "controller.gain", "lagged.velocity_time_constant_s",
                        "status", "engage_time_s_max", "engage_time_s_min", "edge_error_final_max_m",
                        "min_separation_m", "time_to_5cm_s", "peak_excursion_mps", "wall_time_s"}));
  ASSERT_EQ(rows.size(), 12u);
  const char* gains[] = {"0.01", "0.015", "0.03"};
  const char* taus[] = {"1", "3"};
  const char* plants[] = {"kinematic", "lagged"};
  for (size_t k = 0; k < rows.size(); ++k) {
    const Row& row = rows[k];
    SCOPED_TRACE("row " + std::to_string(k));
    // index = (gain * 2 + tau) * 2 + plant: the full factorial, the last key fastest.
    EXPECT_EQ(row.at("controller.gain"), gains[k / 4]);
    EXPECT_EQ(row.at("lagged.velocity_time_constant_s"), taus[(k / 2) % 2]);
    EXPECT_EQ(row.at("plant"), plants[k % 2]);
    EXPECT_EQ(row.at("status"), "completed");
    const fs::path run_dir = dir.path() / "out/runs" / row.at("run_id");
    ASSERT_TRUE(fs::exists(run_dir / "scenario.resolved.yaml"));
    ASSERT_TRUE(fs::exists(run_dir / "summary.json"));  // keep: summary
    EXPECT_FALSE(fs::exists(run_dir / "timeseries.csv"));

    const std::string again = (dir.path() / ("again-" + row.at("run_id"))).string();
    const ProcessResult run = Formsim({"run", (run_dir / "scenario.resolved.yaml").string(),
                                       "--plant", row.at("plant"), "--out", again, "--no-plots"});
    ASSERT_EQ(run.exit_status, 0) << run.err;
    const nlohmann::json s = nlohmann::json::parse(ReadText(again + "/summary.json"));
    EXPECT_EQ(s["controller_gain_per_s"].get<double>(), Number(row.at("controller.gain")));
    std::optional<double> t_max, t_min, peak, edge;
    bool all = true;
    for (const nlohmann::json& v : s["vehicles"]) {
      const std::optional<double> t = MaybeNumber(v["engage_time_s"]);
      if (!t) all = false;
      if (t) t_max = std::max(t_max.value_or(*t), *t), t_min = std::min(t_min.value_or(*t), *t);
      if (const auto p = MaybeNumber(v["peak_bias_error_after_engage_mps"])) {
        peak = std::max(peak.value_or(*p), *p);
      }
    }
    for (const nlohmann::json& e : s["edge_errors_final_m"]) {
      edge = std::max(edge.value_or(e.get<double>()), e.get<double>());
    }
    EXPECT_TRUE(CellIs(row.at("engage_time_s_max"), all ? t_max : std::nullopt));
    EXPECT_TRUE(CellIs(row.at("engage_time_s_min"), t_min));
    EXPECT_TRUE(CellIs(row.at("edge_error_final_max_m"), edge));
    EXPECT_TRUE(CellIs(row.at("min_separation_m"), MaybeNumber(s["min_separation_m"])));
    EXPECT_TRUE(CellIs(row.at("time_to_5cm_s"), MaybeNumber(s["formed_time_s"])));
    EXPECT_TRUE(CellIs(row.at("peak_excursion_mps"), peak));
    EXPECT_GT(Number(row.at("wall_time_s")), 0.0);
  }
  // The kinematic plant has no velocity lag: its rows must not depend on tau.
  for (size_t g = 0; g < 3; ++g) {
    Row a = rows[g * 4], b = rows[g * 4 + 2];
    for (Row* r : {&a, &b}) r->erase("run_id"), r->erase("lagged.velocity_time_constant_s"), r->erase("wall_time_s");
    EXPECT_EQ(a, b) << "gain " << gains[g];
  }
  const nlohmann::json study = nlohmann::json::parse(ReadText(dir / "out/study.json"));
  EXPECT_EQ(study["counts"]["runs"], 12);
  EXPECT_EQ(study["counts"]["grid_points"], 6);
  EXPECT_EQ(study["counts"]["plants"], 2);
}

TEST(SweepTest, ThreeShardsIntoOneFolderThenCollectGiveTheTableOfOneSweep) {
  const TempDir dir("sweep-shards");
  WriteText(dir / "study.yaml", kGridStudy);
  ASSERT_EQ(Formsim({"sweep", dir / "study.yaml", "--out", dir / "whole", "--no-plots"}).exit_status, 0);

  // Shard 0 alone: --collect names the runs of shards 1 and 2 (k mod 3 != 0) and exits 4.
  const ProcessResult first =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "shared", "--shard", "0/3"});
  ASSERT_EQ(first.exit_status, 0) << first.err;
  EXPECT_FALSE(fs::exists(dir / "shared/runs.csv"));  // shards leave the table to --collect
  const ProcessResult partial =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "shared", "--collect", "--no-plots"});
  EXPECT_EQ(partial.exit_status, 4) << partial.err;
  EXPECT_NE(partial.err.find("8 runs missing: 0001 0002 0004 0005 0007 0008 0010 0011"),
            std::string::npos)
      << partial.err;
  EXPECT_EQ(ReadRows(dir / "shared/runs.csv").size(), 4u);

  // Shards 1 and 2 at the same time into the same folder; shard 2 from the Slurm variables of a
  // 1-based array (--array=1-3: task 3 of MIN 1 is shard 2).
  const TempDir capture_one("sweep-shard1");
  Subprocess one({FORMSIM_BINARY, "sweep", dir / "study.yaml", "--out", dir / "shared", "--shard",
                  "1/3"},
                 capture_one.path().string());
  ::setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  const TempDir capture("sweep-shard2");
  Subprocess two({FORMSIM_BINARY, "sweep", dir / "study.yaml", "--out", dir / "shared"},
                 capture.path().string());
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  const ProcessResult r1 = one.Wait(), r2 = two.Wait();
  ASSERT_EQ(r1.exit_status, 0) << r1.err;
  ASSERT_EQ(r2.exit_status, 0) << r2.err;
  EXPECT_NE(r2.err.find("shard 2/3"), std::string::npos) << r2.err;

  const ProcessResult collect =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "shared", "--collect", "--no-plots"});
  ASSERT_EQ(collect.exit_status, 0) << collect.err;
  EXPECT_EQ(WithoutWallTime(ReadRows(dir / "shared/runs.csv")),
            WithoutWallTime(ReadRows(dir / "whole/runs.csv")));
  EXPECT_EQ(ReadText(dir / "shared/study.json"), ReadText(dir / "whole/study.json"));
}

// GNU parallel's input: one command per run; run one by one (as parallel would), they leave the
// files --collect reads.
TEST(SweepTest, ListPrintsOneCommandPerRunThatCollectReads) {
  const TempDir dir("sweep-list");
  // A scenario named relative to the study file; the commands name the study by its absolute
  // path, the sweeps here by a path relative to the working folder: both must see one study.
  fs::create_directories(dir.path() / "sub");
  WriteText(dir / "sub/base.yaml", ReadText(std::string(FORMSIM_SOURCE_DIR) + "/scenarios/report-triangle.yaml"));
  WriteText(dir / "sub/study.yaml",
            "scenario: base.yaml\nplants: [kinematic, lagged]\nset: {duration_s: 20}\n"
            "grid: {controller.gain: [0.01, 0.03]}\n");
  const std::string study = fs::relative(dir.path() / "sub/study.yaml").string();
  ASSERT_FALSE(fs::path(study).is_absolute());
  const ProcessResult list = Formsim({"sweep", study, "--out", dir / "out", "--list"});
  ASSERT_EQ(list.exit_status, 0) << list.err;
  EXPECT_FALSE(fs::exists(dir / "out"));  // listing writes nothing
  std::vector<std::string> lines;
  std::stringstream s(list.out);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u) << list.out;
  for (size_t k = 0; k < lines.size(); ++k) {
    EXPECT_NE(lines[k].find(" --run-id 000" + std::to_string(k)), std::string::npos) << lines[k];
  }
  for (const std::string& line : lines) {
    const TempDir capture("sweep-list-run");
    Subprocess sh({"/bin/sh", "-c", line}, capture.path().string());
    const ProcessResult r = sh.Wait();
    ASSERT_EQ(r.exit_status, 0) << line << "\n" << r.err;
  }
  const ProcessResult collect =
      Formsim({"sweep", study, "--out", dir / "out", "--collect", "--no-plots"});
  ASSERT_EQ(collect.exit_status, 0) << collect.err;
  const ProcessResult whole = Formsim({"sweep", study, "--out", dir / "whole", "--no-plots"});
  ASSERT_EQ(whole.exit_status, 0) << whole.err;
  EXPECT_EQ(WithoutWallTime(ReadRows(dir / "out/runs.csv")),
            WithoutWallTime(ReadRows(dir / "whole/runs.csv")));
  // A sweep into the folder the commands filled sees the same study (and re-flies nothing).
  const ProcessResult again = Formsim({"sweep", study, "--out", dir / "out", "--resume", "--no-plots"});
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_NE(again.err.find("0 runs flown"), std::string::npos) << again.err;
  // With --resume, only runs without a result are listed: none.
  const ProcessResult rest =
      Formsim({"sweep", study, "--out", dir / "out", "--list", "--resume"});
  EXPECT_EQ(rest.out, "");
}

// A value the loader refuses for one grid point, and one that makes the loop blow up: rows with
// their status, and the study goes on.
TEST(SweepTest, InvalidAndDivergingRunsAreRowsWithTheirStatus) {
  const TempDir dir("sweep-fail");
  // k lambda_max(L) dt = 100 * 3 * 0.01 = 3 > 2: the discrete consensus loop is unstable (the
  // errors double each step), with a gain inside controller.gain's range.
  WriteText(dir / "study.yaml",
            "plants: [kinematic]\n"
            "set: {duration_s: 30, engagement.min_time_s: 0}\n"
            "grid: {controller.gain: [0.015, -1, 100]}\n");
  const ProcessResult r =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::vector<Row> rows = ReadRows(dir / "out/runs.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "completed");
  EXPECT_EQ(rows[1].at("status"), "invalid");
  EXPECT_EQ(rows[1].at("engage_time_s_max"), "");
  EXPECT_EQ(rows[2].at("status"), "diverged");
  const nlohmann::json invalid = nlohmann::json::parse(ReadText(dir / "out/runs/0001/result.json"));
  EXPECT_NE(invalid["message"].get<std::string>().find("controller.gain"), std::string::npos)
      << invalid["message"];
  EXPECT_NE(r.err.find("2 not completed"), std::string::npos) << r.err;
}

TEST(SweepTest, ResumeAfterAKillFinishesTheStudyAsACleanSweep) {
  const TempDir dir("sweep-resume");
  WriteText(dir / "study.yaml",
            "plants: [kinematic]\n"
            "set: {duration_s: 150}\n"
            "random:\n"
            "  count: 40\n"
            "  seed: 3\n"
            "  keys:\n"
            "    vehicles[0].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}\n");
  const std::string out = dir / "out";
  auto finished = [&] {
    long n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/runs", ec)) n += fs::exists(e.path() / "result.json");
    return n;
  };
  {
    const TempDir capture("sweep-killed");
    Subprocess sweep({FORMSIM_BINARY, "sweep", dir / "study.yaml", "--out", out, "--jobs", "1",
                      "--no-plots"},
                     capture.path().string());
    ASSERT_TRUE(reliability::WaitFor([&] { return finished() >= 3; }, std::chrono::seconds(60)))
        << sweep.StderrSoFar();
    sweep.Signal(SIGKILL);
    const ProcessResult killed = sweep.Wait();
    ASSERT_EQ(killed.term_signal, SIGKILL) << "the sweep ended before it was killed: " << killed.err;
  }
  const long before = finished();
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 40) << "every run had finished: nothing left to resume";
  EXPECT_FALSE(fs::exists(out + "/runs.csv"));
  const std::string kept = ReadText(out + "/runs/0000/result.json");  // holds its wall time

  const ProcessResult resumed =
      Formsim({"sweep", dir / "study.yaml", "--out", out, "--resume", "--no-plots"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(40 - before) + " runs flown"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(ReadText(out + "/runs/0000/result.json"), kept);  // not flown again

  ASSERT_EQ(Formsim({"sweep", dir / "study.yaml", "--out", dir / "clean", "--jobs", "2",
                     "--no-plots"})
                .exit_status,
            0);
  const std::vector<Row> rows = ReadRows(out + "/runs.csv");
  EXPECT_EQ(rows.size(), 40u);
  EXPECT_EQ(WithoutWallTime(rows), WithoutWallTime(ReadRows(dir / "clean/runs.csv")));
}

// Killed with SIGKILL three times, at seeded random instants (anywhere: while it starts, in the
// middle of a run's timeseries.csv, between runs), each time resumed by the next `--resume`, the
// sweep then finishes with the table of a sweep never interrupted, cell for cell but wall times,
// and every run folder a finished run's. keep: all makes each run write its timeseries, so that a
// kill also lands in a run's own outputs; --jobs 2 has two runs in flight at a kill.
TEST(SweepTest, KilledThreeTimesAtRandomInstantsThenResumedGivesTheUninterruptedTable) {
  const TempDir dir("sweep-kill9");
  WriteText(dir / "study.yaml",
            "plants: [kinematic, lagged]\n"
            "set: {duration_s: 300}\n"
            "random:\n"
            "  count: 25\n"
            "  seed: 5\n"
            "  keys:\n"
            "    vehicles[0].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}\n"
            "keep: all\n");
  const std::string out = dir / "out";
  const long total = 50;
  auto finished = [&] {
    long n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/runs", ec)) n += fs::exists(e.path() / "result.json");
    return n;
  };
  // Each kill comes a seeded random number of finished runs (1 to 6) after the process started,
  // plus a seeded random 0 to 40 ms (a run takes about 70 ms here), so that it lands anywhere in
  // a run or between two, whatever the machine's speed; the three kills leave more than half of
  // the 50 runs for the last --resume.
  std::mt19937 random(20261223);
  std::uniform_int_distribution<long> runs_before_kill(1, 6);
  std::uniform_int_distribution<int> extra_ms(0, 40);
  for (int kill = 0; kill < 3; ++kill) {
    const TempDir capture("sweep-kill9-" + std::to_string(kill));
    std::vector<std::string> argv = {FORMSIM_BINARY, "sweep", dir / "study.yaml", "--out", out,
                                     "--jobs", "2", "--no-plots"};
    if (kill > 0) argv.push_back("--resume");
    const long target = finished() + runs_before_kill(random);
    const int after_ms = extra_ms(random);
    Subprocess sweep(argv, capture.path().string());
    ASSERT_TRUE(reliability::WaitFor([&] { return finished() >= target; }, std::chrono::seconds(60)))
        << "kill " << kill << ": " << target << " runs never finished: " << sweep.StderrSoFar();
    std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
    sweep.Signal(SIGKILL);
    const ProcessResult killed = sweep.Wait();
    ASSERT_EQ(killed.term_signal, SIGKILL)
        << "kill " << kill << " after " << target << " runs: the sweep ended first: " << killed.err;
  }
  const long before = finished();
  ASSERT_LT(before, total) << "every run had finished before the last kill: nothing to resume";
  EXPECT_FALSE(fs::exists(out + "/runs.csv"));

  const ProcessResult resumed =
      Formsim({"sweep", dir / "study.yaml", "--out", out, "--resume", "--jobs", "2", "--no-plots"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(total - before) + " runs flown"), std::string::npos)
      << resumed.err;
  ASSERT_EQ(Formsim({"sweep", dir / "study.yaml", "--out", dir / "clean", "--jobs", "2",
                     "--no-plots"})
                .exit_status,
            0);
  const std::vector<Row> rows = ReadRows(out + "/runs.csv");
  EXPECT_EQ(rows.size(), static_cast<size_t>(total));
  EXPECT_EQ(WithoutWallTime(rows), WithoutWallTime(ReadRows(dir / "clean/runs.csv")));
  EXPECT_EQ(ReadText(out + "/vehicles.csv"), ReadText(dir / "clean/vehicles.csv"));
  // Every run's folder holds what a finished run's holds, and the same timeseries.
  for (const auto& e : fs::directory_iterator(dir / "clean/runs")) {
    const fs::path run = fs::path(out) / "runs" / e.path().filename();
    std::vector<std::string> names, clean_names;
    for (const auto& f : fs::directory_iterator(run)) names.push_back(f.path().filename().string());
    for (const auto& f : fs::directory_iterator(e.path())) clean_names.push_back(f.path().filename().string());
    std::sort(names.begin(), names.end());
    std::sort(clean_names.begin(), clean_names.end());
    EXPECT_EQ(names, clean_names) << run;
    EXPECT_EQ(ReadText(run / "timeseries.csv"), ReadText(e.path() / "timeseries.csv")) << run;
  }
}

// MuJoCo runs on the sweep's worker threads: each run has its own models (compiled one at a time),
// so two at once fly exactly what `formsim run` flies alone (keep: all keeps the timeseries).
TEST(SweepTest, DynamicRunsOnTwoThreadsEqualFormsimRunByteForByte) {
  const TempDir dir("sweep-dynamic");
  WriteText(dir / "study.yaml",
            "plants: [dynamic]\nset: {duration_s: 3}\n"
            "grid: {dynamic.inner_loop: [report, tuned, report, tuned]}\nkeep: all\n");
  const ProcessResult r =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--jobs", "2", "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::vector<Row> rows = ReadRows(dir / "out/runs.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const Row& row : rows) {
    EXPECT_EQ(row.at("status"), "completed");
    const fs::path run_dir = dir.path() / "out/runs" / row.at("run_id");
    const std::string alone = dir / ("alone-" + row.at("run_id"));
    const ProcessResult run = Formsim({"run", (run_dir / "scenario.resolved.yaml").string(),
                                       "--plant", "dynamic", "--out", alone, "--no-plots"});
    ASSERT_EQ(run.exit_status, 0) << run.err;
    const std::string expected = ReadText(alone + "/timeseries.csv");
    EXPECT_FALSE(expected.empty());
    EXPECT_TRUE(ReadText((run_dir / "timeseries.csv").string()) == expected) << row.at("run_id");
  }
  // Runs 0 and 2 are the same settings, flown while another run shared the process.
  EXPECT_EQ(ReadText(dir / "out/runs/0000/timeseries.csv"), ReadText(dir / "out/runs/0002/timeseries.csv"));
}

struct BadStudyCase {
  const char* study;
  const char* message;  // expected in stderr, after "formsim: "
};

// Errors that need the scenario (a `set` value, a key no grid value works for) are found before
// anything is written, and are located in the study file too.
TEST(SweepTest, BadStudyFilesGetLocatedErrorsAndWriteNothing) {
  const TempDir dir("sweep-bad");
  const BadStudyCase cases[] = {
      {"plants: [kinematic]\nset:\n  controller.gain: -1\n",
       "study.yaml:3:3: set.controller.gain: --set controller.gain=-1: controller.gain: must be in "
       "[0, 100], got -1"},
      {"plants: [kinematic]\ngrid:\n  controller.gian: [1, 2]\n",
       "study.yaml:3:3: grid.controller.gian: no value works: --set controller.gian=1:"},
      {"plants: [kinematic]\nrandom:\n  count: 2\n  seed: 1\n  keys:\n"
       "    vehicles[7].bias_ne_mps: {uniform: [[0, 0], [1, 1]]}\n",
       "study.yaml:6:5: random.keys.vehicles[7].bias_ne_mps: its lower bound fails"},
      {"plants: [kinematic]\nkeep: al\n", "study.yaml:2:7: keep: expected none, summary or all"},
      {"plants: [walking]\n", "study.yaml:1:10: plants[0]: unknown plant 'walking'"},
  };
  for (const BadStudyCase& c : cases) {
    WriteText(dir / "study.yaml", c.study);
    const ProcessResult r = Formsim({"sweep", dir / "study.yaml", "--out", dir / "out"});
    EXPECT_EQ(r.exit_status, 2) << c.study;
    EXPECT_NE(r.err.find(std::string("formsim: ") + dir / c.message), std::string::npos)
        << "stderr: " << r.err << "expected: " << c.message;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.study;
  }
  WriteText(dir / "study.yaml", "plants: [kinematic]\n");
  for (const char* shard : {"3/3", "1/0", "x", "-1/2"}) {
    const ProcessResult r =
        Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--shard", shard});
    EXPECT_EQ(r.exit_status, 2) << shard;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  // A folder holding another study is refused, not mixed.
  ASSERT_EQ(Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--no-plots"}).exit_status, 0);
  WriteText(dir / "study.yaml", "plants: [lagged]\n");
  const ProcessResult other = Formsim({"sweep", dir / "study.yaml", "--out", dir / "out"});
  EXPECT_EQ(other.exit_status, 2);
  EXPECT_NE(other.err.find("holds another study"), std::string::npos) << other.err;
}

// --list checks the study as a sweep does, before it prints anything: a study the sweep refuses
// gets the same message and exit status from --list, and no commands.
TEST(SweepTest, ListRefusesWhatASweepRefusesWithTheSameMessage) {
  const TempDir dir("sweep-list-bad");
  for (const char* study : {"plants: [kinematic]\ngrid:\n  controller.gian: [1, 2]\n",
                            "plants: [kinematic]\nset:\n  controller.gain: -1\n",
                            "plants: [kinematic]\nrandom:\n  count: 2\n  seed: 1\n  keys:\n"
                            "    vehicles[7].bias_ne_mps: {uniform: [[0, 0], [1, 1]]}\n"}) {
    WriteText(dir / "study.yaml", study);
    const ProcessResult sweep = Formsim({"sweep", dir / "study.yaml", "--out", dir / "out"});
    const ProcessResult list = Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--list"});
    EXPECT_EQ(sweep.exit_status, 2) << study;
    EXPECT_EQ(list.exit_status, sweep.exit_status) << study;
    EXPECT_EQ(list.err, sweep.err) << study;
    EXPECT_NE(list.err.find("study.yaml:"), std::string::npos) << list.err;
    EXPECT_EQ(list.out, "") << study;
    EXPECT_FALSE(fs::exists(dir / "out")) << study;
  }
}

// The study figures (matplotlib) of a 2-D grid, drawn by `formsim plot` on the study folder (the
// sweep itself calls the same script at its end; --no-plots here keeps the test to one drawing).
TEST(SweepTest, StudyFiguresAreDrawnByFormsimPlot) {
  const TempDir dir("sweep-figures");
  WriteText(dir / "study.yaml",
            "plants: [lagged]\nset: {duration_s: 20}\n"
            "grid: {controller.gain: [0.01, 0.03], lagged.velocity_time_constant_s: [1, 3]}\n"
            "keep: none\n");
  const ProcessResult r =
      Formsim({"sweep", dir / "study.yaml", "--out", dir / "out", "--no-plots"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const char* figures[] = {"study_vs_controller_gain.png",
                           "study_vs_lagged_velocity_time_constant_s.png",
                           "study_heatmap_lagged.png"};
  for (const char* f : figures) EXPECT_FALSE(fs::exists(dir.path() / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out/runs/0000/summary.json"));  // keep: none
  EXPECT_TRUE(fs::exists(dir / "out/runs/0000/scenario.resolved.yaml"));
  const ProcessResult plot = Formsim({"plot", dir / "out"});
  ASSERT_EQ(plot.exit_status, 0) << plot.err;
  for (const char* f : figures) {
    EXPECT_NE(plot.out.find(f), std::string::npos) << plot.out;
    EXPECT_TRUE(fs::exists(dir.path() / "out" / f)) << f;
  }
}

}  // namespace
}  // namespace formsim
