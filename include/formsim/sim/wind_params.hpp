#pragma once
/// @file
/// Scenario keys under `wind:` (the air's horizontal velocity, on every plant) and their tables.
///
/// The block says what the user asked for; Simulation resolves it, once, into the core's wind
/// field parameters (WindParams, core/wind.hpp) with ResolveWind(): a gust intensity becomes the
/// MIL-F-8785C low-altitude sigma and length scale at gusts.altitude_m (default: the take-off
/// altitude dynamic.takeoff_altitude_m), unless sigma_mps or length_scale_m are given. Every key is
/// one row of WindParamTable(), WindSinusoidParamTable() or WindGustParamTable(): loading, `--set`,
/// the resolved copy, the allowed-key list and Scenario::Validate read those tables. docs/air.md
/// gives the equations per plant.

#include <cstdint>
#include <optional>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"
#include "formsim/core/wind.hpp"

namespace formsim {

/// The gust models a scenario may name (wind.gusts.model).
enum class GustModel {
  kDryden,  ///< MIL-F-8785C's Dryden forms (core/wind.hpp)
};

/// The `wind.gusts:` block.
struct WindGustKeys {
  GustModel model = GustModel::kDryden;
  /// The low-altitude intensity (W20 = 15 / 30 / 45 kt) that sets sigma and L at altitude_m.
  GustIntensity intensity = GustIntensity::kLight;
  std::optional<double> sigma_mps;       ///< sigma_u = sigma_v, m/s; overrides the intensity's
  std::optional<double> length_scale_m;  ///< L_u = L_v, m; overrides the altitude formula's
  std::optional<double> altitude_m;      ///< h of the formulas, m; empty: the take-off altitude
  /// V in the transfer functions, m/s: the correlation time is L / V. The default,
  /// DrydenParams's 1 m/s, is of the order of a formation's manoeuvring speeds (a hovering
  /// vehicle crosses no turbulence at all, so V cannot be its airspeed then).
  double airspeed_mps = DrydenParams{}.airspeed_mps;
  GustCorrelation correlation = GustCorrelation::kIndependent;
  std::uint64_t seed = 1;  ///< the gusts' generator seed; the same on every plant
};

/// The `wind:` block.
struct WindKeys {
  Vector2d mean_ne_mps = Vector2d::Zero();  ///< the air's mean velocity (where it goes), m/s
  Vector2d sinusoid_amplitude_ne_mps = Vector2d::Zero();          ///< wind.sinusoid.amplitude_ne_mps
  double sinusoid_period_s = WindParams{}.sinusoid_period_s;      ///< wind.sinusoid.period_s
  std::optional<WindGustKeys> gusts;  ///< wind.gusts; empty: no gusts
};

/// The wind's physical bound: |mean| and |amplitude| (Euclidean norms) at most this, m/s (a
/// rotorcraft formation flies in no stronger air).
inline constexpr double kMaxWindSpeedMps = 50.0;

/// The keys of `wind:` itself (mean_ne_mps).
const ParamTable<WindKeys>& WindParamTable();
/// The keys of `wind.sinusoid:` (amplitude_ne_mps, period_s).
const ParamTable<WindKeys>& WindSinusoidParamTable();
/// The keys of `wind.gusts:`.
const ParamTable<WindGustKeys>& WindGustParamTable();

/// The first problem of @p keys, as (scenario key, problem): a row out of range, or a mean or
/// amplitude whose norm exceeds kMaxWindSpeedMps. Empty when there is none.
std::optional<std::pair<std::string, std::string>> FirstInvalidWindKey(const WindKeys& keys);

/// The gusts' sigma and L as flown: the given values, else MIL-F-8785C's at the altitude
/// (gusts.altitude_m, else @p takeoff_altitude_m).
LowAltitudeGusts ResolvedGustScales(const WindGustKeys& gusts, double takeoff_altitude_m);

/// The wind field's parameters for @p keys (see the file comment).
WindParams ResolveWind(const WindKeys& keys, double takeoff_altitude_m);

}  // namespace formsim
