#include "formsim/io/scenario_loader.hpp"

#include "formsim/core/formation.hpp"
#include "formsim/core/generators.hpp"
#include "formsim/core/graph.hpp"

#include <cmath>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

const char* kReportYaml = R"(name: report-triangle
duration_s: 400
dt_s: 0.01
vehicles:                     # ids are 1..N in order
  - {id: 1, initial_position_ne_m: [1.0, 1.2], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1.2, 2.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [-1.1, 2.6], bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 3], [3, 2]]     # [tail, head]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]   # one per edge, head minus tail
controller: {gain: 0.015}
estimator:
  model: shared_axes          # or per_axis
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
  compensate: true            # false: the estimate is not subtracted (shows what the bias does)
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}      # write one timeseries row every N steps
)";

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {},
                    const ScenarioContext& context = {}) {
  try {
    LoadScenarioText(text, "s.yaml", overrides, context);
  } catch (const ScenarioLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

// kReportYaml with its first @p from replaced by @p to.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = kReportYaml;
  return text.replace(text.find(from), from.size(), to);
}

ScenarioContext OnPlant(const std::string& plant) {
  ScenarioContext context;
  context.plants = {plant};
  return context;
}

TEST(ScenarioLoaderTest, TheIssuesExampleIsTheBuiltInScenario) {
  const Scenario from_file = LoadScenarioText(kReportYaml, "report.yaml");
  const Scenario built_in = LoadBuiltInScenario();
  EXPECT_EQ(ScenarioToYaml(from_file), ScenarioToYaml(built_in));
  EXPECT_EQ(from_file.vehicles.size(), 3u);
  EXPECT_DOUBLE_EQ(from_file.team.controller.gain_per_s, 0.015);
  EXPECT_EQ(from_file.step_count(), 40000);
}

// Without overrides, LoadBuiltInScenario takes ReportScenario() as built instead of reading its
// YAML back: the two must agree in every key the resolved YAML writes (all of them) and in the
// fields that decide which keys it writes, whatever the context.
TEST(ScenarioLoaderTest, BuiltInScenarioWithoutOverridesIsItsYamlReadBack) {
  const Scenario read_back =
      LoadScenarioText(ScenarioToYaml(ReportScenario()), kBuiltInScenarioSource);
  ScenarioContext known;
  known.airframes = {"crazyflie2", read_back.dynamic.airframe};
  known.inner_loops = {read_back.dynamic.inner_loop};
  known.plants = {"kinematic", "lagged", "dynamic"};
  for (const ScenarioContext& context : {ScenarioContext{}, OnPlant("dynamic"), known}) {
    const Scenario direct = LoadBuiltInScenario({}, context);
    EXPECT_EQ(ScenarioToYaml(direct), ScenarioToYaml(read_back));
    EXPECT_EQ(direct.lagged_time_constant_from_preset, read_back.lagged_time_constant_from_preset);
    EXPECT_EQ(direct.safety.enabled, read_back.safety.enabled);
    EXPECT_EQ(direct.network.has_value(), read_back.network.has_value());
    EXPECT_EQ(direct.description, read_back.description);
  }
}

// When the built-in scenario fails a check of its context, the error is the located one of the
// YAML path, as for a file.
TEST(ScenarioLoaderTest, BuiltInScenarioFailingItsContextIsLocated) {
  ScenarioContext context;
  context.airframes = {"crazyflie2"};
  try {
    LoadBuiltInScenario({}, context);
    ADD_FAILURE() << "the built-in scenario's airframe passed for an unknown one";
  } catch (const ScenarioLoadError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(std::string(kBuiltInScenarioSource) + ":", 0), 0u) << message;
    EXPECT_NE(message.find("dynamic.airframe: unknown airframe '" + ReportScenario().dynamic.airframe +
                           "' (available in models/airframes: crazyflie2)"),
              std::string::npos)
        << message;
  }
}

