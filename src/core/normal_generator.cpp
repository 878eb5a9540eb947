#include "formsim/core/normal_generator.hpp"

#include <cmath>

namespace formsim {
namespace {

constexpr int kLayers = 128;
constexpr double kR = 3.442619855899;           // the base layer's right edge
constexpr double kV = 9.91256303526217e-3;      // the area of every layer
constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;

double Density(double x) { return std::exp(-0.5 * x * x); }  // unnormalised N(0, 1)

ZigguratNormal::Tables MakeTables() {
  ZigguratNormal::Tables t;
  t.x[0] = kV / Density(kR);
  t.x[1] = kR;
  for (int i = 1; i < kLayers - 1; ++i) {
    t.x[i + 1] = std::sqrt(-2.0 * std::log(kV / t.x[i] + Density(t.x[i])));
  }
  t.x[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) t.f[i] = Density(t.x[i]);
  return t;
}

const ZigguratNormal::Tables& ZigguratTables() {
  static const ZigguratNormal::Tables tables = MakeTables();
  return tables;
}

double Uniform53(std::uint64_t word) {  // [0, 1)
  return static_cast<double>(static_cast<std::int64_t>(word >> 11)) * kTwoToMinus53;
}

}  // namespace

std::uint64_t SplitMix64Next(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void Xoshiro256PlusPlus::Seed(std::uint64_t seed) {
  std::uint64_t state = seed;
  for (std::uint64_t& s : s_) s = SplitMix64Next(state);
}

ZigguratNormal::ZigguratNormal(std::uint64_t seed) : bits_(seed), tables_(&ZigguratTables()) {}

double ZigguratNormal::Slow(int layer, double x, bool negative) {
  const Tables& t = *tables_;
  for (;;) {
    if (layer == 0) {
      // The tail beyond r (Marsaglia 1964): a = -ln(U1) / r, b = -ln(U2), accept when 2b > a^2.
      double a = 0.0, b = 0.0;
      do {
        a = -std::log1p(-Uniform53(bits_())) / kR;
        b = -std::log1p(-Uniform53(bits_()));
      } while (2.0 * b <= a * a);
      return negative ? -(kR + a) : kR + a;
    }
    // In the wedge of layer i: accept under the density.
    const double y = t.f[layer] + Uniform53(bits_()) * (t.f[layer + 1] - t.f[layer]);
    if (y < Density(x)) return negative ? -x : x;
    const std::uint64_t word = bits_();
    layer = static_cast<int>(word & (kLayers - 1));
    negative = (word >> 7) & 1U;
    x = Uniform53(word) * t.x[layer];
    if (x < t.x[layer + 1]) return negative ? -x : x;
  }
}

}  // namespace formsim
