#pragma once
/// @file
/// Absolute horizontal position measurement, optionally with Gaussian noise.

#include <cstdint>
#include <random>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Parameters of the position sensor.
struct PositionSensorParams {
  double noise_std_m = 0.0;  ///< standard deviation of each axis' additive white noise, m (>= 0)
  std::uint64_t seed = 1;    ///< generator seed; runs with the same seed measure the same noise

  /// @throws std::invalid_argument naming the parameter when out of range.
  void Validate() const;
};

/// The keys of the scenario's `measurement:` block: each member's unit, range and doc.
const ParamTable<PositionSensorParams>& PositionSensorParamTable();


/// Measures a team's positions: y = p + n, n ~ N(0, std^2 I) per vehicle and axis, drawn from one
/// seeded generator in vehicle order (so a run is reproducible bit for bit).
class PositionSensor {
 public:
  explicit PositionSensor(PositionSensorParams params);
  void Reset();
  TeamMatrix Measure(const TeamMatrix& true_positions_ne_m);
  /// The same into @p measured_ne_m (no allocation once it has the team's size), which must not
  /// be @p true_positions_ne_m.
  void Measure(const TeamMatrix& true_positions_ne_m, TeamMatrix& measured_ne_m);
  const PositionSensorParams& params() const { return params_; }

 private:
  PositionSensorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace formsim
