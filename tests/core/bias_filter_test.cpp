#include "formsim/core/bias_filter.hpp"

#include <random>
#include <cmath>
#include <limits>
#include <vector>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

// A vehicle that obeys eq. 1 exactly, commanded u = -b_hat: the filter's model is right.
struct Loop {
  Vector2d p = Vector2d(1.0, 1.2);
  Vector2d bias;
  double noise_std_m = 0.0;
  std::mt19937_64 rng{7};

  template <typename Filter>
  void Run(Filter& f, int fuse_every, double dt, long steps) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (long k = 0; k <= steps; ++k) {
      if (k > 0 && k % fuse_every == 0) {
        f.Fuse(p + noise_std_m * Vector2d(n(rng), n(rng)));
      }
      const Vector2d u = -f.bias_ne_mps();
      f.Predict(u, dt);
      p += dt * (u + bias);
    }
  }
};

TEST(BiasFilterTest, OnePredictionMatchesEquations2And5) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d(1.0, 2.0));
  const double dt = 0.01;
  f.Predict(Vector2d(0.5, -0.25), dt);
  Eigen::Vector3d q_expected(1.0 + dt * 0.5, 2.0 - dt * 0.25, 0.0);
  Eigen::Matrix3d F;
  F << 1, 0, dt, 0, 1, dt, 0, 0, 1;
  Eigen::Matrix<double, 3, 2> G;
  G << dt, 0, 0, dt, 0, 0;
  const Eigen::Matrix3d P_expected = F * F.transpose() + G * (1e-4 * Eigen::Matrix2d::Identity()) * G.transpose();
  EXPECT_TRUE(MatricesNear(q_expected, f.state(), 1e-15));
  EXPECT_TRUE(MatricesNear(P_expected, f.covariance(), 1e-15));
}

TEST(BiasFilterTest, OneFusionMatchesEquations11To13) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d::Zero());
  f.Predict(Vector2d::Zero(), 0.1);
  const Eigen::Matrix3d P = f.covariance();
  Eigen::Matrix<double, 2, 3> H;
  H << 1, 0, 0, 0, 1, 0;
  const Eigen::Matrix2d R = 1e-4 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 3, 2> K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  const Vector2d y(0.01, 0.02);
  const Eigen::Vector3d q_expected = K * y;
  const Eigen::Matrix3d P_expected = P - K * H * P;
  const FusionResult r = f.Fuse(y);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(MatricesNear(q_expected, f.state(), 1e-12));
  EXPECT_TRUE(MatricesNear(P_expected, f.covariance(), 1e-12));
}

TEST(BiasFilterTest, SharedBiasConvergesOnNoiseFreeMeasurements) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d(1.0, 1.2));
  Loop loop;
  loop.bias = Vector2d(0.1, 0.1);
  loop.Run(f, 10, 0.01, 6000);  // 60 s
  // Observed residual ~1e-9 m/s; 1e-6 leaves a wide margin.
  EXPECT_NEAR(f.bias_ne_mps()(0), 0.1, 1e-6);
  EXPECT_EQ(f.fusions_rejected(), 0);
}

TEST(BiasFilterTest, SharedBiasConvergesOnNoisyMeasurements) {
  BiasFilterParams params;
  params.measurement_covariance_diag = Vector2d(0.05 * 0.05, 0.05 * 0.05);
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d(1.0, 1.2));
  Loop loop;
  loop.bias = Vector2d(0.1, 0.1);
  loop.noise_std_m = 0.05;
  loop.Run(f, 10, 0.01, 40000);  // 400 s
  // With 4000 fusions of 5 cm noise the estimate's standard deviation is about 1e-4 m/s
  // (sqrt of P_bb); 2e-3 is many sigmas.
  EXPECT_NEAR(f.bias_ne_mps()(0), 0.1, 2e-3);
  EXPECT_LT(std::sqrt(f.covariance()(2, 2)), 1e-3);
}

