#pragma once
/// @file
/// The air's horizontal velocity at each vehicle: a mean, a sinusoid and Dryden gusts.
///
/// Sources:
/// - MIL-F-8785C, "Flying Qualities of Piloted Airplanes", US Department of Defense, 1980,
///   section 3.7 (atmospheric disturbances: the Dryden forms, and the low-altitude intensities
///   and scales).
/// - MIL-HDBK-1797, "Flying Qualities of Piloted Aircraft", 1997 (the same low-altitude
///   formulas, with the autocorrelations of the Dryden forms).
///
/// Frames: North/East pairs (`_ne`), as in core/types.hpp. The gusts' longitudinal axis u points
/// along the mean wind (North when the mean is zero); the lateral axis v is u turned 90 degrees
/// towards East (u = North gives v = East).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "formsim/core/normal_generator.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Parameters of one Dryden gust process (both horizontal axes, sigma_u = sigma_v, L_u = L_v, as
/// in the low-altitude model of MIL-F-8785C).
struct DrydenParams {
  double sigma_mps = 0.0;        ///< sigma_u = sigma_v, m/s (finite, >= 0; 0: no gusts)
  double length_scale_m = 30.0;  ///< L_u = L_v, m (finite, > 0)
  /// V in the transfer functions, m/s (finite, > 0): the speed at which the vehicle crosses the
  /// frozen turbulence field, which sets the correlation time L / V. The default, 1 m/s, is of
  /// the order of a formation's manoeuvring speeds; callers set it.
  double airspeed_mps = 1.0;
  std::uint64_t seed = 1;  ///< generator seed; the same seed gives the same gusts

  /// @throws std::invalid_argument naming the parameter and the bad value when out of range.
  void Validate() const;
};

/// Low-altitude turbulence intensity of MIL-F-8785C, by the wind speed at 20 ft, W20.
enum class GustIntensity {
  kLight,     ///< W20 = 15 kt
  kModerate,  ///< W20 = 30 kt
  kSevere,    ///< W20 = 45 kt
};

/// W20 of @p intensity, m/s (1 kt = 1852/3600 m/s): 15, 30 or 45 kt.
double WindSpeedAt20FtMps(GustIntensity intensity);

/// sigma and L of the horizontal gusts at an altitude (MIL-F-8785C, low altitude), with
/// h in feet:
///   sigma_w = 0.1 W20,
///   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
///   L_u = L_v = h / (0.177 + 0.000823 h)^1.2   (ft).
/// The formulas are given for 10 ft <= h <= 1000 ft; h is clamped to that band (3.048 m to
/// 304.8 m), so a vehicle below 10 ft sees the 10 ft values. At h = 1000 ft they give
/// sigma_u = sigma_w and L_u = h.
struct LowAltitudeGusts {
  double sigma_mps = 0.0;     ///< sigma_u = sigma_v, m/s
  double length_scale_m = 0;  ///< L_u = L_v, m
};
/// @throws std::invalid_argument if @p altitude_m is not finite.
LowAltitudeGusts LowAltitudeDryden(GustIntensity intensity, double altitude_m);

/// The exact discretisation of the longitudinal form at a step dt.
///
/// H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)   (MIL-F-8785C),
/// driven by white noise of unit one-sided power spectral density (variance = integral over
/// omega in [0, inf) of |H(j omega)|^2, which is sigma_u^2 here). Its output is the stationary
/// Gauss-Markov process with R(tau) = sigma_u^2 exp(-V |tau| / L_u), so at t_k = k dt
///   u(k+1) = a u(k) + sigma_u sqrt(1 - a^2) n(k),  a = exp(-V dt / L_u),  n ~ N(0, 1),
/// holds exactly (no approximation in dt).
struct FirstOrderGustStep {
  double a = 0.0;          ///< exp(-V dt / L)
  double noise_gain = 0;   ///< sqrt(1 - a^2), for a unit-variance process
};
/// Arguments finite and > 0 (not checked here; DrydenGust checks them).
FirstOrderGustStep DiscretiseLongitudinal(double length_scale_m, double airspeed_mps, double dt_s);