TEST(ScenarioLoaderTest, ResolvedYamlReadsBackToTheSameScenario) {
  Scenario s = LoadScenarioText(kReportYaml, "report.yaml",
                                {"controller.gain=0.03", "vehicles[1].bias_ne_mps=[0.2, -0.1]",
                                 "measurement.noise_std_m=0.01", "estimator.model=per_axis"});
  const std::string once = ScenarioToYaml(s);
  const Scenario again = LoadScenarioText(once, "resolved.yaml");
  EXPECT_EQ(once, ScenarioToYaml(again));
  EXPECT_DOUBLE_EQ(again.team.controller.gain_per_s, 0.03);
  EXPECT_TRUE(MatricesNear(Vector2d(0.2, -0.1), again.vehicles[1].bias.initial_ne_mps, 0.0));
  EXPECT_EQ(again.team.estimator.axes, BiasAxes::kPerAxis);
}

// A lagged time constant given in the text is the one flown (it no longer follows the inner-loop
// preset), and the resolved YAML keeps it.
TEST(ScenarioLoaderTest, GivenLaggedTimeConstantReplacesThePresetOne) {
  EXPECT_TRUE(LoadScenarioText(kReportYaml, "report.yaml").lagged_time_constant_from_preset);
  for (const Scenario& s :
       {LoadScenarioText(std::string(kReportYaml) + "lagged: {velocity_time_constant_s: 3}\n",
                         "report.yaml"),
        LoadBuiltInScenario({"lagged.velocity_time_constant_s=3"})}) {
    EXPECT_FALSE(s.lagged_time_constant_from_preset);
    EXPECT_EQ(s.lagged.velocity_time_constant_s, 3.0);
    const Scenario again = LoadScenarioText(ScenarioToYaml(s), "resolved.yaml");
    EXPECT_FALSE(again.lagged_time_constant_from_preset);
    EXPECT_EQ(again.lagged.velocity_time_constant_s, 3.0);
  }
}

TEST(ScenarioLoaderTest, OverridesAcceptDottedIndices) {
  const Scenario s = LoadBuiltInScenario({"vehicles.2.initial_position_ne_m=[5, 6]"});
  EXPECT_TRUE(MatricesNear(Vector2d(5, 6), s.vehicles[2].initial_position_ne_m, 0.0));
}

TEST(ScenarioLoaderTest, ErrorsNameFileLineColumnAndKey) {
  std::string text = kReportYaml;
  text.replace(text.find("gain: 0.015"), 11, "gain: -1");
  EXPECT_EQ(ErrorOf(text).rfind("s.yaml:12:20: controller.gain: must be in [0, 100], got -1", 0), 0u) << ErrorOf(text);

  text = kReportYaml;
  text.replace(text.find("fuse_every"), 10, "fuse_evry");
  EXPECT_EQ(ErrorOf(text).rfind("s.yaml:15:3: estimator.fuse_evry: unknown key (did you mean 'fuse_every'?)", 0), 0u)
      << ErrorOf(text);

  text = kReportYaml;
  text.replace(text.find("[[1, 3], [3, 2]]"), 16, "[[1, 3], [2, 2]]");
  EXPECT_EQ(ErrorOf(text).rfind("s.yaml:9:19: graph.edges[1]: edge [2, 2] is a self-loop", 0), 0u) << ErrorOf(text);
}

TEST(ScenarioLoaderTest, OverrideErrorsNameTheOption) {
  EXPECT_EQ(ErrorOf(kReportYaml, {"controller.gain=fast"}),
            "--set controller.gain=fast: controller.gain: expected a number, got 'fast'");
  EXPECT_EQ(ErrorOf(kReportYaml, {"controller"}).rfind("--set controller: expected KEY=VALUE", 0), 0u);
}

