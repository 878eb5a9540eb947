#include "formsim/flight/mixer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace formsim {
namespace {

// The largest k in [0, 1] that keeps u + k y within [lo, hi], entry by entry (u itself within).
template <class Vector>
double LargestFittingFraction(const Vector& u, const Vector& y, const Vector& lo, const Vector& hi) {
  double k = 1.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (y[j] > 0.0) k = std::min(k, (hi[j] - u[j]) / y[j]);
    if (y[j] < 0.0) k = std::min(k, (lo[j] - u[j]) / y[j]);
  }
  return std::max(k, 0.0);
}

}  // namespace

Mixer::Mixer(const Airframe& airframe) {
  airframe.Validate();
  const auto r = airframe.rotor_positions_B_m();
  const double c = airframe.yaw_moment_per_thrust_m();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& p = r[static_cast<size_t>(k)];
    // Thrust f e_z at p gives the moment p x (f e_z) = f (p_y, -p_x, 0), plus the yaw reaction.
    allocation_.col(k) << 1.0, p.y(), -p.x(), Airframe::kRotorYawSigns[static_cast<size_t>(k)] * c;
  }
  inverse_ = allocation_.inverse();
  f_min_n_ = airframe.min_thrust_per_rotor_n();
  f_max_n_ = airframe.max_thrust_per_rotor_n();
}

MixerOutput Mixer::Mix(double thrust_n, const Eigen::Vector3d& moment_B_n_m) const {
  MixerOutput out;
  const double t = std::clamp(thrust_n, 4.0 * f_min_n_, 4.0 * f_max_n_);
  out.saturated = t != thrust_n;
  const Eigen::Vector4d f_thrust = inverse_.col(0) * t;
  Eigen::Vector4d f_roll_pitch =
      inverse_.col(1) * moment_B_n_m.x() + inverse_.col(2) * moment_B_n_m.y();
  const Eigen::Vector4d f_yaw = inverse_.col(3) * moment_B_n_m.z();

  // Roll/pitch first: scale only if their spread alone does not fit the rotor range.
  const double range = f_max_n_ - f_min_n_;
  const double spread = f_roll_pitch.maxCoeff() - f_roll_pitch.minCoeff();
  if (spread > range) {
    out.roll_pitch_scale = range / spread;
    f_roll_pitch *= out.roll_pitch_scale;
    out.saturated = true;
  }
  Eigen::Vector4d f = f_thrust + f_roll_pitch;
  // Then the collective: shift uniformly (no moment changes) until every rotor fits.
  if (f.maxCoeff() > f_max_n_) {
    f.array() += f_max_n_ - f.maxCoeff();
    out.saturated = true;
  } else if (f.minCoeff() < f_min_n_) {
    f.array() += f_min_n_ - f.minCoeff();
    out.saturated = true;
  }
  // Yaw last: the largest fraction in [0, 1] that keeps every rotor within limits.
  const double yaw_scale = LargestFittingFraction<Eigen::Vector4d>(
      f, f_yaw, Eigen::Vector4d::Constant(f_min_n_),
      Eigen::Vector4d::Constant(f_max_n_));
  if (yaw_scale < 1.0) out.saturated = true;
  out.yaw_scale = yaw_scale;
  f += yaw_scale * f_yaw;
  // Rounding may leave a rotor a few ulps outside.
  out.rotor_thrusts_n = f.cwiseMax(f_min_n_).cwiseMin(f_max_n_);
  return out;
}

