#include "formsim/core/normal_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace formsim {
namespace {

// Every statistical check allows 5 standard errors of its estimate (a correct generator fails one
// with probability 6e-7); the seeds are fixed, so the checks repeat exactly.
constexpr double kStandardErrors = 5.0;

TEST(Xoshiro256PlusPlusTest, SameSeedSameWordsOtherSeedOthers) {
  Xoshiro256PlusPlus a(42), b(42), c(43);
  int same_as_c = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t x = a();
    EXPECT_EQ(x, b());
    if (x == c()) ++same_as_c;
  }
  EXPECT_EQ(same_as_c, 0);
  a.Seed(42);
  Xoshiro256PlusPlus d(42);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a(), d());
}

TEST(Xoshiro256PlusPlusTest, EveryBitIsAFairCoin) {
  // Each of the 64 bits is set with probability 1/2: binomial standard error sqrt(n / 4).
  Xoshiro256PlusPlus g(7);
  const int n = 200000;
  std::vector<int> ones(64, 0);
  for (int k = 0; k < n; ++k) {
    const std::uint64_t x = g();
    for (int bit = 0; bit < 64; ++bit) ones[bit] += static_cast<int>((x >> bit) & 1U);
  }
  for (int bit = 0; bit < 64; ++bit) {
    EXPECT_NEAR(ones[bit], 0.5 * n, kStandardErrors * std::sqrt(0.25 * n)) << "bit " << bit;
  }
}

TEST(ZigguratNormalTest, MomentsAreThoseOfTheStandardNormal) {
  // E X = 0, E X^2 = 1, E X^4 = 3; standard errors sqrt(1 / n), sqrt(2 / n), sqrt(96 / n)
  // (Var X^2 = 3 - 1, Var X^4 = 105 - 9).
  ZigguratNormal z(11);
  const int n = 2000000;
  double m1 = 0.0, m2 = 0.0, m4 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = z();
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  EXPECT_NEAR(m1, 0.0, kStandardErrors * std::sqrt(1.0 / n));
  EXPECT_NEAR(m2, 1.0, kStandardErrors * std::sqrt(2.0 / n));
  EXPECT_NEAR(m4, 3.0, kStandardErrors * std::sqrt(96.0 / n));
}

TEST(ZigguratNormalTest, TailFractionsAreThoseOfTheStandardNormal) {
  // P(X > x) = erfc(x / sqrt 2) / 2 on both sides, at points inside the layers, at the base
  // layer's edge r = 3.442619855899 and in the tail beyond it; binomial standard errors.
  ZigguratNormal z(12);
  const int n = 4000000;
  const double points[] = {0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.442619855899, 3.8, 4.3};
  const int m = sizeof(points) / sizeof(points[0]);
  std::vector<int> above(m, 0), below(m, 0);
  for (int k = 0; k < n; ++k) {
    const double x = z();
    for (int i = 0; i < m; ++i) {
      if (x > points[i]) ++above[i];
      if (x < -points[i]) ++below[i];
    }
  }
  for (int i = 0; i < m; ++i) {
    const double p = 0.5 * std::erfc(points[i] / std::sqrt(2.0));
    const double se = std::sqrt(p * (1.0 - p) / n);
    EXPECT_NEAR(static_cast<double>(above[i]) / n, p, kStandardErrors * se) << "x > " << points[i];
    EXPECT_NEAR(static_cast<double>(below[i]) / n, p, kStandardErrors * se) << "x < -" << points[i];
  }
}

TEST(ZigguratNormalTest, SameSeedSameSeries) {
  ZigguratNormal a(5), b(5);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(a(), b());
  a.Seed(5);
  ZigguratNormal c(5);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a(), c());
}

}  // namespace
}  // namespace formsim
