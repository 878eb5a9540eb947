#pragma once
/// @file
/// MuJoCo's own bitmap font, captured once from the GL context and then drawn on the CPU into
/// read-back frames.
///
/// Why: mjr_overlay and mjr_text draw every glyph with glBitmap, and on llvmpipe each run of
/// glyphs costs a texture upload and a pipeline flush. The text overlay of a video frame took
/// about a fifth of the render thread's time at 640x480 (perf, `render_bench`). Capture() draws
/// each printable ASCII glyph once with mjr_text and reads its pixels back; DrawLine() then
/// blends the same pixels into an RgbImage for the cost of a memory copy. What a frame shows is
/// MuJoCo's font at the context's font scale, pixel for pixel.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "formsim/render/image.hpp"
#include "formsim/render/offscreen.hpp"

namespace formsim {

class BitmapFont {
 public:
  /// Draws the glyphs ' ' .. '~' with mjr_text (font mjFONT_NORMAL or mjFONT_BIG) into the
  /// renderer's off-screen buffer and reads them back. Overwrites the buffer: call it before a
  /// frame is drawn. @throws RenderError on a GL error.
  static BitmapFont Capture(OffscreenRenderer& renderer, int font);

  /// Distance between the baselines of two lines, px.
  int line_height_px() const { return line_height_; }
  /// Rows of ink above / below the baseline (the tallest glyph, the deepest descender), px.
  int ascent_px() const { return ascent_; }
  int descent_px() const { return descent_; }
  /// Pen advance of @p c (MuJoCo's charWidth; characters outside ' '..'~' draw as '?'), px.
  int advance_px(char c) const { return glyph(c).advance; }
  int width_px(std::string_view text) const;

  /// Blends @p text into @p image in colour @p rgb, the pen starting at column @p x with the
  /// baseline on row @p baseline_y (rows from the top). Clipped to the image.
  void DrawLine(RgbImage& image, int x, int baseline_y, std::string_view text,
                const Eigen::Vector3f& rgb) const;

 private:
  struct Glyph {
    int advance = 0;
    std::vector<std::uint8_t> coverage;  ///< box_w_ x box_h_, rows top-down, 0..255
  };
  const Glyph& glyph(char c) const;

  // Every glyph's box has the same size and the same place relative to the pen and baseline:
  // its top-left pixel is (pen + box_dx_, baseline - ascent_).
  int box_w_ = 0;
  int box_h_ = 0;
  int box_dx_ = 0;
  int ascent_ = 0;
  int descent_ = 0;
  int line_height_ = 0;
  std::array<Glyph, 95> glyphs_{};
};

/// Blends a rectangle of colour @p rgb and opacity @p alpha into @p image (x, y: its top-left
/// pixel, rows from the top). Clipped to the image.
void BlendRect(RgbImage& image, int x, int y, int width, int height, const Eigen::Vector3f& rgb,
               float alpha);

/// A rectangle of pixels: top-left pixel (x, y), rows from the top.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// Where a text box sits in its area.
enum class TextCorner { kTopLeft, kBottomLeft };

/// Rows of cells, drawn as a table.
using TextTable = std::vector<std::vector<std::string>>;

/// A table of text in a box, as mjr_overlay draws its two columns: each column as wide as its
/// widest cell, the first column in a dimmer colour, on a translucent dark background, in the
/// corner @p corner of @p area. Returns the box drawn (empty for no rows), TextTableBox's.
PixelRect DrawTextTable(RgbImage& image, const BitmapFont& font, TextCorner corner,
                        const PixelRect& area, const TextTable& rows);
/// The box DrawTextTable draws @p rows in (a margin inside @p area's corner; as wide as the
/// rows need, whatever the area's width: see TextLineRoomPx).
PixelRect TextTableBox(const BitmapFont& font, TextCorner corner, const PixelRect& area,
                       const TextTable& rows);
/// Gap between a text box and its area's edge, px.
int TextBoxMarginPx(const BitmapFont& font);
/// The widest line of a one-column table whose box stays inside an area @p area_width wide, px.
int TextLineRoomPx(const BitmapFont& font, int area_width);
/// @p items joined by @p separator into lines at most @p max_width_px wide, each item whole and
/// in order (an item wider than that on its own stays one line).
std::vector<std::string> WrapItems(const BitmapFont& font, const std::vector<std::string>& items,
                                   const std::string& separator, int max_width_px);

/// One entry of a plot legend: a line's name and colour (no stroke: a note, "+40 more").
struct LegendEntry {
  std::string name;
  Eigen::Vector3f rgb;
  bool stroke = true;
};

/// Rows a legend needs at @p width px: entries (a short stroke in the colour, then the name)
/// flow left to right and wrap.
int LegendHeightPx(const BitmapFont& font, int width, const std::vector<LegendEntry>& entries);
/// @p entries as they fit in @p max_rows rows at @p width px: all of them if they fit, else the
/// first ones and a last entry without stroke naming how many were left out ("+97 more").
std::vector<LegendEntry> FitLegend(const BitmapFont& font, int width, std::vector<LegendEntry> entries,
                                   int max_rows);
/// Draws the legend into @p area (its background is left as it is).
void DrawLegend(RgbImage& image, const BitmapFont& font, const PixelRect& area,
                const std::vector<LegendEntry>& entries);

}  // namespace formsim
