#pragma once
// Internals shared by the metric implementations; not part of the public API.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framegraph/io/image.hpp"

namespace fg::metrics::detail {

/// Whether `image` is non-empty with 1..4 channels and a pixel vector of the right length.
inline bool shape_ok(const io::Image& image) {
  if (image.width == 0 || image.height == 0 || image.channels < 1 || image.channels > 4) return false;
  return image.pixels.size() == static_cast<std::size_t>(image.width) * image.height * image.channels;
}

/// Whether both images are well formed and the same shape.
inline bool same_shape(const io::Image& a, const io::Image& b) {
  return shape_ok(a) && shape_ok(b) && a.width == b.width && a.height == b.height && a.channels == b.channels;
}

/// Pixel `i` as RGB; grey images (1 or 2 channels) repeat channel 0.
inline std::array<double, 3> rgb_at(const io::Image& image, std::size_t i) {
  const float* p = image.pixels.data() + i * image.channels;
  if (image.channels < 3) return {p[0], p[0], p[0]};
  return {p[0], p[1], p[2]};
}

/// Rec. 709 luminance of pixel `i`.
inline double luminance_at(const io::Image& image, std::size_t i) {
  const auto c = rgb_at(image, i);
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

/// The pixels one band of a banded metric covers (its own rows, halo rows aside): the working set
/// of FLIP and SSIM is this many pixels times a few hundred bytes, whatever the image's size.
inline constexpr std::uint64_t kBandPixels = std::uint64_t{1} << 19;

/// Rows [core_first, core_last) of an image, computed from rows [first, last): the core rows plus
/// up to `halo` rows each side, as far as the image has them. A filter that reaches at most `halo`
/// rows gives the core rows exactly what it gives them on the whole image, since the band's edges
/// are the image's own wherever the halo is cut short.
struct Band {
  std::uint32_t first, last, core_first, core_last;
  bool whole(std::uint32_t height) const { return first == 0 && last == height; }
  std::size_t core_offset() const { return core_first - first; }  ///< core's first row within the band
  std::size_t core_end() const { return core_last - first; }      ///< core's end row within the band
};

/// Rows per band core for an image `width` wide: about kBandPixels pixels, and at least 4 halos.
std::uint32_t band_rows(std::uint32_t width, int halo);

/// Calls `fn(Band)` for each band of an image `height` rows tall, top to bottom.
template <typename F>
void for_each_band(std::uint32_t width, std::uint32_t height, int halo, F fn) {
  const std::uint32_t rows = band_rows(width, halo);
  const auto h = static_cast<std::uint32_t>(halo);
  for (std::uint32_t y0 = 0; y0 < height; y0 = y0 + std::min(rows, height - y0)) {
    const std::uint32_t y1 = y0 + std::min(rows, height - y0);
    fn(Band{y0 > h ? y0 - h : 0, height - y1 > h ? y1 + h : height, y0, y1});
  }
}

/// Rows [first, last) of `image` as an image of their own.
io::Image rows_of(const io::Image& image, std::uint32_t first, std::uint32_t last);

/// How many rows FLIP's filters (CSF and feature detectors) reach at `ppd` pixels per degree.
int flip_halo(double ppd);

/// FLIP's per-pixel error of `reference` against `test` (same shape, display values), every row,
/// with the borders of these images replicated.
std::vector<double> flip_errors(const io::Image& reference, const io::Image& test, double ppd);

}  // namespace fg::metrics::detail
