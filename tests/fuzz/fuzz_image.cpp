// libFuzzer target: the PNG and OpenEXR decoders on bytes in memory. Nothing may crash or throw,
// and a decoded image's pixel count matches its shape.
#include <cstddef>
#include <cstdint>
#include <span>

#include "framegraph/io/detail/codecs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  fg::Diagnostics d;
  std::optional<fg::io::Image> img;
  if (fg::io::detail::is_png(bytes))
    img = fg::io::detail::decode_png("fuzz.png", bytes, d);
  else if (fg::io::detail::is_exr(bytes))
    img = fg::io::detail::decode_exr("fuzz.exr", bytes, d);
  if (img && img->pixels.size() != std::size_t{img->width} * img->height * img->channels) __builtin_trap();
  return 0;
}