TEST(BiasFilterTest, PerAxisFilterSeparatesTheAxes) {
  BiasFilterParams params;
  params.axes = BiasAxes::kPerAxis;
  BiasKalmanFilter<2> f(params);
  f.Reset(Vector2d(0.0, 0.0));
  Loop loop;
  loop.bias = Vector2d(0.1, -0.05);
  loop.Run(f, 10, 0.01, 6000);
  EXPECT_TRUE(MatricesNear(Vector2d(0.1, -0.05), f.bias_ne_mps(), 1e-6));
}

TEST(BiasFilterTest, NonPositiveDefiniteFusionIsRejectedAndCounted) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d::Zero());
  // Position variances so large that P - K H P cancels to zero in double precision.
  BiasKalmanFilter<1>::Covariance P = BiasKalmanFilter<1>::Covariance::Zero();
  P.diagonal() << 1e40, 1e40, 1.0;
  f.set_covariance(P);
  const auto before = f.state();
  const FusionResult r = f.Fuse(Vector2d(1.0, 1.0));
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(f.fusions_rejected(), 1);
  EXPECT_TRUE(MatricesNear(before, f.state(), 0.0));
  EXPECT_TRUE(MatricesNear(P, f.covariance(), 0.0));
}

TEST(BiasFilterTest, InvalidParametersNameTheirKey) {
  BiasFilterParams params;
  params.measurement_covariance_diag = Vector2d(1e-4, -1.0);
  try {
    BiasKalmanFilter<1> f(params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("estimator.measurement_covariance_diag"), std::string::npos);
  }
  params = BiasFilterParams{};
  params.fuse_every = 0;
  EXPECT_THROW(BiasKalmanFilter<1>{params}, std::invalid_argument);
  params = BiasFilterParams{};
  params.initial_covariance_diag = Eigen::Vector4d(1, 1, 1, 1);  // 4 entries: per-axis only
  EXPECT_THROW(BiasKalmanFilter<1>{params}, std::invalid_argument);
  params.axes = BiasAxes::kPerAxis;
  EXPECT_NO_THROW(BiasKalmanFilter<2>{params});
}

TEST(BiasFilterTest, VariantDispatchesToTheChosenModel) {
  BiasFilterParams params;
  EXPECT_EQ(BiasFilter(params).state_dim(), 3);
  params.axes = BiasAxes::kPerAxis;
  EXPECT_EQ(BiasFilter(params).state_dim(), 4);
}

// The NEES is e^T P^-1 e: against the closed form for a diagonal P (sum of e_i^2 / P_ii), and
// against Eigen's explicit inverse for full positive-definite P of 3 and 4 states (an error of a
// few ulp from the Cholesky factor's rounding, far below 1e-12). A P that is not positive
// definite has no Cholesky factor: it takes the LDLT, whose e^T x for P x = e it must equal
// exactly (P singular along a direction e has none of; a negative pivot is still solved).
template <typename Filter>
void CheckNeesAgainstInverse(std::mt19937_64& rng) {
  using Covariance = typename Filter::Covariance;
  using State = typename Filter::State;
  constexpr int n = Filter::kStateDim;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Covariance A;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = u(rng);
    }
    // Scales from 1e-8 to 1: the report's P ranges over about that.
    const double scale = std::pow(10.0, -8.0 * (trial % 5) / 4.0);
    const Covariance P = scale * (A * A.transpose() + 0.1 * Covariance::Identity());
    State e;
    for (int i = 0; i < n; ++i) e(i) = u(rng) * std::sqrt(scale);
    const typename Filter::NeesFactor f(P);
    ASSERT_TRUE(f.cholesky()) << "trial " << trial;
    const double expected = e.dot(P.inverse() * e);
    EXPECT_NEAR(f.Nees(e), expected, 1e-12 * expected) << "trial " << trial;
  }
}

