#include "formsim/flight/aero.hpp"

#include "formsim/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void RequireFinite(double value, const std::string& name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(name + " must be finite, got " + FormatNumber(value));
  }
}

void RequireFinitePositive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(name + " must be finite and > 0, got " + FormatNumber(value));
  }
}

void RequireFiniteNonNegative(double value, const std::string& name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(name + " must be finite and >= 0, got " + FormatNumber(value));
  }
}

}  // namespace

double GroundEffectThrustFactor(double height_m, double rotor_radius_m) {
  RequireFinite(height_m, "height_m");
  RequireFinitePositive(rotor_radius_m, "rotor_radius_m");
  const double z = std::max(height_m, kGroundEffectMinHeightPerRadius * rotor_radius_m);
  const double q = rotor_radius_m / (4.0 * z);
  return 1.0 / (1.0 - q * q);
}

double HoverThrustOutOfGroundEffect(double weight_n, double height_m, double rotor_radius_m) {
  RequireFinite(weight_n, "weight_n");
  return weight_n / GroundEffectThrustFactor(height_m, rotor_radius_m);
}

void RotorWakeParams::Validate() const {
  RequireFiniteNonNegative(thrust_n, "wake.thrust_n");
  RequireFinitePositive(disk_area_m2, "wake.disk_area_m2");
  RequireFinitePositive(air_density_kgpm3, "wake.air_density_kgpm3");
  RequireFinitePositive(spreading_rate, "wake.spreading_rate");
}

double HoverInducedVelocityMps(const RotorWakeParams& wake) {
  wake.Validate();
  return std::sqrt(wake.thrust_n / (2.0 * wake.air_density_kgpm3 * wake.disk_area_m2));
}

double DownwashVelocityMps(const RotorWakeParams& wake, double below_m, double lateral_m) {
  wake.Validate();
  RequireFinite(below_m, "below_m");
  RequireFinite(lateral_m, "lateral_m");
  if (below_m <= 0.0) return 0.0;
  const double b0 = 2.0 * std::sqrt(wake.disk_area_m2 / kPi);
  const double b = b0 + wake.spreading_rate * below_m;
  const double centre = std::sqrt(2.0 * wake.thrust_n / (kPi * wake.air_density_kgpm3)) / b;
  const double r = lateral_m / b;
  return centre * std::exp(-r * r);
}

Downwash DownwashOn(const RotorWakeParams& wake, double drag_area_m2, double below_m,
                    double lateral_m) {
  RequireFiniteNonNegative(drag_area_m2, "drag_area_m2");
  Downwash out;
  out.velocity_mps = DownwashVelocityMps(wake, below_m, lateral_m);
  out.force_n = 0.5 * wake.air_density_kgpm3 * drag_area_m2 * out.velocity_mps * out.velocity_mps;
  return out;
}

}  // namespace formsim
