#pragma once
/// @file
/// The true actuator bias b_i(t) of a vehicle (report eq. 1 has it constant).

#include <cstdint>
#include <random>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// How a vehicle's true bias evolves. Every kind starts at `initial_ne_mps`.
struct BiasProfile {
  enum class Kind { kConstant, kStep, kRamp, kSinusoid, kRandomWalk };
  Kind kind = Kind::kConstant;
  Vector2d initial_ne_mps = Vector2d(0.1, 0.1);  ///< b(0), m/s
  Vector2d step_to_ne_mps = Vector2d::Zero();    ///< kStep: value after step_time_s, m/s
  double step_time_s = 0.0;                      ///< kStep: when it jumps, s
  Vector2d rate_ne_mps2 = Vector2d::Zero();      ///< kRamp: d b/dt, m/s^2
  Vector2d amplitude_ne_mps = Vector2d::Zero();  ///< kSinusoid: b = initial + A sin(2 pi t / T)
  double period_s = 100.0;                       ///< kSinusoid: T, s
  double random_walk_std_mps_per_sqrt_s = 0.0;   ///< kRandomWalk: increment std per sqrt(s)
  std::uint64_t seed = 1;                        ///< kRandomWalk: generator seed

  /// @throws std::invalid_argument naming the parameter ("bias.period_s") when out of range
  ///         (BiasProfileParamTable()).
  void Validate() const;
};

/// The keys of a vehicle's `bias:` mapping: each member's unit, range and doc. Every bias number
/// is bounded by 50 (m/s, m/s^2, m/s per sqrt(s)): ten times a fast rotorcraft's cruise speed, so
/// that a mistyped exponent is refused instead of flown.
const ParamTable<BiasProfile>& BiasProfileParamTable();

/// Samples a BiasProfile along a run. Deterministic for a given profile (random walks are seeded).
class BiasProcess {
 public:
  explicit BiasProcess(const BiasProfile& profile);

  /// Back to t = 0.
  void Reset();
  /// The bias at the current time.
  const Vector2d& value_ne_mps() const { return value_ne_mps_; }
  /// Moves the bias to time t_s, which is dt_s after the current time.
  void Advance(double t_s, double dt_s);
  /// False for a constant bias, which Advance() leaves as it is.
  bool varies() const { return profile_.kind != BiasProfile::Kind::kConstant; }

 private:
  BiasProfile profile_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vector2d value_ne_mps_;
};

}  // namespace formsim
