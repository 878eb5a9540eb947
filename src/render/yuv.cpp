#include "formsim/render/yuv.hpp"

#include <stdexcept>
#include <string>

namespace formsim {
namespace {

// BT.709, limited range, in fixed point with 14 fractional bits (yuv.hpp has the formulas).
constexpr double kKr = 0.2126, kKb = 0.0722, kKg = 1.0 - kKr - kKb;
constexpr int kShift = 14;
constexpr int Fixed(double x) { return static_cast<int>(x * (1 << kShift) + (x < 0 ? -0.5 : 0.5)); }
constexpr double kYScale = 219.0 / 255.0, kCScale = 224.0 / 255.0;
constexpr int kYR = Fixed(kYScale * kKr), kYG = Fixed(kYScale * kKg), kYB = Fixed(kYScale * kKb);
// Cb = (B - Y') / (2 (1 - Kb)), Cr = (R - Y') / (2 (1 - Kr)), per unit of R, G, B.
constexpr int kUR = Fixed(kCScale * -kKr / (2.0 * (1.0 - kKb)));
constexpr int kUG = Fixed(kCScale * -kKg / (2.0 * (1.0 - kKb)));
constexpr int kUB = Fixed(kCScale * 0.5);
constexpr int kVR = Fixed(kCScale * 0.5);
constexpr int kVG = Fixed(kCScale * -kKg / (2.0 * (1.0 - kKr)));
constexpr int kVB = Fixed(kCScale * -kKb / (2.0 * (1.0 - kKr)));
constexpr int kYOffset = (16 << kShift) + (1 << (kShift - 1));
// Chroma comes from sums of four pixels: two more bits, and the rounding at the new scale.
constexpr int kCOffset = (128 << (kShift + 2)) + (1 << (kShift + 1));

inline std::uint8_t Luma(const std::uint8_t* p) {
  return static_cast<std::uint8_t>((kYR * p[0] + kYG * p[1] + kYB * p[2] + kYOffset) >> kShift);
}

}  // namespace

void RgbToYuv420(const RgbImage& image, std::vector<std::uint8_t>& i420) {
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0 || w % 2 != 0 || h % 2 != 0) {
    throw std::invalid_argument("RgbToYuv420: " + std::to_string(w) + "x" + std::to_string(h) +
                                " is not an even, non-empty size");
  }
  i420.resize(Yuv420Bytes(w, h));
  std::uint8_t* y_plane = i420.data();
  std::uint8_t* cb_plane = y_plane + static_cast<size_t>(w) * h;
  std::uint8_t* cr_plane = cb_plane + static_cast<size_t>(w / 2) * (h / 2);
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; y += 2) {
    const std::uint8_t* top = image.rgb.data() + static_cast<size_t>(y) * stride;
    const std::uint8_t* bottom = top + stride;
    std::uint8_t* y_top = y_plane + static_cast<size_t>(y) * w;
    std::uint8_t* y_bottom = y_top + w;
    std::uint8_t* cb = cb_plane + static_cast<size_t>(y / 2) * (w / 2);
    std::uint8_t* cr = cr_plane + static_cast<size_t>(y / 2) * (w / 2);
    for (int x = 0; x < w; x += 2) {
      const std::uint8_t* a = top + 3 * x;
      const std::uint8_t* b = bottom + 3 * x;
      y_top[x] = Luma(a);
      y_top[x + 1] = Luma(a + 3);
      y_bottom[x] = Luma(b);
      y_bottom[x + 1] = Luma(b + 3);
      const int r = a[0] + a[3] + b[0] + b[3];
      const int g = a[1] + a[4] + b[1] + b[4];
      const int bl = a[2] + a[5] + b[2] + b[5];
      cb[x / 2] = static_cast<std::uint8_t>((kUR * r + kUG * g + kUB * bl + kCOffset) >> (kShift + 2));
      cr[x / 2] = static_cast<std::uint8_t>((kVR * r + kVG * g + kVB * bl + kCOffset) >> (kShift + 2));
    }
  }
}

}  // namespace formsim