// The kinematic and lagged plants have no physics timestep: dt_s = 0.001 is fine on them, and
// only the dynamic plant needs dt_s to be a whole multiple of dynamic.physics_timestep_s.
TEST(ScenarioLoaderTest, PhysicsTimestepRuleHoldsOnTheDynamicPlantOnly) {
  const std::string fine_dt = Edited("dt_s: 0.01", "dt_s: 0.001");
  for (const char* plant : {"kinematic", "lagged"}) {
    EXPECT_EQ(ErrorOf(fine_dt, {}, OnPlant(plant)), "(no error)") << plant;
  }
  EXPECT_EQ(ErrorOf(fine_dt), "(no error)") << "no plant named: plant-independent rules only";
  EXPECT_DOUBLE_EQ(LoadScenarioText(fine_dt, "s.yaml", {}, OnPlant("kinematic")).dt_s, 0.001);

  // dt_s given, the timestep a default: the message points at dt_s (line 3, column 7).
  EXPECT_EQ(ErrorOf(fine_dt, {}, OnPlant("dynamic")),
            "s.yaml:3:7: dt_s: must be a whole multiple of dynamic.physics_timestep_s (0.002) on "
            "the dynamic plant, got 0.001");
  // Both given: at the timestep (line 22, column 31).
  const std::string both = fine_dt + "dynamic: {physics_timestep_s: 0.002}\n";
  EXPECT_EQ(ErrorOf(both, {}, OnPlant("dynamic")),
            "s.yaml:22:31: dynamic.physics_timestep_s: dt_s (0.001) must be a whole multiple of it "
            "(0.002) on the dynamic plant");
  EXPECT_EQ(ErrorOf(both, {}, OnPlant("kinematic")), "(no error)");
  // Not a multiple although larger than the timestep: 0.01 / 0.003.
  EXPECT_EQ(ErrorOf(kReportYaml, {"dynamic.physics_timestep_s=0.003"}, OnPlant("dynamic")),
            "--set dynamic.physics_timestep_s=0.003: dynamic.physics_timestep_s: dt_s (0.01) must "
            "be a whole multiple of it (0.003) on the dynamic plant");
  // From the command line, the option that set dt_s is blamed, also on the built-in scenario
  // (whose text gives every key).
  try {
    LoadBuiltInScenario({"dt_s=0.001"}, OnPlant("dynamic"));
    ADD_FAILURE() << "dt_s = 0.001 accepted on the dynamic plant";
  } catch (const ScenarioLoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set dt_s=0.001: dt_s: must be a whole multiple of dynamic.physics_timestep_s "
              "(0.002) on the dynamic plant, got 0.001");
  }
  EXPECT_NO_THROW(LoadBuiltInScenario({"dt_s=0.004"}, OnPlant("dynamic")));
  // The timestep itself must be positive whatever the plant.
  EXPECT_EQ(ErrorOf(kReportYaml, {"dynamic.physics_timestep_s=0"}),
            "--set dynamic.physics_timestep_s=0: dynamic.physics_timestep_s: must be in (0, 1], "
            "got 0");
}

TEST(ScenarioLoaderTest, UnknownAirframeIsLocatedWhenTheAirframesAreKnown) {
  const std::string text = std::string(kReportYaml) + "dynamic:\n  airframe: jumbo-jet\n";
  ScenarioContext context;
  context.airframes = {"crazyflie2", "report-quad"};
  EXPECT_EQ(ErrorOf(text, {}, context),
            "s.yaml:23:13: dynamic.airframe: unknown airframe 'jumbo-jet' (available in "
            "models/airframes: crazyflie2, report-quad)");
  EXPECT_EQ(ErrorOf(kReportYaml, {"dynamic.airframe=jumbo-jet"}, context),
            "--set dynamic.airframe=jumbo-jet: dynamic.airframe: unknown airframe 'jumbo-jet' "
            "(available in models/airframes: crazyflie2, report-quad)");
  EXPECT_EQ(ErrorOf(kReportYaml, {"dynamic.airframe=crazyflie2"}, context), "(no error)");
  EXPECT_EQ(ErrorOf(text), "(no error)") << "without a list the plant checks the name";
}

TEST(ScenarioLoaderTest, UnknownInnerLoopPresetIsLocatedWhenThePresetsAreKnown) {
  const std::string text = std::string(kReportYaml) + "dynamic:\n  inner_loop: aggressive\n";
  ScenarioContext context;
  context.inner_loops = {"report", "tuned"};
  EXPECT_EQ(ErrorOf(text, {}, context),
            "s.yaml:23:15: dynamic.inner_loop: unknown inner-loop preset 'aggressive' (available: "
            "report, tuned)");
  EXPECT_EQ(ErrorOf(kReportYaml, {"dynamic.inner_loop=tuned"}, context), "(no error)");
  EXPECT_EQ(ErrorOf(text), "(no error)") << "without a list the plant checks the name";
}

