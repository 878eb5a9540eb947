#include "formsim/render/bitmap_font.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace formsim {
namespace {

constexpr int kFirstChar = 32;  // ' '
constexpr int kGlyphCount = 95; // ' ' .. '~'

// dst + (src - dst) a / 255, rounded, all in integers (a and the colours in 0..255).
std::uint8_t Mix(std::uint8_t dst, int src, int a) {
  const int d = (src - dst) * a;
  return static_cast<std::uint8_t>(dst + (d >= 0 ? (d + 127) / 255 : -((127 - d) / 255)));
}

// Space between a box's edge and its text, px.
int PaddingPx(const BitmapFont& font) { return std::max(2, font.line_height_px() / 3); }

// Baseline of the first line of text whose line box starts at row @p top: the ink centred in
// the line height.
int FirstBaseline(const BitmapFont& font, int top) {
  return top + (font.line_height_px() - font.ascent_px() - font.descent_px() - 1) / 2 + font.ascent_px();
}

int Byte(float unit) { return static_cast<int>(std::lround(255.0f * std::clamp(unit, 0.0f, 1.0f))); }

}  // namespace

BitmapFont BitmapFont::Capture(OffscreenRenderer& renderer, int font) {
  const mjrContext* con = renderer.context();
  const int* widths = font == mjFONT_BIG ? con->charWidthBig : con->charWidth;
  const int char_h = font == mjFONT_BIG ? con->charHeightBig : con->charHeight;
  int max_w = 1;
  for (int k = 0; k < kGlyphCount; ++k) max_w = std::max(max_w, widths[kFirstChar + k]);

  // Each glyph is drawn alone in a cell with room on every side (a glyph may reach left of its
  // pen and below its baseline); its raster point is `pad` from the cell's left and char_h above
  // its bottom.
  const int pad = char_h;
  const int cell_w = max_w + 2 * pad;
  const int cell_h = 3 * char_h;
  const int W = renderer.width(), H = renderer.height();
  const int cols = W / cell_w, rows = H / cell_h;
  if (cols < 1 || rows < 1) {
    throw RenderError("frame " + std::to_string(W) + "x" + std::to_string(H) +
                      " is too small to capture the font (needs " + std::to_string(cell_w) + "x" +
                      std::to_string(cell_h) + ")");
  }
  const int per_pass = cols * rows;
  const int baseline_row = cell_h - 1 - char_h;  // the raster point's row in a cell, from the top

  std::vector<std::vector<std::uint8_t>> cells(kGlyphCount);
  RgbImage frame;
  for (int first = 0; first < kGlyphCount; first += per_pass) {
    const int last = std::min(kGlyphCount, first + per_pass);
    mjr_rectangle(renderer.full_viewport(), 0.0f, 0.0f, 0.0f, 1.0f);  // also sets the viewport
    for (int k = first; k < last; ++k) {
      const int j = k - first;
      const int px = (j % cols) * cell_w + pad;
      const int py = (j / cols) * cell_h + char_h;  // GL rows count from the bottom
      const char text[2] = {static_cast<char>(kFirstChar + k), '\0'};
      // The quarter pixel keeps the raster point off pixel edges, so rounding is the same for all.
      mjr_text(font, text, con, (static_cast<float>(px) + 0.25f) / static_cast<float>(W),
               (static_cast<float>(py) + 0.25f) / static_cast<float>(H), 1.0f, 1.0f, 1.0f);
    }
    renderer.ReadPixels(frame);  // rows top-down
    for (int k = first; k < last; ++k) {
      const int j = k - first;
      const int x0 = (j % cols) * cell_w;
      const int y0 = H - (j / cols + 1) * cell_h;  // the cell's top row
      std::vector<std::uint8_t>& cell = cells[static_cast<size_t>(k)];
      cell.resize(static_cast<size_t>(cell_w) * static_cast<size_t>(cell_h));
      for (int y = 0; y < cell_h; ++y) {
        for (int x = 0; x < cell_w; ++x) {
          cell[static_cast<size_t>(y * cell_w + x)] = frame.rgb[(static_cast<size_t>(y0 + y) * static_cast<size_t>(W) + static_cast<size_t>(x0 + x)) * 3];
        }
      }
    }
  }

  // One box for all glyphs: the union of their ink.
  int r0 = cell_h, r1 = -1, c0 = cell_w, c1 = -1;
  for (const auto& cell : cells) {
    for (int y = 0; y < cell_h; ++y) {
      for (int x = 0; x < cell_w; ++x) {
        if (cell[static_cast<size_t>(y * cell_w + x)] == 0) continue;
        r0 = std::min(r0, y);
        r1 = std::max(r1, y);
        c0 = std::min(c0, x);
        c1 = std::max(c1, x);
      }
    }
  }
  if (r1 < 0) throw RenderError("mjr_text drew no glyph while capturing the font");

  BitmapFont f;
  f.box_w_ = c1 - c0 + 1;
  f.box_h_ = r1 - r0 + 1;
  f.box_dx_ = c0 - pad;
  f.ascent_ = baseline_row - r0;
  f.descent_ = r1 - baseline_row;
  f.line_height_ = std::max(char_h, f.box_h_) + std::max(1, char_h / 6);
  for (int k = 0; k < kGlyphCount; ++k) {
    Glyph& g = f.glyphs_[static_cast<size_t>(k)];
    g.advance = widths[kFirstChar + k];
    g.coverage.resize(static_cast<size_t>(f.box_w_) * static_cast<size_t>(f.box_h_));
    const auto& cell = cells[static_cast<size_t>(k)];
    for (int y = 0; y < f.box_h_; ++y) {
      for (int x = 0; x < f.box_w_; ++x) {
        g.coverage[static_cast<size_t>(y * f.box_w_ + x)] = cell[static_cast<size_t>((r0 + y) * cell_w + c0 + x)];
      }
    }
  }
  return f;
}