TEST(BiasFilterTest, NeesIsTheErrorsMahalanobisSquare) {
  using Shared = BiasKalmanFilter<1>;
  using PerAxis = BiasKalmanFilter<2>;
  const Eigen::Vector3d diag(4e-4, 1e-4, 2.5e-7);
  const Shared::NeesFactor d(Shared::Covariance(diag.asDiagonal()));
  const Eigen::Vector3d e(0.02, -0.01, 1e-3);
  EXPECT_NEAR(d.Nees(e), 0.02 * 0.02 / 4e-4 + 0.01 * 0.01 / 1e-4 + 1e-6 / 2.5e-7, 1e-13);
  std::mt19937_64 rng(11);
  CheckNeesAgainstInverse<Shared>(rng);
  CheckNeesAgainstInverse<PerAxis>(rng);

  // Not positive definite: singular (third state unobserved), and indefinite.
  Shared::Covariance singular = Shared::Covariance::Zero();
  singular(0, 0) = 1e-4;
  singular(1, 1) = 2e-4;
  const Eigen::Vector3d in_range(0.01, 0.02, 0.0);
  const Shared::NeesFactor s(singular);
  EXPECT_FALSE(s.cholesky());
  EXPECT_EQ(s.Nees(in_range), in_range.dot(singular.ldlt().solve(in_range)));
  EXPECT_NEAR(s.Nees(in_range), 1.0 + 2.0, 1e-12);
  Shared::Covariance indefinite = Shared::Covariance::Identity();
  indefinite(2, 2) = -1.0;
  const Shared::NeesFactor i(indefinite);
  EXPECT_FALSE(i.cholesky());
  EXPECT_EQ(i.Nees(e), e.dot(indefinite.ldlt().solve(e)));
}

// Property: a BiasFilterBank, which computes P, the gain and P's factorisation once for the
// filters that share them, leaves every filter exactly (to the bit: tolerance 0) as its own
// Predict / Fuse / Nees would, in both models, with a filter of another model in the team (whose
// P must not be taken from the lead), one of the same model whose P differs (it fused once on its
// own before: its P must not be taken either) and with different data per vehicle.
TEST(BiasFilterTest, BankPredictionFusionAndNeesEqualEachFiltersOwn) {
  for (const BiasAxes axes : {BiasAxes::kShared, BiasAxes::kPerAxis}) {
    BiasFilterParams params;
    params.axes = axes;
    BiasFilterParams other = params;
    other.input_covariance_diag = Vector2d(4e-4, 1e-4);
    other.bias_process_noise_psd = 1e-6;
    std::vector<BiasFilter> filters = {BiasFilter(params), BiasFilter(params), BiasFilter(other),
                                       BiasFilter(params), BiasFilter(params)};
    const int n = static_cast<int>(filters.size());
    TeamMatrix p(n, 2), u(n, 2), b_true(n, 2);
    for (int i = 0; i < n; ++i) p.row(i) = Eigen::RowVector2d(0.3 * i, -0.2 * i);
    for (int i = 0; i < n; ++i) filters[static_cast<size_t>(i)].Reset(p.row(i).transpose());
    filters.back().Fuse(p.row(n - 1).transpose());  // the same model, another P
    std::vector<BiasFilter> alone = filters;
    BiasFilterBank bank(filters);
    EXPECT_EQ(bank.sharing_count(), 3);  // the lead and filters 1 and 3
    std::vector<double> nis(static_cast<size_t>(n), -1.0), nees;
    const Eigen::RowVector2d bias(0.1, -0.05);
    for (int i = 0; i < n; ++i) b_true.row(i) = Eigen::RowVector2d(0.3 - 0.05 * i, 0.1);
    for (long k = 0; k <= 2000; ++k) {
      if (k > 0 && k % 10 == 0) {
        bank.Fuse(p, nis);
        for (int i = 0; i < n; ++i) {
          const double own = alone[static_cast<size_t>(i)].Fuse(p.row(i).transpose()).nis;
          ASSERT_EQ(nis[static_cast<size_t>(i)], own) << "step " << k << ", vehicle " << i;
        }
      }
      for (int i = 0; i < n; ++i) {
        u.row(i) = -alone[static_cast<size_t>(i)].bias_ne_mps().transpose() +
                   Eigen::RowVector2d(0.01 * i, 0.0);
      }
      bank.Predict(u, 0.01);
      for (int i = 0; i < n; ++i) alone[static_cast<size_t>(i)].Predict(u.row(i).transpose(), 0.01);
      p += 0.01 * (u.rowwise() + bias);
      bank.Nees(p, b_true, nees);
      for (int i = 0; i < n; ++i) {
        const BiasFilter& a = bank[static_cast<size_t>(i)];
        const BiasFilter& b = alone[static_cast<size_t>(i)];
        ASSERT_TRUE(MatricesNear(a.bias_ne_mps(), b.bias_ne_mps(), 0.0)) << "vehicle " << i;
        ASSERT_TRUE(MatricesNear(a.position_ne_m(), b.position_ne_m(), 0.0)) << "vehicle " << i;
        // The NEES reads P: equal NEES means equal P (as far as it shows).
        ASSERT_EQ(nees[static_cast<size_t>(i)],
                  b.Nees(p.row(i).transpose(), b_true.row(i).transpose()))
            << "step " << k << ", vehicle " << i;
      }
    }
    EXPECT_EQ(bank.sharing_count(), 3);
  }
}

