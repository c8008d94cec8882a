#pragma once
// Image formats as the core sees them: a name, a texel size, and whether it is a depth format.
// The Vulkan backend maps each to a VkFormat; the core never needs more than this.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace fg {

/// Texture formats known to the graph. Names follow the YAML spelling (`rgba16f`).
enum class Format : std::uint8_t {
  undefined,
  r8,
  rg8,
  rgba8,
  rgba8_srgb,
  bgra8,
  bgra8_srgb,
  r16f,
  rg16f,
  rgba16f,
  r32f,
  rg32f,
  rgba32f,
  r32ui,
  rg32ui,
  r11g11b10f,
  rgb10a2,
  d16,
  d32f,
  d24s8,
  d32fs8,
};

/// The YAML name of a format ("rgba16f"); "undefined" for Format::undefined.
std::string_view to_string(Format f);
/// Parses a YAML format name; nullopt when unknown.
std::optional<Format> parse_format(std::string_view name);
/// Every defined format, in declaration order (for hints and `fg passes`).
const std::vector<Format>& all_formats();
/// Bytes per texel (0 for undefined).
std::uint32_t texel_bytes(Format f);
/// True for depth (and depth-stencil) formats.
bool is_depth(Format f);
/// True when the format can back a storage image (depth formats cannot).
bool supports_storage(Format f);

}  // namespace fg
