// RGB to BT.709 limited-range I420 (yuv.hpp) against the closed form in double precision.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formsim/render/yuv.hpp"

namespace formsim {
namespace {

struct Ycc {
  double y, cb, cr;
};

// yuv.hpp's formulas, unrounded, for 0..255 channels.
Ycc ClosedForm(double r, double g, double b) {
  const double kr = 0.2126, kb = 0.0722;
  r /= 255.0, g /= 255.0, b /= 255.0;
  const double luma = kr * r + (1.0 - kr - kb) * g + kb * b;
  return {16.0 + 219.0 * luma, 128.0 + 224.0 * (b - luma) / (2.0 * (1.0 - kb)),
          128.0 + 224.0 * (r - luma) / (2.0 * (1.0 - kr))};
}

RgbImage Filled(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  RgbImage im;
  im.Resize(w, h);
  for (size_t k = 0; k < im.rgb.size(); k += 3) {
    im.rgb[k] = r;
    im.rgb[k + 1] = g;
    im.rgb[k + 2] = b;
  }
  return im;
}

TEST(RgbToYuv420Test, CornersOfTheColourCubeGiveTheLimitedRangeValues) {
  // Black and white span 16..235 with neutral chroma; each primary and secondary is the closed
  // form rounded to the nearest level (fixed point with 14 bits: within 0.5 + 2^-10).
  for (int corner = 0; corner < 8; ++corner) {
    const std::uint8_t r = (corner & 1) ? 255 : 0, g = (corner & 2) ? 255 : 0, b = (corner & 4) ? 255 : 0;
    std::vector<std::uint8_t> out;
    RgbToYuv420(Filled(4, 2, r, g, b), out);
    ASSERT_EQ(out.size(), 8u + 2u + 2u);
    const Ycc want = ClosedForm(r, g, b);
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(out[k], want.y, 0.501) << "corner " << corner;
    EXPECT_NEAR(out[8], want.cb, 0.501) << "corner " << corner;
    EXPECT_NEAR(out[10], want.cr, 0.501) << "corner " << corner;
  }
  std::vector<std::uint8_t> out;
  RgbToYuv420(Filled(2, 2, 0, 0, 0), out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{16, 16, 16, 16, 128, 128}));
  RgbToYuv420(Filled(2, 2, 255, 255, 255), out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{235, 235, 235, 235, 128, 128}));
  RgbToYuv420(Filled(2, 2, 255, 0, 0), out);  // BT.709 red: Y 62.56, Cb 102.34, Cr 240
  EXPECT_EQ(out, (std::vector<std::uint8_t>{63, 63, 63, 63, 102, 240}));
}

TEST(RgbToYuv420Test, RandomPixelsMatchTheClosedFormAndChromaIsTheBlocksMean) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 255);
  const int w = 10, h = 6;
  RgbImage im;
  im.Resize(w, h);
  for (std::uint8_t& v : im.rgb) v = static_cast<std::uint8_t>(level(rng));
  std::vector<std::uint8_t> out;
  RgbToYuv420(im, out);
  ASSERT_EQ(out.size(), Yuv420Bytes(w, h));
  ASSERT_EQ(Yuv420Bytes(w, h), 60u + 15u + 15u);
  auto channel = [&](int x, int y, int c) { return static_cast<double>(im.rgb[(static_cast<size_t>(y) * w + x) * 3 + c]); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      EXPECT_NEAR(out[static_cast<size_t>(y) * w + x], ClosedForm(channel(x, y, 0), channel(x, y, 1), channel(x, y, 2)).y, 0.501)
          << "Y at " << x << ", " << y;
    }
  }
  const size_t cb0 = static_cast<size_t>(w) * h, cr0 = cb0 + static_cast<size_t>(w / 2) * (h / 2);
  for (int by = 0; by < h / 2; ++by) {
    for (int bx = 0; bx < w / 2; ++bx) {
      double r = 0, g = 0, b = 0;
      for (int k = 0; k < 4; ++k) {
        r += channel(2 * bx + k % 2, 2 * by + k / 2, 0) / 4.0;
        g += channel(2 * bx + k % 2, 2 * by + k / 2, 1) / 4.0;
        b += channel(2 * bx + k % 2, 2 * by + k / 2, 2) / 4.0;
      }
      const Ycc want = ClosedForm(r, g, b);
      const size_t i = static_cast<size_t>(by) * (w / 2) + bx;
      EXPECT_NEAR(out[cb0 + i], want.cb, 0.501) << "Cb of block " << bx << ", " << by;
      EXPECT_NEAR(out[cr0 + i], want.cr, 0.501) << "Cr of block " << bx << ", " << by;
    }
  }
}

TEST(RgbToYuv420Test, OddOrEmptySizesAreRefused) {
  std::vector<std::uint8_t> out;
  for (const auto& [w, h] : {std::pair{3, 2}, std::pair{2, 5}, std::pair{0, 0}}) {
    RgbImage im;
    im.Resize(w, h);
    EXPECT_THROW(RgbToYuv420(im, out), std::invalid_argument) << w << "x" << h;
  }
}

}  // namespace
}  // namespace formsim