// A fusion that one sharing filter rejects (a non-finite measurement makes q_f non-finite) and
// the lead accepts leaves the two with different P: the bank must stop giving that filter the
// lead's P, and it must still match the filter run on its own.
TEST(BiasFilterTest, BankStopsSharingWhenAFusionGoesAnotherWay) {
  BiasFilterParams params;
  std::vector<BiasFilter> alone(3, BiasFilter(params));
  TeamMatrix p(3, 2);
  p << 0.0, 1.0, 2.0, 3.0, -1.0, 0.5;
  for (int i = 0; i < 3; ++i) alone[static_cast<size_t>(i)].Reset(p.row(i).transpose());
  BiasFilterBank bank(alone);
  ASSERT_EQ(bank.sharing_count(), 3);
  TeamMatrix y = p;
  y(1, 0) = std::numeric_limits<double>::infinity();
  std::vector<double> nis;
  bank.Fuse(y, nis);
  for (int i = 0; i < 3; ++i) alone[static_cast<size_t>(i)].Fuse(y.row(i).transpose());
  EXPECT_EQ(bank[1].fusions_rejected(), 1);
  EXPECT_EQ(bank.sharing_count(), 2);
  const TeamMatrix u = TeamMatrix::Constant(3, 2, 0.02);
  for (int k = 0; k < 50; ++k) {
    bank.Predict(u, 0.01);
    for (int i = 0; i < 3; ++i) alone[static_cast<size_t>(i)].Predict(u.row(i).transpose(), 0.01);
  }
  std::vector<double> nees;
  bank.Nees(p, TeamMatrix::Zero(3, 2), nees);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(nees[static_cast<size_t>(i)],
              alone[static_cast<size_t>(i)].Nees(p.row(i).transpose(), Vector2d::Zero()))
        << "vehicle " << i;
  }
  bank.Reset(p);  // all at P(0) again: all share
  EXPECT_EQ(bank.sharing_count(), 3);
}

