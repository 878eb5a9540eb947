#include "formsim/core/consensus.hpp"

#include <cmath>
#include <random>

#include "support/linalg_reference.hpp"
#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

TeamMatrix RandomPositions(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  TeamMatrix p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng);
  return p;
}

ConsensusController Make(const Graph& g, const TeamMatrix& target, double k) {
  return ConsensusController(g, Formation::FromPositions(g, target), ConsensusParams{k});
}

TEST(ConsensusTest, CommandEqualsDenseFormulaOfEquation18) {
  const Graph g(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}});
  const ConsensusController c = Make(g, RandomPositions(4, 1), 0.7);
  const TeamMatrix p = RandomPositions(4, 2);
  const Eigen::MatrixXd B = g.IncidenceMatrix();
  const Eigen::MatrixXd delta = c.formation().displacements_ne_m();
  const Eigen::MatrixXd e = B.transpose() * p - delta;                 // eq. 16, both axes
  const Eigen::MatrixXd u = -0.7 * B * e;                              // eq. 18/25
  EXPECT_TRUE(MatricesNear(e, c.EdgeErrors(p), 1e-12));
  EXPECT_TRUE(MatricesNear(u, c.Command(p), 1e-12));
  EXPECT_NEAR(ConsensusController::Lyapunov(c.EdgeErrors(p)), 0.5 * e.squaredNorm(), 1e-9);
}

TEST(ConsensusTest, CommandIsZeroInFormationAndSumsToZero) {
  const Graph g(3, {{0, 2}, {2, 1}});
  const TeamMatrix target = RandomPositions(3, 3);
  const ConsensusController c = Make(g, target, 0.015);
  const TeamMatrix shifted = target.rowwise() + Eigen::RowVector2d(5.0, -2.0);
  EXPECT_TRUE(MatricesNear(TeamMatrix::Zero(3, 2), c.Command(shifted), 1e-12));
  // 1^T B = 0: the command never moves the centroid.
  const TeamMatrix u = c.Command(RandomPositions(3, 4));
  EXPECT_NEAR(u.col(0).sum(), 0.0, 1e-12);
  EXPECT_NEAR(u.col(1).sum(), 0.0, 1e-12);
}

struct Family {
  std::string name;
  Graph graph;
};

std::vector<Family> Families() {
  std::vector<Family> out;
  for (int n = 3; n <= 12; ++n) {
    std::vector<Edge> path, cycle, complete;
    for (int i = 0; i + 1 < n; ++i) path.push_back({i, i + 1});
    cycle = path;
    cycle.push_back({n - 1, 0});
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) complete.push_back({i, j});
    out.push_back({"path" + std::to_string(n), Graph(n, path)});
    out.push_back({"cycle" + std::to_string(n), Graph(n, cycle)});
    out.push_back({"complete" + std::to_string(n), Graph(n, complete)});
  }
  return out;
}

