#include "formsim/core/wind.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "test_util.hpp"

namespace formsim {
namespace {

using formsim::testing::MatricesNear;

constexpr double kPi = 3.14159265358979323846;

// The closed-form autocorrelations of the Dryden forms (MIL-HDBK-1797), unit variance.
double RhoLongitudinal(double tau, double L, double V) { return std::exp(-V * std::abs(tau) / L); }
double RhoLateral(double tau, double L, double V) {
  const double x = V * std::abs(tau) / L;
  return (1.0 - 0.5 * x) * std::exp(-x);
}

// exp(M) by scaling and squaring of a 30-term Taylor series: the test's own matrix exponential.
Eigen::Matrix2d Expm(const Eigen::Matrix2d& M) {
  int squarings = 0;
  double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.5) {
    norm *= 0.5;
    ++squarings;
  }
  const Eigen::Matrix2d S = M / std::pow(2.0, squarings);
  Eigen::Matrix2d sum = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d term = Eigen::Matrix2d::Identity();
  for (int k = 1; k < 30; ++k) {
    term = term * S / k;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

Eigen::Matrix2d LateralA(double beta) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -beta * beta, -2.0 * beta;
  return A;
}

// Simpson's rule on [a, b] with n (even) intervals. The result type is the integrand's, not
// `auto`: for an Eigen integrand `sum * c` is an expression that refers to the local sum.
template <typename F>
decltype(std::declval<F>()(0.0)) Simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  decltype(f(a)) sum = f(a);
  sum += f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * (h / 3.0);
}

// The midpoint rule on [a, b] with n intervals (no end points).
template <typename F>
double Midpoint(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += f(a + (i + 0.5) * h);
  return sum * h;
}

// ---- Statistics of a long run, with their standard errors from the closed-form rho.
//
// For a stationary Gaussian series with zero mean, N samples at step dt and autocorrelation
// rho(k dt):
// - the sample variance s2 = (1/N) sum x^2 has Var(s2) = (2 sigma^4 / N) sum_{k in Z} rho(k)^2
//   (for rho = exp(-|tau| / Tc) this is sigma^4 / N_eff with N_eff = N dt / (2 Tc));
// - the sample autocorrelation r(h) = sum x_t x_{t+h} / sum x_t^2 has Var(r(h)) = w_hh / N,
//   w_hh = sum_{k >= 1} (rho(k + h) + rho(k - h) - 2 rho(h) rho(k))^2 (Bartlett's formula,
//   Brockwell and Davis, "Time Series: Theory and Methods", 2nd ed., theorem 7.2.1);
// - the cross-correlation at lag 0 of two independent series with the same rho has
//   Var(r_xy) = (1/N) sum_{k in Z} rho(k)^2.
// The sums run to 60 correlation times, where rho is below 1e-25.
struct SeriesModel {
  std::function<double(int)> rho;  // rho at lag k steps
  int horizon_steps;
};

double SumRhoSquared(const SeriesModel& m) {
  double s = 1.0;
  for (int k = 1; k <= m.horizon_steps; ++k) s += 2.0 * m.rho(k) * m.rho(k);
  return s;
}

double BartlettVariance(const SeriesModel& m, int h) {
  double w = 0.0;
  for (int k = 1; k <= m.horizon_steps + h; ++k) {
    const double d = m.rho(k + h) + m.rho(std::abs(k - h)) - 2.0 * m.rho(h) * m.rho(k);
    w += d * d;
  }
  return w;
}

double SampleVariance(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s / static_cast<double>(x.size());
}

double SampleAutocorrelation(const std::vector<double>& x, int h) {
  double num = 0.0;
  double den = 0.0;
  for (std::size_t t = 0; t < x.size(); ++t) {
    den += x[t] * x[t];
    if (t + h < x.size()) num += x[t] * x[t + h];
  }
  return num / den;
}

double SampleCrossCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  double xy = 0.0, xx = 0.0, yy = 0.0;
  for (std::size_t t = 0; t < x.size(); ++t) {
    xy += x[t] * y[t];
    xx += x[t] * x[t];
    yy += y[t] * y[t];
  }
  return xy / std::sqrt(xx * yy);
}

