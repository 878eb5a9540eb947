#pragma once
/// @file
/// RGB frames to the Y'CbCr 4:2:0 that H.264 video carries (ffmpeg's yuv420p, "I420"), done on
/// formsim's writer thread so that ffmpeg gets half the bytes and no colour conversion of its own.
///
/// The matrix is BT.709's (Kr = 0.2126, Kb = 0.0722) in limited ("TV") range, as the video is
/// tagged: with R, G, B in [0, 1] and Y' = Kr R + (1 - Kr - Kb) G + Kb B,
///   Y  = 16 + 219 Y',   Cb = 128 + 224 (B - Y') / (2 (1 - Kb)),   Cr = 128 + 224 (R - Y') / (2 (1 - Kr)),
/// each rounded to the nearest integer. Cb and Cr are taken from the mean of each 2 x 2 block of
/// pixels (the conversion is linear, so this is the mean of the four pixels' chroma).

#include <cstdint>
#include <vector>

#include "formsim/render/image.hpp"

namespace formsim {

/// Bytes of a width x height I420 frame: the Y plane, then Cb and Cr at half the width and height.
inline size_t Yuv420Bytes(int width, int height) {
  return static_cast<size_t>(width) * height + 2 * (static_cast<size_t>(width / 2) * (height / 2));
}

/// Converts @p image into @p i420 (resized to Yuv420Bytes). @throws std::invalid_argument for odd
/// or empty sizes (4:2:0 needs even ones).
void RgbToYuv420(const RgbImage& image, std::vector<std::uint8_t>& i420);

}  // namespace formsim
