// PNG through Debian's compiled libstb: this file only includes the stb headers for their
// declarations and never defines STB_IMAGE(_WRITE)_IMPLEMENTATION (see CMakeLists.txt).
#include <stb_image.h>
#include <stb_image_write.h>

#include <array>
#include <climits>
#include <cstring>
#include <memory>
#include <new>

#include "framegraph/io/detail/codecs.hpp"
#include "framegraph/io/detail/file.hpp"
#include "framegraph/io/detail/shape.hpp"

namespace fg::io {

namespace {

// stb_image_write sizes its buffers in int: the filtered image alone is (width * channels + 1) *
// height bytes and the zlib stream can grow past that, so stay far below INT_MAX.
constexpr std::uint64_t kMaxPngBytes = std::uint64_t{1} << 30;

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

struct PngSink {
  std::vector<std::uint8_t> bytes;
  bool out_of_memory = false;
};

// Called from inside stb's C code, which an exception must not unwind through.
void append_to_sink(void* context, void* data, int size) {
  auto* sink = static_cast<PngSink*>(context);
  if (sink->out_of_memory || size <= 0) return;
  try {
    const auto* first = static_cast<const std::uint8_t*>(data);
    sink->bytes.insert(sink->bytes.end(), first, first + size);
  } catch (const std::bad_alloc&) {
    sink->out_of_memory = true;
  }
}

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

constexpr auto kCrcTable = make_crc_table();

// The CRC-32 PNG stores after each chunk (ISO 3309, as in zlib).
std::uint32_t png_crc(std::span<const std::uint8_t> data) {
  std::uint32_t c = 0xffffffffu;
  for (const std::uint8_t b : data) c = kCrcTable[(c ^ b) & 0xffu] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

std::uint32_t load_be32(std::span<const std::uint8_t> bytes, std::size_t at) {
  return (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) | (std::uint32_t{bytes[at + 2]} << 8) |
         std::uint32_t{bytes[at + 3]};
}

// stb_image checks no CRC and stops reading once it has the pixels, so a file cut off after its
// image data or with flipped bits in a chunk would decode "fine". Walking every chunk to IEND
// turns both into errors, which is what a golden-image comparison needs. Empty when intact.
std::string check_chunks(std::span<const std::uint8_t> bytes) {
  std::size_t at = sizeof kPngSignature;
  for (;;) {
    if (bytes.size() - at < 12) return "truncated: the file ends before its IEND chunk";
    const std::uint32_t length = load_be32(bytes, at);
    if (length > 0x7fffffffu) return "corrupt: a chunk length is out of range";
    if (bytes.size() - at - 12 < length) return "truncated: a chunk runs past the end of the file";
    if (png_crc(bytes.subspan(at + 4, std::size_t{length} + 4)) != load_be32(bytes, at + 8 + length)) {
      return "corrupt: chunk CRC mismatch";
    }
    const bool end = std::memcmp(bytes.data() + at + 4, "IEND", 4) == 0;
    at += std::size_t{length} + 12;
    if (end) return {};
  }
}

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

std::string stb_reason() {
  const char* reason = stbi_failure_reason();
  return reason != nullptr ? reason : "unknown error";
}

// Widens decoded samples to float by the full-scale value, without any transfer function.
template <typename Sample>
Image widen(const Sample* data, int width, int height, int channels, float full_scale) {
  Image image{
      static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), static_cast<std::uint32_t>(channels), {}};
  image.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = static_cast<float>(data[i]) / full_scale;
  return image;
}

}  // namespace

std::string png_shape_problem(std::uint32_t width, std::uint32_t height, std::uint32_t channels) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width > detail::kMaxSide || height > detail::kMaxSide)
    return "image " + size + " is too large: each side must be at most " + std::to_string(detail::kMaxSide);
  const std::uint64_t filtered = (std::uint64_t{width} * channels + 1) * height;
  if (filtered > kMaxPngBytes) return "image " + size + " is too large for PNG output (over 1 GiB of pixel data)";
  return {};
}

bool write_png(const std::string& path, const Image8& image, Diagnostics& diags) {
  if (!detail::check_shape(path, image.width, image.height, image.channels, image.pixels.size(), diags)) return false;
  if (const auto why = png_shape_problem(image.width, image.height, image.channels); !why.empty()) {
    detail::report(diags, path, why, "write an EXR instead");
    return false;
  }
  PngSink sink;
  const int ok = stbi_write_png_to_func(append_to_sink, &sink, static_cast<int>(image.width),
                                        static_cast<int>(image.height), static_cast<int>(image.channels),
                                        image.pixels.data(), static_cast<int>(image.width * image.channels));
  if (ok == 0 || sink.out_of_memory || sink.bytes.empty()) {
    detail::report(diags, path, "cannot write: PNG encoding ran out of memory");
    return false;
  }
  return detail::write_file_atomically(path, sink.bytes, diags);
}

namespace detail {

bool is_png(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < sizeof kPngSignature) return false;
  for (std::size_t i = 0; i < sizeof kPngSignature; ++i) {
    if (bytes[i] != kPngSignature[i]) return false;
  }
  return true;
}

std::optional<Image> decode_png(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    report(diags, path, "cannot read: PNG file is larger than 2 GiB");
    return std::nullopt;
  }
  if (const std::string problem = check_chunks(bytes); !problem.empty()) {
    report(diags, path, "cannot read: PNG is " + problem);
    return std::nullopt;
  }
  // stb's vertical-flip switch is process-global; we never set it, and nothing else sharing libstb
  // may either (or it must use the _thread variant), or this reads images upside down.
  const auto len = static_cast<int>(bytes.size());
  int width = 0;
  int height = 0;
  int channels = 0;
  if (stbi_is_16_bit_from_memory(bytes.data(), len) != 0) {
    std::unique_ptr<stbi_us, StbFree> data(stbi_load_16_from_memory(bytes.data(), len, &width, &height, &channels, 0));
    if (data) return widen(data.get(), width, height, channels, 65535.0f);
  } else {
    std::unique_ptr<stbi_uc, StbFree> data(stbi_load_from_memory(bytes.data(), len, &width, &height, &channels, 0));
    if (data) return widen(data.get(), width, height, channels, 255.0f);
  }
  report(diags, path, "cannot read: corrupt or truncated PNG (" + stb_reason() + ")");
  return std::nullopt;
}

}  // namespace detail

}  // namespace fg::io
