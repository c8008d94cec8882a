#include <cmath>
#include <cstring>

#include "framegraph/io/detail/shape.hpp"
#include "framegraph/io/image.hpp"

namespace fg::io {

namespace {

// Why the checks: a readback pointer with a bad pitch would read past the mapping, so an
// ill-described buffer produces nothing rather than a partly garbage image.
bool readback_ok(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                 std::uint32_t channels, std::size_t sample_bytes) {
  if (data == nullptr || width == 0 || height == 0 || channels < 1 || channels > 4) return false;
  if (width > detail::kMaxSide || height > detail::kMaxSide) return false;
  if (detail::sample_count(width, height, channels) == 0) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels * sample_bytes;
  std::size_t span_bytes = 0;
  if (__builtin_mul_overflow(row_pitch_bytes, static_cast<std::size_t>(height - 1), &span_bytes)) return false;
  return row_pitch_bytes >= row_bytes;
}

// Copies `height` rows of `Src` samples `row_pitch_bytes` apart into a tight vector, converting
// each with `convert`. memcpy per sample because mapped memory carries no alignment promise.
template <typename Src, typename Dst, typename Convert>
std::vector<Dst> copy_rows(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                           std::uint32_t channels, Convert convert) {
  const std::size_t row_samples = static_cast<std::size_t>(width) * channels;
  std::vector<Dst> out(row_samples * height);
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t y = 0; y < height; ++y) {
    const unsigned char* row = bytes + y * row_pitch_bytes;
    Dst* dst = out.data() + y * row_samples;
    for (std::size_t i = 0; i < row_samples; ++i) {
      Src sample;
      std::memcpy(&sample, row + i * sizeof(Src), sizeof(Src));
      dst[i] = convert(sample);
    }
  }
  return out;
}

bool well_formed(const Image& image) {
  return image.channels >= 1 && image.channels <= 4 &&
         detail::sample_count(image.width, image.height, image.channels) == image.pixels.size() &&
         !image.pixels.empty();
}

// NaN fails both comparisons and so lands on 0, which is what a viewer should show for it.
float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

std::uint8_t to_unorm8(float v) { return static_cast<std::uint8_t>(clamp01(v) * 255.0f + 0.5f); }

std::uint8_t to_srgb_unorm8(float v) { return to_unorm8(static_cast<float>(srgb_encode(clamp01(v)))); }

}  // namespace

double srgb_encode(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

double srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

Image from_rgba16f(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                   std::uint32_t channels) {
  if (!readback_ok(data, width, height, row_pitch_bytes, channels, sizeof(std::uint16_t))) return {};
  return {width, height, channels,
          copy_rows<std::uint16_t, float>(data, width, height, row_pitch_bytes, channels, half_to_float)};
}

Image from_rgba32f(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                   std::uint32_t channels) {
  if (!readback_ok(data, width, height, row_pitch_bytes, channels, sizeof(float))) return {};
  return {width, height, channels,
          copy_rows<float, float>(data, width, height, row_pitch_bytes, channels, [](float v) { return v; })};
}

Image8 from_rgba8(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                  std::uint32_t channels) {
  if (!readback_ok(data, width, height, row_pitch_bytes, channels, sizeof(std::uint8_t))) return {};
  return {width, height, channels,
          copy_rows<std::uint8_t, std::uint8_t>(data, width, height, row_pitch_bytes, channels,
                                                [](std::uint8_t v) { return v; })};
}

Image8 to_srgb8(const Image& image) {
  if (!well_formed(image)) return {};
  Image8 out{image.width, image.height, image.channels, std::vector<std::uint8_t>(image.pixels.size())};
  const bool has_alpha = image.channels == 4;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const bool alpha = has_alpha && i % 4 == 3;
    out.pixels[i] = alpha ? to_unorm8(image.pixels[i]) : to_srgb_unorm8(image.pixels[i]);
  }
  return out;
}

std::size_t count_non_finite_pixels(const Image& image) {
  if (image.channels == 0) return 0;
  std::size_t count = 0;
  const std::size_t pixels = image.pixels.size() / image.channels;
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* px = image.pixels.data() + p * image.channels;
    for (std::uint32_t c = 0; c < image.channels; ++c) {
      if (!std::isfinite(px[c])) {
        ++count;
        break;
      }
    }
  }
  return count;
}

}  // namespace fg::io