/// The exact discretisation of the lateral form at a step dt, for a unit-variance process
/// (the gust is sigma_v times its output).
///
/// H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2
/// (MIL-F-8785C), with the same unit one-sided white noise; its output has
/// R(tau) = sigma_v^2 (1 - V |tau| / (2 L_v)) exp(-V |tau| / L_v).
///
/// Realisation, with beta = V / L and x = [x1, x2]:
///   x' = A x + b w,  A = [0, 1; -beta^2, -2 beta],  b = [0, 1],  E[w(t) w(t')] = pi delta(t - t')
///   (unit one-sided density is two-sided intensity pi),
///   y = c^T x,  c = k [beta^2, sqrt(3) beta],  k = 1 / sqrt(pi beta)   (sigma_v = 1),
/// so that c^T (sI - A)^-1 b = H_v(s) / sigma_v. Over a step T = dt, exactly:
///   Phi = exp(A T) = exp(-beta T) [1 + beta T, T; -beta^2 T, 1 - beta T]
///   (A + beta I is nilpotent), and the noise covariance
///   Q = pi integral_0^T exp(A s) b b^T exp(A^T s) ds, with exp(A s) b = exp(-beta s) [s, 1 - beta s]:
///   Q11 = pi integral_0^T s^2 exp(-2 beta s) ds = pi 2 / (2 beta)^3 P(3, 2 beta T),
///   Q12 = pi integral_0^T s (1 - beta s) exp(-2 beta s) ds = (pi / 2) T^2 exp(-2 beta T),
///   Q22 = pi integral_0^T (1 - beta s)^2 exp(-2 beta s) ds
///       = pi ((1 - exp(-2 beta T)) / (4 beta) + (T / 2) (1 - beta T) exp(-2 beta T)),
/// (the integrands of Q12 and Q22 are the derivatives of exp(-2 beta s) s^2 / 2 and of
/// exp(-2 beta s) (s / 2 - beta s^2 / 2 - 1 / (4 beta)); P is the regularised lower incomplete
/// gamma function, summed by its series when 2 beta T < 1, so no digits cancel at small steps).
/// The stationary covariance is
///   P_inf = diag(pi / (4 beta^3), pi / (4 beta)),  with c^T P_inf c = 1,
/// and P_inf = Phi P_inf Phi^T + Q.
struct SecondOrderGustStep {
  Eigen::Matrix2d phi = Eigen::Matrix2d::Zero();          ///< exp(A dt)
  Eigen::Matrix2d noise_cov = Eigen::Matrix2d::Zero();    ///< Q
  Eigen::Matrix2d noise_factor = Eigen::Matrix2d::Zero(); ///< lower triangular L, L L^T = Q
  Eigen::Vector2d output = Eigen::Vector2d::Zero();       ///< c
  Eigen::Vector2d stationary_var = Eigen::Vector2d::Zero();  ///< diag of P_inf
};
/// Arguments finite and > 0 (not checked here; DrydenGust checks them).
SecondOrderGustStep DiscretiseLateral(double length_scale_m, double airspeed_mps, double dt_s);

/// One Dryden gust process: the longitudinal and lateral gust along the axes (u, v), sampled at
/// t_k = k dt. Both axes start from their stationary distributions, so the process is stationary
/// from k = 0. One generator per process (a ZigguratNormal on xoshiro256++ seeded with
/// params.seed: 32 bytes of state, and a series fixed by the seed alone); each step draws, in
/// order, one normal for u and two for v.
class DrydenGust {
 public:
  /// @throws std::invalid_argument if @p params fails Validate() or @p dt_s is not finite > 0.
  DrydenGust(DrydenParams params, double dt_s);

  /// Back to k = 0, with the seed's first draws.
  void Reset();
  /// k -> k + 1.
  void Step();
  /// [u, v] gust at t_k, m/s.
  Eigen::Vector2d gust_uv_mps() const;

  const DrydenParams& params() const { return params_; }
  double dt_s() const { return dt_s_; }

