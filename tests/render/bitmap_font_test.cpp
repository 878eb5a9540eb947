// The CPU copy of MuJoCo's font against MuJoCo drawing the same text (real OSMesa + mjr_text).

#include <gtest/gtest.h>

#include "formsim/mujoco/mj_model.hpp"
#include "formsim/render/bitmap_font.hpp"
#include "formsim/render/overlays.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {
namespace {

// A scene with nothing in it: only its GL context and fonts are used.
MjModelPtr EmptyModel() {
  return CompileMjcf("<mujoco><visual><global offwidth='640' offheight='480'/></visual>"
                     "<worldbody/></mujoco>");
}

int InkPixels(const RgbImage& image) {
  int n = 0;
  for (size_t i = 0; i < image.rgb.size(); i += 3) n += image.rgb[i] != 0 || image.rgb[i + 1] != 0 || image.rgb[i + 2] != 0;
  return n;
}

class BitmapFontTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

// What DrawLine puts into a black image is what mjr_text draws into a black frame, pixel for
// pixel, for both fonts and two resolutions (two font scales).
TEST_P(BitmapFontTest, DrawLineReproducesMjrText) {
  const auto [height, font] = GetParam();
  const int width = height * 4 / 3;
  MjModelPtr model = EmptyModel();
  OffscreenRenderer renderer(*model, width, height, 10);
  const BitmapFont f = BitmapFont::Capture(renderer, font);
  ASSERT_GT(f.ascent_px(), 0);
  ASSERT_GT(f.line_height_px(), f.ascent_px());

  const std::string text = "t = 61.3 s  Q2 in formation {|}_gjpqy~ -0.013 m/s";
  const int px = 17, py = height / 2;  // pen and baseline, GL pixels from the bottom left
  mjr_rectangle(renderer.full_viewport(), 0, 0, 0, 1);
  mjr_text(font, text.c_str(), renderer.context(), (px + 0.25f) / width, (py + 0.25f) / height, 1, 1, 1);
  RgbImage gl;
  renderer.ReadPixels(gl);

  RgbImage cpu;
  cpu.Resize(width, height);
  f.DrawLine(cpu, px, height - 1 - py, text, Eigen::Vector3f(1, 1, 1));

  ASSERT_GT(InkPixels(gl), 100);
  int differing = 0;
  for (size_t i = 0; i < gl.rgb.size(); ++i) differing += gl.rgb[i] != cpu.rgb[i];
  EXPECT_EQ(differing, 0) << "of " << gl.rgb.size() << " channel values";
}

INSTANTIATE_TEST_SUITE_P(FontsAndScales, BitmapFontTest,
                         ::testing::Combine(::testing::Values(240, 480),
                                            ::testing::Values(int{mjFONT_NORMAL}, int{mjFONT_BIG})));

TEST(BitmapFontLayoutTest, WidthsAddUpAndSpacesDrawNothing) {
  MjModelPtr model = EmptyModel();
  OffscreenRenderer renderer(*model, 320, 240, 10);
  const BitmapFont f = BitmapFont::Capture(renderer, mjFONT_NORMAL);
  EXPECT_EQ(f.width_px("ab"), f.advance_px('a') + f.advance_px('b'));
  EXPECT_EQ(f.advance_px('\x01'), f.advance_px('?'));  // outside ' '..'~'
  RgbImage image;
  image.Resize(64, 32);
  f.DrawLine(image, 2, 20, "    ", Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(InkPixels(image), 0);
  // Clipped at every edge without touching memory outside the image (ASan watches in CI).
  f.DrawLine(image, -5, 3, "WWWWWWWWWWWWWWWW", Eigen::Vector3f(1, 1, 1));
  f.DrawLine(image, 50, 40, "WWWW", Eigen::Vector3f(1, 1, 1));
  EXPECT_GT(InkPixels(image), 0);
}

// A table changes pixels only inside the box it reports, which lies in its corner of the area.
TEST(BitmapFontLayoutTest, TableDrawsInsideItsBox) {
  MjModelPtr model = EmptyModel();
  OffscreenRenderer renderer(*model, 320, 240, 10);
  const BitmapFont f = BitmapFont::Capture(renderer, mjFONT_NORMAL);
  for (TextCorner corner : {TextCorner::kTopLeft, TextCorner::kBottomLeft}) {
    RgbImage image;
    image.Resize(300, 200);
    std::fill(image.rgb.begin(), image.rgb.end(), std::uint8_t{200});
    const PixelRect area{10, 20, 250, 170};
    const PixelRect box = DrawTextTable(image, f, corner, area, {{"time", "1.0 s"}, {"Q1", "take-off", "x"}});
    ASSERT_GT(box.width, f.width_px("Q1") + f.width_px("take-off"));
    EXPECT_EQ(box.height, 2 * f.line_height_px() + 2 * std::max(2, f.line_height_px() / 3));
    EXPECT_GE(box.x, area.x);
    if (corner == TextCorner::kTopLeft) {
      EXPECT_LT(box.y - area.y, f.line_height_px());
    } else {
      EXPECT_LT(area.y + area.height - (box.y + box.height), f.line_height_px());
    }
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const bool inside = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
        if (!inside) {
          ASSERT_EQ(image.at(x, y), Eigen::Vector3i(200, 200, 200)) << x << ", " << y;
        }
      }
    }
  }
}