AllocationMixer::AllocationMixer(const ActuatorAllocation& a)
    : allocation_(a.allocation), u_min_(a.u_min), u_max_(a.u_max) {
  const Eigen::Index n = allocation_.cols();
  if (n < 1 || u_min_.size() != n || u_max_.size() != n) {
    throw std::invalid_argument("actuator allocation: expected 4 x n with n >= 1 and n control "
                                "limits, got 4 x " + std::to_string(n));
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(u_min_[j] < u_max_[j])) {
      throw std::invalid_argument("actuator allocation: control " + std::to_string(j) +
                                  " has an empty range");
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(allocation_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  if (sigma.size() < 4 || !(sigma[3] > 1e-9 * sigma[0])) {
    throw std::invalid_argument("actuator allocation: A has not full row rank");
  }
  inverse_ = svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  // Entries of p_T at rounding level of its largest are zeros (a moment actuator of a wrench).
  const Eigen::VectorXd d = inverse_.col(0);
  const double scale = d.cwiseAbs().maxCoeff();
  moves_with_thrust_.resize(static_cast<size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    moves_with_thrust_[static_cast<size_t>(j)] = std::abs(d[j]) > 1e-12 * scale;
  }
  const auto [lo, hi] = CollectiveInterval(Eigen::VectorXd::Zero(n));
  if (!(lo <= hi)) {
    throw std::invalid_argument("actuator allocation: no collective thrust fits the ranges with "
                                "zero moment");
  }
  thrust_min_n_ = lo;
  thrust_max_n_ = hi;
}

std::pair<double, double> AllocationMixer::CollectiveInterval(const Eigen::VectorXd& f) const {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < f.size(); ++j) {
    if (moves_with_thrust_[static_cast<size_t>(j)]) {
      const double d = inverse_(j, 0);
      const double a = (u_min_[j] - f[j]) / d;
      const double b = (u_max_[j] - f[j]) / d;
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    } else if (f[j] < u_min_[j] || f[j] > u_max_[j]) {
      return {1.0, 0.0};  // empty: the collective cannot move this control back
    }
  }
  return {lo, hi};
}

AllocationMixerOutput AllocationMixer::Mix(double thrust_n, const Eigen::Vector3d& M) const {
  AllocationMixerOutput out;
  const Eigen::Index n = allocation_.cols();
  const double t = std::clamp(thrust_n, thrust_min_n_, thrust_max_n_);
  out.saturated = t != thrust_n;
  Eigen::VectorXd r = inverse_.col(1) * M.x() + inverse_.col(2) * M.y();
  const Eigen::VectorXd y = inverse_.col(3) * M.z();

  // Roll/pitch: the largest s in [0, 1] for which an alpha fits. Every bound of alpha is linear
  // in s (bound = c + e s); s must keep each lower bound below each upper bound, and each control
  // the collective does not move within its range.
  double s = 1.0;
  std::vector<std::pair<double, double>> lower;  // (c, e)
  std::vector<std::pair<double, double>> upper;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (moves_with_thrust_[static_cast<size_t>(j)]) {
      const double d = inverse_(j, 0);
      const std::pair<double, double> at_min{u_min_[j] / d, -r[j] / d};
      const std::pair<double, double> at_max{u_max_[j] / d, -r[j] / d};
      lower.push_back(d > 0.0 ? at_min : at_max);
      upper.push_back(d > 0.0 ? at_max : at_min);
    } else if (r[j] > 0.0) {
      s = std::min(s, u_max_[j] / r[j]);
    } else if (r[j] < 0.0) {
      s = std::min(s, u_min_[j] / r[j]);
    }
  }
  for (const auto& [c_lo, e_lo] : lower) {
    for (const auto& [c_hi, e_hi] : upper) {
      if (e_lo - e_hi > 0.0) s = std::min(s, (c_hi - c_lo) / (e_lo - e_hi));
    }
  }
  s = std::max(s, 0.0);
  if (s < 1.0) {
    out.roll_pitch_scale = s;
    r *= s;
    out.saturated = true;
  }
  // The collective: the thrust closest to t that fits with the roll/pitch part.
  const auto [alpha_lo, alpha_hi] = CollectiveInterval(r);
  // At s's limit the interval is one point, which rounding may leave a few ulps empty.
  const double alpha =
      alpha_lo <= alpha_hi ? std::clamp(t, alpha_lo, alpha_hi) : 0.5 * (alpha_lo + alpha_hi);
  if (alpha != t) out.saturated = true;
  Eigen::VectorXd u = r + alpha * inverse_.col(0);
  // Yaw last: the largest fraction in [0, 1] that keeps every control within its range.
  const double k = LargestFittingFraction(u, y, u_min_, u_max_);
  if (k < 1.0) out.saturated = true;
  out.yaw_scale = k;
  u += k * y;
  // Rounding may leave a control a few ulps outside.
  out.controls = u.cwiseMax(u_min_).cwiseMin(u_max_);
  return out;
}

}  // namespace formsim