// The generators' math is tested in tests/core (graph, formation, generators); here, that each
// key reaches its generator with its value, and that the expansion is explicit lists.
TEST(ScenarioLoaderTest, GeneratorsExpandToExplicitLists) {
  const Scenario s = LoadScenarioText(R"(
name: ring
vehicles:
  count: 6
  initial_positions: {grid_spacing_m: 2}
  biases: {random_uniform_ne_mps: [-0.1, 0.1], seed: 5}
graph: {type: cycle}
formation: {shape: regular_polygon, side_m: 4, rotation_deg: 15}
)",
                                      "ring.yaml");
  ASSERT_EQ(s.vehicles.size(), 6u);
  const TeamMatrix grid = GridPositions(6, 2.0);
  const TeamMatrix biases = RandomUniformBiases(6, -0.1, 0.1, 5);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(s.vehicles[static_cast<size_t>(i)].id, i + 1);
    EXPECT_TRUE(MatricesNear(Vector2d(grid.row(i).transpose()),
                             s.vehicles[static_cast<size_t>(i)].initial_position_ne_m, 0.0));
    EXPECT_TRUE(MatricesNear(Vector2d(biases.row(i).transpose()),
                             s.vehicles[static_cast<size_t>(i)].bias.initial_ne_mps, 0.0));
  }
  const Graph cycle = Graph::Cycle(6);
  ASSERT_EQ(s.edges.size(), cycle.edges().size());
  for (size_t j = 0; j < s.edges.size(); ++j) {
    EXPECT_EQ(s.edges[j], std::make_pair(cycle.edges()[j].tail + 1, cycle.edges()[j].head + 1));
  }
  EXPECT_TRUE(MatricesNear(Formation::RegularPolygon(cycle, 4.0, 15.0).displacements_ne_m(),
                           s.displacements_ne_m, 0.0));
  // The default seeds: 1 for positions, 2 for biases.
  const Scenario d = LoadScenarioText(
      "vehicles: {count: 4, initial_positions: {random_box_ne_m: [[0, 0], [9, 9]]}, "
      "biases: {random_uniform_ne_mps: [0, 1]}}\ngraph: {type: path}\n"
      "formation: {shape: regular_polygon, side_m: 1}\n", "d.yaml");
  const TeamMatrix box = RandomBoxPositions(4, Vector2d(0, 0), Vector2d(9, 9), 1);
  const TeamMatrix uniform = RandomUniformBiases(4, 0.0, 1.0, 2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(MatricesNear(Vector2d(box.row(i).transpose()),
                             d.vehicles[static_cast<size_t>(i)].initial_position_ne_m, 0.0));
    EXPECT_TRUE(MatricesNear(Vector2d(uniform.row(i).transpose()),
                             d.vehicles[static_cast<size_t>(i)].bias.initial_ne_mps, 0.0));
  }
  // Seeded: the written lists read back to the same scenario.
  const Scenario again = LoadScenarioText(ScenarioToYaml(s), "again.yaml");
  EXPECT_EQ(ScenarioToYaml(s), ScenarioToYaml(again));
}

TEST(ScenarioLoaderTest, GraphTypesAndTheStarsCenterReachTheCore) {
  const std::string base = "vehicles: {count: 5, initial_positions: {grid_spacing_m: 1}, biases: {constant_ne_mps: [0, 0]}}\n"
                           "formation: {shape: regular_polygon, side_m: 2}\n";
  const auto edges_of = [](const Graph& g) {
    std::vector<std::pair<int, int>> out;
    for (const Edge& e : g.edges()) out.emplace_back(e.tail + 1, e.head + 1);
    return out;
  };
  EXPECT_EQ(LoadScenarioText(base + "graph: {type: star, center: 3}\n", "x").edges, edges_of(Graph::Star(5, 2)));
  EXPECT_EQ(LoadScenarioText(base + "graph: {type: star}\n", "x").edges, edges_of(Graph::Star(5, 0)));
  EXPECT_EQ(LoadScenarioText(base + "graph: {type: complete}\n", "x").edges, edges_of(Graph::Complete(5)));
  EXPECT_EQ(LoadScenarioText(base + "graph: {type: path}\n", "x").edges, edges_of(Graph::Path(5)));
}

