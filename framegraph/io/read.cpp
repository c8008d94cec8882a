#include <algorithm>
#include <cctype>
#include <filesystem>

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

}  // namespace

std::optional<Image> read_image(const std::string& path, Diagnostics& diags, FileKind* kind) {
  const auto bytes = detail::read_file(path, diags);
  if (!bytes) return std::nullopt;
  // The magic bytes decide, so a misnamed file still reads; the extension only tells us what the
  // user expected when neither matches.
  if (detail::is_png(*bytes)) {
    if (kind) *kind = FileKind::png;
    return detail::decode_png(path, *bytes, diags);
  }
  if (detail::is_exr(*bytes)) {
    if (kind) *kind = FileKind::exr;
    return detail::decode_exr(path, *bytes, diags);
  }
  const std::string ext = lower_extension(path);
  if (bytes->empty()) {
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

}  // namespace fg::io
