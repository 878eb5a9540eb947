#pragma once
/// @file
/// Rotor aerodynamics near the ground and below another vehicle: the ground effect on thrust and
/// the downwash of a hovering rotor's wake.
///
/// Sources:
/// - I. C. Cheeseman and W. E. Bennett, "The effect of the ground on a helicopter rotor in
///   forward flight", Aeronautical Research Council R&M 3021, 1955 (the image-source model of
///   the ground effect in hover).
/// - J. G. Leishman, "Principles of Helicopter Aerodynamics", 2nd ed., Cambridge University
///   Press, 2006, chapter 2 (momentum theory: the hover induced velocity).
/// - S. B. Pope, "Turbulent Flows", Cambridge University Press, 2000, section 5.1 (the
///   self-similar round jet: centreline velocity decaying as 1 / distance, half-width spreading
///   rate S = 0.094).

namespace formsim {

/// Below this height per rotor radius the ground-effect factor is held at its value there.
constexpr double kGroundEffectMinHeightPerRadius = 0.5;

/// Thrust in ground effect over thrust out of it, at the same power (Cheeseman and Bennett 1955):
///   T / T_inf = 1 / (1 - (R / (4 z))^2),
/// z the rotor's height above the ground, R its radius, both m. The image-source model behind it
/// diverges at z = R / 4; it is used down to z = R / 2, where the factor is 4 / 3, and held at
/// 4 / 3 below (z < R / 2, the ground itself and below it included). The clamp is a choice: it
/// keeps the factor finite and continuous, and the model's correction (R / 4z)^2 is at most 1/4
/// where it is used, a range over which the source model stays a small perturbation of the free
/// rotor. Above, the factor falls towards 1: 16/15 at z = R, 64/63 at z = 2R.
/// @throws std::invalid_argument if @p height_m is not finite or @p rotor_radius_m is not
/// finite and > 0.
double GroundEffectThrustFactor(double height_m, double rotor_radius_m);

/// The out-of-ground-effect thrust T_inf that holds a vehicle of weight @p weight_n (N) in hover
/// with its rotors at @p height_m: T_inf * factor(z) = m g, so T_inf = m g / factor(z)
/// = m g (1 - (R / 4z)^2) above the clamp, and 3 m g / 4 below it. N.
/// @throws std::invalid_argument as GroundEffectThrustFactor, or if @p weight_n is not finite.
double HoverThrustOutOfGroundEffect(double weight_n, double height_m, double rotor_radius_m);

/// The hovering upper vehicle's wake, as one actuator disk of all its rotors.
struct RotorWakeParams {
  double thrust_n = 0.0;                 ///< the upper vehicle's total thrust T, N (finite, >= 0)
  double disk_area_m2 = 0.0;             ///< A, the sum of its rotor disks' areas, m^2 (> 0)
  double air_density_kgpm3 = 1.225;      ///< rho, kg/m^3 (> 0; ISA sea level)
  /// db/dd, the wake's 1/e radius per distance below the disk (> 0): Pope's half-width spreading
  /// rate 0.094 over sqrt(ln 2), the half-width of a Gaussian profile per its 1/e radius.
  double spreading_rate = 0.094 / 0.83255461115769776;

  /// @throws std::invalid_argument naming the parameter and the bad value when out of range.
  void Validate() const;
};

/// Momentum theory's hover induced velocity at the disk, v_h = sqrt(T / (2 rho A)), m/s.
double HoverInducedVelocityMps(const RotorWakeParams& wake);

/// The downwash at a point @p below_m under the upper vehicle's disk (m, > 0 below) and
/// @p lateral_m from its axis (m): the wake as a round turbulent jet of momentum flux T,
///   w(d, r) = w_c(d) exp(-(r / b(d))^2),  b(d) = b0 + S d,
///   w_c(d) = sqrt(2 T / (pi rho)) / b(d)   (rho pi b^2 w_c^2 / 2 = T at every d),
///   b0 = 2 sqrt(A / pi)                    (so that w_c(0) = v_h),
/// which decays as 1 / d far below (Pope's self-similar jet) and starts at the disk with the
/// momentum-theory induced velocity. On the axis it decays from the disk down; at an offset r it
/// grows with d while the wake spreads towards the point and decays once b(d) >= sqrt(2) r (the
/// maximum of -ln b - r^2 / b^2). Zero at and above the disk's plane (d <= 0). m/s, downward,
/// >= 0.
/// @throws std::invalid_argument if @p wake fails Validate() or an offset is not finite.
double DownwashVelocityMps(const RotorWakeParams& wake, double below_m, double lateral_m);

/// What the wake does to a vehicle in it.
struct Downwash {
  double velocity_mps = 0.0;  ///< w, the air's downward velocity at the vehicle, m/s (>= 0)
  /// The extra downward force of that air on the vehicle, as quadratic drag on its vertical drag
  /// area: F = rho C_D A_v w^2 / 2, N (>= 0).
  double force_n = 0.0;
};

/// The downwash on a vehicle of vertical drag area @p drag_area_m2 (C_D A_v, m^2, finite >= 0)
/// at @p below_m under and @p lateral_m beside the upper vehicle (DownwashVelocityMps).
/// @throws std::invalid_argument as DownwashVelocityMps, or for a bad @p drag_area_m2.
Downwash DownwashOn(const RotorWakeParams& wake, double drag_area_m2, double below_m,
                    double lateral_m);

}  // namespace formsim
