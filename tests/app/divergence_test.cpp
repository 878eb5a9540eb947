// Divergence is a status: a run whose state leaves HealthBounds ends kDiverged, with the step, the
// time, the vehicle and the quantity, on every plant, and with its outputs complete up to that
// step. A saturated flight that stays sensible continues and reports its saturated time.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formsim/app/plant_factory.hpp"
#include "formsim/app/run.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace formsim {
namespace {

const std::vector<std::string> kPlants = {"kinematic", "lagged", "dynamic"};

Scenario Built(const std::vector<std::string>& overrides, const std::string& plant) {
  return LoadBuiltInScenario(overrides, ScenarioContextFor({plant}));
}

RunOutcome Fly(const Scenario& s, const std::string& plant, FormationLaw law = {}) {
  Simulation sim(s, MakePlant(s, plant));
  if (law) sim.SetFormationLaw(std::move(law));
  return sim.Run();
}

// --- The bounds themselves, at and just beyond each one -------------------------------------

TEST(CheckVehicleHealth, EachBoundHoldsAtItsValueAndBreaksJustBeyond) {
  using B = HealthBounds;
  const Vector2d zero = Vector2d::Zero();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto above = [&](double bound) { return std::nextafter(bound, inf); };
  // On a bound: healthy (the bounds are inclusive).
  EXPECT_FALSE(CheckVehicleHealth(0, 0, 0.0, Vector2d(B::kPosition_m, 0.0), Vector2d(0.0, B::kSpeed_mps),
                                  Vector2d(B::kBiasEstimate_mps, 0.0), B::kCovariance));
  struct Case {
    Vector2d p, v, b;
    double P;
    const char* quantity;
  };
  const std::vector<Case> cases = {
      {Vector2d(0.0, above(B::kPosition_m)), zero, zero, 1.0, "position"},
      {Vector2d(nan, 0.0), zero, zero, 1.0, "position"},
      {zero, Vector2d(above(B::kSpeed_mps), 0.0), zero, 1.0, "velocity command"},
      {zero, Vector2d(0.0, -inf), zero, 1.0, "velocity command"},
      {zero, zero, Vector2d(0.0, above(B::kBiasEstimate_mps)), 1.0, "bias estimate"},
      {zero, zero, Vector2d(nan, nan), 1.0, "bias estimate"},
      {zero, zero, zero, above(B::kCovariance), "covariance"},
      {zero, zero, zero, nan, "covariance"},
      // Several at once: the first in the documented order.
      {Vector2d(inf, 0.0), Vector2d(inf, 0.0), Vector2d(inf, 0.0), inf, "position"},
      {zero, Vector2d(nan, 0.0), Vector2d(nan, 0.0), nan, "velocity command"},
  };
  for (const Case& c : cases) {
    const auto d = CheckVehicleHealth(4, 17, 0.17, c.p, c.v, c.b, c.P);
    ASSERT_TRUE(d) << c.quantity;
    EXPECT_EQ(d->quantity, c.quantity);
    EXPECT_EQ(d->vehicle, 4);
    EXPECT_EQ(d->step, 17);
    EXPECT_EQ(d->t_s, 0.17);
  }
}

// --- The runaway command: an actuator input of 1e300 m/s -----------------------------

// The bias of 1e300 m/s made v_ref = u + b astronomically large; validation refuses such
// a bias, so the same actuator input comes from a formation law that writes 1e300 into vehicle
// 1's command once it engages. Before, the kinematic run completed and the MuJoCo vehicle sat
// still (its inner loop cut an infinite horizontal thrust to zero). Now the run stops at the
// step of that command, before any plant sees it: the divergence is at vehicle 1's engagement.
TEST(Divergence, AnAstronomicalCommandDivergesAtItsStepOnEveryPlant) {
  for (const std::string& plant : kPlants) {
    SCOPED_TRACE(plant);
    const Scenario s = Built({"duration_s=60"}, plant);
    Simulation sim(s, MakePlant(s, plant));
    sim.SetFormationLaw([](long, double, const TeamMatrix&, const std::vector<bool>&,
                           TeamMatrix& u) { u(0, 0) = 1e300; });
    const RunOutcome o = sim.Run();
    ASSERT_EQ(o.status, RunStatus::kDiverged) << o.message;
    ASSERT_TRUE(o.divergence);
    EXPECT_EQ(o.divergence->quantity, "velocity command");
    EXPECT_EQ(o.divergence->vehicle, 0);
    ASSERT_TRUE(sim.team().engage_time_s(0));
    EXPECT_EQ(o.divergence->t_s, *sim.team().engage_time_s(0));
    EXPECT_EQ(o.divergence->step, o.steps);
    // |v_ref| = 1e300 up to the bias and the other axis (relative 1e-300).
    EXPECT_DOUBLE_EQ(o.divergence->value, 1e300);
    EXPECT_NE(o.message.find("vehicle 1"), std::string::npos) << o.message;
  }
}

// --- A runaway position ----------------------------------------------------------------------

// Vehicle 1 starts 0.745 m inside the position bound and drifts North at its bias of 1 m/s,
// uncompensated (estimator.compensate false: its command is its bias until it engages at 10 s).
// Kinematic: p(t) = p0 + t, beyond the bound from t = 0.745 s, so at step 75 (0.74 s leaves it
// 5 mm inside, 0.75 s 5 mm beyond: far from rounding). Lagged (tau = 2 s, from rest):
// p(t) = p0 + t - tau (1 - exp(-t / tau)), the first step after the crossing time t*.
TEST(Divergence, ARunawayPositionDivergesAtTheStepItCrossesTheBound) {
  const double p0 = HealthBounds::kPosition_m - 0.745;
  const std::vector<std::string> o = {
      "vehicles[0].initial_position_ne_m=[" + std::to_string(p0) + ", 0]",
      "vehicles[0].bias_ne_mps=[1, 0]", "estimator.compensate=false", "duration_s=20",
      "lagged.velocity_time_constant_s=2"};
  {
    const RunOutcome k = Fly(Built(o, "kinematic"), "kinematic");
    ASSERT_EQ(k.status, RunStatus::kDiverged) << k.message;
    ASSERT_TRUE(k.divergence);
    EXPECT_EQ(k.divergence->quantity, "position");
    EXPECT_EQ(k.divergence->vehicle, 0);
    EXPECT_EQ(k.divergence->step, 75);
    EXPECT_GT(k.divergence->value, HealthBounds::kPosition_m);
  }
  {
    const double tau = 2.0;
    const auto moved = [&](double t) { return t - tau * (1.0 - std::exp(-t / tau)); };
    double lo = 0.0, hi = 20.0;  // moved() increases: bisect moved(t) = 0.745
    for (int i = 0; i < 200; ++i) ((moved(0.5 * (lo + hi)) < 0.745) ? lo : hi) = 0.5 * (lo + hi);
    const long expected_step = static_cast<long>(std::ceil(hi / 0.01));
    ASSERT_GT(expected_step * 0.01 - hi, 1e-6) << "t* too close to a step for this check";
    const RunOutcome l = Fly(Built(o, "lagged"), "lagged");
    ASSERT_EQ(l.status, RunStatus::kDiverged) << l.message;
    ASSERT_TRUE(l.divergence);
    EXPECT_EQ(l.divergence->quantity, "position");
    EXPECT_EQ(l.divergence->vehicle, 0);
    EXPECT_EQ(l.divergence->step, expected_step);
  }
}

// --- Saturation ------------------------------------------------------------------------------

// A bias of 40 m/s on both axes (|b| = 56.6 m/s, beyond the saturation speed of 50 m/s),
// uncompensated, so that vehicle 1's command is its bias until it engages (at min_time_s).
// Stepping to zero at 5 s, the bias saturates the command for exactly the 500 steps before:
// saturated_time_s 5 s, 0 for the other vehicles, and the run completes. Held, with engagement at
// 20 s, it saturates the command for longer than 10 s: the run ends at the first step whose
// saturation exceeds it, step 1001 (10.01 s).
TEST(Divergence, SaturationCountsAndEndsTheRunOnlyWhenItLastsTooLong) {
  const std::string step_bias =
      "vehicles[0]={id: 1, initial_position_ne_m: [0, 0], bias: {kind: step, initial_ne_mps: "
      "[40, 40], step_to_ne_mps: [0, 0], step_time_s: 5}}";
  const RunOutcome brief = Fly(
      Built({step_bias, "estimator.compensate=false", "duration_s=30"}, "kinematic"), "kinematic");
  ASSERT_EQ(brief.status, RunStatus::kCompleted) << brief.message;
  ASSERT_EQ(brief.saturated_time_s.size(), 3u);
  EXPECT_NEAR(brief.saturated_time_s[0], 5.0, 1e-9);
  EXPECT_EQ(brief.saturated_time_s[1], 0.0);
  EXPECT_EQ(brief.saturated_time_s[2], 0.0);

  const RunOutcome held = Fly(Built({"vehicles[0].bias_ne_mps=[40, 40]",
                                     "estimator.compensate=false", "engagement.min_time_s=20",
                                     "duration_s=30"},
                                    "kinematic"),
                              "kinematic");
  ASSERT_EQ(held.status, RunStatus::kDiverged) << held.message;
  ASSERT_TRUE(held.divergence);
  EXPECT_EQ(held.divergence->quantity, "saturation");
  EXPECT_EQ(held.divergence->vehicle, 0);
  EXPECT_EQ(held.divergence->step, 1001);
  EXPECT_NEAR(held.divergence->value, 10.01, 1e-9);
}

// The dynamic plant at its tilt limit: a bias of 10 m/s asks the `tuned` loop (1 s velocity time
// constant) for about 10 m/s^2 at take-off, 45 deg of tilt, beyond its 35 deg limit; it flies at
// the limit for a while and then, nearer its set-point, below it. The run completes and reports
// the saturated time, more than zero and well below the 10 s that would end it; with a bias of
// 1 m/s (6 deg) it never saturates.
TEST(Divergence, TheDynamicPlantAtItsTiltLimitContinuesAndReportsIt) {
  const auto run = [](double bias) {
    const std::string b = "[" + std::to_string(bias) + ", 0]";
    return Fly(Built({"dynamic.inner_loop=tuned", "duration_s=12", "vehicles[0].bias_ne_mps=" + b,
                      "vehicles[1].bias_ne_mps=" + b, "vehicles[2].bias_ne_mps=" + b},
                     "dynamic"),
               "dynamic");
  };
  const RunOutcome fast = run(10.0);
  ASSERT_EQ(fast.status, RunStatus::kCompleted) << fast.message;
  for (double t : fast.saturated_time_s) {
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, HealthBounds::kMaxSaturatedTime_s);
  }
  const RunOutcome slow = run(1.0);
  ASSERT_EQ(slow.status, RunStatus::kCompleted) << slow.message;
  for (double t : slow.saturated_time_s) EXPECT_EQ(t, 0.0);
}

