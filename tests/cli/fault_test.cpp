// Faults and numerical health in the outputs, on the real binary:
// a run whose state stops being finite ends with status "diverged", exit status 3, and every
// output up to that point, complete; fusions the filters reject are counted in summary.json.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

namespace fs = std::filesystem;

/// The t_s of timeseries.csv's last row, and its number of rows; every row must have the
/// header's cell count.
std::pair<double, long> LastTime(const std::string& path) {
  std::istringstream in(ReadText(path));
  std::string line;
  std::getline(in, line);
  const long columns = std::count(line.begin(), line.end(), ',') + 1;
  double last = -1.0;
  long rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << path << " row " << rows + 1;
    last = std::stod(line.substr(0, line.find(',')));
    ++rows;
  }
  return {last, rows};
}

struct Divergence {
  std::string name;
  std::vector<std::string> sets;  ///< --set overrides that make the run diverge
  std::string message;            ///< in summary.json's "message"
};

void PrintTo(const Divergence& d, std::ostream* os) { *os << d.name; }

class DivergenceTest : public ::testing::TestWithParam<Divergence> {};

TEST_P(DivergenceTest, EndsDivergedWithStatusThreeAndCompleteOutputs) {
  TempDir tmp("fault");
  TempDir capture("fault-capture");
  const std::string out = tmp / "run";
  std::vector<std::string> args = {"run", "--out", out, "--no-plots"};
  for (const std::string& s : GetParam().sets) args.insert(args.end(), {"--set", s});
  const ProcessResult r = RunFormsim(args, capture.path());

  EXPECT_EQ(r.exit_status, 3) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out + "/summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(summary["status"], "diverged");
  // The step, the time, the vehicle and the quantity, in the summary and on stderr.
  ASSERT_TRUE(summary.contains("divergence")) << summary.dump();
  const nlohmann::json& d = summary["divergence"];
  EXPECT_EQ(d["time_s"].get<double>(), summary["sim_time_s"].get<double>());
  EXPECT_EQ(d["vehicle"], summary["diverged_vehicle"]);
  EXPECT_NE(r.err.find("diverged at step " + std::to_string(d["step"].get<long>())),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(d["quantity"].get<std::string>()), std::string::npos) << r.err;
  EXPECT_NE(summary["message"].get<std::string>().find(GetParam().message), std::string::npos)
      << summary["message"];
  const double sim_time_s = summary["sim_time_s"].get<double>();
  EXPECT_LT(sim_time_s, summary["duration_s"].get<double>());

  const auto [last_t_s, rows] = LastTime(out + "/timeseries.csv");
  EXPECT_GE(rows, 1);
  EXPECT_DOUBLE_EQ(last_t_s, sim_time_s) << "the timeseries must end where the run ended";
  EXPECT_TRUE(fs::exists(out + "/scenario.resolved.yaml"));
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinematic, DivergenceTest,
    ::testing::Values(
        // Values within the physical bounds whose discrete-time consensus is unstable: the edge
        // errors grow by |1 - k dt lambda| per step (k dt lambda = 100 x 1 x 3 = 300 on the
        // report's path graph, lambda_max(L) = 3), so the command runs past its bound of
        // 1000 m/s within a few steps of engaging.
        Divergence{"runaway_gain", {"controller.gain=100", "dt_s=1"}, "beyond the bound 1000 at t"},
        // Commands stay finite and within bounds; vehicle 1, 0.745 m inside the position bound
        // of 1e6 m, drifts beyond it at its uncompensated bias (0.75 s).
        Divergence{"runaway_position",
                   {"vehicles[0].initial_position_ne_m=[999999.255, 0]",
                    "vehicles[0].bias_ne_mps=[1, 0]", "estimator.compensate=false"},
                   "vehicle 1: position 1000000.005 beyond the bound 1000000 at t = 0.75 s (step 75)"},
        // A command beyond the saturation speed (|b| = 56.6 m/s, uncompensated, engaging at
        // 20 s) for longer than 10 s.
        Divergence{"saturated_command",
                   {"vehicles[0].bias_ne_mps=[40, 40]", "estimator.compensate=false",
                    "engagement.min_time_s=20"},
                   "vehicle 1: saturated (command beyond 50 m/s) for 10.01 s"}),
    [](const ::testing::TestParamInfo<Divergence>& info) { return info.param.name; });

// A measurement covariance far below the rounding of the position variance (1e-300 next to 1)
// leaves P_f = P - K H P with a position block that is zero up to rounding, never positive
// definite: every fusion of the run is rejected (eq. 13's check), and summary.json must count
// them per vehicle. A healthy run reports zero.
TEST(FusionHealth, RejectedFusionsAreCountedInTheSummary) {
  TempDir capture("fusion-capture");
  auto run = [&](const std::string& out, const std::vector<std::string>& sets) {
    std::vector<std::string> args = {"run", "--out", out, "--no-plots", "--set", "duration_s=20"};
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    const ProcessResult r = RunFormsim(args, capture.path());
    EXPECT_EQ(r.exit_status, 0) << r.err;
    return nlohmann::json::parse(ReadText(out + "/summary.json"));
  };
  TempDir tmp("fusion");
  const nlohmann::json healthy = run(tmp / "healthy", {});
  for (const nlohmann::json& v : healthy["vehicles"]) EXPECT_EQ(v["fusions_rejected"], 0);

  const nlohmann::json sick =
      run(tmp / "sick", {"estimator.measurement_covariance_diag=[1e-300, 1e-300]"});
  const long fusions = 2000 / 10;  // steps of 20 s at dt 0.01, fused every 10th
  ASSERT_EQ(sick["vehicles"].size(), 3u);
  for (const nlohmann::json& v : sick["vehicles"]) {
    EXPECT_EQ(v["fusions_rejected"].get<long>(), fusions) << "vehicle " << v["id"];
  }
}

}  // namespace
}  // namespace formsim::reliability
