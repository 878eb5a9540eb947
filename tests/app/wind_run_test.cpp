// The wind through the whole run (docs/air.md): scenarios/report-triangle-wind.yaml against the
// report's run with its bias, on the kinematic plant (exactly the same run) and on the MuJoCo
// plant with the air-referenced loop (the filters estimate the wind as the bias).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/app/run.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/timeseries_recorder.hpp"

namespace formsim {
namespace {

const std::string kScenarios = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/";

RunResult FlyInMemory(const std::string& file, const std::string& plant,
                      const std::vector<std::string>& overrides = {}) {
  const Scenario s = LoadScenarioFile(kScenarios + file, overrides);
  RunRequest request;
  request.plant = plant;
  request.plots = false;
  request.in_memory = true;
  return RunScenario(s, request);
}

// Every number of @p a against the same place in @p b, to @p tolerance, the keys in @p skip left
// out; null against null, strings and booleans equal. Counts the numbers compared.
void ExpectSameNumbers(const nlohmann::json& a, const nlohmann::json& b, double tolerance,
                       const std::vector<std::string>& skip, const std::string& path,
                       int& compared) {
  if (a.is_object()) {
    ASSERT_TRUE(b.is_object()) << path;
    for (const auto& [key, value] : a.items()) {
      if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
      ASSERT_TRUE(b.contains(key)) << path << "." << key << " is missing";
      ExpectSameNumbers(value, b[key], tolerance, skip, path + "." + key, compared);
    }
    for (const auto& [key, value] : b.items()) {
      if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
      EXPECT_TRUE(a.contains(key)) << path << "." << key << " is extra";
    }
  } else if (a.is_array()) {
    ASSERT_TRUE(b.is_array()) << path;
    ASSERT_EQ(a.size(), b.size()) << path;
    for (size_t i = 0; i < a.size(); ++i) {
      ExpectSameNumbers(a[i], b[i], tolerance, skip, path + "[" + std::to_string(i) + "]", compared);
    }
  } else if (a.is_number()) {
    ASSERT_TRUE(b.is_number()) << path;
    EXPECT_NEAR(a.get<double>(), b.get<double>(), tolerance) << path;
    ++compared;
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

// The column @p name of an in-memory timeseries.
const std::vector<double>& Column(const RunResult& r, const std::string& name) {
  const auto& names = r.table->names();
  const auto at = std::find(names.begin(), names.end(), name);
  if (at == names.end()) throw std::runtime_error("no column " + name);
  return r.table->columns()[static_cast<size_t>(at - names.begin())];
}

// p(k+1) = p(k) + dt (u + b + w): with b = 0 and w = 0.1 the sum is the report run's u + b with
// b = 0.1, term for term, so the positions agree to the bit and every summary number with them.
// Left out: the wall time, bias_true_ne_mps (0 against 0.1 by construction) and the wind block
// (only the wind run has one). The bias errors and NEES are against d = b + w (docs/air.md), so
// they are compared too.
TEST(WindRunTest, OnTheKinematicPlantASteadyWindIsTheReportsBias) {
  const RunResult bias = FlyInMemory("report-triangle.yaml", "kinematic");
  const RunResult wind = FlyInMemory("report-triangle-wind.yaml", "kinematic");
  ASSERT_EQ(wind.outcome.status, RunStatus::kCompleted) << wind.outcome.message;
  int compared = 0;
  nlohmann::json a = bias.summary, b = wind.summary;
  a.erase("scenario");
  b.erase("scenario");
  ExpectSameNumbers(a, b, 1e-9, {"wall_time_s", "bias_true_ne_mps", "wind", "files"}, "summary",
                    compared);
  EXPECT_GT(compared, 60);  // the vehicles, pairs, edges, graph and engagement: all of them
  ASSERT_TRUE(wind.summary.contains("wind"));
  EXPECT_FALSE(bias.summary.contains("wind"));
  EXPECT_EQ(wind.summary["wind"]["model"], "none");
  for (const auto& v : wind.summary["vehicles"]) {
    EXPECT_EQ(v["bias_true_ne_mps"][0].get<double>(), 0.0);
  }
  // Positions bit for bit at every logged row, and the wind columns hold w.
  for (int i = 1; i <= 3; ++i) {
    for (const char* axis : {"north_", "east_"}) {
      const std::string p = std::string("p_") + axis + std::to_string(i);
      EXPECT_EQ(Column(bias, p), Column(wind, p)) << p;
      for (double w : Column(wind, std::string("wind_") + axis + std::to_string(i))) {
        ASSERT_EQ(w, 0.1);
      }
    }
  }
}

// The MuJoCo plant with dynamic.velocity_reference: air, no bias, the 0.1 m/s wind. The loop
// holds v - w at v_ref and cancels the drag on v - w exactly, so the vehicle obeys
// v_dot = (v_ref + w - v) / tau_v: the wind enters where the report's bias does, before the lag.
// The estimates end within 3% of 0.1 m/s (observed 0.5%, 0.1005 m/s), the triangle forms (edge
// errors below 5 cm; observed 2.6 mm), and each vehicle engages when it does in the report's run
// with the bias (observed 46.2 s in both; the runs are not the same to the bit: the edges come
// within 5 cm at 240.6 and 240.8 s).
TEST(WindRunTest, OnTheMujocoPlantTheAirReferencedLoopMakesTheWindTheBias) {
  const RunResult wind = FlyInMemory("report-triangle-wind.yaml", "dynamic");
  const RunResult bias = FlyInMemory("report-triangle.yaml", "dynamic");
  ASSERT_EQ(wind.outcome.status, RunStatus::kCompleted) << wind.outcome.message;
  ASSERT_EQ(wind.summary["wind"]["velocity_reference"], "air");
  const auto& vehicles = wind.summary["vehicles"];
  for (size_t i = 0; i < vehicles.size(); ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      const double estimate = vehicles[i]["bias_estimate_final_ne_mps"][axis].get<double>();
      EXPECT_NEAR(estimate, 0.1, 0.03 * 0.1) << "vehicle " << i + 1;
    }
    ASSERT_TRUE(vehicles[i]["engage_time_s"].is_number());
    // One fusion interval (0.1 s): the engagement rule looks at the estimate once per fusion.
    EXPECT_NEAR(vehicles[i]["engage_time_s"].get<double>(),
                bias.summary["vehicles"][i]["engage_time_s"].get<double>(), 0.1 + 1e-9)
        << "vehicle " << i + 1;
  }
  for (const auto& e : wind.summary["edge_errors_final_m"]) EXPECT_LT(e.get<double>(), 0.05);
  EXPECT_TRUE(wind.summary["formed_time_s"].is_number());
}

// The same wind with the default ground-referenced loop: it is a disturbance the loop rejects
// up to the drag it does not know, so the filters see only the loop's steady drift (about 1.3%
// of w, tests/mujoco/wind_plant_test.cpp) and estimate that, not 0.1 m/s.
TEST(WindRunTest, OnTheMujocoPlantTheGroundReferencedLoopRejectsMostOfTheWind) {
  const RunResult wind =
      FlyInMemory("report-triangle-wind.yaml", "dynamic", {"dynamic.velocity_reference=ground"});
  ASSERT_EQ(wind.outcome.status, RunStatus::kCompleted) << wind.outcome.message;
  for (const auto& v : wind.summary["vehicles"]) {
    const double estimate = v["bias_estimate_final_ne_mps"][0].get<double>();
    EXPECT_GT(estimate, 0.0);
    EXPECT_LT(estimate, 0.005);  // observed 0.0014 .. 0.0015 m/s
  }
}

// summary.json's measured gust sigma (RunStatistics: every outer step and vehicle, along the
// mean's direction and across it) against the sigma asked for. sigma 0.5 m/s, L / V = 1 s, 2000 s,
// three independent vehicles. For a stationary process the sample variance's relative standard
// deviation is about sqrt(2 T_c / T) with T_c = 2 integral of rho^2 (rho the autocorrelation over
// sigma^2): T_c = 1 s for the first-order form, 0.625 s for the second-order one. That is 3.2%
// (and less) per vehicle, 1.8% over three, 0.9% on sigma; the tolerance, 5%, is more than 5 of
// those (observed: 0.4875 and 0.5030 m/s). The axis is the mean's direction.
TEST(WindRunTest, TheSummarysMeasuredGustSigmaIsTheSigmaAskedFor) {
  const RunResult r = FlyInMemory("report-triangle-wind.yaml", "kinematic",
                                  {"duration_s=2000", "output.log_every=1000",
                                   "wind.mean_ne_mps=[0.3,-0.4]", "wind.gusts.sigma_mps=0.5",
                                   "wind.gusts.length_scale_m=1", "wind.gusts.airspeed_mps=1"});
  ASSERT_EQ(r.outcome.status, RunStatus::kCompleted) << r.outcome.message;
  const nlohmann::json& w = r.summary["wind"];
  EXPECT_EQ(w["model"], "dryden");
  EXPECT_EQ(w["correlation"], "independent");
  EXPECT_DOUBLE_EQ(w["gust_sigma_mps"].get<double>(), 0.5);
  EXPECT_NEAR(w["gust_sigma_measured_longitudinal_mps"].get<double>(), 0.5, 0.05 * 0.5);
  EXPECT_NEAR(w["gust_sigma_measured_lateral_mps"].get<double>(), 0.5, 0.05 * 0.5);
  EXPECT_NEAR(w["longitudinal_axis_ne"][0].get<double>(), 0.6, 1e-15);
  EXPECT_NEAR(w["longitudinal_axis_ne"][1].get<double>(), -0.8, 1e-15);
}

}  // namespace
}  // namespace formsim
