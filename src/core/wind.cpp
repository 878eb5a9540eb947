#include "formsim/core/wind.hpp"

#include "formsim/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace formsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMetresPerFoot = 0.3048;
constexpr double kMpsPerKnot = 1852.0 / 3600.0;

void RequireFinitePositive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(name + " must be finite and > 0, got " + FormatNumber(value));
  }
}

void RequireFiniteVector(const Vector2d& value, const std::string& name) {
  if (!value.allFinite()) {
    throw std::invalid_argument(name + " must be finite, got [" + FormatNumber(value[0]) + ", " +
                                FormatNumber(value[1]) + "]");
  }
}

/// I_n = integral_0^T s^n exp(-2 beta s) ds, through the regularised lower
/// incomplete gamma function P(n + 1, x), x = 2 beta T.
double ExponentialMoment(int n, double beta, double T) {
  const double x = 2.0 * beta * T;
  double factorial = 1.0;
  for (int k = 2; k <= n; ++k) factorial *= k;
  double p = 0.0;  // P(n + 1, x)
  if (x < 1.0) {
    // exp(-x) sum_{k > n} x^k / k!: every term positive, so nothing cancels.
    double term = 1.0;
    for (int k = 1; k <= n + 1; ++k) term *= x / k;
    double sum = 0.0;
    for (int k = n + 1; k < 60 && term > 1e-18 * sum; ++k) {
      sum += term;
      term *= x / (k + 1);
    }
    p = std::exp(-x) * sum;
  } else {
    double term = 1.0;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      sum += term;
      term *= x / (k + 1);
    }
    p = 1.0 - std::exp(-x) * sum;
  }
  return factorial / std::pow(2.0 * beta, n + 1) * p;
}

/// Draws a process's stationary start: u ~ N(0, 1), x_v ~ N(0, P_inf).
void StartGust(const SecondOrderGustStep& lateral, ZigguratNormal& normal, double& u,
               Eigen::Vector2d& x_v) {
  u = normal();
  const double n1 = normal();
  const double n2 = normal();
  x_v << std::sqrt(lateral.stationary_var[0]) * n1, std::sqrt(lateral.stationary_var[1]) * n2;
}

/// One step of a process: one normal for u, then two for v.
void StepGust(const FirstOrderGustStep& longitudinal, const SecondOrderGustStep& lateral,
              ZigguratNormal& normal, double& u, Eigen::Vector2d& x_v) {
  u = longitudinal.a * u + longitudinal.noise_gain * normal();
  const double n1 = normal();
  const double n2 = normal();
  x_v = lateral.phi * x_v + lateral.noise_factor * Eigen::Vector2d(n1, n2);
}

Eigen::Vector2d GustUv(double sigma_mps, const SecondOrderGustStep& lateral, double u,
                       const Eigen::Vector2d& x_v) {
  return sigma_mps * Eigen::Vector2d(u, lateral.output.dot(x_v));
}

}  // namespace

void DrydenParams::Validate() const {
  if (!std::isfinite(sigma_mps) || sigma_mps < 0.0) {
    throw std::invalid_argument("gusts.sigma_mps must be finite and >= 0, got " +
                                FormatNumber(sigma_mps));
  }
  RequireFinitePositive(length_scale_m, "gusts.length_scale_m");
  RequireFinitePositive(airspeed_mps, "gusts.airspeed_mps");
}

double WindSpeedAt20FtMps(GustIntensity intensity) {
  switch (intensity) {
    case GustIntensity::kLight: return 15.0 * kMpsPerKnot;
    case GustIntensity::kModerate: return 30.0 * kMpsPerKnot;
    case GustIntensity::kSevere: return 45.0 * kMpsPerKnot;
  }
  throw std::invalid_argument("unknown gust intensity");
}

LowAltitudeGusts LowAltitudeDryden(GustIntensity intensity, double altitude_m) {
  if (!std::isfinite(altitude_m)) {
    throw std::invalid_argument("gusts.altitude_m must be finite, got " + FormatNumber(altitude_m));
  }
  const double h_ft = std::min(std::max(altitude_m / kMetresPerFoot, 10.0), 1000.0);
  const double base = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * WindSpeedAt20FtMps(intensity);
  LowAltitudeGusts out;
  out.sigma_mps = sigma_w / std::pow(base, 0.4);
  out.length_scale_m = h_ft / std::pow(base, 1.2) * kMetresPerFoot;
  return out;
}

FirstOrderGustStep DiscretiseLongitudinal(double length_scale_m, double airspeed_mps,
                                          double dt_s) {
  FirstOrderGustStep step;
  step.a = std::exp(-airspeed_mps * dt_s / length_scale_m);
  // 1 - a^2 = -expm1(-2 V dt / L), without cancellation at small steps.
  step.noise_gain = std::sqrt(-std::expm1(-2.0 * airspeed_mps * dt_s / length_scale_m));
  return step;
}

