// Interruption: a real SIGINT or SIGTERM sent to a real `formsim run` in the
// middle of a long run. The run must stop at a step boundary, keep a timeseries.csv that parses
// to its last row, write summary.json (last) with status "interrupted" and the time reached, and
// exit with 128 + the signal number. (The MP4 part waits for the video feature.)

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

struct ParsedCsv {
  std::vector<std::string> header;
  long rows = 0;
  double last_t_s = 0.0;
};

/// Parses timeseries.csv strictly: a header, then rows of the header's cell count whose cells
/// are numbers (or empty, for values not known yet), with t_s increasing. Fails the test on the
/// first bad line, naming it.
ParsedCsv ParseTimeseries(const std::string& path) {
  ParsedCsv csv;
  std::istringstream in(ReadText(path));
  std::string line;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << path << ": empty";
    return csv;
  }
  csv.header = SplitCells(line);
  EXPECT_EQ(csv.header.at(0), "t_s");
  double previous_t = -1.0;
  for (long number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != csv.header.size()) {
      ADD_FAILURE() << path << ":" << number << ": " << cells.size() << " cells, header has "
                    << csv.header.size();
      return csv;
    }
    for (const std::string& c : cells) {
      if (c.empty()) continue;
      char* end = nullptr;
      std::strtod(c.c_str(), &end);
      if (end != c.c_str() + c.size()) {
        ADD_FAILURE() << path << ":" << number << ": '" << c << "' is not a number";
        return csv;
      }
    }
    const double t = std::strtod(cells[0].c_str(), nullptr);
    EXPECT_GT(t, previous_t) << path << ":" << number;
    previous_t = t;
    csv.last_t_s = t;
    ++csv.rows;
  }
  return csv;
}

class InterruptTest : public ::testing::TestWithParam<int> {};

TEST_P(InterruptTest, StopsAtAStepBoundaryAndKeepsEverything) {
  const int signal_number = GetParam();
  TempDir tmp("interrupt");
  TempDir capture("interrupt-capture");
  const std::string out = tmp / "run";
  // 10^7 steps: minutes of work, so the signal always lands mid-run.
  Subprocess child({FORMSIM_BINARY, "run", "--out", out, "--no-plots", "--set",
                    "duration_s=100000", "--set", "output.log_every=100"},
                   capture.path());

  // Wait until rows are being written, then a little longer so that t > 0 for sure.
  const std::string partial = out + "/timeseries.csv.partial";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::error_code ec;
  while (!(fs::exists(partial, ec) && fs::file_size(partial, ec) > 20000)) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the run never started writing";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(fs::exists(out + "/summary.json")) << "the run ended before the signal";
  child.Signal(signal_number);
  const ProcessResult r = child.Wait(std::chrono::seconds(120));

  EXPECT_EQ(r.term_signal, 0) << "killed by the signal instead of handling it";
  EXPECT_EQ(r.exit_status, 128 + signal_number) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, out + "\n") << "the run folder is printed even after an interruption";

  ASSERT_TRUE(fs::exists(out + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(partial));
  const ParsedCsv csv = ParseTimeseries(out + "/timeseries.csv");
  EXPECT_GT(csv.rows, 2);
  EXPECT_GT(csv.last_t_s, 0.0);
  EXPECT_LT(csv.last_t_s, 100000.0);

  ASSERT_TRUE(fs::exists(out + "/summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_DOUBLE_EQ(summary["sim_time_s"].get<double>(), csv.last_t_s)
      << "summary and timeseries disagree on the time reached";
  EXPECT_DOUBLE_EQ(summary["duration_s"].get<double>(), 100000.0);
  EXPECT_TRUE(fs::exists(out + "/scenario.resolved.yaml"));
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return info.param == SIGINT ? std::string("SIGINT") : std::string("SIGTERM");
                         });

}  // namespace
}  // namespace formsim::reliability
