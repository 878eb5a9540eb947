// Numerical health of the bias filter: over a million steps of the report's
// loop (prediction every step, fusion every 10th, the report's covariances), the covariance
// stays positive definite and equal to an independent long-double recursion (Joseph form of
// eq. 13), no fusion is rejected, the bias estimate stays right, and the bias variance follows
// its closed-form decay. The report's filter has no bias process noise, so its bias variance
// shrinks like 1/t: the case where rounding would first break positive definiteness.
//
// The decay: the position is a random walk of PSD q = Q dt = 1e-6 m^2/s per axis (eq. 5: G Q G^T
// per step dt), drifting at the bias. The drift of a random walk seen over T has variance q / T;
// the shared bias drives two axes, so P_bb(T) -> q / (2 T) (per-axis model: q / T per bias). The
// measurement noise only adds a relative correction of order 1/T (6.3/T observed).

#include <gtest/gtest.h>

#include <random>
#include <string>

#include <Eigen/Dense>

#include "formsim/core/bias_filter.hpp"

namespace formsim {
namespace {

constexpr long kSteps = 1'000'000;
constexpr double kDt = 0.01;
// Largest relative deviation of P from the long-double reference. Observed over 10^6 steps:
// 6.4e-13 (shared), 1.3e-12 (per axis); the bound is about 10x that. A 1% change in Q or R moves P
// by about 1e-2 in these units (Q scaled by 1.01 in eq. 5: 0.0100).
constexpr double kMaxDeviation = 1e-11;
// Bias variance at t = 10^4 s against q / (2 T): the 1/T correction is 6.3e-4 there (observed).
constexpr double kDecayTolerance = 2e-3;

struct Health {
  long steps_checked = 0;
  double worst_deviation = 0.0;     ///< max |P - P_ref|_ij / sqrt(P_ref_ii P_ref_jj), in long double
  double smallest_eigenvalue = 1e300;
  long first_bad_step = -1;         ///< first step whose P failed, -1 if none
  std::string first_bad_reason;
};

template <int NB>
Health RunLoop(BiasAxes axes, const Vector2d& bias_ne_mps, BiasKalmanFilter<NB>* filter_out = nullptr) {
  BiasFilterParams params;  // the report's: P0 = I, Q = R = 1e-4 I, fuse every 10
  params.axes = axes;
  BiasKalmanFilter<NB> f(params);
  Vector2d p_true(1.0, 1.2);
  f.Reset(p_true);
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double measurement_std_m = 0.01;  // sqrt of R
  // The reference: the same covariance recursion (eqs. 4-13) in long double, with the Joseph
  // form P_f = (I - K H) P (I - K H)^T + K R K^T for eq. 13. It needs no data.
  using RefMatrix = Eigen::Matrix<long double, 2 + NB, 2 + NB>;
  RefMatrix F = RefMatrix::Identity();
  for (int i = 0; i < 2; ++i) F(i, NB == 1 ? 2 : 2 + i) = kDt;
  Eigen::Matrix<long double, 2 + NB, 2> G = Eigen::Matrix<long double, 2 + NB, 2>::Zero();
  G(0, 0) = G(1, 1) = kDt;
  Eigen::Matrix<long double, 2, 2 + NB> H = Eigen::Matrix<long double, 2, 2 + NB>::Zero();
  H(0, 0) = H(1, 1) = 1;
  const Eigen::Matrix<long double, 2, 2> Q = 1e-4L * Eigen::Matrix<long double, 2, 2>::Identity();
  const Eigen::Matrix<long double, 2, 2> R = 1e-4L * Eigen::Matrix<long double, 2, 2>::Identity();
  RefMatrix P_ref = RefMatrix::Identity();
  Health h;
  auto check = [&](long k) {
    const auto& P = f.covariance();
    // Each entry's error in units of sqrt(P_ii P_jj), so the tiny bias variance counts as much as
    // the position variances.
    const auto inv_std = P_ref.diagonal().cwiseSqrt().cwiseInverse().asDiagonal();
    const double deviation = static_cast<double>(
        (inv_std * (P.template cast<long double>() - P_ref) * inv_std).cwiseAbs().maxCoeff());
    h.worst_deviation = std::max(h.worst_deviation, deviation);
    const Eigen::SelfAdjointEigenSolver<typename BiasKalmanFilter<NB>::Covariance> eig(
        P, Eigen::EigenvaluesOnly);
    const double lambda_min = eig.eigenvalues().minCoeff();
    h.smallest_eigenvalue = std::min(h.smallest_eigenvalue, lambda_min);
    ++h.steps_checked;
    if (h.first_bad_step < 0 && (!P.allFinite() || deviation > kMaxDeviation || lambda_min <= 0.0)) {
      h.first_bad_step = k;
      h.first_bad_reason = "relative deviation from the reference " + std::to_string(deviation) +
                           ", smallest eigenvalue " + std::to_string(lambda_min);
    }
  };
  for (long k = 0; k <= kSteps; ++k) {
    if (k > 0 && k % params.fuse_every == 0) {
      f.Fuse(p_true + measurement_std_m * Vector2d(unit(rng), unit(rng)));
      const Eigen::Matrix<long double, 2 + NB, 2> K =
          P_ref * H.transpose() * (H * P_ref * H.transpose() + R).inverse();
      const RefMatrix I_KH = RefMatrix::Identity() - K * H;
      P_ref = I_KH * P_ref * I_KH.transpose() + K * R * K.transpose();
      check(k);
    }
    // A slow manoeuvre, compensated by the estimate as in the report's loop.
    const double t = static_cast<double>(k) * kDt;
    const Vector2d u = 0.2 * Vector2d(std::sin(0.01 * t), std::cos(0.013 * t)) - f.bias_ne_mps();
    f.Predict(u, kDt);
    P_ref = F * P_ref * F.transpose() + G * Q * G.transpose();
    p_true += kDt * (u + bias_ne_mps);
    // The eigen-solve every step would dominate; after a prediction a Cholesky is enough.
    if (k % 97 == 0) check(k);
    else if (Eigen::LLT<typename BiasKalmanFilter<NB>::Covariance>(f.covariance()).info() !=
             Eigen::Success) {
      check(k);
    }
  }
  if (filter_out != nullptr) *filter_out = f;
  return h;
}

TEST(BiasFilterHealthTest, SharedModelCovarianceFollowsTheReferenceAndStaysPositiveDefinite) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  const Health h = RunLoop<1>(BiasAxes::kShared, Vector2d(0.1, 0.1), &f);
  EXPECT_EQ(h.first_bad_step, -1) << h.first_bad_reason;
  EXPECT_GT(h.smallest_eigenvalue, 0.0);
  EXPECT_LT(h.worst_deviation, kMaxDeviation);
  EXPECT_GT(h.steps_checked, kSteps / 10);
  EXPECT_EQ(f.fusions_rejected(), 0);
  EXPECT_NEAR(f.bias_ne_mps()(0), 0.1, 1e-3);
  const double T = static_cast<double>(kSteps) * kDt, q = 1e-4 * kDt;
  EXPECT_NEAR(f.covariance()(2, 2) / (q / (2.0 * T)), 1.0, kDecayTolerance);
}

TEST(BiasFilterHealthTest, PerAxisModelCovarianceFollowsTheReferenceAndStaysPositiveDefinite) {
  BiasFilterParams params;
  params.axes = BiasAxes::kPerAxis;
  BiasKalmanFilter<2> f(params);
  const Health h = RunLoop<2>(BiasAxes::kPerAxis, Vector2d(0.1, -0.05), &f);
  EXPECT_EQ(h.first_bad_step, -1) << h.first_bad_reason;
  EXPECT_GT(h.smallest_eigenvalue, 0.0);
  EXPECT_LT(h.worst_deviation, kMaxDeviation);
  EXPECT_EQ(f.fusions_rejected(), 0);
  EXPECT_NEAR(f.bias_ne_mps()(0), 0.1, 1e-3);
  EXPECT_NEAR(f.bias_ne_mps()(1), -0.05, 1e-3);
  const double T = static_cast<double>(kSteps) * kDt, q = 1e-4 * kDt;
  for (int i = 2; i < 4; ++i) {
    EXPECT_NEAR(f.covariance()(i, i) / (q / T), 1.0, kDecayTolerance) << "bias " << i - 1;
  }
}

// The check that guards eq. 13: a fusion whose P_f is not positive definite is refused and
// counted, and the filter keeps its predicted state and covariance.
TEST(BiasFilterHealthTest, NonPositiveDefiniteFusionIsRejectedCountedAndHarmless) {
  BiasFilterParams params;
  BiasKalmanFilter<1> f(params);
  f.Reset(Vector2d::Zero());
  Eigen::Matrix3d broken = Eigen::Matrix3d::Identity();
  broken(2, 2) = -1.0;  // a negative bias variance survives the update untouched
  f.set_covariance(broken);
  const auto q_before = f.state();
  const FusionResult r = f.Fuse(Vector2d(0.5, 0.5));
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(f.fusions_rejected(), 1);
  EXPECT_EQ(f.state(), q_before);
  EXPECT_EQ(f.covariance(), broken);
}

}  // namespace
}  // namespace formsim