const BitmapFont::Glyph& BitmapFont::glyph(char c) const {
  const int k = static_cast<unsigned char>(c) - kFirstChar;
  return glyphs_[static_cast<size_t>(k >= 0 && k < kGlyphCount ? k : '?' - kFirstChar)];
}

int BitmapFont::width_px(std::string_view text) const {
  int w = 0;
  for (char c : text) w += advance_px(c);
  return w;
}

void BitmapFont::DrawLine(RgbImage& image, int x, int baseline_y, std::string_view text,
                          const Eigen::Vector3f& rgb) const {
  const int src[3] = {Byte(rgb[0]), Byte(rgb[1]), Byte(rgb[2])};
  const int top = baseline_y - ascent_;
  const int y_begin = std::max(0, -top), y_end = std::min(box_h_, image.height - top);
  int pen = x;
  for (char c : text) {
    const Glyph& g = glyph(c);
    const int left = pen + box_dx_;
    pen += g.advance;
    if (c == ' ') continue;
    const int x_begin = std::max(0, -left), x_end = std::min(box_w_, image.width - left);
    for (int y = y_begin; y < y_end; ++y) {
      const std::uint8_t* cov = g.coverage.data() + static_cast<size_t>(y) * static_cast<size_t>(box_w_);
      std::uint8_t* row = image.rgb.data() + (static_cast<size_t>(top + y) * static_cast<size_t>(image.width)) * 3;
      for (int xx = x_begin; xx < x_end; ++xx) {
        if (cov[xx] == 0) continue;
        const int a = cov[xx];
        std::uint8_t* p = row + static_cast<size_t>(left + xx) * 3;
        for (int ch = 0; ch < 3; ++ch) p[ch] = Mix(p[ch], src[ch], a);
      }
    }
  }
}

void BlendRect(RgbImage& image, int x, int y, int width, int height, const Eigen::Vector3f& rgb,
               float alpha) {
  const int x0 = std::max(0, x), x1 = std::min(image.width, x + width);
  const int y0 = std::max(0, y), y1 = std::min(image.height, y + height);
  if (x0 >= x1 || y0 >= y1) return;
  // One alpha for the whole box: each channel's result is a function of its old value only,
  // tabulated once (Mix per pixel made the text boxes a few per cent of a 1280x720 frame).
  const int a = Byte(alpha);
  std::uint8_t mixed[3][256];
  for (int ch = 0; ch < 3; ++ch) {
    const int src = Byte(rgb[ch]);
    for (int d = 0; d < 256; ++d) mixed[ch][d] = Mix(static_cast<std::uint8_t>(d), src, a);
  }
  for (int yy = y0; yy < y1; ++yy) {
    std::uint8_t* p = image.rgb.data() + (static_cast<size_t>(yy) * static_cast<size_t>(image.width) + static_cast<size_t>(x0)) * 3;
    for (int xx = x0; xx < x1; ++xx, p += 3) {
      p[0] = mixed[0][p[0]];
      p[1] = mixed[1][p[1]];
      p[2] = mixed[2][p[2]];
    }
  }
}

namespace {

// The columns' widths of a table (each its widest cell) and the gap between two columns.
std::vector<int> ColumnWidths(const BitmapFont& font, const TextTable& rows) {
  std::vector<int> widths;
  for (const auto& row : rows) {
    if (widths.size() < row.size()) widths.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], font.width_px(row[c]));
  }
  return widths;
}

int ColumnGap(const BitmapFont& font) { return std::max(4, (2 * font.line_height_px()) / 3); }

}  // namespace

int TextBoxMarginPx(const BitmapFont& font) { return std::max(2, font.line_height_px() / 4); }

int TextLineRoomPx(const BitmapFont& font, int area_width) {
  return area_width - 2 * TextBoxMarginPx(font) - 2 * PaddingPx(font);
}

