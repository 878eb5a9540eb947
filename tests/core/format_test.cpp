#include "formsim/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace formsim {
namespace {

std::string Standard(double x) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), x).ptr);
}

std::string Fast(double x) {
  char buf[kShortestMaxChars];
  return std::string(buf, WriteShortest(buf, x));
}

// Counts mismatches against std::to_chars and reports the first few with the value's bits.
class Comparison {
 public:
  void Check(double x) {
    ++checked_;
    const std::string expected = Standard(x);
    const std::string actual = Fast(x);
    if (expected != actual && ++mismatches_ <= 5) {
      ADD_FAILURE() << std::hexfloat << x << ": std::to_chars " << expected << ", WriteShortest "
                    << actual;
    }
  }
  long mismatches() const { return mismatches_; }
  long checked() const { return checked_; }

 private:
  long checked_ = 0;
  long mismatches_ = 0;
};

TEST(WriteShortestTest, SpecialValuesReadLikeTheStandard) {
  EXPECT_EQ(Fast(0.0), "0");
  EXPECT_EQ(Fast(-0.0), "-0");
  EXPECT_EQ(Fast(400.0), "400");
  EXPECT_EQ(Fast(0.1), "0.1");
  EXPECT_EQ(Fast(1e-05), "1e-05");
  EXPECT_EQ(Fast(0.30000000000000004), "0.30000000000000004");
  EXPECT_EQ(Fast(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(Fast(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(Fast(std::numeric_limits<double>::quiet_NaN()), Standard(std::numeric_limits<double>::quiet_NaN()));
}

// Property: the same text as std::to_chars, over values of every kind: uniformly random bit
// patterns (mostly outside the fast range: they check the fallback), random magnitudes across the
// fast range 2^-73 .. 2^53 and their neighbours, decimal grids such as t = k dt (ties and short
// texts), powers of two (the asymmetric interval) and of ten with their neighbours.
TEST(WriteShortestTest, MatchesStdToCharsEverywhere) {
  Comparison c;
  std::mt19937_64 rng(15);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof(x));
    c.Check(x);
  }
  std::uniform_real_distribution<double> log10_magnitude(-23.0, 16.5);
  for (int i = 0; i < 200000; ++i) {
    const double x = std::pow(10.0, log10_magnitude(rng)) * ((rng() & 1) != 0 ? 1.0 : -1.0);
    c.Check(x);
    c.Check(std::nextafter(x, 0.0));
    c.Check(std::nextafter(x, 2.0 * x));
  }
  for (long k = -20000; k <= 20000; ++k) {
    c.Check(static_cast<double>(k) * 0.01);
    c.Check(static_cast<double>(k) * 0.1);
    c.Check(static_cast<double>(k) * 1e-5);
    c.Check(static_cast<double>(k) / 3.0);
    c.Check(static_cast<double>(k) * 0.5);
    c.Check(static_cast<double>(k));
  }
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    c.Check(p);
    c.Check(std::nextafter(p, 0.0));
    c.Check(std::nextafter(p, 4.0 * p));
    c.Check(3.0 * p);
  }
  for (int e = -30; e <= 20; ++e) {
    const double p = std::pow(10.0, e);
    for (int d = 1; d <= 999; ++d) c.Check(d * p);
    c.Check(std::nextafter(p, 0.0));
    c.Check(std::nextafter(p, 1.0e300));
  }
  EXPECT_EQ(c.mismatches(), 0) << "of " << c.checked();
}

// The text is stored from three words of digits, with the point put in by shifts that differ
// with its place (after 1 to 7, 8, 9 to 15 or 16 digits) and the zeros of "0.000ddd" stored
// first: every place, with 1 to 17 significant digits, and their neighbours (shorter texts,
// which lose trailing zeros).
TEST(WriteShortestTest, PointAfterEveryDigitCountAndEveryLength) {
  Comparison c;
  const double digits17 = 1.2345678901234567;
  for (int place = -5; place <= 16; ++place) {
    const double scale = std::pow(10.0, place - 1);  // the point after `place` digits
    for (int length = 1; length <= 17; ++length) {
      const double x = std::round(digits17 * std::pow(10.0, length - 1)) /
                       std::pow(10.0, length - 1) * scale;
      c.Check(x);
      c.Check(-x);
      c.Check(std::nextafter(x, 0.0));
      c.Check(std::nextafter(x, 2.0 * x));
    }
  }
  EXPECT_EQ(Fast(1234567.8901234567), "1234567.8901234567");    // point after 7 digits
  EXPECT_EQ(Fast(12345678.901234567), "12345678.901234567");    // after 8
  EXPECT_EQ(Fast(123456789.01234567), "123456789.01234567");    // after 9
  EXPECT_EQ(Fast(1234567890123456.8), "1234567890123456.8");    // after 16
  EXPECT_EQ(Fast(0.00012345678901234567), "0.00012345678901234567");
  EXPECT_EQ(c.mismatches(), 0) << "of " << c.checked();
}

}  // namespace
}  // namespace formsim