// A large team's legend keeps its first entries and says how many it left out, in the rows
// allowed; one that fits comes back whole.
TEST(BitmapFontLayoutTest, LegendThatDoesNotFitEndsWithHowManyWereLeftOut) {
  MjModelPtr model = EmptyModel();
  OffscreenRenderer renderer(*model, 320, 240, 10);
  const BitmapFont f = BitmapFont::Capture(renderer, mjFONT_NORMAL);
  std::vector<LegendEntry> all;
  for (int i = 1; i <= 100; ++i) all.push_back({std::to_string(i) + " N", Eigen::Vector3f(0.2f, 0.5f, 0.8f)});
  const int width = 300;
  const std::vector<LegendEntry> fitted = FitLegend(f, width, all, 3);
  ASSERT_GE(fitted.size(), 2u);
  ASSERT_LT(fitted.size(), all.size());
  const int padding = (LegendHeightPx(f, width, {all[0]}) - f.line_height_px()) / 2;
  EXPECT_LE(LegendHeightPx(f, width, fitted), 3 * f.line_height_px() + 2 * padding);
  for (size_t k = 0; k + 1 < fitted.size(); ++k) {
    EXPECT_EQ(fitted[k].name, all[k].name);
    EXPECT_TRUE(fitted[k].stroke);
  }
  EXPECT_EQ(fitted.back().name, "+" + std::to_string(all.size() - (fitted.size() - 1)) + " more");
  EXPECT_FALSE(fitted.back().stroke);
  // One entry more would not have fitted beside the note.
  std::vector<LegendEntry> longer(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(fitted.size()));
  longer.push_back({"+" + std::to_string(all.size() - fitted.size()) + " more", Eigen::Vector3f::Zero(), false});
  EXPECT_GT(LegendHeightPx(f, width, longer), 3 * f.line_height_px() + 2 * padding);

  const std::vector<LegendEntry> few(all.begin(), all.begin() + 3);
  const std::vector<LegendEntry> same = FitLegend(f, width, few, 3);
  ASSERT_EQ(same.size(), few.size());
  for (size_t k = 0; k < few.size(); ++k) EXPECT_EQ(same[k].name, few[k].name);
}

// A box blended at one alpha: every pixel inside is old + (colour - old) * alpha, rounded to the
// nearest integer (each channel on its own), over all 256 old values; outside, nothing changes.
TEST(BitmapFontLayoutTest, BlendRectMixesEveryChannelValueByTheClosedForm) {
  RgbImage image;
  image.Resize(256, 3);
  for (int x = 0; x < 256; ++x) {
    for (int y = 0; y < 3; ++y) {
      for (int ch = 0; ch < 3; ++ch) image.rgb[(static_cast<size_t>(y) * 256 + static_cast<size_t>(x)) * 3 + static_cast<size_t>(ch)] = static_cast<std::uint8_t>((x + 85 * ch) % 256);
    }
  }
  const RgbImage before = image;
  const Eigen::Vector3f colour(0.05f, 0.5f, 1.0f);
  const float alpha = 0.6f;
  BlendRect(image, 0, 1, 256, 1, colour, alpha);
  const int a = static_cast<int>(std::lround(255.0f * alpha));
  for (int x = 0; x < 256; ++x) {
    for (int ch = 0; ch < 3; ++ch) {
      const int old = before.at(x, 1)[ch];
      const int src = static_cast<int>(std::lround(255.0f * colour[ch]));
      const double exact = old + (src - old) * a / 255.0;
      EXPECT_EQ(image.at(x, 1)[ch], static_cast<int>(std::lround(exact))) << "old " << old << ", channel " << ch;
      EXPECT_EQ(image.at(x, 0)[ch], before.at(x, 0)[ch]);
      EXPECT_EQ(image.at(x, 2)[ch], before.at(x, 2)[ch]);
    }
  }
  // Boxes reaching out of the image are clipped, empty ones draw nothing.
  RgbImage clipped = before;
  BlendRect(clipped, -10, -10, 5, 5, colour, alpha);
  BlendRect(clipped, 250, 2, 20, 20, colour, 1.0f);
  EXPECT_EQ(clipped.at(255, 2), Eigen::Vector3i(13, 128, 255));
  EXPECT_EQ(clipped.at(249, 2), before.at(249, 2));
  EXPECT_EQ(clipped.at(0, 0), before.at(0, 0));
}

}  // namespace
}  // namespace formsim