// --- The delayed 6-cycle, through the whole run and its outputs ----------------------

// scenarios/delayed-ring.yaml: the 6-cycle with k = 0.2 1/s, lambda_max(L) = 4, so the delayed
// consensus is stable for k lambda_max tau < pi / 2, tau < 1.963 s; at four times that the
// formation's alternating mode grows (to edge errors of 3.7e66 m over the 300 s). Every plant
// must end diverged long before the 300 s, and the outputs must be complete up to that step:
// timeseries.csv's last row at sim_time_s, every row with the header's fields, summary.json
// with the divergence, no .partial file.
TEST(Divergence, TheDelayedSixCycleBeyondItsMarginDivergesWithCompleteOutputs) {
  const double margin_s = 3.14159265358979323846 / (2.0 * 0.2 * 4.0);
  const fs::path dir = fs::temp_directory_path() / ("formsim-diverge-" + std::to_string(::getpid()));
  for (const std::string& plant : kPlants) {
    SCOPED_TRACE(plant);
    const Scenario s =
        LoadScenarioFile(std::string(FORMSIM_SOURCE_DIR) + "/scenarios/delayed-ring.yaml",
                         {"network.delay_s=" + std::to_string(4.0 * margin_s)},
                         ScenarioContextFor({plant}));
    RunRequest request;
    request.plant = plant;
    request.out_dir = (dir / plant).string();
    request.plots = false;
    const RunResult r = RunScenario(s, request);
    ASSERT_EQ(r.outcome.status, RunStatus::kDiverged) << r.outcome.message;
    ASSERT_TRUE(r.outcome.divergence);
    EXPECT_LT(r.outcome.sim_time_s, s.duration_s);
    EXPECT_TRUE(r.outcome.divergence->vehicle);

    const nlohmann::json summary =
        nlohmann::json::parse(std::ifstream(*request.out_dir + "/summary.json"));
    EXPECT_EQ(summary["status"], "diverged");
    EXPECT_EQ(summary["divergence"]["quantity"], r.outcome.divergence->quantity);
    EXPECT_EQ(summary["divergence"]["step"].get<long>(), r.outcome.divergence->step);
    EXPECT_EQ(summary["divergence"]["time_s"].get<double>(), r.outcome.sim_time_s);

    std::ifstream csv(*request.out_dir + "/timeseries.csv");
    std::string line, last;
    std::getline(csv, line);
    const long fields = std::count(line.begin(), line.end(), ',') + 1;
    while (std::getline(csv, line)) {
      ASSERT_EQ(std::count(line.begin(), line.end(), ',') + 1, fields) << line.substr(0, 80);
      last = line;
    }
    EXPECT_EQ(std::stod(last.substr(0, last.find(','))), r.outcome.sim_time_s);
    for (const fs::directory_entry& e : fs::directory_iterator(*request.out_dir)) {
      EXPECT_NE(e.path().extension(), ".partial") << e.path();
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace formsim