// With the bias compensated exactly (p_dot = u), e_dot = -k B^T B e: the edge error decays at
// k * lambda_2(L) once the faster modes have died out, and V never increases (eq. 23).
TEST(ConsensusTest, EdgeErrorDecaysAtKTimesAlgebraicConnectivityForEveryFamily) {
  const double k = 1.0, dt = 0.01;
  for (const Family& f : Families()) {
    SCOPED_TRACE(f.name);
    const int n = f.graph.vehicle_count();
    const ConsensusController c = Make(f.graph, RandomPositions(n, 10), k);
    const Eigen::VectorXd eigenvalues = testing::SymmetricEigenvalues(f.graph.Laplacian());
    const double lambda2 = eigenvalues(1);
    // First eigenvalue above lambda_2 (cycles repeat lambda_2); its mode must have died out.
    double lambda_next = lambda2;
    for (int i = 2; i < n; ++i) {
      if (eigenvalues(i) > lambda2 + 1e-9) {
        lambda_next = eigenvalues(i);
        break;
      }
    }
    const double gap = lambda_next > lambda2 ? lambda_next - lambda2 : 1.0;
    // Long enough for the next mode to fade by exp(-20), short enough that e stays far above
    // rounding (exp(-15) of its start).
    const double T = std::min(20.0 / (k * gap), 15.0 / (k * lambda2));
    const long steps = std::lround(T / dt);
    const long window = std::lround(1.0 / dt);
    TeamMatrix p = RandomPositions(n, 11);
    double v_prev = ConsensusController::Lyapunov(c.EdgeErrors(p));
    double norm_at_window_start = 0.0;
    for (long s = 1; s <= steps; ++s) {
      p += dt * c.Command(p);
      const double v = ConsensusController::Lyapunov(c.EdgeErrors(p));
      ASSERT_LE(v, v_prev * (1.0 + 1e-12)) << "V increased at step " << s;
      v_prev = v;
      if (s == steps - window) norm_at_window_start = c.EdgeErrors(p).norm();
    }
    const double measured = -std::log(c.EdgeErrors(p).norm() / norm_at_window_start) / (window * dt);
    const double expected = -std::log(1.0 - k * lambda2 * dt) / dt;  // explicit Euler of the mode
    EXPECT_NEAR(measured, expected, 1e-5 * expected);
    EXPECT_NEAR(expected, k * lambda2, k * lambda2 * k * lambda2 * dt);  // = k lambda_2 to O(dt)
  }
}

// Without compensation p_dot = u + b with a constant b (N x 2): 1^T B = 0 gives a centroid velocity
// of exactly mean(b), and e_dot = -k B^T B e + B^T b settles at e* = (1/k) B^T L^+ b. The
// Euler recursion e <- e + dt (-k B^T B e + B^T b) has the same fixed point, so the
// only residual is the transient, exp(-k lambda_2 T) ~ exp(-30) of the start.
TEST(ConsensusTest, UncompensatedBiasGivesTheClosedFormDriftAndShapeErrorForEveryFamily) {
  const double k = 1.0, dt = 0.05;  // k lambda_max dt <= 0.6 < 2 (complete graph of 12: 12)
  for (const Family& f : Families()) {
    SCOPED_TRACE(f.name);
    const int n = f.graph.vehicle_count();
    const ConsensusController c = Make(f.graph, RandomPositions(n, 20), k);
    const TeamMatrix b = 0.01 * RandomPositions(n, 21);  // different per vehicle and axis, m/s
    const Eigen::MatrixXd B = f.graph.IncidenceMatrix();
    const Eigen::MatrixXd L = f.graph.Laplacian();
    const Eigen::MatrixXd L_pinv = testing::PseudoInverse(L);
    const Eigen::MatrixXd expected_e = (1.0 / k) * B.transpose() * L_pinv * b;
    const double lambda2 = testing::SymmetricEigenvalues(L)(1);
    const long steps = std::lround(30.0 / (k * lambda2) / dt);
    TeamMatrix p = RandomPositions(n, 22);
    const Eigen::RowVector2d centroid0 = p.colwise().mean();
    for (long s = 0; s < steps; ++s) p += dt * (c.Command(p) + b);
    const Eigen::RowVector2d drift = (p.colwise().mean() - centroid0) / (steps * dt);
    // Observed residuals: drift below 1e-15 m/s, shape up to 4e-13 m (transient and rounding).
    EXPECT_TRUE(MatricesNear(b.colwise().mean(), drift, 1e-14));
    EXPECT_TRUE(MatricesNear(expected_e, c.EdgeErrors(p), 1e-11));
    EXPECT_GT(expected_e.norm(), 1e-3);  // the distortion is there to be checked
  }
}

TEST(ConsensusTest, NegativeGainIsRejected) {
  const Graph g(2, {{0, 1}});
  EXPECT_THROW(Make(g, TeamMatrix::Zero(2, 2), -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
