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

// 10^0 .. 10^16: what WriteShortest compares and scales its digits (at most 17) with.
constexpr std::uint64_t kPow10[17] = {1ull,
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
                                      10000000000000000ull};

constexpr int kMaxScale = 38;  // 10^38 < 2^128
struct WidePowers {
  u128 p[kMaxScale + 1];
  constexpr WidePowers() : p() {
    u128 v = 1;
    for (int k = 0; k <= kMaxScale; ++k, v *= 10) p[k] = v;
  }
};
constexpr WidePowers kWide;

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the characters of a text are packed into words first character lowest");

// The 8 characters of v < 10^8 (with leading zeros), first character in the lowest byte, by
// splitting the number in lanes of one word: 4 + 4 digits in 32-bit lanes, then 2 + 2 in 16-bit
// and 1 + 1 in 8-bit lanes. x / 100 for x < 10^4 is (x 10486) >> 20 and x / 10 for x < 100 is
// (x 103) >> 10, exact in those ranges, and no lane's product reaches the next lane.
std::uint64_t Chars8(std::uint32_t v) {
  const std::uint64_t x4 = (v / 10000) | (static_cast<std::uint64_t>(v % 10000) << 32);
  const std::uint64_t h2 = ((x4 * 10486) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t x2 = h2 | ((x4 - h2 * 100) << 16);
  const std::uint64_t h1 = ((x2 * 103) >> 10) & 0x000F000F000F000Full;
  const std::uint64_t x1 = h1 | ((x2 - h1 * 10) << 8);
  return x1 | 0x3030303030303030ull;
}

void Store8(char* out, std::uint64_t w) { std::memcpy(out, &w, sizeof(w)); }

// Stores c[0..16] (the words of WriteShortest) with a '.' after c[p - 1], 1 <= p <= 16: 18
// characters, and scratch after them within kShortestMaxChars.
void InsertPoint(char* out, int p, std::uint64_t w0, std::uint64_t w1, std::uint64_t w2) {
  if (p < 8) {
    const int b = 8 * p;
    Store8(out, w0);
    out[p] = '.';
    Store8(out + p + 1, (w0 >> b) | (w1 << (64 - b)));
    Store8(out + p + 9, (w1 >> b) | (w2 << (64 - b)));
  } else if (p == 8) {
    Store8(out, w0);
    out[8] = '.';
    Store8(out + 9, w1);
    Store8(out + 17, w2);
  } else if (p < 16) {
    const int b = 8 * (p - 8);
    Store8(out, w0);
    Store8(out + 8, w1);
    out[p] = '.';
    Store8(out + p + 1, (w1 >> b) | (w2 << (64 - b)));
  } else {
    Store8(out, w0);
    Store8(out + 8, w1);
    out[16] = '.';
    Store8(out + 17, w2);
  }
}

char* Fallback(char* out, double value) {
  return std::to_chars(out, out + kShortestMaxChars, value).ptr;
}

// Products and fractions below are fixed-point numbers with kPoint fraction bits.
constexpr int kPoint = 125;
constexpr u128 kFractionMask = (static_cast<u128>(1) << kPoint) - 1;

// What the conversion below needs of a binary exponent E in -73 .. 52 (x = m 2^q, q = E - 52,
// 2^52 <= m < 2^53), which depends on E alone: a decimal scale k at which the gap between the
// doubles around x, 2^q 10^k, is at least 1 and below 10, so that the round-trip interval holds
// an integer and at most one multiple of 10; and half that gap, h = 2^(q-1) 10^k, as the exact
// fixed-point integer 10^k 2^(q - 1 + kPoint) = 5^k 2^(k + q - 1 + kPoint), below 7 2^kPoint <
// 2^128. Then x 10^k = 2m h exactly. When m = 2^52 the interval is 3/4 as wide (the lower
// neighbour is half as far): its own k keeps the width in [1, 10).
struct ExponentScale {
  u128 half_gap = 0;  // h in fixed point
  int k = 0;
};
constexpr int kMinExponent = -73;
constexpr int kMaxExponent = 52;
// The least k >= 0 with num 10^k >= 2^shift (2^shift < 2^127, num <= 3).
constexpr int LeastScale(u128 num, int shift) {
  const u128 target = static_cast<u128>(1) << shift;
  int k = 0;
  while (num * kWide.p[k] < target) ++k;
  return k;
}
constexpr ExponentScale MakeScale(int E, int k) {
  const int q = E - 52;
  ExponentScale x;
  x.k = k;
  // 10^k 2^(q - 1 + kPoint): 10^k shifted left, or right by its exact factors of 2.
  const int shift = q - 1 + kPoint;
  x.half_gap = shift >= 0 ? kWide.p[k] << shift : kWide.p[k] >> -shift;
  return x;
}
struct ExponentScales {
  ExponentScale regular[kMaxExponent - kMinExponent + 1];  // width 2^q 10^k
  ExponentScale lowest[kMaxExponent - kMinExponent + 1];   // m = 2^52: width 3/4 2^q 10^k
  constexpr ExponentScales() : regular(), lowest() {
    for (int E = kMinExponent; E <= kMaxExponent; ++E) {
      const int q = E - 52;
      regular[E - kMinExponent] = MakeScale(E, LeastScale(1, -q));    // 10^k >= 2^-q
      lowest[E - kMinExponent] = MakeScale(E, LeastScale(3, 2 - q));  // 3 10^k >= 2^(2-q)
    }
  }
};
constexpr ExponentScales kScales;
static_assert(kScales.regular[0].k <= kMaxScale && kScales.lowest[0].k <= kMaxScale);
// The fixed-point shift by -(q - 1 + kPoint) loses no bits: 10^k has k factors of 2.
static_assert(kScales.regular[0].k + (kMinExponent - 52) - 1 + kPoint >= 0);

// a h for a < 2^56 and h < 2^128, split at the point: *frac = the low kPoint bits, returned the
// rest (below 2^(56 + 128 - kPoint) = 2^59).
std::uint64_t MulFixed(std::uint64_t a, u128 h, u128* frac) {
  const u128 low = static_cast<u128>(a) * static_cast<std::uint64_t>(h);
  const u128 high = static_cast<u128>(a) * static_cast<std::uint64_t>(h >> 64);
  const u128 mid = (low >> 64) + static_cast<std::uint64_t>(high);  // bits 64 .. 191, < 2^65
  const std::uint64_t w1 = static_cast<std::uint64_t>(mid);
  const std::uint64_t w2 = static_cast<std::uint64_t>(high >> 64) + static_cast<std::uint64_t>(mid >> 64);
  *frac = (static_cast<u128>(w1 & ((1ull << (kPoint - 64)) - 1)) << 64) | static_cast<std::uint64_t>(low);
  return (w2 << (128 - kPoint)) | (w1 >> (kPoint - 64));
}

}  // namespace

