#include "framegraph/core/format.hpp"

#include <array>

namespace fg {
namespace {

struct FormatInfo {
  Format format;
  std::string_view name;
  std::uint32_t bytes;
  bool depth;
};

constexpr std::array kFormats{
    FormatInfo{Format::undefined, "undefined", 0, false},
    FormatInfo{Format::r8, "r8", 1, false},
    FormatInfo{Format::rg8, "rg8", 2, false},
    FormatInfo{Format::rgba8, "rgba8", 4, false},
    FormatInfo{Format::rgba8_srgb, "rgba8_srgb", 4, false},
    FormatInfo{Format::bgra8, "bgra8", 4, false},
    FormatInfo{Format::bgra8_srgb, "bgra8_srgb", 4, false},
    FormatInfo{Format::r16f, "r16f", 2, false},
    FormatInfo{Format::rg16f, "rg16f", 4, false},
    FormatInfo{Format::rgba16f, "rgba16f", 8, false},
    FormatInfo{Format::r32f, "r32f", 4, false},
    FormatInfo{Format::rg32f, "rg32f", 8, false},
    FormatInfo{Format::rgba32f, "rgba32f", 16, false},
    FormatInfo{Format::r32ui, "r32ui", 4, false},
    FormatInfo{Format::rg32ui, "rg32ui", 8, false},
    FormatInfo{Format::r11g11b10f, "r11g11b10f", 4, false},
    FormatInfo{Format::rgb10a2, "rgb10a2", 4, false},
    FormatInfo{Format::d16, "d16", 2, true},
    FormatInfo{Format::d32f, "d32f", 4, true},
    FormatInfo{Format::d24s8, "d24s8", 4, true},
    FormatInfo{Format::d32fs8, "d32fs8", 8, true},
};

const FormatInfo& info(Format f) {
  const auto i = static_cast<std::size_t>(f);
  return i < kFormats.size() ? kFormats[i] : kFormats[0];
}

}  // namespace

std::string_view to_string(Format f) { return info(f).name; }

std::optional<Format> parse_format(std::string_view name) {
  for (const auto& fi : kFormats) {
    if (fi.format != Format::undefined && fi.name == name) return fi.format;
  }
  return std::nullopt;
}

const std::vector<Format>& all_formats() {
  static const std::vector<Format> formats = [] {
    std::vector<Format> v;
    for (const auto& fi : kFormats) {
      if (fi.format != Format::undefined) v.push_back(fi.format);
    }
    return v;
  }();
  return formats;
}

std::uint32_t texel_bytes(Format f) { return info(f).bytes; }
bool is_depth(Format f) { return info(f).depth; }
bool supports_storage(Format f) { return f != Format::undefined && !is_depth(f); }

}  // namespace fg
