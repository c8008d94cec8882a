#include "framegraph/scene/detail/image_decode.hpp"

#include <climits>
#include <memory>

// The one stb_image implementation in fg_scene. STB_IMAGE_STATIC keeps its symbols local to this
// file, so another library that also embeds stb_image cannot clash with it at link time.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO  // only memory decoding; files are read (and checked) by the loader
#include <stb_image.h>

namespace fg::scene::detail {

std::optional<Texture> decode_image_rgba8(const std::uint8_t* bytes, std::size_t size, std::string& error) {
  if (bytes == nullptr || size == 0) {
    error = "image data is empty";
    return std::nullopt;
  }
  if (size > static_cast<std::size_t>(INT_MAX)) {
    error = "image data is larger than 2 GiB";
    return std::nullopt;
  }
  const int len = static_cast<int>(size);
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, len, &w, &h, &comp)) {
    error = std::string("cannot decode image: ") + stbi_failure_reason();
    return std::nullopt;
  }
  if (w <= 0 || h <= 0 || w > kMaxImageDimension || h > kMaxImageDimension) {
    error = "image is " + std::to_string(w) + " x " + std::to_string(h) + ", outside 1 .. " +
            std::to_string(kMaxImageDimension) + " per side";
    return std::nullopt;
  }
  // Asking for 4 channels converts grey, grey-alpha and RGB, and 16-bit PNGs come back as 8-bit.
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(bytes, len, &w, &h, &comp, 4),
                                                   stbi_image_free);
  if (!pixels) {
    error = std::string("cannot decode image: ") + stbi_failure_reason();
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