PixelRect TextTableBox(const BitmapFont& font, TextCorner corner, const PixelRect& area,
                       const TextTable& rows) {
  if (rows.empty()) return PixelRect{};
  const std::vector<int> widths = ColumnWidths(font, rows);
  const int pad = PaddingPx(font);
  int box_w = 2 * pad;
  for (size_t c = 0; c < widths.size(); ++c) box_w += widths[c] + (c > 0 ? ColumnGap(font) : 0);
  const int box_h = 2 * pad + static_cast<int>(rows.size()) * font.line_height_px();
  const int margin = TextBoxMarginPx(font);
  const int x = area.x + margin;
  const int y = corner == TextCorner::kTopLeft ? area.y + margin : area.y + area.height - margin - box_h;
  return PixelRect{x, y, box_w, box_h};
}

PixelRect DrawTextTable(RgbImage& image, const BitmapFont& font, TextCorner corner,
                        const PixelRect& area, const TextTable& rows) {
  if (rows.empty()) return PixelRect{};
  const std::vector<int> widths = ColumnWidths(font, rows);
  const int lh = font.line_height_px();
  const int pad = PaddingPx(font);
  const int gap = ColumnGap(font);
  const PixelRect box = TextTableBox(font, corner, area, rows);
  BlendRect(image, box.x, box.y, box.width, box.height, Eigen::Vector3f(0.05f, 0.06f, 0.08f), 0.6f);
  const int first_baseline = FirstBaseline(font, box.y + pad);
  const Eigen::Vector3f dim(0.72f, 0.76f, 0.82f), bright(1.0f, 1.0f, 1.0f);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int baseline = first_baseline + static_cast<int>(r) * lh;
    int cx = box.x + pad;
    for (size_t c = 0; c < rows[r].size(); ++c) {
      font.DrawLine(image, cx, baseline, rows[r][c], c == 0 && widths.size() > 1 ? dim : bright);
      cx += widths[c] + gap;
    }
  }
  return box;
}

std::vector<std::string> WrapItems(const BitmapFont& font, const std::vector<std::string>& items,
                                   const std::string& separator, int max_width_px) {
  std::vector<std::string> lines;
  for (const std::string& item : items) {
    if (!lines.empty() && font.width_px(lines.back() + separator + item) <= max_width_px) {
      lines.back() += separator + item;
    } else {
      lines.push_back(item);
    }
  }
  return lines;
}

namespace {

// Lays out a legend: calls place(entry, x, row) for each entry; returns the number of rows.
template <typename Place>
int LayOutLegend(const BitmapFont& font, int width, const std::vector<LegendEntry>& entries,
                 Place place) {
  const int lh = font.line_height_px();
  const int pad = PaddingPx(font);
  const int stroke = lh;
  int x = pad, row = 0;
  for (size_t k = 0; k < entries.size(); ++k) {
    const int w = (entries[k].stroke ? stroke + pad : 0) + font.width_px(entries[k].name);
    if (x > pad && x + w > width - pad) {
      x = pad;
      ++row;
    }
    place(entries[k], x, row);
    x += w + lh;
  }
  return entries.empty() ? 0 : row + 1;
}

}  // namespace

int LegendHeightPx(const BitmapFont& font, int width, const std::vector<LegendEntry>& entries) {
  const int rows = LayOutLegend(font, width, entries, [](const LegendEntry&, int, int) {});
  return rows == 0 ? 0 : rows * font.line_height_px() + 2 * PaddingPx(font);
}

std::vector<LegendEntry> FitLegend(const BitmapFont& font, int width, std::vector<LegendEntry> entries,
                                   int max_rows) {
  auto rows = [&](const std::vector<LegendEntry>& e) {
    return LayOutLegend(font, width, e, [](const LegendEntry&, int, int) {});
  };
  if (rows(entries) <= max_rows) return entries;
  const size_t all = entries.size();
  for (;;) {  // drop entries from the end until they fit beside the note (at worst, the note alone)
    entries.pop_back();
    std::vector<LegendEntry> trial = entries;
    trial.push_back({"+" + std::to_string(all - entries.size()) + " more", Eigen::Vector3f::Zero(), false});
    if (entries.empty() || rows(trial) <= max_rows) return trial;
  }
}

void DrawLegend(RgbImage& image, const BitmapFont& font, const PixelRect& area,
                const std::vector<LegendEntry>& entries) {
  const int lh = font.line_height_px();
  const int pad = PaddingPx(font);
  const int thickness = std::max(2, lh / 7);
  const int first_baseline = FirstBaseline(font, area.y + pad);
  LayOutLegend(font, area.width, entries, [&](const LegendEntry& e, int x, int row) {
    const int baseline = first_baseline + row * lh;
    const int mid = baseline - font.ascent_px() / 2;
    if (e.stroke) BlendRect(image, area.x + x, mid - thickness / 2, lh, thickness, e.rgb, 1.0f);
    font.DrawLine(image, area.x + x + (e.stroke ? lh + pad : 0), baseline, e.name, Eigen::Vector3f(0.93f, 0.93f, 0.93f));
  });
}

}  // namespace formsim
