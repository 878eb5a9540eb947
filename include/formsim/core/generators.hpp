#pragma once
/// @file
/// Vehicle generators: initial positions and biases for a team of N vehicles, as a scenario's
/// `vehicles: {count, initial_positions, biases}` names them. Each returns N x 2 rows (North, East),
/// row i for vehicle i + 1. The random ones are seeded std::mt19937_64 streams that draw North
/// then East for vehicle 1, then vehicle 2, and so on, so a seed fixes the team on every platform
/// whose standard library implements uniform_real_distribution alike (libstdc++ here).

#include <cstdint>

#include "formsim/core/types.hpp"

namespace formsim {

/// Positions drawn uniformly in the box [south_west, north_east] (m).
/// @throws std::invalid_argument if count < 1 or south_west is not south-west of north_east.
TeamMatrix RandomBoxPositions(int count, const Vector2d& south_west_ne_m,
                              const Vector2d& north_east_ne_m, std::uint64_t seed);

/// Positions on a square grid of @p spacing_m (m) with ceil(sqrt(count)) columns, filled row by
/// row from the origin: vehicle i (0-based) at spacing * (i / columns, i % columns).
/// @throws std::invalid_argument if count < 1 or spacing_m is not > 0.
TeamMatrix GridPositions(int count, double spacing_m);

/// Constant biases, each axis of each vehicle drawn uniformly in [low, high) (m/s).
/// @throws std::invalid_argument if count < 1 or not low < high.
TeamMatrix RandomUniformBiases(int count, double low_mps, double high_mps, std::uint64_t seed);

/// The same bias @p value_ne_mps (m/s) for every vehicle.
/// @throws std::invalid_argument if count < 1.
TeamMatrix ConstantBiases(int count, const Vector2d& value_ne_mps);

}  // namespace formsim
