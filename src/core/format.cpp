#include "formsim/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace formsim {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, result.ptr);
}

namespace {

__extension__ typedef unsigned __int128 u128;  // GCC and Clang on 64-bit targets

constexpr std::uint64_t kPow10[20] = {1ull,
                                      10ull,
                                      100ull,
                                      1000ull,
                                      10000ull,
                                      100000ull,
                                      1000000ull,
                                      10000000ull,
                                      100000000ull,
                                      1000000000ull,
                                      10000000000ull,
                                      100000000000ull,
                                      1000000000000ull,
                                      10000000000000ull,
                                      100000000000000ull,
                                      1000000000000000ull,
                                      10000000000000000ull,
                                      100000000000000000ull,
                                      1000000000000000000ull,
                                      10000000000000000000ull};

constexpr int kMaxScale = 38;  // 10^38 < 2^128
struct WidePowers {
  u128 p[kMaxScale + 1];
  constexpr WidePowers() : p() {
    u128 v = 1;
    for (int k = 0; k <= kMaxScale; ++k, v *= 10) p[k] = v;
  }
};
constexpr WidePowers kWide;

// "00" .. "99".
struct DigitPairs {
  char c[200];
  constexpr DigitPairs() : c() {
    for (int i = 0; i < 100; ++i) {
      c[2 * i] = static_cast<char>('0' + i / 10);
      c[2 * i + 1] = static_cast<char>('0' + i % 10);
    }
  }
};
constexpr DigitPairs kPairs;

// Writes the 8 decimal digits of v < 10^8 (with leading zeros).
void Write8(char* out, std::uint32_t v) {
  const std::uint32_t high = v / 10000;
  const std::uint32_t low = v % 10000;
  std::memcpy(out, kPairs.c + 2 * (high / 100), 2);
  std::memcpy(out + 2, kPairs.c + 2 * (high % 100), 2);
  std::memcpy(out + 4, kPairs.c + 2 * (low / 100), 2);
  std::memcpy(out + 6, kPairs.c + 2 * (low % 100), 2);
}

// Writes the 18 decimal digits of v < 10^18 (with leading zeros).
void Write18(char* out, std::uint64_t v) {
  const std::uint64_t top = v / 100000000;
  Write8(out + 10, static_cast<std::uint32_t>(v % 100000000));
  Write8(out + 2, static_cast<std::uint32_t>(top % 100000000));
  std::memcpy(out, kPairs.c + 2 * (top / 100000000), 2);
}

char* Fallback(char* out, double value) {
  return std::to_chars(out, out + kShortestMaxChars, value).ptr;
}

// q = floor(a b / 2^shift) (known to fit in 64 bits) and *frac = a b mod 2^shift, for a < 2^56,
// b < 2^128, 1 <= shift <= 127, mask = 2^shift - 1.
std::uint64_t MulShift(std::uint64_t a, u128 b, int shift, u128 mask, u128* frac) {
  const u128 p0 = static_cast<u128>(a) * static_cast<std::uint64_t>(b);
  const u128 p1 = static_cast<u128>(a) * static_cast<std::uint64_t>(b >> 64);
  const u128 low = p0 + (p1 << 64);
  const std::uint64_t top =
      static_cast<std::uint64_t>(p1 >> 64) + (low < p0 ? 1 : 0);  // bits 128 .. 191
  *frac = low & mask;
  return static_cast<std::uint64_t>((low >> shift) | (static_cast<u128>(top) << (128 - shift)));
}

// What the conversion below needs of a binary exponent E in -73 .. 52, which depends on E alone:
// the decimal scale k = 16 - floor(E log10(2)) (78913 / 2^18 ~ log10(2), exact for |E| < 1650),
// so that 10^16 <= x 10^k < 2 10^17 (k in 1 .. 38); s = 53 - E (x 10^k = 2m 10^k / 2^s); and the
// integer and fraction parts of 10^k / 2^s, half the gap to the neighbouring doubles there.
struct ExponentScale {
  u128 scale = 0;       // 10^k
  u128 mask = 0;        // 2^s - 1
  u128 scale_frac = 0;  // 10^k mod 2^s
  u128 half = 0;        // 2^(s - 1)
  std::uint64_t scale_int = 0;  // floor(10^k / 2^s)
  int k = 0;
  int s = 0;
};
constexpr int kMinExponent = -73;
constexpr int kMaxExponent = 52;
struct ExponentScales {
  ExponentScale at[kMaxExponent - kMinExponent + 1];
  constexpr ExponentScales() : at() {
    for (int E = kMinExponent; E <= kMaxExponent; ++E) {
      ExponentScale& x = at[E - kMinExponent];
      x.s = 53 - E;
      x.k = 16 - ((E * 78913) >> 18);
      x.scale = kWide.p[x.k];
      x.mask = (static_cast<u128>(1) << x.s) - 1;
      x.scale_frac = x.scale & x.mask;
      x.half = static_cast<u128>(1) << (x.s - 1);
      x.scale_int = static_cast<std::uint64_t>(x.scale >> x.s);
    }
  }
};
constexpr ExponentScales kScales;

// Removes c digits from the candidates if a multiple of 10^c remains in (below_lo, hi].
template <std::uint64_t kDiv>
int TryRemove(std::uint64_t& hi, std::uint64_t& below_lo, std::uint64_t& exact_int,
              std::uint64_t& removed_value, std::uint64_t& removed_scale) {
  if (hi / kDiv <= below_lo / kDiv) return 0;
  hi /= kDiv;
  below_lo /= kDiv;
  removed_value += (exact_int % kDiv) * removed_scale;
  removed_scale *= kDiv;
  exact_int /= kDiv;
  return 1;
}

}  // namespace

