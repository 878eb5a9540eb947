#include "formsim/sim/wind_params.hpp"

#include <string>
#include <utility>

#include "formsim/core/format.hpp"

namespace formsim {

const ParamTable<WindKeys>& WindParamTable() {
  using W = WindKeys;
  // clang-format off
  static const ParamTable<W> table = {
    {"mean_ne_mps", &W::mean_ne_mps, "m/s", ParamRange::Closed(-kMaxWindSpeedMps, kMaxWindSpeedMps), "the air's mean velocity, [north, east] (where the air goes; |mean| <= 50)"},
  };
  // clang-format on
  return table;
}

const ParamTable<WindKeys>& WindSinusoidParamTable() {
  using W = WindKeys;
  // clang-format off
  static const ParamTable<W> table = {
    {"amplitude_ne_mps", &W::sinusoid_amplitude_ne_mps, "m/s", ParamRange::Closed(-kMaxWindSpeedMps, kMaxWindSpeedMps), "A in mean + A sin(2 pi t / period_s), [north, east] (|A| <= 50)"},
    {"period_s", &W::sinusoid_period_s, "s", ParamRange::LeftOpen(0.0, 1e6), "the sinusoid's period"},
  };
  // clang-format on
  return table;
}

const ParamTable<WindGustKeys>& WindGustParamTable() {
  using G = WindGustKeys;
  // Bounds: 20 m/s of gust sigma is beyond MIL-F-8785C's severe low-altitude turbulence (about
  // 4.6 m/s at 10 ft); a length scale past 10 km or an airspeed past 100 m/s is no rotorcraft's.
  // clang-format off
  static const ParamTable<G> table = {
    {"model", EnumOf<&G::model>(), "", ParamRange::OneOf({"dryden"}), "the gusts' spectra: dryden (MIL-F-8785C; longitudinal first order, lateral second order)"},
    {"intensity", EnumOf<&G::intensity>(), "", ParamRange::OneOf({"light", "moderate", "severe"}), "low-altitude intensity, W20 = 15 / 30 / 45 kt: sets sigma_mps and length_scale_m at altitude_m"},
    {"sigma_mps", &G::sigma_mps, "m/s", ParamRange::Closed(0.0, 20.0), "sigma_u = sigma_v (default: the intensity's at altitude_m)"},
    {"length_scale_m", &G::length_scale_m, "m", ParamRange::LeftOpen(0.0, 1e4), "L_u = L_v (default: the altitude formula's)"},
    {"altitude_m", &G::altitude_m, "m", ParamRange::Closed(0.0, 1e4), "h of the low-altitude formulas, clamped to 10..1000 ft (default: dynamic.takeoff_altitude_m)"},
    {"airspeed_mps", &G::airspeed_mps, "m/s", ParamRange::LeftOpen(0.0, 100.0), "V of the transfer functions: the correlation time is L / V"},
    {"correlation", EnumOf<&G::correlation>(), "", ParamRange::OneOf({"independent", "shared"}), "independent: one gust process per vehicle; shared: one gust for the team"},
    {"seed", &G::seed, "", ParamRange::Any(), "seed of the gusts (the same gusts on every plant)"},
  };
  // clang-format on
  return table;
}

std::optional<std::pair<std::string, std::string>> FirstInvalidWindKey(const WindKeys& keys) {
  if (auto bad = FirstInvalidParam(WindParamTable(), keys, "wind")) return bad;
  if (auto bad = FirstInvalidParam(WindSinusoidParamTable(), keys, "wind.sinusoid")) return bad;
  if (keys.gusts) {
    if (auto bad = FirstInvalidParam(WindGustParamTable(), *keys.gusts, "wind.gusts")) return bad;
  }
  const auto norm = [](const char* key, const Vector2d& v)
      -> std::optional<std::pair<std::string, std::string>> {
    if (v.norm() <= kMaxWindSpeedMps) return std::nullopt;
    return {{key, "must have a norm <= " + FormatNumber(kMaxWindSpeedMps) + " m/s, got " +
                      FormatNumber(v.norm())}};
  };
  if (auto bad = norm("wind.mean_ne_mps", keys.mean_ne_mps)) return bad;
  return norm("wind.sinusoid.amplitude_ne_mps", keys.sinusoid_amplitude_ne_mps);
}

LowAltitudeGusts ResolvedGustScales(const WindGustKeys& gusts, double takeoff_altitude_m) {
  LowAltitudeGusts out =
      LowAltitudeDryden(gusts.intensity, gusts.altitude_m ? *gusts.altitude_m : takeoff_altitude_m);
  if (gusts.sigma_mps) out.sigma_mps = *gusts.sigma_mps;
  if (gusts.length_scale_m) out.length_scale_m = *gusts.length_scale_m;
  return out;
}

WindParams ResolveWind(const WindKeys& keys, double takeoff_altitude_m) {
  WindParams p;
  p.mean_ne_mps = keys.mean_ne_mps;
  p.sinusoid_amplitude_ne_mps = keys.sinusoid_amplitude_ne_mps;
  p.sinusoid_period_s = keys.sinusoid_period_s;
  if (keys.gusts) {
    const LowAltitudeGusts scales = ResolvedGustScales(*keys.gusts, takeoff_altitude_m);
    DrydenParams d;
    d.sigma_mps = scales.sigma_mps;
    d.length_scale_m = scales.length_scale_m;
    d.airspeed_mps = keys.gusts->airspeed_mps;
    d.seed = keys.gusts->seed;
    p.gusts = d;
    p.correlation = keys.gusts->correlation;
  }
  return p;
}

}  // namespace formsim