// The tolerance of every statistical check: 5 standard errors (a correct generator fails one
// check with probability 6e-7). With the fixed seeds below every check observed on this machine
// lies within 1.7 standard errors (the largest, 1.6, the lateral rho at lag 8 of L / V = 2 s);
// each check prints its z-score on failure.
constexpr double kStandardErrors = 5.0;

struct GustCase {
  double L, V, dt;
  int steps;
};

// L / V = 2 s at dt = 0.5 s (a coarse step: an Euler or Tustin discretisation would miss the
// autocorrelation by many standard errors), and L / V = 0.5 s at dt = 0.01 s.
const GustCase kCases[] = {{2.0, 1.0, 0.5, 400000}, {1.0, 2.0, 0.01, 1000000}};

TEST(DrydenTest, TransferFunctionsHaveUnitOneSidedNormalisation) {
  // integral_0^inf |H(j omega)|^2 d omega = sigma^2 for both forms of MIL-F-8785C, with
  // omega = (V / L) tan(theta) so the infinite range becomes [0, pi / 2).
  const double sigma = 0.8, L = 7.0, V = 1.5;
  const double a = L / V;
  const auto Hu = [&](double w) {
    return sigma * std::sqrt(2.0 * L / (kPi * V)) / (1.0 + std::complex<double>(0, a * w));
  };
  const auto Hv = [&](double w) {
    const std::complex<double> s(0, w);
    return sigma * std::sqrt(L / (kPi * V)) * (1.0 + std::sqrt(3.0) * a * s) /
           ((1.0 + a * s) * (1.0 + a * s));
  };
  for (const auto& H : {std::function<std::complex<double>(double)>(Hu),
                        std::function<std::complex<double>(double)>(Hv)}) {
    const auto integrand = [&](double theta) {
      const double w = std::tan(theta) / a;
      return std::norm(H(w)) / (a * std::cos(theta) * std::cos(theta));
    };
    // In theta both integrands are trigonometric polynomials of degree 2, which the midpoint
    // rule integrates to rounding.
    EXPECT_NEAR(Midpoint(integrand, 0.0, 0.5 * kPi, 2000), sigma * sigma, 1e-12);
  }
}

TEST(DrydenTest, LateralRealisationIsTheMilForm) {
  // c^T (j omega I - A)^-1 b = H_v(j omega) / sigma_v at frequencies across the band.
  const double L = 5.0, V = 2.0, beta = V / L;
  const SecondOrderGustStep step = DiscretiseLateral(L, V, 0.1);
  const Eigen::Matrix2cd A = LateralA(beta).cast<std::complex<double>>();
  for (double w : {0.0, 0.01, 0.1, 0.4, 1.0, 10.0}) {
    const std::complex<double> s(0, w);
    const Eigen::Matrix2cd M = s * Eigen::Matrix2cd::Identity() - A;
    const Eigen::Vector2cd x = M.inverse() * Eigen::Vector2cd(0.0, 1.0);
    const std::complex<double> got = step.output.cast<std::complex<double>>().dot(x);
    const std::complex<double> expected = std::sqrt(L / (kPi * V)) *
                                          (1.0 + std::sqrt(3.0) * (L / V) * s) /
                                          ((1.0 + (L / V) * s) * (1.0 + (L / V) * s));
    EXPECT_NEAR(std::abs(got - expected), 0.0, 1e-12 * std::abs(expected)) << "omega " << w;
  }
}

TEST(DrydenTest, LongitudinalStepIsExact) {
  for (const GustCase& c : kCases) {
    const FirstOrderGustStep step = DiscretiseLongitudinal(c.L, c.V, c.dt);
    EXPECT_DOUBLE_EQ(step.a, std::exp(-c.V * c.dt / c.L));
    // Stationary: a^2 + g^2 = 1, so the variance stays 1 step after step.
    EXPECT_NEAR(step.a * step.a + step.noise_gain * step.noise_gain, 1.0, 1e-15);
  }
}

