#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <span>
#include <utility>

#include "framegraph/core/read.hpp"

#include "framegraph/io/detail/codecs.hpp"
#include "framegraph/io/detail/file.hpp"
#include "framegraph/io/image.hpp"

namespace fg::io {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A PNG's size from its IHDR chunk, which the format puts first; nullopt when it is not there.
std::optional<std::pair<std::uint32_t, std::uint32_t>> png_size(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 24 || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) return std::nullopt;
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) |
           (std::uint32_t{bytes[at + 2]} << 8) | std::uint32_t{bytes[at + 3]};
  };
  return std::pair{be32(16), be32(20)};
}

std::optional<Image> read(const std::string& path, Diagnostics& diags, const ReadImageOptions& options,
                          ImageFileInfo& info) {
  const auto text = read_bounded(path, {kMaxImageFileBytes, "image file", ""}, diags);
  if (!text) return std::nullopt;
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(text->data()), text->size());
  // The magic bytes decide, so a misnamed file still reads; the extension only tells us what the
  // user expected when neither matches.
  if (detail::is_png(bytes)) {
    info.kind = FileKind::png;
    const auto size = png_size(bytes);
    if (options.max_pixels != 0 && size && size->first > options.max_pixels / std::max(size->second, 1u)) {
      detail::report_too_many_pixels(diags, path, size->first, size->second, options.max_pixels);
      return std::nullopt;
    }
    return detail::decode_png(path, bytes, diags);
  }
  if (detail::is_exr(bytes)) {
    info.kind = FileKind::exr;
    return detail::decode_exr(path, bytes, diags, options.max_pixels, &info.alpha_only);
  }
  const std::string ext = lower_extension(path);
  if (bytes.empty()) {
    detail::report(diags, path, "cannot read: the file is empty", "a write that was interrupted, or the wrong file?");
  } else if (ext == ".png" || ext == ".exr") {
    detail::report(diags, path,
                   "cannot read: not a valid " + std::string(ext == ".png" ? "PNG" : "OpenEXR") +
                       " file (its signature is wrong); the file is corrupt or of another format");
  } else {
    detail::report(diags, path, "cannot read: unrecognised image format", "read_image reads PNG and OpenEXR files");
  }
  return std::nullopt;
}

}  // namespace

namespace detail {

void report_too_many_pixels(Diagnostics& diags, const std::string& path, std::uint64_t width, std::uint64_t height,
                            std::uint64_t max_pixels) {
  report(diags, path,
         "the image is " + std::to_string(width) + "x" + std::to_string(height) + " (" +
             std::to_string(width * height) + " pixels), over the limit of " + std::to_string(max_pixels) + " pixels",
         "use a smaller image (a crop or a downscaled copy)");
}

}  // namespace detail

std::optional<Image> read_image(const std::string& path, Diagnostics& diags, FileKind* kind) {
  ImageFileInfo info;
  auto image = read_image(path, diags, ReadImageOptions{}, &info);
  if (kind) *kind = info.kind;
  return image;
}

std::optional<Image> read_image(const std::string& path, Diagnostics& diags, const ReadImageOptions& options,
                                ImageFileInfo* info) {
  ImageFileInfo found;
  auto image = read(path, diags, options, found);
  if (info) *info = found;
  return image;
}

}  // namespace fg::io
