#pragma once
// The one dimension check both writers run before touching the disk.

#include <cstddef>
#include <cstdint>
#include <string>

#include "framegraph/core/diagnostics.hpp"

namespace fg::io::detail {

/// Both libraries count pixels in `int`, so no side may exceed this.
inline constexpr std::uint32_t kMaxSide = 0x7fffffffu;

/// width * height * channels, or 0 when the product overflows std::size_t.
std::size_t sample_count(std::uint32_t width, std::uint32_t height, std::uint32_t channels);

/// True when the sizes describe a real image (non-zero, 1..4 channels, no overflow) and
/// `stored_samples` equals width * height * channels; otherwise reports why against `path`.
bool check_shape(const std::string& path, std::uint32_t width, std::uint32_t height, std::uint32_t channels,
                 std::size_t stored_samples, Diagnostics& diags);

}  // namespace fg::io::detail
