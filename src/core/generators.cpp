#include "formsim/core/generators.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace formsim {
namespace {

void RequireTeam(int count) {
  if (count < 1) {
    throw std::invalid_argument("a team needs at least one vehicle, got " + std::to_string(count));
  }
}

}  // namespace

TeamMatrix RandomBoxPositions(int count, const Vector2d& south_west_ne_m,
                              const Vector2d& north_east_ne_m, std::uint64_t seed) {
  RequireTeam(count);
  if (!(south_west_ne_m.array() < north_east_ne_m.array()).all()) {
    throw std::invalid_argument("the first corner of a box must be south-west of the second");
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> north(south_west_ne_m(0), north_east_ne_m(0));
  std::uniform_real_distribution<double> east(south_west_ne_m(1), north_east_ne_m(1));
  TeamMatrix out(count, 2);
  for (int i = 0; i < count; ++i) {
    out(i, 0) = north(rng);  // North first: the order of the draws is part of the seed's meaning
    out(i, 1) = east(rng);
  }
  return out;
}

TeamMatrix GridPositions(int count, double spacing_m) {
  RequireTeam(count);
  if (!(spacing_m > 0.0)) throw std::invalid_argument("a grid's spacing must be > 0 m");
  const long columns = static_cast<long>(std::ceil(std::sqrt(static_cast<double>(count))));
  TeamMatrix out(count, 2);
  for (long i = 0; i < count; ++i) {
    out.row(i) << spacing_m * static_cast<double>(i / columns),
        spacing_m * static_cast<double>(i % columns);
  }
  return out;
}

TeamMatrix RandomUniformBiases(int count, double low_mps, double high_mps, std::uint64_t seed) {
  RequireTeam(count);
  if (!(low_mps < high_mps)) throw std::invalid_argument("a bias range needs low < high");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dist(low_mps, high_mps);
  TeamMatrix out(count, 2);
  for (int i = 0; i < count; ++i) {
    out(i, 0) = dist(rng);  // North first, as above
    out(i, 1) = dist(rng);
  }
  return out;
}

TeamMatrix ConstantBiases(int count, const Vector2d& value_ne_mps) {
  RequireTeam(count);
  return value_ne_mps.transpose().replicate(count, 1);
}

}  // namespace formsim
