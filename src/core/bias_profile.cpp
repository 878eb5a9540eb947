#include "formsim/core/bias_profile.hpp"

#include <cmath>
#include <stdexcept>

namespace formsim {

const ParamTable<BiasProfile>& BiasProfileParamTable() {
  using B = BiasProfile;
  const ParamRange bias = ParamRange::Closed(-50.0, 50.0);
  // clang-format off
  static const ParamTable<B> table = {
    {"kind", EnumOf<&B::kind>(), "", ParamRange::OneOf({"constant", "step", "ramp", "sinusoid", "random_walk"}), "how the bias evolves; every kind starts at initial_ne_mps"},
    {"initial_ne_mps", &B::initial_ne_mps, "m/s", bias, "b(0), [north, east]"},
    {"step_to_ne_mps", &B::step_to_ne_mps, "m/s", bias, "step: the value after step_time_s"},
    {"step_time_s", &B::step_time_s, "s", ParamRange::Closed(0.0, 1e9), "step: when the bias jumps"},
    {"rate_ne_mps2", &B::rate_ne_mps2, "m/s^2", bias, "ramp: d b / dt"},
    {"amplitude_ne_mps", &B::amplitude_ne_mps, "m/s", bias, "sinusoid: A in b = initial + A sin(2 pi t / T)"},
    {"period_s", &B::period_s, "s", ParamRange::LeftOpen(0.0, 1e9), "sinusoid: T"},
    {"random_walk_std_mps_per_sqrt_s", &B::random_walk_std_mps_per_sqrt_s, "m/s/sqrt(s)", ParamRange::Closed(0.0, 50.0), "random_walk: standard deviation of the increment per sqrt(s)"},
    {"seed", &B::seed, "", ParamRange::Any(), "random_walk: generator seed"},
  };
  // clang-format on
  return table;
}

void BiasProfile::Validate() const { ThrowIfInvalidParam(BiasProfileParamTable(), *this, "bias"); }

BiasProcess::BiasProcess(const BiasProfile& profile) : profile_(profile) {
  profile_.Validate();
  Reset();
}

void BiasProcess::Reset() {
  rng_.seed(profile_.seed);
  normal_.reset();
  value_ne_mps_ = profile_.initial_ne_mps;
  if (profile_.kind == BiasProfile::Kind::kStep && profile_.step_time_s <= 0.0) {
    value_ne_mps_ = profile_.step_to_ne_mps;
  }
}

void BiasProcess::Advance(double t_s, double dt_s) {
  using Kind = BiasProfile::Kind;
  switch (profile_.kind) {
    case Kind::kConstant:
      break;
    case Kind::kStep:
      value_ne_mps_ = t_s >= profile_.step_time_s ? profile_.step_to_ne_mps : profile_.initial_ne_mps;
      break;
    case Kind::kRamp:
      value_ne_mps_ = profile_.initial_ne_mps + t_s * profile_.rate_ne_mps2;
      break;
    case Kind::kSinusoid:
      value_ne_mps_ = profile_.initial_ne_mps +
                      std::sin(2.0 * M_PI * t_s / profile_.period_s) * profile_.amplitude_ne_mps;
      break;
    case Kind::kRandomWalk: {
      const double s = profile_.random_walk_std_mps_per_sqrt_s * std::sqrt(dt_s);
      value_ne_mps_ += s * Vector2d(normal_(rng_), normal_(rng_));
      break;
    }
  }
}

}  // namespace formsim
