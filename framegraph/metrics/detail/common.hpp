#pragma once
// Internals shared by the metric implementations; not part of the public API.

#include <array>
#include <cstddef>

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

}  // namespace fg::metrics::detail
