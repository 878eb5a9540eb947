#include "formsim/sim/lagged_params.hpp"

namespace formsim {

const ParamTable<LaggedParams>& LaggedParamTable() {
  using L = LaggedParams;
  // clang-format off
  static const ParamTable<L> table = {
    // 1000 s: past it the vehicle does not follow its command within any run's duration.
    {"velocity_time_constant_s", &L::velocity_time_constant_s, "s", ParamRange::LeftOpen(0.0, 1000.0), "tau of v_dot = (v_ref - v) / tau (absent: dynamic.inner_loop's preset's)"},
  };
  // clang-format on
  return table;
}

void LaggedParams::Validate() const { ThrowIfInvalidParam(LaggedParamTable(), *this, "lagged"); }

}  // namespace formsim
