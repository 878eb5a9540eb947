// The network model (core/network.hpp) in a pure core loop: single integrators
// x(k+1) = x(k) + dt u(k), u from ConsensusController::CommandFromEndpointErrors on the network's
// per-endpoint edge errors (the kinematic plant without bias).
//
// Closed forms used:
//  - `relative` delay: u = -k L x(t - tau) converges iff tau < pi / (2 k lambda_max(L))
//    (Olfati-Saber and Murray 2004). With Euler steps dt and d = tau / dt whole steps, each mode
//    of L obeys z^d (z - 1) + a = 0, a = k dt lambda; its roots cross the unit circle at
//    z = e^{i w} with |e^{i w} - 1| = 2 sin(w / 2) = a and d w + (pi / 2 + w / 2) = pi, so the
//    discrete margin is d* = pi / (4 asin(a_max / 2)) - 1/2 steps (= tau* / dt - 1/2 to O(a^2)):
//    stable for d < d*, unstable above.
//  - `neighbours`: u_i = -k sum_j (x_i(t) - x_j(t - tau)). In z: ((z - 1) I + k dt D) X =
//    k dt A z^{-d} X. For |z| >= 1, z != 1, row i of (((z - 1) I + k dt D)^{-1} k dt A z^{-d}) sums
//    (in absolute value) to c_i / |z - (1 - c_i)| with c_i = k dt deg_i; the disc
//    |z - (1 - c)| <= c lies inside the unit disc, touching it only at z = 1, when c <= 1, so the
//    row sums are < 1 and no root lies on or outside the unit circle but z = 1 (consensus): the
//    loop converges for every delay when k dt deg_max <= 1 (continuous time: for every k > 0,
//    the same argument with |s + k d_i| > k d_i for Re s >= 0, s != 0).
#include "formsim/core/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "formsim/core/consensus.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/core/team.hpp"
#include "support/linalg_reference.hpp"