TEST(DrydenTest, LateralStepIsExact) {
  // Phi against the test's own matrix exponential, Q against Simpson's rule of its defining
  // integral, P_inf against the Lyapunov equation, c^T P_inf c = 1, and the discrete model's
  // autocorrelation c^T Phi^k P_inf c against the closed form at every lag.
  const struct { double L, V, dt; } cases[] = {
      {2.0, 1.0, 0.5}, {1.0, 2.0, 0.01}, {30.0, 1.0, 0.001}, {0.5, 3.0, 2.0}};
  for (const auto& c : cases) {
    SCOPED_TRACE("L " + std::to_string(c.L) + " V " + std::to_string(c.V) + " dt " +
                 std::to_string(c.dt));
    const double beta = c.V / c.L;
    const SecondOrderGustStep step = DiscretiseLateral(c.L, c.V, c.dt);
    const Eigen::Matrix2d A = LateralA(beta);
    const Eigen::Matrix2d phi = Expm(A * c.dt);
    EXPECT_TRUE(MatricesNear(phi, step.phi, 1e-12 * phi.cwiseAbs().maxCoeff()));

    const Eigen::Vector2d b(0.0, 1.0);
    const auto integrand = [&](double s) -> Eigen::Matrix2d {
      const Eigen::Vector2d e = Expm(A * s) * b;
      return kPi * e * e.transpose();
    };
    // 400 intervals per 1 / (2 beta), the integrand's decay length: Simpson's error is then
    // below 1e-10 of each entry, or 2e-13 of the largest where an entry is a near cancellation
    // (Q12 at beta dt = 12, observed); the tolerance is that with a margin.
    const int intervals = 400 * static_cast<int>(std::ceil(2.0 * beta * c.dt));
    const Eigen::Matrix2d Q = Simpson(integrand, 0.0, c.dt, intervals);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(step.noise_cov(i, j), Q(i, j), 1e-10 * std::abs(Q(i, j)) + 1e-12 * Q.cwiseAbs().maxCoeff())
            << " relative " << (step.noise_cov(i, j) - Q(i, j)) / Q(i, j)
            << "Q(" << i << "," << j << ")";
      }
    }
    EXPECT_TRUE(MatricesNear(step.noise_cov,
                             Eigen::Matrix2d(step.noise_factor *
                                             step.noise_factor.transpose()),
                             1e-12 * step.noise_cov.cwiseAbs().maxCoeff()));

    const Eigen::Matrix2d P = step.stationary_var.asDiagonal();
    const Eigen::Matrix2d lyapunov = step.phi * P * step.phi.transpose() + step.noise_cov;
    EXPECT_TRUE(MatricesNear(P, lyapunov, 1e-11 * P.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(step.output.dot(P * step.output), 1.0, 1e-13);

    Eigen::Matrix2d phi_k = Eigen::Matrix2d::Identity();
    for (int k = 0; k <= 200; ++k) {
      EXPECT_NEAR(step.output.dot(phi_k * P * step.output), RhoLateral(k * c.dt, c.L, c.V),
                  1e-11)
          << "lag " << k;
      phi_k = step.phi * phi_k;
    }
  }
}

struct Series {
  std::vector<double> u, v;
};

Series RunGust(const DrydenParams& p, double dt, int steps) {
  DrydenGust gust(p, dt);
  Series s;
  s.u.reserve(steps);
  s.v.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector2d g = gust.gust_uv_mps();
    s.u.push_back(g[0]);
    s.v.push_back(g[1]);
    gust.Step();
  }
  return s;
}

void ExpectMatchesClosedForm(const std::vector<double>& x, double sigma, const SeriesModel& m,
                             const std::vector<int>& lags, const std::string& axis) {
  const double n = static_cast<double>(x.size());
  const double var = SampleVariance(x);
  const double var_se = sigma * sigma * std::sqrt(2.0 * SumRhoSquared(m) / n);
  EXPECT_NEAR(var, sigma * sigma, kStandardErrors * var_se)
      << axis << " variance, z = " << (var - sigma * sigma) / var_se;
  for (int h : lags) {
    const double r = SampleAutocorrelation(x, h);
    const double se = std::sqrt(BartlettVariance(m, h) / n);
    EXPECT_NEAR(r, m.rho(h), kStandardErrors * se)
        << axis << " rho at lag " << h << ", z = " << (r - m.rho(h)) / se;
  }
}