// The shortest decimal that reads back as x = m 2^e is found as in Steele & White / Ryu, but with
// exact integers instead of tables of rounded powers: at the scale 10^k chosen so that x 10^k has
// 17 or 18 digits, the exact value and its round-trip interval (the half-way points to the
// neighbouring doubles, included when m is even because reading rounds ties to even) are
//   x 10^k = 2m 10^k / 2^s,  bounds (2m -/+ 1) 10^k / 2^s,  s = 1 - e
// (the lower one (4m - 1) 10^k / 2^(s+1) when m = 2^52, whose lower neighbour is closer). Digits
// are then removed while the interval still holds a number with that many digits fewer (a binary
// search over the count), and the last digit is rounded to nearest (ties to even) and kept inside
// the interval: the shortest text, closest to x, which is what std::to_chars must produce.
char* WriteShortest(char* out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  const bool negative = (bits >> 63) != 0;
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction = bits & ((1ull << 52) - 1);
  if (biased_exponent == 0 && fraction == 0) {
    if (negative) *out++ = '-';
    *out++ = '0';
    return out;
  }
  // Binary exponent E of x in [2^E, 2^(E+1)); 2^-73 ~ 1.06e-22, 2^53 ~ 9.0e15.
  const int E = biased_exponent - 1023;
  if (biased_exponent == 0x7ff || biased_exponent == 0 || E < kMinExponent || E > kMaxExponent) {
    return Fallback(out, value);
  }
  const std::uint64_t m = fraction | (1ull << 52);  // x = m 2^(E - 52)
  const ExponentScale& es = kScales.at[E - kMinExponent];
  const int s = es.s;
  const int k = es.k;
  const u128 scale = es.scale;
  const bool inclusive = (m & 1) == 0;
  u128 exact_frac;
  std::uint64_t exact_int = MulShift(2 * m, scale, s, es.mask, &exact_frac);
  // The bounds are exact -/+ scale / 2^s: add the integer and fraction parts with carry/borrow.
  const u128 mask = es.mask;
  const std::uint64_t scale_int = es.scale_int;
  const u128 scale_frac = es.scale_frac;
  const u128 high_sum = exact_frac + scale_frac;  // < 2^(s+1)
  // Integers D with low < D 2^s < high (<= when inclusive) form (below_lo, hi].
  std::uint64_t hi = exact_int + scale_int + static_cast<std::uint64_t>(high_sum >> s);
  if ((high_sum & mask) == 0 && !inclusive) --hi;
  std::uint64_t below_lo;
  if (fraction == 0 && E > -1022) {  // m = 2^52: the lower neighbour is half as far
    u128 low_frac;
    below_lo = MulShift(4 * m - 1, scale, s + 1, (mask << 1) | 1, &low_frac);
    if (low_frac == 0) --below_lo;  // m is even: inclusive
  } else {
    below_lo = exact_int - scale_int - (exact_frac < scale_frac ? 1 : 0);
    if (exact_frac == scale_frac && inclusive) --below_lo;
  }
  const u128 half = es.half;
  // 10^16 <= exact_int < 2 10^17.
  int n = exact_int >= 100000000000000000ull ? 18 : 17;

  // Remove as many digits as the interval allows, keeping the removed digits of the exact value
  // (removed_value < removed_scale = 10^removed) for the rounding. Most logged numbers lose 0 to
  // 2 digits (16 or 17 are left), so those and a third are tried one at a time; then a binary
  // search (3 + 8 + 4 + 2 + 1 >= 17, the most there can be).
  std::uint64_t removed_value = 0;
  std::uint64_t removed_scale = 1;
  int removed = 0;
  while (removed < 3 && TryRemove<10ull>(hi, below_lo, exact_int, removed_value, removed_scale) != 0) {
    ++removed;
  }
  if (removed == 3) {
    removed += 8 * TryRemove<100000000ull>(hi, below_lo, exact_int, removed_value, removed_scale);
    removed += 4 * TryRemove<10000ull>(hi, below_lo, exact_int, removed_value, removed_scale);
    removed += 2 * TryRemove<100ull>(hi, below_lo, exact_int, removed_value, removed_scale);
    removed += TryRemove<10ull>(hi, below_lo, exact_int, removed_value, removed_scale);
  }
  n -= removed;
  std::uint64_t digits = exact_int;
  bool round_up;
  if (removed == 0) {
    round_up = exact_frac > half || (exact_frac == half && (digits & 1) != 0);
  } else {
    const std::uint64_t half_removed = removed_scale / 2;
    round_up = removed_value > half_removed ||
               (removed_value == half_removed && (exact_frac != 0 || (digits & 1) != 0));
  }
  if (round_up) ++digits;
  if (digits > hi) digits = hi;
  if (digits <= below_lo) digits = below_lo + 1;
  if (digits == kPow10[n]) ++n;
  while (digits % 10 == 0) {  // cannot happen (the search would have gone on), but keep it safe
    digits /= 10;
    ++removed;
    --n;
  }
  // The digits with 18 spare bytes after them, so that every copy below has a fixed size (and
  // compiles to a few moves): bytes past the text are scratch, within kShortestMaxChars.
  char text[18 + 18];
  Write18(text, digits);
  const char* d = text + 18 - n;  // the n significant digits

  const int X = n - 1 + removed - k;  // scientific exponent: value = d.ddd * 10^X
  const int abs_x = X < 0 ? -X : X;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_x >= 100 ? 3 : 2);
  int fixed_len;
  if (X >= 0) {
    fixed_len = n <= X + 1 ? X + 1 : n + 1;
  } else {
    fixed_len = n + 1 - X;  // "0." and -X - 1 zeros (at most 4, else scientific is shorter)
  }
  if (negative) *out++ = '-';
  if (fixed_len <= sci_len) {
    if (X >= 0) {
      if (n <= X + 1) {  // an integer: digits, then zeros (at most 16 characters in all here)
        std::memcpy(out, d, 18);
        for (int i = n; i < X + 1; ++i) out[i] = '0';
        out += X + 1;
      } else {  // X + 1 < n <= 18 digits before and after the point
        std::memcpy(out, d, 18);
        out[X + 1] = '.';
        std::memcpy(out + X + 2, d + X + 1, 16);
        out += n + 1;
      }
    } else {
      std::memcpy(out, "0.0000", 6);
      std::memcpy(out + 1 - X, d, 18);
      out += fixed_len;
    }
  } else {
    out[0] = d[0];
    out[1] = '.';
    std::memcpy(out + 2, d + 1, 16);
    out += n > 1 ? n + 1 : 1;
    *out++ = 'e';
    *out++ = X < 0 ? '-' : '+';
    if (abs_x >= 100) *out++ = static_cast<char>('0' + abs_x / 100);
    *out++ = static_cast<char>('0' + (abs_x / 10) % 10);
    *out++ = static_cast<char>('0' + abs_x % 10);
  }
  return out;
}

}  // namespace formsim
