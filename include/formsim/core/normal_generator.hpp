#pragma once
/// @file
/// A small-state pseudorandom generator and a fast standard normal sampler built on it, with
/// results that depend only on the seed (no implementation-defined distribution of the standard
/// library), so the same seed gives the same series with every compiler and plant.
///
/// Sources:
/// - D. Blackman and S. Vigna, "Scrambled linear pseudorandom number generators", ACM
///   Transactions on Mathematical Software 47(4), 2021: xoshiro256++ (state s[0..3], output
///   rotl(s0 + s3, 23) + s0, then t = s1 << 17, s2 ^= s0, s3 ^= s1, s1 ^= s2, s0 ^= s3,
///   s2 ^= t, s3 = rotl(s3, 45)); its state is seeded with SplitMix64, as the authors advise.
/// - G. L. Steele, D. Lea and C. H. Flood, "Fast splittable pseudorandom number generators",
///   OOPSLA 2014: SplitMix64 (gamma 0x9E3779B97F4A7C15 and the mix of MurmurHash3's finaliser
///   variant 13).
/// - G. Marsaglia and W. W. Tsang, "The Ziggurat Method for Generating Random Variables",
///   Journal of Statistical Software 5(8), 2000: the normal sampler, 128 layers,
///   r = 3.442619855899, v = 9.91256303526217e-3, with Marsaglia's exponential tail.

#include <array>
#include <cstdint>

namespace formsim {

/// SplitMix64: advances @p state by the golden gamma and returns its mixed value.
std::uint64_t SplitMix64Next(std::uint64_t& state);

/// xoshiro256++ (32 bytes of state, period 2^256 - 1). Meets UniformRandomBitGenerator.
class Xoshiro256PlusPlus {
 public:
  using result_type = std::uint64_t;
  explicit Xoshiro256PlusPlus(std::uint64_t seed = 1) { Seed(seed); }
  /// s[0..3] = four successive SplitMix64 outputs from state @p seed (never all zero).
  void Seed(std::uint64_t seed);
  std::uint64_t operator()() {
    const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  static constexpr std::uint64_t min() { return 0; }
  static constexpr std::uint64_t max() { return ~std::uint64_t{0}; }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

/// Standard normal N(0, 1) draws by the ziggurat: one 64-bit word per draw on the fast path
/// (about 98.8% of draws): bits 0-6 pick the layer, bit 7 the sign, bits 11-63 the abscissa.
class ZigguratNormal {
 public:
  /// The layers' edges x[i] (x[0] = v / f(r), the base's virtual width; x[1] = r; x[128] = 0)
  /// and f[i] = exp(-x[i]^2 / 2); layer i >= 1 is [0, x[i]] x [f[i], f[i + 1]].
  struct Tables {
    double x[129];
    double f[129];
  };

  explicit ZigguratNormal(std::uint64_t seed = 1);
  void Seed(std::uint64_t seed) { bits_.Seed(seed); }
  double operator()() {
    const std::uint64_t word = bits_();
    const int layer = static_cast<int>(word & 127U);
    const bool negative = (word >> 7) & 1U;
    // word >> 11 < 2^53: converted through int64_t, exactly, in one instruction.
    const double x = static_cast<double>(static_cast<std::int64_t>(word >> 11)) *
                     (1.0 / 9007199254740992.0) * tables_->x[layer];
    if (x < tables_->x[layer + 1]) return negative ? -x : x;  // inside the layer's rectangle
    return Slow(layer, x, negative);
  }

 private:
  double Slow(int layer, double x, bool negative);
  Xoshiro256PlusPlus bits_;
  const Tables* tables_;  ///< shared by every sampler, built once
};

}  // namespace formsim