TEST(DrydenTest, VarianceAndAutocorrelationMatchTheClosedForms) {
  for (const GustCase& c : kCases) {
    SCOPED_TRACE("L " + std::to_string(c.L) + " V " + std::to_string(c.V) + " dt " +
                 std::to_string(c.dt));
    DrydenParams p;
    p.sigma_mps = 0.7;
    p.length_scale_m = c.L;
    p.airspeed_mps = c.V;
    p.seed = 11;
    const Series s = RunGust(p, c.dt, c.steps);
    const double Tc = c.L / c.V;
    const int horizon = static_cast<int>(60.0 * Tc / c.dt);
    // Lags of about Tc / 4, Tc / 2, Tc and 2 Tc (and at least one step).
    std::vector<int> lags;
    for (double f : {0.25, 0.5, 1.0, 2.0}) {
      lags.push_back(std::max(1, static_cast<int>(std::lround(f * Tc / c.dt))));
    }
    const SeriesModel mu{[&](int k) { return RhoLongitudinal(k * c.dt, c.L, c.V); }, horizon};
    const SeriesModel mv{[&](int k) { return RhoLateral(k * c.dt, c.L, c.V); }, horizon};
    ExpectMatchesClosedForm(s.u, p.sigma_mps, mu, lags, "longitudinal");
    ExpectMatchesClosedForm(s.v, p.sigma_mps, mv, lags, "lateral");
    // The two axes of one process are independent.
    const double se = std::sqrt(
        [&] {
          double sum = 1.0;
          for (int k = 1; k <= horizon; ++k) sum += 2.0 * mu.rho(k) * mv.rho(k);
          return sum;
        }() /
        c.steps);
    EXPECT_NEAR(SampleCrossCorrelation(s.u, s.v), 0.0, kStandardErrors * se);
  }
}

TEST(DrydenTest, StationaryFromTheFirstSample) {
  // Across 20000 seeds, the samples at k = 0 and k = 1 have variance sigma^2 on both axes
  // (independent samples: the standard error of the variance is sigma^2 sqrt(2 / N)).
  const int n = 20000;
  const double sigma = 0.6;
  for (int k : {0, 1}) {
    std::vector<double> u, v;
    for (int s = 0; s < n; ++s) {
      DrydenParams p;
      p.sigma_mps = sigma;
      p.length_scale_m = 4.0;
      p.seed = VehicleGustSeed(99, s);
      DrydenGust gust(p, 0.05);
      for (int j = 0; j < k; ++j) gust.Step();
      u.push_back(gust.gust_uv_mps()[0]);
      v.push_back(gust.gust_uv_mps()[1]);
    }
    const double se = sigma * sigma * std::sqrt(2.0 / n);
    EXPECT_NEAR(SampleVariance(u), sigma * sigma, kStandardErrors * se)
        << "k " << k << ", z = " << (SampleVariance(u) - sigma * sigma) / se;
    EXPECT_NEAR(SampleVariance(v), sigma * sigma, kStandardErrors * se)
        << "k " << k << ", z = " << (SampleVariance(v) - sigma * sigma) / se;
  }
}

TEST(DrydenTest, SameSeedSameSeriesAndResetRepeats) {
  DrydenParams p;
  p.sigma_mps = 1.0;
  p.seed = 5;
  const Series a = RunGust(p, 0.01, 1000);
  const Series b = RunGust(p, 0.01, 1000);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  p.seed = 6;
  const Series c = RunGust(p, 0.01, 1000);
  EXPECT_NE(a.u, c.u);
  EXPECT_NE(a.v, c.v);

  p.seed = 5;
  DrydenGust gust(p, 0.01);
  for (int k = 0; k < 500; ++k) gust.Step();
  gust.Reset();
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(gust.gust_uv_mps()[0], a.u[k]) << "step " << k;
    ASSERT_EQ(gust.gust_uv_mps()[1], a.v[k]) << "step " << k;
    gust.Step();
  }
}

