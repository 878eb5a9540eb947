#pragma once
/// @file
/// Scenario keys under `lagged:` (the kinematic model with a first-order velocity lag, --plant
/// lagged): the parameter struct the lagged plant takes, and its table. The scenario holds this
/// struct without knowing the plant.

#include "formsim/core/param_table.hpp"

namespace formsim {

/// Parameters of the lagged plant. Defaults are the in-class initialisers; ranges are in the table.
struct LaggedParams {
  double velocity_time_constant_s = 10.0;  ///< tau of v_dot = (v_ref - v) / tau, s
  /// @throws std::invalid_argument naming the key (lagged.velocity_time_constant_s) when out of
  ///         range (LaggedParamTable()).
  void Validate() const;
};

/// The keys of the `lagged:` block.
const ParamTable<LaggedParams>& LaggedParamTable();

}  // namespace formsim