namespace formsim {
namespace {

constexpr double kDt = 0.01;
constexpr double kPi = 3.14159265358979323846;

double LambdaMax(const Graph& g) {
  return testing::SymmetricEigenvalues(g.Laplacian())(g.vehicle_count() - 1);
}

double ContinuousMargin_s(const Graph& g, double k) { return kPi / (2.0 * k * LambdaMax(g)); }

double DiscreteMargin_steps(const Graph& g, double k) {
  return kPi / (4.0 * std::asin(k * kDt * LambdaMax(g) / 2.0)) - 0.5;
}

/// Positions that are not in formation: a fixed irregular pattern (no mode left out).
TeamMatrix Scattered(int n) {
  TeamMatrix p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << std::sin(1.3 * i + 0.4) * 3.0, std::cos(2.1 * i) * 2.0;
  return p;
}

struct LoopResult {
  double initial_error_m = 0.0;   ///< max edge-error norm at t = 0
  double final_error_m = 0.0;     ///< max edge-error norm at the end
  TeamMatrix final_positions_ne_m;
  long messages_lost = 0;
};

/// Runs the delayed consensus on @p graph (zero desired displacements: consensus) for @p steps.
/// Without @p params the perfect network (CommandFromErrors).
LoopResult Fly(const Graph& graph, double k, const std::optional<NetworkParams>& params, long steps,
               TeamMatrix x, const TeamMatrix& delta) {
  ConsensusParams cp;
  cp.gain_per_s = k;
  const ConsensusController ctrl(graph, Formation(graph, delta), cp);
  std::optional<Network> net;
  if (params) {
    net.emplace(graph, *params, kDt);
    net->Reset(x);
  }
  const auto max_error = [&](const TeamMatrix& p) { return ctrl.EdgeErrors(p).rowwise().norm().maxCoeff(); };
  LoopResult r;
  r.initial_error_m = max_error(x);
  for (long s = 0; s < steps; ++s) {
    TeamMatrix u;
    if (net) {
      net->Step(x, delta);
      u = ctrl.CommandFromEndpointErrors(net->head_errors_ne_m(), net->tail_errors_ne_m());
    } else {
      u = ctrl.CommandFromErrors(ctrl.EdgeErrors(x));
    }
    x += kDt * u;
  }
  r.final_error_m = max_error(x);
  r.final_positions_ne_m = x;
  if (net) r.messages_lost = net->messages_lost();
  return r;
}

LoopResult FlyConsensus(const Graph& graph, double k, const std::optional<NetworkParams>& params,
                        long steps) {
  const int n = graph.vehicle_count();
  return Fly(graph, k, params, steps, Scattered(n), TeamMatrix::Zero(graph.edge_count(), 2));
}

NetworkParams Delayed(double delay_s, const std::string& model = "relative") {
  NetworkParams p;
  p.delay_s = delay_s;
  p.delay_applies_to = model;
  return p;
}

struct GraphCase {
  std::string name;
  Graph graph;
};

std::vector<GraphCase> Graphs() {
  return {{"path6", Graph::Path(6)}, {"cycle6", Graph::Cycle(6)}, {"complete5", Graph::Complete(5)},
          {"path4", Graph::Path(4)}};
}

// The issue's number: the 6-cycle's Laplacian has lambda_max = 2 - 2 cos(pi) = 4, so with
// k = 0.2 1/s the margin is pi / 1.6 = 1.963 s.
TEST(NetworkDelayMarginTest, SixCycleMarginIsTheIssuesNumber) {
  EXPECT_NEAR(LambdaMax(Graph::Cycle(6)), 4.0, 1e-12);
  EXPECT_NEAR(ContinuousMargin_s(Graph::Cycle(6), 0.2), 1.963, 5e-4);
  // Euler steps of 0.01 s move it by half a step (file comment): 195.85 steps.
  EXPECT_NEAR(DiscreteMargin_steps(Graph::Cycle(6), 0.2), 1.963495 / kDt - 0.5, 1e-3);
}

// Below the margin (0.8 x) the edge errors converge, above it (1.25 x) they grow, on path, cycle
// and complete graphs and two gains. The slowest mode's rate, from the roots of
// z^d (z - 1) + k dt lambda = 0 (numpy, once), is at least 0.059 1/s in either direction, so over
// 150 s a stable run shrinks by e^-8.9 = 1.4e-4 and an unstable one grows by e^8.9 (less the
// projection of the start on that mode): thresholds 1e-2 and 1e2 are far from both.
TEST(NetworkDelayMarginTest, ConvergesBelowAndGrowsAboveTheMarginOnSeveralGraphsAndGains) {
  const long steps = 15000;
  for (const GraphCase& c : Graphs()) {
    for (double k : {0.2, 0.5}) {
      const double margin = ContinuousMargin_s(c.graph, k);
      SCOPED_TRACE(c.name + " k=" + std::to_string(k) + " margin=" + std::to_string(margin));
      const LoopResult below = FlyConsensus(c.graph, k, Delayed(0.8 * margin), steps);
      const LoopResult above = FlyConsensus(c.graph, k, Delayed(1.25 * margin), steps);
      EXPECT_LT(below.final_error_m, 1e-2 * below.initial_error_m);
      EXPECT_GT(above.final_error_m, 1e2 * above.initial_error_m);
    }
  }
}

/// Whether the delayed consensus grows: the start is the lambda_max mode alone (the others
/// would only add decaying terms), run for 2000 s; compare the largest error in the last 20 s
/// with that in the 20 s before the midpoint. Near the margin the dominant root's rate is
/// about 3e-4 1/s at one step above d* and -1.6e-3 1/s one step below it (cycle, k = 0.2; numpy),
/// so the ratio is e^{+0.28} or e^{-1.6}: growth or decay is unmistakable.
bool Grows(const Graph& graph, double k, long delay_steps) {
  const int n = graph.vehicle_count();
  const Eigen::MatrixXd modes = testing::SymmetricEigenvectors(graph.Laplacian());
  TeamMatrix x(n, 2);
  x.col(0) = modes.col(n - 1);
  x.col(1) = 0.5 * modes.col(n - 1);
  ConsensusParams cp;
  cp.gain_per_s = k;
  const TeamMatrix delta = TeamMatrix::Zero(graph.edge_count(), 2);
  const ConsensusController ctrl(graph, Formation(graph, delta), cp);
  Network net(graph, Delayed(static_cast<double>(delay_steps) * kDt), kDt);
  net.Reset(x);
  const long steps = 200000;
  const long window = 2000;
  double mid = 0.0;
  double end = 0.0;
  for (long t = 0; t < steps; ++t) {
    net.Step(x, delta);
    x += kDt * ctrl.CommandFromEndpointErrors(net.head_errors_ne_m(), net.tail_errors_ne_m());
    const double size = x.cwiseAbs().maxCoeff();
    if (t >= steps / 2 - window && t < steps / 2) mid = std::max(mid, size);
    if (t >= steps - window) end = std::max(end, size);
  }
  return end > mid;
}

// The margin measured by bisection on the delay, in whole steps, is the discrete closed form:
// the largest stable delay is floor(d*) steps (cycle k = 0.2: 195 steps = 1.95 s against the
// continuous 1.963 s; path k = 0.5: 83 steps against 0.842 s).
TEST(NetworkDelayMarginTest, MarginMeasuredByBisectionIsTheDiscreteClosedForm) {
  struct Case {
    Graph graph;
    double k;
  };
  for (const Case& c : {Case{Graph::Cycle(6), 0.2}, Case{Graph::Path(6), 0.5}}) {
    long stable = 0;
    long unstable = 400;
    ASSERT_TRUE(Grows(c.graph, c.k, unstable));
    while (unstable - stable > 1) {
      const long mid = (stable + unstable) / 2;
      (Grows(c.graph, c.k, mid) ? unstable : stable) = mid;
    }
    const double d_star = DiscreteMargin_steps(c.graph, c.k);
    std::cout << "measured margin: " << stable << " steps stable, " << unstable
              << " unstable (dt " << kDt << " s); discrete closed form " << d_star
              << " steps; continuous " << ContinuousMargin_s(c.graph, c.k) << " s\n";
    EXPECT_EQ(stable, static_cast<long>(std::floor(d_star)));
  }
}

// The `neighbours` model converges for every delay when k dt deg_max <= 1 (file comment): at
// 0.8, 1.25 and 5 times the relative model's margin, where the relative model diverges for the
// last two. Its slowest rate falls with the delay (about k lambda_2 / (1 + k deg tau)): at 5 x
// the cycle's margin about 0.04 1/s, so 400 s shrink the errors by e^-16; threshold 1e-2.
TEST(NetworkNeighboursModelTest, ConvergesForEveryDelayWhenTheGainIsSmallEnough) {
  const long steps = 40000;
  for (const GraphCase& c : Graphs()) {
    for (double k : {0.2, 0.5}) {
      int max_degree = 0;
      for (const auto& adj : c.graph.adjacency()) max_degree = std::max(max_degree, static_cast<int>(adj.size()));
      ASSERT_LE(k * kDt * max_degree, 1.0);
      const double margin = ContinuousMargin_s(c.graph, k);
      for (double factor : {0.8, 1.25, 5.0}) {
        SCOPED_TRACE(c.name + " k=" + std::to_string(k) + " x" + std::to_string(factor));
        const LoopResult r = FlyConsensus(c.graph, k, Delayed(factor * margin, "neighbours"), steps);
        EXPECT_LT(r.final_error_m, 1e-2 * r.initial_error_m);
      }
    }
  }
}

// With a delay of zero and no loss or range, the network is the perfect one to the bit: both
// endpoints see B^T p - delta computed with the same operations.
TEST(NetworkTest, ZeroDelayIsThePerfectNetworkToTheBit) {
  const Graph g = Graph::Path(5);  // a tree: any displacements are consistent
  TeamMatrix delta(4, 2);
  for (int j = 0; j < 4; ++j) delta.row(j) << std::cos(0.7 * j), std::sin(0.3 * j);
  const LoopResult perfect = Fly(g, 0.3, std::nullopt, 3000, Scattered(5), delta);
  const LoopResult network = Fly(g, 0.3, NetworkParams{}, 3000, Scattered(5), delta);
  EXPECT_TRUE(perfect.final_positions_ne_m == network.final_positions_ne_m)
      << (perfect.final_positions_ne_m - network.final_positions_ne_m);
}

// The delay line: with d steps, the relative model's endpoints see exactly p(k - d) (the start
// before t = 0), and the neighbours model the own position now.
TEST(NetworkTest, EndpointsSeeThePositionsDStepsOld) {
  const Graph g(2, {{0, 1}});
  const TeamMatrix delta = TeamMatrix::Zero(1, 2);
  for (const std::string model : {"relative", "neighbours"}) {
    Network net(g, Delayed(3 * kDt, model), kDt);
    ASSERT_EQ(net.delay_steps(), 3);
    const auto at = [](int k) { return (TeamMatrix(2, 2) << 0.0, 0.0, 10.0 + k, 20.0 + 2 * k).finished(); };
    net.Reset(at(-1));  // the history before t = 0
    for (int k = 0; k < 8; ++k) {
      net.Step(at(k), delta);
      const TeamMatrix sent = k >= 3 ? at(k - 3) : at(-1);
      const Eigen::RowVector2d old_rel = sent.row(1) - sent.row(0);
      const Eigen::RowVector2d head_expect = model == "relative" ? old_rel : Eigen::RowVector2d(at(k).row(1) - sent.row(0));
      const Eigen::RowVector2d tail_expect = model == "relative" ? old_rel : Eigen::RowVector2d(sent.row(1) - at(k).row(0));
      EXPECT_TRUE(net.head_errors_ne_m().row(0) == head_expect) << model << " k=" << k;
      EXPECT_TRUE(net.tail_errors_ne_m().row(0) == tail_expect) << model << " k=" << k;
    }
  }
}

// Delay that is not a whole number of steps is rounded.
TEST(NetworkTest, DelayIsRoundedToWholeSteps) {
  EXPECT_EQ(Network(Graph::Path(2), Delayed(0.0149), kDt).delay_steps(), 1);
  EXPECT_EQ(Network(Graph::Path(2), Delayed(0.0151), kDt).delay_steps(), 2);
  EXPECT_DOUBLE_EQ(Network(Graph::Path(2), Delayed(1.8049), kDt).delay_used_s(), 180 * kDt);
}

// Loss 0.5 on a delayed 6-cycle: still converges, the seed fixes the run (same seed: the same
// positions to the bit; another seed: different), and the number lost is binomial(2 M steps, p):
// within 5 standard deviations of the mean.
TEST(NetworkLossTest, HalfTheMessagesLostStillConvergesAndTheSeedFixesTheRun) {
  const Graph g = Graph::Cycle(6);
  NetworkParams p = Delayed(0.5);
  p.loss_probability = 0.5;
  const long steps = 15000;
  p.seed = 7;
  const LoopResult a = FlyConsensus(g, 0.2, p, steps);
  const LoopResult b = FlyConsensus(g, 0.2, p, steps);
  p.seed = 8;
  const LoopResult c = FlyConsensus(g, 0.2, p, steps);
  EXPECT_LT(a.final_error_m, 1e-2 * a.initial_error_m);
  EXPECT_LT(c.final_error_m, 1e-2 * c.initial_error_m);
  EXPECT_TRUE(a.final_positions_ne_m == b.final_positions_ne_m);
  EXPECT_FALSE(a.final_positions_ne_m == c.final_positions_ne_m);
  EXPECT_NE(a.messages_lost, c.messages_lost);
  const double messages = 2.0 * g.edge_count() * steps;
  EXPECT_NEAR(static_cast<double>(a.messages_lost), 0.5 * messages, 5.0 * std::sqrt(messages * 0.25));
}

// A range that keeps every link up gives the perfect network's result to the bit.
TEST(NetworkRangeTest, RangeThatKeepsEveryLinkUpEqualsThePerfectNetwork) {
  const Graph g = Graph::Cycle(6);
  NetworkParams p;
  p.range_m = 100.0;  // the scattered start spans under 8 m; consensus only shrinks it
  const TeamMatrix delta = TeamMatrix::Zero(6, 2);
  const LoopResult perfect = Fly(g, 0.2, std::nullopt, 5000, Scattered(6), delta);
  const LoopResult ranged = Fly(g, 0.2, p, 5000, Scattered(6), delta);
  EXPECT_TRUE(perfect.final_positions_ne_m == ranged.final_positions_ne_m);
}

// Links out of range are down and contribute nothing; the graph of up links gives links_up,
// connectivity and lambda_2 (closed forms: a path of 3 has lambda_2 = 1, a split graph 0).
TEST(NetworkRangeTest, LinksOutOfRangeAreDownAndTheConnectivityFollows) {
  const Graph g = Graph::Path(3);  // edges 0-1, 1-2
  NetworkParams p;
  p.range_m = 5.0;
  Network net(g, p, kDt);
  const TeamMatrix delta = (TeamMatrix(2, 2) << 1.0, 0.0, 1.0, 0.0).finished();
  TeamMatrix x = (TeamMatrix(3, 2) << 0.0, 0.0, 4.0, 0.0, 8.0, 0.0).finished();
  net.Reset(x);
  net.Step(x, delta);
  EXPECT_EQ(net.links_up(), 2);
  EXPECT_TRUE(net.connected());
  ASSERT_TRUE(net.lambda2());
  EXPECT_NEAR(*net.lambda2(), 1.0, 1e-12);
  x(2, 0) = 9.5;  // vehicle 3 leaves vehicle 2's range
  net.Step(x, delta);
  EXPECT_EQ(net.links_up(), 1);
  EXPECT_FALSE(net.link_up(1));
  EXPECT_FALSE(net.connected());
  EXPECT_EQ(*net.lambda2(), 0.0);
  EXPECT_TRUE(net.head_errors_ne_m().row(1).isZero(0.0));
  EXPECT_TRUE(net.tail_errors_ne_m().row(1).isZero(0.0));
  EXPECT_TRUE(net.head_errors_ne_m().row(0) == Eigen::RowVector2d(3.0, 0.0));
  EXPECT_EQ(net.steps_disconnected(), 1);
  EXPECT_EQ(*net.min_lambda2(), 0.0);
  x(2, 0) = 8.0;  // back in range: up again
  net.Step(x, delta);
  EXPECT_EQ(net.links_up(), 2);
  EXPECT_NEAR(*net.lambda2(), 1.0, 1e-12);
  EXPECT_TRUE(net.tail_errors_ne_m().row(1) == Eigen::RowVector2d(3.0, 0.0));
}

// A link that comes back into range contributes only once a message has arrived on it: with
// every message lost, it stays silent.
TEST(NetworkRangeTest, LinkBackInRangeWaitsForAMessage) {
  const Graph g(2, {{0, 1}});
  NetworkParams p;
  p.range_m = 5.0;
  p.loss_probability = 0.999999;
  Network net(g, p, kDt);
  const TeamMatrix delta = TeamMatrix::Zero(1, 2);
  TeamMatrix x = (TeamMatrix(2, 2) << 0.0, 0.0, 3.0, 0.0).finished();
  net.Reset(x);
  net.Step(x, delta);  // lost, but the history before t = 0 counts as received
  EXPECT_TRUE(net.head_errors_ne_m().row(0) == Eigen::RowVector2d(3.0, 0.0));
  x(1, 0) = 6.0;
  net.Step(x, delta);
  x(1, 0) = 3.0;
  net.Step(x, delta);
  EXPECT_TRUE(net.link_up(0));
  EXPECT_TRUE(net.head_errors_ne_m().row(0).isZero(0.0));
  EXPECT_EQ(net.messages_lost(), 4);  // the two steps in range, both directions
}

// Drawing for every link at every step, in range or not, keeps the draw sequence (and so the
// losses on links that stay up) independent of range.
TEST(NetworkLossTest, RangeDoesNotShiftTheDrawSequence) {
  const Graph g(3, {{0, 1}, {1, 2}});
  NetworkParams p;
  p.loss_probability = 0.5;
  p.seed = 3;
  NetworkParams ranged = p;
  ranged.range_m = 5.0;
  Network a(g, p, kDt);
  Network b(g, ranged, kDt);
  const TeamMatrix delta = TeamMatrix::Zero(2, 2);
  TeamMatrix x = (TeamMatrix(3, 2) << 0.0, 0.0, 1.0, 0.0, 20.0, 0.0).finished();  // link 1-2 out
  a.Reset(x);
  b.Reset(x);
  for (int k = 0; k < 200; ++k) {
    x(0, 1) = 0.01 * k;  // vehicle 0 moves, so a received message differs from a held one
    a.Step(x, delta);
    b.Step(x, delta);
    ASSERT_TRUE(a.head_errors_ne_m().row(0) == b.head_errors_ne_m().row(0)) << k;
    ASSERT_TRUE(a.tail_errors_ne_m().row(0) == b.tail_errors_ne_m().row(0)) << k;
  }
}

// The range gate's hysteresis: a pair that hovers at the range (4.9, 5.1, 4.9, ... m against
// 5 m) makes its link flap at every step with one threshold; with 0.5 m of hysteresis the link
// goes down once and comes back only within 4.5 m. Without hysteresis the link follows the
// distance; with it, the state machine below.
TEST(NetworkRangeTest, HysteresisStopsALinkFlappingAtTheRange) {
  const Graph g(2, {{0, 1}});
  const TeamMatrix delta = TeamMatrix::Zero(1, 2);
  const std::vector<double> distances = {4.9, 5.1, 4.9, 5.1, 4.9, 4.6, 4.5, 4.9, 5.0, 5.1, 4.4};
  for (const double h : {0.0, 0.5}) {
    NetworkParams p;
    p.range_m = 5.0;
    p.range_hysteresis_m = h;
    Network net(g, p, kDt);
    TeamMatrix x = TeamMatrix::Zero(2, 2);
    net.Reset(x);
    bool expected = true;
    int changes = 0;
    for (size_t k = 0; k < distances.size(); ++k) {
      x(1, 0) = distances[k];
      net.Step(x, delta);
      const bool next = expected ? distances[k] <= 5.0 : distances[k] <= 5.0 - h;
      changes += next != expected ? 1 : 0;
      expected = next;
      ASSERT_EQ(net.link_up(0), expected) << "h " << h << ", step " << k << ", " << distances[k] << " m";
      EXPECT_EQ(net.links_up(), expected ? 1 : 0);
    }
    // One threshold: down at every 5.1 (three times) and up again after each: 6 changes. With
    // the hysteresis: down at the first 5.1, up at 4.5, down at the last 5.1, up at 4.4.
    EXPECT_EQ(changes, h == 0.0 ? 6 : 4) << h;
  }
}

TEST(NetworkTest, ParametersOutOfRangeAreRefusedByName) {
  const auto refuses = [](NetworkParams p, const std::string& key) {
    try {
      Network(Graph::Path(2), p, kDt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  NetworkParams p;
  p.delay_s = -1.0;
  EXPECT_TRUE(refuses(p, "network.delay_s"));
  p = {};
  p.delay_applies_to = "both";
  EXPECT_TRUE(refuses(p, "network.delay_applies_to"));
  p = {};
  p.loss_probability = 1.0;
  EXPECT_TRUE(refuses(p, "network.loss_probability"));
  p = {};
  p.range_m = 0.0;
  EXPECT_TRUE(refuses(p, "network.range_m"));
  p = {};
  p.range_hysteresis_m = 1.0;  // without a range
  EXPECT_TRUE(refuses(p, "network.range_hysteresis_m"));
  p.range_m = 1.0;  // not below the range
  EXPECT_TRUE(refuses(p, "network.range_hysteresis_m"));
  p.range_hysteresis_m = -0.1;
  EXPECT_TRUE(refuses(p, "network.range_hysteresis_m"));
  p.range_hysteresis_m = 0.9;
  EXPECT_FALSE(refuses(p, "network"));
}

// The engagement rule uses each vehicle's own position and its own command, never a neighbour's,
// and a vehicle that has not engaged gets no formation command: so a network delay cannot move an
// engagement. The same team with and without a 1 s delay (fixture of two vehicles whose filters
// settle at different steps) engages at the same instants, and only afterwards do they differ.
TEST(NetworkTeamTest, DelayDoesNotMoveTheEngagement) {
  const Graph graph(2, {{0, 1}});
  const TeamMatrix delta = (TeamMatrix(1, 2) << 1.0, -0.5).finished();
  TeamParams params;
  params.controller.gain_per_s = 0.5;
  params.estimator.fuse_every = 3;
  params.engagement.min_time_s = 1.0;
  params.engagement.bias_rate_threshold_mps2 = 1e-6;
  const auto make = [&] {
    return FormationTeam(ConsensusController(graph, Formation(graph, delta), params.controller), params);
  };
  FormationTeam plain = make();
  FormationTeam delayed = make();
  delayed.SetNetwork(Network(graph, Delayed(1.0), 0.1));
  const TeamMatrix b = (TeamMatrix(2, 2) << 0.1, 0.1, -0.05, -0.05).finished();
  TeamMatrix y_plain = (TeamMatrix(2, 2) << 0.0, 0.0, 2.0, 1.0).finished();
  TeamMatrix y_delayed = y_plain;
  plain.Reset(y_plain);
  delayed.Reset(y_delayed);
  bool differed = false;
  for (long k = 0; k < 200; ++k) {
    const double t = 0.1 * k;
    y_plain += 0.1 * (plain.Command(k, t, y_plain) + b);
    y_delayed += 0.1 * (delayed.Command(k, t, y_delayed) + b);
    plain.Predict(0.1);
    delayed.Predict(0.1);
    differed = differed || !(y_plain == y_delayed);
  }
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(plain.engage_time_s(i));
    EXPECT_EQ(plain.engage_time_s(i), delayed.engage_time_s(i)) << i;
  }
  EXPECT_NE(*plain.engage_time_s(0), *plain.engage_time_s(1));  // the rule really ran per vehicle
  EXPECT_TRUE(differed);  // and the delay did act on the formation afterwards
}

}  // namespace
}  // namespace formsim