TEST(DrydenTest, ValidateNamesTheParameter) {
  const auto message = [](DrydenParams p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DrydenParams p;
  p.sigma_mps = -0.1;
  EXPECT_NE(message(p).find("gusts.sigma_mps"), std::string::npos) << message(p);
  p = DrydenParams{};
  p.sigma_mps = std::nan("");
  EXPECT_NE(message(p).find("gusts.sigma_mps"), std::string::npos) << message(p);
  p = DrydenParams{};
  p.length_scale_m = 0.0;
  EXPECT_NE(message(p).find("gusts.length_scale_m"), std::string::npos) << message(p);
  p = DrydenParams{};
  p.airspeed_mps = -1.0;
  EXPECT_NE(message(p).find("gusts.airspeed_mps"), std::string::npos) << message(p);
  EXPECT_EQ(message(DrydenParams{}), "no error");
  EXPECT_THROW(DrydenGust(DrydenParams{}, 0.0), std::invalid_argument);
}

TEST(DrydenTest, LowAltitudeFormulas) {
  const double kt = 1852.0 / 3600.0;
  EXPECT_DOUBLE_EQ(WindSpeedAt20FtMps(GustIntensity::kLight), 15.0 * kt);
  EXPECT_DOUBLE_EQ(WindSpeedAt20FtMps(GustIntensity::kModerate), 30.0 * kt);
  EXPECT_DOUBLE_EQ(WindSpeedAt20FtMps(GustIntensity::kSevere), 45.0 * kt);
  // At 1000 ft the base 0.177 + 0.000823 h is 1: sigma_u = sigma_w = 0.1 W20 and L_u = h.
  const LowAltitudeGusts top = LowAltitudeDryden(GustIntensity::kModerate, 304.8);
  EXPECT_NEAR(top.sigma_mps, 3.0 * kt, 1e-12);
  EXPECT_NEAR(top.length_scale_m, 304.8, 1e-9);
  // Between, L_u / h = (sigma_u / sigma_w)^3 (exponents 1.2 = 3 x 0.4), and at 100 ft
  // sigma_u / sigma_w = 0.2593^-0.4 = 1.7158487 (python3: 0.2593**-0.4).
  for (double h_m : {3.048, 10.0, 30.48, 100.0, 250.0}) {
    const LowAltitudeGusts g = LowAltitudeDryden(GustIntensity::kLight, h_m);
    const double ratio = g.sigma_mps / (1.5 * kt);
    EXPECT_NEAR(g.length_scale_m / h_m, ratio * ratio * ratio, 1e-12) << "h " << h_m;
  }
  EXPECT_NEAR(LowAltitudeDryden(GustIntensity::kLight, 30.48).sigma_mps / (1.5 * kt), 1.7158487,
              1e-7);
  // Intensities scale sigma 1 : 2 : 3 and leave L alone.
  const LowAltitudeGusts l = LowAltitudeDryden(GustIntensity::kLight, 20.0);
  const LowAltitudeGusts s = LowAltitudeDryden(GustIntensity::kSevere, 20.0);
  EXPECT_NEAR(s.sigma_mps, 3.0 * l.sigma_mps, 1e-12);
  EXPECT_DOUBLE_EQ(s.length_scale_m, l.length_scale_m);
  // Clamped to 10 ft .. 1000 ft.
  const LowAltitudeGusts low = LowAltitudeDryden(GustIntensity::kLight, 1.0);
  const LowAltitudeGusts at10 = LowAltitudeDryden(GustIntensity::kLight, 3.048);
  EXPECT_DOUBLE_EQ(low.sigma_mps, at10.sigma_mps);
  EXPECT_DOUBLE_EQ(low.length_scale_m, at10.length_scale_m);
  EXPECT_DOUBLE_EQ(LowAltitudeDryden(GustIntensity::kLight, 2000.0).length_scale_m,
                   LowAltitudeDryden(GustIntensity::kLight, 304.8).length_scale_m);
  EXPECT_THROW(LowAltitudeDryden(GustIntensity::kLight, std::nan("")), std::invalid_argument);
}

// ---- The wind field.

WindParams Gusty(GustCorrelation correlation, double sigma = 0.5) {
  WindParams w;
  w.mean_ne_mps = Vector2d(0.1, 0.1);
  DrydenParams g;
  g.sigma_mps = sigma;
  g.length_scale_m = 3.0;
  g.airspeed_mps = 1.0;
  g.seed = 3;
  w.gusts = g;
  w.correlation = correlation;
  return w;
}

std::vector<TeamMatrix> Record(WindField& field, int steps) {
  std::vector<TeamMatrix> out;
  for (int k = 0; k < steps; ++k) {
    out.push_back(field.air_velocity_ne_mps());
    field.Step();
  }
  return out;
}

TEST(WindFieldTest, ZeroSigmaGivesExactlyTheMeanAndSinusoid) {
  WindParams w = Gusty(GustCorrelation::kIndependent, 0.0);
  WindField steady(w, 3, 0.01);
  for (int k = 0; k < 2000; ++k) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(steady.air_velocity_ne_mps()(i, 0), 0.1) << "step " << k;
      ASSERT_EQ(steady.air_velocity_ne_mps()(i, 1), 0.1) << "step " << k;
    }
    steady.Step();
  }
  w.sinusoid_amplitude_ne_mps = Vector2d(0.05, -0.02);
  w.sinusoid_period_s = 7.0;
  WindField wavy(w, 2, 0.01);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01;
    EXPECT_DOUBLE_EQ(wavy.time_s(), t);
    const double s = std::sin(2.0 * kPi * t / 7.0);
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(wavy.air_velocity_ne_mps()(i, 0), 0.1 + 0.05 * s, 1e-15) << "step " << k;
      ASSERT_NEAR(wavy.air_velocity_ne_mps()(i, 1), 0.1 - 0.02 * s, 1e-15) << "step " << k;
    }
    wavy.Step();
  }
}