 private:
  DrydenParams params_;
  double dt_s_;
  FirstOrderGustStep longitudinal_;
  SecondOrderGustStep lateral_;
  ZigguratNormal normal_;
  double u_ = 0.0;                                  ///< unit-variance longitudinal state
  Eigen::Vector2d x_v_ = Eigen::Vector2d::Zero();   ///< lateral state (unit-variance output)
};

/// How the vehicles' gusts relate.
enum class GustCorrelation {
  kIndependent,  ///< one process per vehicle, seeded from the seed and the vehicle's index
  kShared,       ///< one process for the team: every vehicle feels the same gust
};

/// Parameters of the wind field.
struct WindParams {
  Vector2d mean_ne_mps = Vector2d::Zero();  ///< the air's mean velocity (where it goes), m/s
  Vector2d sinusoid_amplitude_ne_mps = Vector2d::Zero();  ///< m/s, added to the mean
  double sinusoid_period_s = 60.0;                        ///< s (finite, > 0)
  std::optional<DrydenParams> gusts;                      ///< none: no gusts
  GustCorrelation correlation = GustCorrelation::kIndependent;

  /// @throws std::invalid_argument naming the parameter and the bad value when out of range.
  void Validate() const;
};

/// The seed of vehicle @p index's process under kIndependent: SplitMix64 (Steele, Lea and
/// Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014) of
/// seed + (index + 1) * 0x9E3779B97F4A7C15, so neighbouring indices get unrelated streams.
/// kShared uses vehicle 0's seed.
std::uint64_t VehicleGustSeed(std::uint64_t seed, int index);

/// The air's horizontal velocity at each vehicle of a team, at t_k = k dt:
///   w_i(t_k) = mean + A sin(2 pi t_k / P) + g_u,i(t_k) e_u + g_v,i(t_k) e_v,
/// with e_u the mean's direction (North when the mean is zero) and e_v = [-e_u,E, e_u,N].
/// Deterministic for its parameters, team size and dt; it knows nothing of the plant. Vehicle i's
/// gusts are those of DrydenGust with the seed VehicleGustSeed(seed, i) (vehicle 0's for every
/// vehicle under kShared); the field keeps the processes' discretisation once and each process's
/// state (its generator, u and x_v) in arrays, so a step reads about 64 bytes per process.
class WindField {
 public:
  /// @throws std::invalid_argument if @p params fails Validate(), @p vehicle_count < 1 or
  /// @p dt_s is not finite > 0.
  WindField(WindParams params, int vehicle_count, double dt_s);

  /// Back to k = 0.
  void Reset();
  /// k -> k + 1.
  void Step();

  /// w at t_k, one row per vehicle, m/s.
  const TeamMatrix& air_velocity_ne_mps() const { return air_ne_mps_; }
  /// t_k = k dt, s.
  double time_s() const { return static_cast<double>(step_) * dt_s_; }
  /// e_u, the gusts' longitudinal axis, and e_v, the lateral one.
  const Vector2d& longitudinal_axis_ne() const { return axis_u_ne_; }
  const Vector2d& lateral_axis_ne() const { return axis_v_ne_; }
  /// mean + A sin(2 pi t_k / P): w at t_k without the gusts, m/s.
  const Vector2d& steady_ne_mps() const { return steady_ne_mps_; }
  const WindParams& params() const { return params_; }

 private:
  void Update();

  WindParams params_;
  int vehicle_count_;
  double dt_s_;
  Vector2d axis_u_ne_;
  Vector2d axis_v_ne_;
  /// One discretisation for every process (they differ only in their seeds).
  FirstOrderGustStep longitudinal_;
  SecondOrderGustStep lateral_;
  std::vector<std::uint64_t> seeds_;     ///< none, one (shared) or one per vehicle
  std::vector<ZigguratNormal> normals_;  ///< each process's generator
  std::vector<double> u_;                ///< each process's unit-variance longitudinal state
  std::vector<Eigen::Vector2d> x_v_;     ///< each process's lateral state
  long long step_ = 0;
  Vector2d steady_ne_mps_ = Vector2d::Zero();
  TeamMatrix air_ne_mps_;
};

}  // namespace formsim