TEST(ScenarioLoaderTest, TimeVaryingBiasesRoundTrip) {
  const Scenario s = LoadBuiltInScenario(
      {"vehicles[0].bias_ne_mps=null", "vehicles[0].bias={kind: sinusoid, initial_ne_mps: [0.1, 0.1], amplitude_ne_mps: [0.02, 0], period_s: 50}"});
  EXPECT_EQ(s.vehicles[0].bias.kind, BiasProfile::Kind::kSinusoid);
  const Scenario again = LoadScenarioText(ScenarioToYaml(s), "x");
  EXPECT_EQ(again.vehicles[0].bias.kind, BiasProfile::Kind::kSinusoid);
  EXPECT_DOUBLE_EQ(again.vehicles[0].bias.period_s, 50.0);
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// The network: block: every key of its table is read and validated with the file's
// line and column; the resolved copy writes the delay actually flown (whole steps of dt_s) and
// says so; no block, no network and no network key in the resolved copy.
const std::string kNetworkYaml = std::string(kReportYaml) + R"(network:
  delay_s: 0.123
  delay_applies_to: neighbours
  loss_probability: 0.25
  range_m: 8
  seed: 42
)";
constexpr int kNetworkLine = 22;  // the line of "network:" (kReportYaml has 21)

TEST(ScenarioLoaderNetworkTest, EveryKeyIsReadAndTheResolvedCopyFliesTheRoundedDelay) {
  const Scenario s = LoadScenarioText(kNetworkYaml, "s.yaml");
  ASSERT_TRUE(s.network);
  EXPECT_EQ(s.network->delay_s, 0.123);
  EXPECT_EQ(s.network->delay_applies_to, "neighbours");
  EXPECT_EQ(s.network->loss_probability, 0.25);
  EXPECT_EQ(s.network->range_m, 8.0);
  EXPECT_EQ(s.network->seed, 42u);
  const std::string resolved = ScenarioToYaml(s);
  EXPECT_NE(resolved.find("delay_s: 0.12\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("# network.delay_s: 0.12 s = 12 steps of dt_s"), std::string::npos) << resolved;
  EXPECT_EQ(DelayRoundingNote(s),
            "network.delay_s 0.123 is not a whole number of steps of dt_s (0.01): flown as 0.12 s (12 steps)");
  const Scenario again = LoadScenarioText(resolved, "resolved.yaml");
  ASSERT_TRUE(again.network);
  EXPECT_EQ(again.network->DelaySteps(again.dt_s), 12);
  EXPECT_EQ(again.network->range_m, 8.0);
  EXPECT_EQ(ScenarioToYaml(again), resolved);  // a resolved scenario resolves to itself
  EXPECT_FALSE(DelayRoundingNote(again));       // already whole steps

  EXPECT_FALSE(LoadScenarioText(kReportYaml, "s.yaml").network);
  EXPECT_EQ(ScenarioToYaml(LoadScenarioText(kReportYaml, "s.yaml")).find("network"), std::string::npos);
  // --set creates the block.
  const Scenario set = LoadScenarioText(kReportYaml, "s.yaml", {"network.delay_s=0.5"});
  ASSERT_TRUE(set.network);
  EXPECT_EQ(set.network->DelaySteps(set.dt_s), 50);
}

TEST(ScenarioLoaderNetworkTest, BadValuesNameFileLineColumnAndKey) {
  const auto edited = [](const std::string& from, const std::string& to) {
    std::string text = kNetworkYaml;
    return text.replace(text.find(from), from.size(), to);
  };
  const std::string at = "s.yaml:" + std::to_string(kNetworkLine + 1);
  EXPECT_EQ(ErrorOf(edited("delay_s: 0.123", "delay_s: -1")).rfind(at + ":12: network.delay_s: must be in [0, 3600], got -1", 0), 0u)
      << ErrorOf(edited("delay_s: 0.123", "delay_s: -1"));
  const std::string at2 = "s.yaml:" + std::to_string(kNetworkLine + 2);
  EXPECT_EQ(ErrorOf(edited("neighbours", "both")).rfind(at2 + ":21: network.delay_applies_to: must be one of relative, neighbours", 0), 0u)
      << ErrorOf(edited("neighbours", "both"));
  const std::string at3 = "s.yaml:" + std::to_string(kNetworkLine + 3);
  EXPECT_EQ(ErrorOf(edited("0.25", "1")).rfind(at3 + ":21: network.loss_probability: must be in [0, 1), got 1", 0), 0u)
      << ErrorOf(edited("0.25", "1"));
  const std::string at4 = "s.yaml:" + std::to_string(kNetworkLine + 4);
  EXPECT_EQ(ErrorOf(edited("range_m: 8", "range_m: 0")).rfind(at4 + ":12: network.range_m: must be in (0, 1e+06], got 0", 0), 0u)
      << ErrorOf(edited("range_m: 8", "range_m: 0"));
  EXPECT_EQ(ErrorOf(edited("seed: 42", "sed: 42")).rfind("s.yaml:" + std::to_string(kNetworkLine + 5) + ":3: network.sed: unknown key (did you mean 'seed'?)", 0), 0u)
      << ErrorOf(edited("seed: 42", "sed: 42"));
  EXPECT_NE(ErrorOf(kReportYaml, {"network.delay_s=1e9"}).find("network.delay_s"), std::string::npos)
      << ErrorOf(kReportYaml, {"network.delay_s=1e9"});
  // The hysteresis: its own range, then against range_m, at its own line and column.
  const std::string at6 = "s.yaml:" + std::to_string(kNetworkLine + 5);
  const std::string hysteresis = edited("seed: 42", "range_hysteresis_m: 8\n  seed: 42");
  EXPECT_EQ(ErrorOf(hysteresis).rfind(at6 + ":23: network.range_hysteresis_m: must be below network.range_m (8), got 8", 0), 0u)
      << ErrorOf(hysteresis);
  const std::string negative = edited("seed: 42", "range_hysteresis_m: -0.5\n  seed: 42");
  EXPECT_EQ(ErrorOf(negative).rfind(at6 + ":23: network.range_hysteresis_m: must be", 0), 0u) << ErrorOf(negative);
  const std::string unranged = edited("  range_m: 8\n", "  range_hysteresis_m: 1\n");
  EXPECT_EQ(ErrorOf(unranged).rfind(at4 + ":23: network.range_hysteresis_m: needs network.range_m", 0), 0u)
      << ErrorOf(unranged);
  EXPECT_EQ(LoadScenarioText(edited("seed: 42", "range_hysteresis_m: 0.5\n  seed: 42"), "s.yaml")
                .network->range_hysteresis_m,
            0.5);
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// controller.law and formation.motion survive the resolved copy (law, reference, leaders by id),
// and a scenario without them writes neither key.
TEST(ScenarioLoaderTest, FormationLawAndMotionReadBackFromTheResolvedYaml) {
  const std::string dir = std::string(FORMSIM_SOURCE_DIR) + "/scenarios/";
  for (const char* stem : {"hexagon-distance", "hexagon-bearing", "leader-follower-line",
                           "triangle-square-path"}) {
    const Scenario s = LoadScenarioFile(dir + stem + ".yaml");
    const std::string once = ScenarioToYaml(s);
    const Scenario again = LoadScenarioText(once, "resolved.yaml");
    EXPECT_EQ(once, ScenarioToYaml(again)) << stem;
    EXPECT_EQ(again.team.law, s.team.law) << stem;
    ASSERT_EQ(again.motion.has_value(), s.motion.has_value()) << stem;
    if (s.motion) {
      EXPECT_EQ(again.motion->leaders, s.motion->leaders) << stem;
      EXPECT_EQ(again.motion->waypoints_ne_m.size(), s.motion->waypoints_ne_m.size()) << stem;
      EXPECT_EQ(again.motion->velocity_ne_mps.has_value(), s.motion->velocity_ne_mps.has_value());
    }
  }
  const Scenario lf = LoadScenarioFile(dir + "leader-follower-line.yaml");
  EXPECT_EQ(lf.motion->leaders, std::vector<int>{0});  // id 1, 0-based
  EXPECT_EQ(LoadScenarioFile(dir + "hexagon-bearing.yaml").team.law, FormationLawKind::kBearing);
  const std::string plain = ScenarioToYaml(LoadScenarioFile(dir + "report-triangle-cycle.yaml"));
  EXPECT_EQ(plain.find("law:"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("motion:"), std::string::npos) << plain;
}

}  // namespace
}  // namespace formsim