SecondOrderGustStep DiscretiseLateral(double length_scale_m, double airspeed_mps, double dt_s) {
  const double beta = airspeed_mps / length_scale_m;
  const double T = dt_s;
  SecondOrderGustStep step;
  const double decay = std::exp(-beta * T);
  step.phi << decay * (1.0 + beta * T), decay * T,  //
      -decay * beta * beta * T, decay * (1.0 - beta * T);
  const double q11 = kPi * ExponentialMoment(2, beta, T);
  const double q12 = 0.5 * kPi * T * T * std::exp(-2.0 * beta * T);
  const double q22 = kPi * (-std::expm1(-2.0 * beta * T) / (4.0 * beta) +
                            0.5 * T * (1.0 - beta * T) * std::exp(-2.0 * beta * T));
  step.noise_cov << q11, q12, q12, q22;
  const double l11 = std::sqrt(q11);
  const double l21 = q12 / l11;
  step.noise_factor << l11, 0.0, l21, std::sqrt(std::max(0.0, q22 - l21 * l21));
  const double k = 1.0 / std::sqrt(kPi * beta);
  step.output << k * beta * beta, k * std::sqrt(3.0) * beta;
  step.stationary_var << kPi / (4.0 * beta * beta * beta), kPi / (4.0 * beta);
  return step;
}

DrydenGust::DrydenGust(DrydenParams params, double dt_s) : params_(params), dt_s_(dt_s) {
  params_.Validate();
  RequireFinitePositive(dt_s, "dt_s");
  longitudinal_ = DiscretiseLongitudinal(params_.length_scale_m, params_.airspeed_mps, dt_s_);
  lateral_ = DiscretiseLateral(params_.length_scale_m, params_.airspeed_mps, dt_s_);
  Reset();
}

void DrydenGust::Reset() {
  normal_.Seed(params_.seed);
  StartGust(lateral_, normal_, u_, x_v_);
}

void DrydenGust::Step() {
  StepGust(longitudinal_, lateral_, normal_, u_, x_v_);
}

Eigen::Vector2d DrydenGust::gust_uv_mps() const {
  return GustUv(params_.sigma_mps, lateral_, u_, x_v_);
}

void WindParams::Validate() const {
  RequireFiniteVector(mean_ne_mps, "wind.mean_ne_mps");
  RequireFiniteVector(sinusoid_amplitude_ne_mps, "wind.sinusoid.amplitude_ne_mps");
  RequireFinitePositive(sinusoid_period_s, "wind.sinusoid.period_s");
  if (gusts) gusts->Validate();
}

std::uint64_t VehicleGustSeed(std::uint64_t seed, int index) {
  std::uint64_t z = seed + static_cast<std::uint64_t>(index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

WindField::WindField(WindParams params, int vehicle_count, double dt_s)
    : params_(std::move(params)), vehicle_count_(vehicle_count), dt_s_(dt_s) {
  params_.Validate();
  if (vehicle_count_ < 1) {
    throw std::invalid_argument("vehicle count must be >= 1, got " +
                                std::to_string(vehicle_count_));
  }
  RequireFinitePositive(dt_s_, "dt_s");
  const double speed = params_.mean_ne_mps.norm();
  axis_u_ne_ = speed > 0.0 ? Vector2d(params_.mean_ne_mps / speed) : Vector2d(1.0, 0.0);
  axis_v_ne_ = Vector2d(-axis_u_ne_[1], axis_u_ne_[0]);
  if (params_.gusts) {
    const int processes =
        params_.correlation == GustCorrelation::kShared ? 1 : vehicle_count_;
    const DrydenParams& g = *params_.gusts;
    longitudinal_ = DiscretiseLongitudinal(g.length_scale_m, g.airspeed_mps, dt_s_);
    lateral_ = DiscretiseLateral(g.length_scale_m, g.airspeed_mps, dt_s_);
    for (int i = 0; i < processes; ++i) seeds_.push_back(VehicleGustSeed(g.seed, i));
    normals_.resize(seeds_.size());
    u_.resize(seeds_.size());
    x_v_.resize(seeds_.size());
  }
  air_ne_mps_.resize(vehicle_count_, 2);
  Reset();
}

void WindField::Reset() {
  step_ = 0;
  for (std::size_t i = 0; i < seeds_.size(); ++i) {
    normals_[i].Seed(seeds_[i]);
    StartGust(lateral_, normals_[i], u_[i], x_v_[i]);
  }
  Update();
}

void WindField::Step() {
  ++step_;
  for (std::size_t i = 0; i < seeds_.size(); ++i) {
    StepGust(longitudinal_, lateral_, normals_[i], u_[i], x_v_[i]);
  }
  Update();
}

void WindField::Update() {
  steady_ne_mps_ =
      params_.mean_ne_mps +
      params_.sinusoid_amplitude_ne_mps * std::sin(2.0 * kPi * time_s() / params_.sinusoid_period_s);
  const Vector2d& steady = steady_ne_mps_;
  const double sigma = params_.gusts ? params_.gusts->sigma_mps : 0.0;
  for (int i = 0; i < vehicle_count_; ++i) {
    Vector2d w = steady;
    if (!seeds_.empty()) {
      const std::size_t k = seeds_.size() == 1 ? 0 : static_cast<std::size_t>(i);
      const Eigen::Vector2d g = GustUv(sigma, lateral_, u_[k], x_v_[k]);
      w += g[0] * axis_u_ne_ + g[1] * axis_v_ne_;
    }
    air_ne_mps_.row(i) = w.transpose();
  }
}

}  // namespace formsim