TEST(WindFieldTest, GustsLieAlongTheMeanWind) {
  // The field's deviation from the mean is g_u e_u + g_v e_v, with g from the vehicle's process.
  for (const Vector2d& mean : {Vector2d(0.0, 0.0), Vector2d(0.0, 2.0), Vector2d(0.3, 0.3)}) {
    WindParams w = Gusty(GustCorrelation::kIndependent);
    w.mean_ne_mps = mean;
    WindField field(w, 2, 0.05);
    const Vector2d eu = mean.norm() > 0 ? Vector2d(mean.normalized()) : Vector2d(1.0, 0.0);
    EXPECT_TRUE(MatricesNear(eu, field.longitudinal_axis_ne(), 1e-15));
    const Vector2d ev(-eu[1], eu[0]);  // North -> East
    DrydenParams p = *w.gusts;
    p.seed = VehicleGustSeed(w.gusts->seed, 1);
    DrydenGust own(p, 0.05);
    for (int k = 0; k < 200; ++k) {
      const Vector2d d = field.air_velocity_ne_mps().row(1).transpose() - mean;
      const Eigen::Vector2d g = own.gust_uv_mps();
      ASSERT_NEAR(d.dot(eu), g[0], 1e-14) << "step " << k;
      ASSERT_NEAR(d.dot(ev), g[1], 1e-14) << "step " << k;
      field.Step();
      own.Step();
    }
  }
}

TEST(WindFieldTest, SharedGivesEveryVehicleTheSameGust) {
  WindField field(Gusty(GustCorrelation::kShared), 5, 0.05);
  const std::vector<TeamMatrix> w = Record(field, 2000);
  double spread = 0.0;
  for (const TeamMatrix& m : w) {
    for (int i = 1; i < 5; ++i) ASSERT_EQ(m.row(i), m.row(0));
    spread = std::max(spread, (m.row(0) - Eigen::RowVector2d(0.1, 0.1)).norm());
  }
  EXPECT_GT(spread, 0.1);  // there are gusts (sigma 0.5)
}

