#pragma once
// Image files for captures, golden images and quality tests: PNG (8-bit) and OpenEXR (half or
// float) in and out, plus the conversions a GPU readback needs. Writes are atomic, so a crashed or
// failed run never leaves a truncated file where a good one was; every failure is a diagnostic
// naming the file.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/io/half.hpp"

namespace fg::io {

/// A linear float image: `channels` (1..4) interleaved values per pixel, row-major, top row first.
struct Image {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t channels = 0;
  std::vector<float> pixels;
};

/// An 8-bit image with the same layout as Image; what PNG stores.
struct Image8 {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t channels = 0;
  std::vector<std::uint8_t> pixels;
};

/// How write_exr stores samples in the file.
enum class ExrPixelType { half, float32 };

/// How write_exr compresses scanlines (both lossless).
enum class ExrCompression { none, zip };

/// Options for write_exr. Half is the usual choice for colour; float32 keeps values bit-exact.
struct ExrWriteOptions {
  ExrPixelType pixel_type = ExrPixelType::half;
  ExrCompression compression = ExrCompression::zip;
};

/// Writes an 8-bit PNG (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA channels) atomically: the bytes go to a
/// temporary file beside `path`, which is renamed over it only once complete. False on error, with
/// the reason (bad dimensions, missing directory, permission, disk full) in `diags`.
bool write_png(const std::string& path, const Image8& image, Diagnostics& diags);

/// Why write_png would refuse an image of this shape (too large for PNG output, or a side beyond
/// the writers' limit), or empty when it would not: to decide before the work that makes it.
std::string png_shape_problem(std::uint32_t width, std::uint32_t height, std::uint32_t channels);

/// Writes a scanline OpenEXR file atomically, like write_png. Channels are named R, G, B, A in
/// order, so a 2-channel image (e.g. motion vectors) becomes R and G.
bool write_exr(const std::string& path, const Image& image, Diagnostics& diags, const ExrWriteOptions& options = {});

/// The sRGB transfer curves (IEC 61966-2-1) on one value, without clamping: encode takes linear
/// to display values (linear toe below 0.0031308, then a 1/2.4 power), decode the inverse.
double srgb_encode(double linear);
double srgb_decode(double encoded);

/// The container read_image found.
enum class FileKind { png, exr };

/// The largest image file read_image reads (2^30 float samples uncompressed); a file is also
/// refused when it is not a regular file (a FIFO, a device, a directory), checked on the open
/// descriptor.
inline constexpr std::uint64_t kMaxImageFileBytes = std::uint64_t{4} << 30;

/// Limits read_image checks before decoding.
struct ReadImageOptions {
  /// The most pixels (width x height) the file may hold, read from its header before any pixel is
  /// decoded; 0 for no limit beyond the decoders' own. A larger image is an error naming the file.
  std::uint64_t max_pixels = 0;
};

/// What read_image learnt about the file beyond its pixels.
struct ImageFileInfo {
  FileKind kind = FileKind::png;
  /// An EXR whose only channel read is A: its one channel is alpha, not grey.
  bool alpha_only = false;
};

/// Reads a PNG or OpenEXR file, recognised by its magic bytes (the extension only shapes the
/// error message). PNG samples become value / 255 (or / 65535 for 16-bit files) with NO sRGB
/// decoding: the floats are the stored code values, so a PNG written by to_srgb8 reads back
/// encoded. EXR (single-part scanline) channels R, G, B, A give 1 to 4 channels up to the last one
/// present (a gap reads as 0); a Y file gives Y or Y, A; a lone channel of another name is taken
/// as is; anything else stored is left out with a warning. Half samples widen exactly.
/// nullopt on error, with the reason in `diags`. `kind`, when given, receives which container the
/// file was (PNG code values versus EXR linear values).
std::optional<Image> read_image(const std::string& path, Diagnostics& diags, FileKind* kind = nullptr);

/// As read_image, with a pixel limit checked from the header before decoding; `info`, when
/// given, receives the container and whether the only channel read is an EXR's alpha.
std::optional<Image> read_image(const std::string& path, Diagnostics& diags, const ReadImageOptions& options,
                                ImageFileInfo* info);

/// Copies a mapped readback of half-float texels (`channels` halves per pixel, rows
/// `row_pitch_bytes` apart, no alignment needed) into an Image. An empty Image (0x0) when the
/// arguments cannot describe an image: null data, channels outside 1..4, or a pitch shorter than a row.
Image from_rgba16f(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                   std::uint32_t channels);

/// As from_rgba16f, for 32-bit float texels.
Image from_rgba32f(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                   std::uint32_t channels);

/// As from_rgba16f, for 8-bit unorm texels; the bytes are copied unchanged (no sRGB conversion).
Image8 from_rgba8(const void* data, std::uint32_t width, std::uint32_t height, std::size_t row_pitch_bytes,
                  std::uint32_t channels);

/// Encodes linear values with the sRGB transfer function into 8 bits, for viewing or PNG output.
/// Values are clamped to [0, 1] first and NaN becomes 0. In a 4-channel image the fourth channel
/// is alpha and is scaled linearly, as sRGB formats do. An empty Image8 when `image` is malformed.
Image8 to_srgb8(const Image& image);

/// How many pixels hold at least one NaN or infinity; the quick check for a poisoned target.
std::size_t count_non_finite_pixels(const Image& image);

}  // namespace fg::io
