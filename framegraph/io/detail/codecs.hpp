#pragma once
// Decoders behind read_image, one per format, each given the file's bytes already in memory.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/io/image.hpp"

namespace fg::io::detail {

/// True when `bytes` start with the PNG signature.
bool is_png(std::span<const std::uint8_t> bytes);
/// True when `bytes` start with the OpenEXR magic number.
bool is_exr(std::span<const std::uint8_t> bytes);

/// Decodes a PNG held in `bytes`; `path` only names the file in diagnostics.
std::optional<Image> decode_png(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags);
/// Decodes a single-part scanline OpenEXR held in `bytes`; `path` only names the file in diagnostics.
/// A data window of more than `max_pixels` (when not 0) is refused before decoding; `alpha_only`,
/// when given, is set when the one channel read is A.
std::optional<Image> decode_exr(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags,
                                std::uint64_t max_pixels = 0, bool* alpha_only = nullptr);

/// The error for an image of `width` x `height` over a pixel limit, naming `path`.
void report_too_many_pixels(Diagnostics& diags, const std::string& path, std::uint64_t width, std::uint64_t height,
                            std::uint64_t max_pixels);

}  // namespace fg::io::detail