// F and G of eqs. 2-3 for the shared model, and a comparison of doubles that tells signed zeros
// apart and lets any NaN match any NaN: what the term-by-term predictions are checked against.
Eigen::Matrix3d SharedTransition(double dt) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = dt;
  F(1, 2) = dt;
  return F;
}
Eigen::Matrix<double, 3, 2> SharedInput(double dt) {
  Eigen::Matrix<double, 3, 2> G = Eigen::Matrix<double, 3, 2>::Zero();
  G(0, 0) = dt;
  G(1, 1) = dt;
  return G;
}
bool SameNumber(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

// The shared model's covariance prediction (eq. 5) is written out term by term too; it must give
// the bits of F P F^T + G Q G^T for any P, with zeros of either sign, infinities and NaN in it.
TEST(BiasFilterTest, SharedCovariancePredictionEqualsTheMatrixProducts) {
  BiasFilterParams params;
  params.input_covariance_diag = Vector2d(2e-4, 3e-4);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<int> pick(0, 9);
  const double special[] = {0.0, -0.0, inf, -inf, nan, 1e-300};
  for (const double dt : {0.01, 0.5}) {
    const Eigen::Matrix3d F = SharedTransition(dt);
    const Eigen::Matrix<double, 3, 2> G = SharedInput(dt);
    const Eigen::Matrix2d Q = params.input_covariance_diag.asDiagonal();
    for (int trial = 0; trial < 3000; ++trial) {
      Eigen::Matrix3d P;
      for (int i = 0; i < 9; ++i) {
        const int c = pick(rng);  // 4 in 10 entries special (zeros twice as often)
        P.data()[i] = c < 6 ? u(rng) : special[c == 9 ? pick(rng) % 6 : (c - 6) % 2];
      }
      if (trial % 3 == 0) P = 0.5 * (P + P.transpose()).eval();  // symmetric ones too
      BiasKalmanFilter<1> f(params);
      f.set_covariance(P);
      f.PredictCovariance(dt);
      const Eigen::Matrix3d expected = F * P * F.transpose() + G * Q * G.transpose();
      for (int i = 0; i < 9; ++i) {
        ASSERT_TRUE(SameNumber(f.covariance().data()[i], expected.data()[i]))
            << "entry " << i << ": " << f.covariance().data()[i] << " against "
            << expected.data()[i] << ", dt " << dt << ", trial " << trial << "\nP =\n" << P;
      }
    }
  }
}

// The shared model's state prediction is written out term by term; it must give the bits of the
// matrix products F q + G u of eq. 2, also with signed zeros, for any state and command.
TEST(BiasFilterTest, SharedStatePredictionEqualsTheMatrixProducts) {
  BiasFilterParams params;
  const double dt = 0.01;
  const Eigen::Matrix3d F = SharedTransition(dt);
  const Eigen::Matrix<double, 3, 2> G = SharedInput(dt);
  const double inf = std::numeric_limits<double>::infinity();
  const double values[] = {0.0, -0.0, 1.0, -2.5, 0.1, 1e-300, -3e7, inf};
  int cases = 0;
  for (double pn : values) {
    for (double pe : values) {
      for (double un : values) {
        for (double ue : values) {
          for (const bool with_bias : {false, true}) {
          BiasKalmanFilter<1> f(params);
          f.Reset(Vector2d(pn, pe));
          if (with_bias) {  // P's position-bias terms, then a fusion: a nonzero bias estimate
            if (!std::isfinite(pn) || !std::isfinite(pe)) continue;
            f.PredictCovariance(dt);
            f.Fuse(Vector2d(pn + 0.3, pe - 0.2));
            ASSERT_NE(f.state()(2), 0.0);
          }
          const Eigen::Vector3d q = f.state();
          const Vector2d u(un, ue);
          f.PredictState(u, dt);
          const Eigen::Vector3d expected = F * q + G * u;
          for (int r = 0; r < 3; ++r) {
            ASSERT_TRUE(SameNumber(f.state()(r), expected(r)))
                << "row " << r << ": " << f.state()(r) << " against " << expected(r) << " for p "
                << pn << ", " << pe << ", u " << un << ", " << ue << ", bias " << with_bias;
          }
          // Once more from there.
          const Eigen::Vector3d q2 = f.state();
          f.PredictState(-u, dt);
          const Eigen::Vector3d expected2 = F * q2 + G * (-u);
          for (int r = 0; r < 3; ++r) ASSERT_TRUE(SameNumber(f.state()(r), expected2(r)));
          ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, (8 * 8 + 7 * 7) * 8 * 8);
}

}  // namespace
}  // namespace formsim