// The shortest decimal that reads back as x = m 2^q is found as in Steele & White, Ryu and
// Schubfach, but with exact integers instead of tables of rounded powers. At the scale 10^k at
// which the gap between x and its neighbouring doubles is at least 1 and below 10, x 10^k has 16
// or 17 digits, and its round-trip interval (the half-way points to the neighbours, included
// when m is even because reading rounds ties to even) holds at least one integer and at most one
// multiple of 10. A multiple of 10 in it is the one text with fewer digits than the integers
// there (its trailing zeros then go); otherwise the integer closest to x is the answer: x 10^k
// rounded to nearest, ties to even, kept inside the interval. That is the shortest text, closest
// to x, which is what std::to_chars must produce.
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
  const bool lowest = fraction == 0;  // m = 2^52 (E > -1022 here): the lower neighbour is closer
  const ExponentScale& es =
      lowest ? kScales.lowest[E - kMinExponent] : kScales.regular[E - kMinExponent];
  const int k = es.k;
  const u128 h = es.half_gap;
  const bool inclusive = (m & 1) == 0;
  // x 10^k = exact_int + exact_frac / 2^kPoint; the interval is x 10^k -/+ h (the lower end
  // x 10^k - h / 2 when m = 2^52), its ends included when m is even (reading rounds ties to even).
  u128 exact_frac;
  const std::uint64_t exact_int = MulFixed(2 * m, h, &exact_frac);
  const std::uint64_t h_int = static_cast<std::uint64_t>(h >> kPoint);
  const u128 h_frac = h & kFractionMask;
  // Integers D in the interval form (below_lo, hi]. The carries, borrows and ties are computed
  // as numbers, not branched on: they follow the data, which no predictor can learn.
  const u128 high_sum = exact_frac + h_frac;  // < 2^(kPoint + 1)
  const std::uint64_t exclusive = inclusive ? 0 : 1;
  const std::uint64_t hi = exact_int + h_int + static_cast<std::uint64_t>(high_sum >> kPoint) -
                           (((high_sum & kFractionMask) == 0) & exclusive);
  const std::uint64_t l_int = lowest ? static_cast<std::uint64_t>(h >> (kPoint + 1)) : h_int;
  const u128 l_frac = lowest ? (h >> 1) & kFractionMask : h_frac;
  const u128 low_diff = exact_frac - l_frac;  // wraps (bit 127 set) when exact_frac < l_frac
  const std::uint64_t below_lo = exact_int - l_int - static_cast<std::uint64_t>(low_diff >> 127) -
                                 ((low_diff == 0) & (1 - exclusive));
  // The interval is at least 1 and less than 10 wide: it holds at most one multiple of 10. If it
  // holds one, that is the shortest text (with its trailing zeros removed), whatever is closer;
  // if not, the shortest are the integers in it, and the one closest to x is the exact value
  // rounded to nearest (ties to even), kept inside the interval.
  std::uint64_t digits;
  int removed = 0;
  int n;
  if (hi / 10 > below_lo / 10) {
    digits = hi / 10;
    removed = 1;
    n = digits >= kPow10[15] ? 16 : 15;
    if (digits % 100000000 == 0) { digits /= 100000000; removed += 8; n -= 8; }
    if (digits % 10000 == 0) { digits /= 10000; removed += 4; n -= 4; }
    if (digits % 100 == 0) { digits /= 100; removed += 2; n -= 2; }
    if (digits % 10 == 0) { digits /= 10; removed += 1; n -= 1; }
  } else {
    // Up when exact_frac > 1/2, or = 1/2 and exact_int is odd: when exact_frac + odd > 1/2.
    constexpr u128 kHalf = static_cast<u128>(1) << (kPoint - 1);
    digits = exact_int + static_cast<std::uint64_t>((kHalf - (exact_frac + (exact_int & 1))) >> 127);
    digits = digits > hi ? hi : digits;
    digits = digits <= below_lo ? below_lo + 1 : digits;
    n = 16 + (digits >= kPow10[16] ? 1 : 0);
  }
  // The n significant digits as 17 characters c[0..16] (zeros after the n-th), held in three
  // words, c[0..7], c[8..15] and c[16]. The text is stored from those words, in ascending order:
  // reading back characters just stored in pieces would stall the loads.
  const std::uint64_t padded = digits * kPow10[17 - n];
  const std::uint64_t first16 = padded / 10;
  const std::uint64_t w0 = Chars8(static_cast<std::uint32_t>(first16 / 100000000));
  const std::uint64_t w1 = Chars8(static_cast<std::uint32_t>(first16 % 100000000));
  const std::uint64_t w2 = '0' + padded % 10;

  const int X = n - 1 + removed - k;  // scientific exponent: value = d.ddd * 10^X
  const int abs_x = X < 0 ? -X : X;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_x >= 100 ? 3 : 2);
  int fixed_len;
  if (X >= 0) {
    fixed_len = n <= X + 1 ? X + 1 : n + 1;
  } else {
    fixed_len = n + 1 - X;  // "0." and -X - 1 zeros (at most 4, else scientific is shorter)
  }
  *out = '-';
  out += negative ? 1 : 0;
  if (fixed_len <= sci_len) {
    if (X < 0) {  // "0.", -X - 1 zeros, the digits
      Store8(out, 0x3030303030302e30ull);  // "0.000000"
      Store8(out + 1 - X, w0);
      Store8(out + 9 - X, w1);
      Store8(out + 17 - X, w2);
    } else if (n <= X + 1) {  // an integer: the digits, then zeros (X + 1 <= 16 here)
      Store8(out, w0);
      Store8(out + 8, w1);
    } else {  // the point after c[X]
      InsertPoint(out, X + 1, w0, w1, w2);
    }
    out += fixed_len;
  } else {
    if (n > 1) {
      InsertPoint(out, 1, w0, w1, w2);
      out += n + 1;
    } else {
      *out++ = static_cast<char>(w0);
    }
    *out++ = 'e';
    *out++ = X < 0 ? '-' : '+';
    if (abs_x >= 100) *out++ = static_cast<char>('0' + abs_x / 100);
    *out++ = static_cast<char>('0' + (abs_x / 10) % 10);
    *out++ = static_cast<char>('0' + abs_x % 10);
  }
  return out;
}

}  // namespace formsim