TEST(WindFieldTest, IndependentGivesUncorrelatedGusts) {
  // L / V = 3 s at dt = 0.1 s, 300000 steps: N_eff = N dt / (2 L / V) = 5000.
  const int steps = 300000;
  const double dt = 0.1, L = 3.0, V = 1.0;
  WindField field(Gusty(GustCorrelation::kIndependent), 3, dt);
  const Vector2d eu = field.longitudinal_axis_ne();
  const Vector2d ev(-eu[1], eu[0]);
  std::vector<std::vector<double>> u(3), v(3);
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 3; ++i) {
      const Vector2d d = field.air_velocity_ne_mps().row(i).transpose() - Vector2d(0.1, 0.1);
      u[i].push_back(d.dot(eu));
      v[i].push_back(d.dot(ev));
    }
    field.Step();
  }
  const int horizon = static_cast<int>(60.0 * L / V / dt);
  const SeriesModel mu{[&](int k) { return RhoLongitudinal(k * dt, L, V); }, horizon};
  const SeriesModel mv{[&](int k) { return RhoLateral(k * dt, L, V); }, horizon};
  const double se_u = std::sqrt(SumRhoSquared(mu) / steps);
  const double se_v = std::sqrt(SumRhoSquared(mv) / steps);
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double ru = SampleCrossCorrelation(u[i], u[j]);
      const double rv = SampleCrossCorrelation(v[i], v[j]);
      EXPECT_NEAR(ru, 0.0, kStandardErrors * se_u) << i << "-" << j << " u, z = " << ru / se_u;
      EXPECT_NEAR(rv, 0.0, kStandardErrors * se_v) << i << "-" << j << " v, z = " << rv / se_v;
    }
    // Each vehicle's own process still has the Dryden variance.
    EXPECT_NEAR(SampleVariance(u[i]), 0.25, kStandardErrors * 0.25 * std::sqrt(2.0 * SumRhoSquared(mu) / steps));
    EXPECT_NEAR(SampleVariance(v[i]), 0.25, kStandardErrors * 0.25 * std::sqrt(2.0 * SumRhoSquared(mv) / steps));
  }
}

TEST(WindFieldTest, SameSeedSameFieldAndResetRepeats) {
  for (GustCorrelation c : {GustCorrelation::kIndependent, GustCorrelation::kShared}) {
    WindField a(Gusty(c), 4, 0.02);
    WindField b(Gusty(c), 4, 0.02);
    const std::vector<TeamMatrix> wa = Record(a, 500);
    const std::vector<TeamMatrix> wb = Record(b, 500);
    for (int k = 0; k < 500; ++k) ASSERT_EQ(wa[k], wb[k]) << "step " << k;
    a.Reset();
    EXPECT_EQ(a.time_s(), 0.0);
    const std::vector<TeamMatrix> again = Record(a, 500);
    for (int k = 0; k < 500; ++k) ASSERT_EQ(again[k], wa[k]) << "step " << k;
    WindParams other = Gusty(c);
    other.gusts->seed = 4;
    WindField d(other, 4, 0.02);
    EXPECT_NE(Record(d, 10)[5], wa[5]);
  }
  // A vehicle's independent process does not depend on the team's size.
  WindField small(Gusty(GustCorrelation::kIndependent), 2, 0.02);
  WindField large(Gusty(GustCorrelation::kIndependent), 6, 0.02);
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(small.air_velocity_ne_mps().row(1), large.air_velocity_ne_mps().row(1));
    small.Step();
    large.Step();
  }
}

TEST(WindFieldTest, ValidateNamesTheParameter) {
  const auto message = [](const WindParams& w) {
    try {
      w.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  WindParams w;
  EXPECT_EQ(message(w), "no error");
  w.mean_ne_mps[1] = std::nan("");
  EXPECT_NE(message(w).find("wind.mean_ne_mps"), std::string::npos) << message(w);
  w = WindParams{};
  w.sinusoid_amplitude_ne_mps[0] = INFINITY;
  EXPECT_NE(message(w).find("wind.sinusoid.amplitude_ne_mps"), std::string::npos) << message(w);
  w = WindParams{};
  w.sinusoid_period_s = 0.0;
  EXPECT_NE(message(w).find("wind.sinusoid.period_s"), std::string::npos) << message(w);
  w = Gusty(GustCorrelation::kShared);
  w.gusts->length_scale_m = -3.0;
  EXPECT_NE(message(w).find("gusts.length_scale_m"), std::string::npos) << message(w);
  EXPECT_THROW(WindField(WindParams{}, 0, 0.01), std::invalid_argument);
  EXPECT_THROW(WindField(WindParams{}, 2, -0.01), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
