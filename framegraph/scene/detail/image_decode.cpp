#include "framegraph/scene/detail/image_decode.hpp"

#include <cctype>
#include <climits>
#include <cstring>
#include <memory>

// The one stb_image implementation in fg_scene. STB_IMAGE_STATIC keeps its symbols local to this
// file, so another library that also embeds stb_image cannot clash with it at link time.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO  // only memory decoding; files are read (and checked) by the loader
#include <stb_image.h>

#include "framegraph/core/text.hpp"

namespace fg::scene::detail {

namespace {

std::uint32_t load_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// stb_image stops at the first chunk it cannot use and names it by its raw type bytes (which can be
// NUL, leaving an empty reason), and says nothing of a file cut short. Walking the chunks first
// gives a reason a user can act on; empty when the chunk structure is whole.
std::string png_structure_problem(const std::uint8_t* bytes, std::size_t size) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(bytes, kSignature, 8) != 0) return {};
  for (std::size_t at = 8;;) {
    if (size - at < 12) return "corrupt or truncated PNG: the data ends before its IEND chunk";
    const std::uint32_t length = load_be32(bytes + at);
    if (length > 0x7fffffffu || size - at - 12 < length)
      return "corrupt or truncated PNG: the chunk at byte " + std::to_string(at) + " runs past the end of the data";
    const std::uint8_t* type = bytes + at + 4;
    for (int i = 0; i < 4; ++i)
      if (!std::isalpha(type[i]))
        return "corrupt PNG: the chunk at byte " + std::to_string(at) + " has an invalid type";
    if (std::memcmp(type, "IEND", 4) == 0) return {};
    at += std::size_t{length} + 12;
  }
}

// stb's reason, or a generic one when it gave none.
std::string stb_reason() {
  const char* reason = stbi_failure_reason();
  if (reason == nullptr || *reason == '\0') return "corrupt image data (the decoder gave no reason)";
  return printable(reason);
}

}  // namespace

std::optional<std::pair<std::uint32_t, std::uint32_t>> image_extent(const std::uint8_t* bytes, std::size_t size,
                                                                    std::string& error) {
  if (bytes == nullptr || size == 0) {
    error = "image data is empty";
    return std::nullopt;
  }
  if (size > static_cast<std::size_t>(INT_MAX)) {
    error = "image data is larger than 2 GiB";
    return std::nullopt;
  }
  if (const std::string problem = png_structure_problem(bytes, size); !problem.empty()) {
    error = "cannot decode image: " + problem;
    return std::nullopt;
  }
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, static_cast<int>(size), &w, &h, &comp)) {
    error = "cannot decode image: " + stb_reason();
    return std::nullopt;
  }
  if (w <= 0 || h <= 0 || w > kMaxImageDimension || h > kMaxImageDimension) {
    error = "image is " + std::to_string(w) + " x " + std::to_string(h) + ", outside 1 .. " +
            std::to_string(kMaxImageDimension) + " per side";
    return std::nullopt;
  }
  return std::pair{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h)};
}

std::optional<Texture> decode_image_rgba8(const std::uint8_t* bytes, std::size_t size, std::string& error) {
  if (!image_extent(bytes, size, error)) return std::nullopt;
  const int len = static_cast<int>(size);
  int w = 0, h = 0, comp = 0;
  // Asking for 4 channels converts grey, grey-alpha and RGB, and 16-bit PNGs come back as 8-bit.
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(bytes, len, &w, &h, &comp, 4),
                                                   stbi_image_free);
  if (!pixels) {
    error = "cannot decode image: " + stb_reason();
    return std::nullopt;
  }
  Texture t;
  t.width = static_cast<std::uint32_t>(w);
  t.height = static_cast<std::uint32_t>(h);
  // w and h are at most 16384, so this product cannot overflow size_t.
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4;
  t.rgba8.assign(pixels.get(), pixels.get() + n);
  return t;
}

}  // namespace fg::scene::detail
