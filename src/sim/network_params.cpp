#include "formsim/sim/network_params.hpp"

namespace formsim {

const ParamTable<NetworkParams>& NetworkParamTable() {
  using N = NetworkParams;
  ParamRange probability = ParamRange::Closed(0.0, 1.0);  // [0, 1): a link that loses everything is no link
  probability.hi_open = true;
  // clang-format off
  static const ParamTable<N> table = {
    {"delay_s", &N::delay_s, "s", ParamRange::NonNegative(), "transport delay of every link, rounded to whole dt_s steps"},
    {"delay_applies_to", &N::delay_applies_to, "", ParamRange::OneOf({"relative", "neighbours"}), "relative: p_i(t - tau) - p_j(t - tau); neighbours: own position now, the neighbour's delayed"},
    {"loss_probability", &N::loss_probability, "", probability, "each message on each directed link is lost with this probability; the last received is held"},
    {"range_m", &N::range_m, "m", ParamRange::Positive(), "a link exists only while the pair is within this distance (absent: always)"},
    {"range_hysteresis_m", &N::range_hysteresis_m, "m", ParamRange::NonNegative(), "a link that is down comes back only within range_m minus this (< range_m; 0: one threshold)"},
    {"seed", &N::seed, "", ParamRange::Any(), "seed of the loss draws"},
  };
  // clang-format on
  return table;
}

}  // namespace formsim
