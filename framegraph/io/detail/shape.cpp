#include "framegraph/io/detail/shape.hpp"

namespace fg::io::detail {

std::size_t sample_count(std::uint32_t width, std::uint32_t height, std::uint32_t channels) {
  std::size_t pixels = 0;
  std::size_t samples = 0;
  if (__builtin_mul_overflow(static_cast<std::size_t>(width), static_cast<std::size_t>(height), &pixels)) return 0;
  if (__builtin_mul_overflow(pixels, static_cast<std::size_t>(channels), &samples)) return 0;
  return samples;
}

bool check_shape(const std::string& path, std::uint32_t width, std::uint32_t height, std::uint32_t channels,
                 std::size_t stored_samples, Diagnostics& diags) {
  const SourceLoc loc{path, 0, 0};
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width == 0 || height == 0) {
    diags.error(loc, "cannot write an empty image (" + size + ")", "both width and height must be at least 1");
    return false;
  }
  if (width > kMaxSide || height > kMaxSide) {
    diags.error(loc, "image " + size + " is too large: each side must be at most " + std::to_string(kMaxSide));
    return false;
  }
  if (channels < 1 || channels > 4) {
    diags.error(loc, "unsupported channel count " + std::to_string(channels), "images have 1 to 4 channels");
    return false;
  }
  const std::size_t expected = sample_count(width, height, channels);
  if (expected == 0) {
    diags.error(loc, "image " + size + " with " + std::to_string(channels) + " channels is too large to address");
    return false;
  }
  if (stored_samples != expected) {
    diags.error(loc,
                "pixel data holds " + std::to_string(stored_samples) + " values but " + size + " with " +
                    std::to_string(channels) + " channels needs " + std::to_string(expected),
                "pixels must be width * height * channels values, row-major, top row first");
    return false;
  }
  return true;
}

}  // namespace fg::io::detail
