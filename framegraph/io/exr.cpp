// OpenEXR through Debian's compiled libtinyexr (which brings its own zlib dependency); this file
// only includes tinyexr.h for declarations and never defines TINYEXR_IMPLEMENTATION.
#include <tinyexr.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numeric>

#include "framegraph/io/detail/codecs.hpp"
#include "framegraph/io/detail/file.hpp"
#include "framegraph/io/detail/shape.hpp"

namespace fg::io {

namespace {

// How far past a chunk tinyexr's PIZ decoder may read before its own check: the bitmap (8192
// bytes) and the 4-byte length after it, with room to spare.
constexpr std::size_t kPizReadPast = 16 * 1024;

constexpr const char* kChannelNames[4] = {"R", "G", "B", "A"};
constexpr std::uint8_t kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
// tinyexr allocates whatever the header's data window asks for and does not check malloc, so a
// corrupt header could crash the reader; 2^30 samples (4 GiB of floats) is far beyond any capture.
constexpr std::int64_t kMaxReadSamples = std::int64_t{1} << 30;

// Owners for what tinyexr allocates, so every early return frees it.
struct ExrError {
  const char* text = nullptr;
  ~ExrError() {
    if (text != nullptr) FreeEXRErrorMessage(text);
  }
  std::string str() const {
    std::string s = text != nullptr ? text : "unknown error";
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();  // tinyexr ends lines with \n
    return s;
  }
};

struct ExrBuffer {
  unsigned char* data = nullptr;
  ~ExrBuffer() { std::free(data); }  // tinyexr allocates the encoded file with malloc
};

struct ExrHeaderOwner {
  EXRHeader header;
  ExrHeaderOwner() { InitEXRHeader(&header); }
  ~ExrHeaderOwner() { FreeEXRHeader(&header); }
  ExrHeaderOwner(const ExrHeaderOwner&) = delete;
  ExrHeaderOwner& operator=(const ExrHeaderOwner&) = delete;
};

// When LoadEXRImageFromMemory fails after allocating, tinyexr (1.0.1) calls FreeEXRImage itself
// but leaves the pointers dangling, so freeing again would be a double free: ownership starts
// only once a load succeeds. See decode_exr for the matching leak workaround.
struct ExrImageOwner {
  EXRImage image;
  bool loaded = false;
  ExrImageOwner() { InitEXRImage(&image); }
  ~ExrImageOwner() {
    if (loaded) FreeEXRImage(&image);
  }
  ExrImageOwner(const ExrImageOwner&) = delete;
  ExrImageOwner& operator=(const ExrImageOwner&) = delete;
};

// OpenEXR requires the channel list sorted by name (A, B, G, R), so planes are stored that way.
std::vector<std::uint32_t> sorted_channel_order(std::uint32_t channels) {
  std::vector<std::uint32_t> order(channels);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [](std::uint32_t a, std::uint32_t b) { return std::strcmp(kChannelNames[a], kChannelNames[b]) < 0; });
  return order;
}

// tinyexr takes one plane per channel rather than interleaved pixels.
template <typename T, typename Convert>
std::vector<std::vector<T>> split_planes(const Image& image, const std::vector<std::uint32_t>& order, Convert convert) {
  const std::size_t pixels = image.pixels.size() / image.channels;
  std::vector<std::vector<T>> planes(order.size(), std::vector<T>(pixels));
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t p = 0; p < pixels; ++p) planes[i][p] = convert(image.pixels[p * image.channels + order[i]]);
  }
  return planes;
}

template <typename T>
std::vector<unsigned char*> plane_pointers(std::vector<std::vector<T>>& planes) {
  std::vector<unsigned char*> pointers;
  for (auto& plane : planes) pointers.push_back(reinterpret_cast<unsigned char*>(plane.data()));
  return pointers;
}

int find_channel(const EXRHeader& header, const char* name) {
  for (int c = 0; c < header.num_channels; ++c) {
    if (std::strcmp(header.channels[c].name, name) == 0) return c;
  }
  return -1;
}

// Which stored channels become Image channels, in order; -1 is a gap read as 0 (a file with R
// and B but no G). Empty when nothing recognisable is stored.
std::vector<int> pick_channels(const EXRHeader& header) {
  const int r = find_channel(header, "R");
  const int g = find_channel(header, "G");
  const int b = find_channel(header, "B");
  const int a = find_channel(header, "A");
  const int y = find_channel(header, "Y");
  if (r >= 0 || g >= 0 || b >= 0) {
    std::vector<int> picked{r};
    if (g >= 0 || b >= 0 || a >= 0) picked.push_back(g);
    if (b >= 0 || a >= 0) picked.push_back(b);
    if (a >= 0) picked.push_back(a);
    return picked;
  }
  if (y >= 0) return a >= 0 ? std::vector<int>{y, a} : std::vector<int>{y};
  if (a >= 0) return {a};
  if (header.num_channels == 1) return {0};
  return {};
}

std::string channel_list(const EXRHeader& header) {
  std::string names;
  for (int c = 0; c < header.num_channels; ++c) names += std::string(c > 0 ? ", " : "") + header.channels[c].name;
  return names.empty() ? "none" : names;
}

// Names the stored channels read_image leaves out, so a layered file does not lose data silently.
void warn_ignored(const std::string& path, const EXRHeader& header, const std::vector<int>& picked,
                  Diagnostics& diags) {
  std::string ignored;
  for (int c = 0; c < header.num_channels; ++c) {
    if (std::find(picked.begin(), picked.end(), c) != picked.end()) continue;
    ignored += std::string(ignored.empty() ? "" : ", ") + header.channels[c].name;
  }
  if (!ignored.empty()) diags.warning(SourceLoc{path, 0, 0}, "ignored EXR channels: " + ignored);
}

float sample_at(const EXRImage& image, const EXRHeader& header, int channel, std::size_t index) {
  if (header.requested_pixel_types[channel] == TINYEXR_PIXELTYPE_UINT) {
    return static_cast<float>(reinterpret_cast<const unsigned int*>(image.images[channel])[index]);
  }
  return reinterpret_cast<const float*>(image.images[channel])[index];
}

// Interleaves the picked planes; halves were already widened by tinyexr (exactly: every half is a float).
Image interleave(const EXRImage& exr, const EXRHeader& header, const std::vector<int>& picked) {
  Image image{static_cast<std::uint32_t>(exr.width),
              static_cast<std::uint32_t>(exr.height),
              static_cast<std::uint32_t>(picked.size()),
              {}};
  const std::size_t pixels = static_cast<std::size_t>(exr.width) * static_cast<std::size_t>(exr.height);
  image.pixels.assign(pixels * picked.size(), 0.0f);
  for (std::size_t i = 0; i < picked.size(); ++i) {
    if (picked[i] < 0) continue;
    for (std::size_t p = 0; p < pixels; ++p) image.pixels[p * picked.size() + i] = sample_at(exr, header, picked[i], p);
  }
  return image;
}

}  // namespace

bool write_exr(const std::string& path, const Image& image, Diagnostics& diags, const ExrWriteOptions& options) {
  if (!detail::check_shape(path, image.width, image.height, image.channels, image.pixels.size(), diags)) return false;
  const auto order = sorted_channel_order(image.channels);
  const bool half = options.pixel_type == ExrPixelType::half;
  // Our own float_to_half rounds to nearest even and keeps NaN; the halves go to tinyexr as is.
  std::vector<std::vector<std::uint16_t>> half_planes;
  std::vector<std::vector<float>> float_planes;
  std::vector<unsigned char*> planes;
  if (half) {
    half_planes = split_planes<std::uint16_t>(image, order, float_to_half);
    planes = plane_pointers(half_planes);
  } else {
    float_planes = split_planes<float>(image, order, [](float v) { return v; });
    planes = plane_pointers(float_planes);
  }
  std::vector<EXRChannelInfo> infos(image.channels);
  for (std::size_t i = 0; i < infos.size(); ++i) {
    std::memset(&infos[i], 0, sizeof infos[i]);
    std::strcpy(infos[i].name, kChannelNames[order[i]]);
  }
  std::vector<int> types(image.channels, half ? TINYEXR_PIXELTYPE_HALF : TINYEXR_PIXELTYPE_FLOAT);

  // Not an ExrHeaderOwner: every array here is ours, and FreeEXRHeader would free them.
  EXRHeader header;
  InitEXRHeader(&header);
  header.num_channels = static_cast<int>(image.channels);
  header.channels = infos.data();
  header.pixel_types = types.data();            // what the planes hold
  header.requested_pixel_types = types.data();  // what the file stores
  header.compression_type =
      options.compression == ExrCompression::zip ? TINYEXR_COMPRESSIONTYPE_ZIP : TINYEXR_COMPRESSIONTYPE_NONE;
  EXRImage exr;
  InitEXRImage(&exr);
  exr.images = planes.data();
  exr.width = static_cast<int>(image.width);
  exr.height = static_cast<int>(image.height);
  exr.num_channels = static_cast<int>(image.channels);

  ExrBuffer encoded;
  ExrError error;
  const std::size_t size = SaveEXRImageToMemory(&exr, &header, &encoded.data, &error.text);
  if (size == 0 || encoded.data == nullptr) {
    detail::report(diags, path, "cannot write: EXR encoding failed: " + error.str());
    return false;
  }
  return detail::write_file_atomically(path, {encoded.data, size}, diags);
}

namespace detail {

bool is_exr(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= sizeof kExrMagic && std::equal(std::begin(kExrMagic), std::end(kExrMagic), bytes.begin());
}

std::optional<Image> decode_exr(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags,
                                std::uint64_t max_pixels, bool* alpha_only) {
  EXRVersion version;
  if (ParseEXRVersionFromMemory(&version, bytes.data(), bytes.size()) != TINYEXR_SUCCESS) {
    report(diags, path, "cannot read: corrupt or truncated EXR (bad version field)");
    return std::nullopt;
  }
  if (version.multipart != 0 || version.non_image != 0 || version.tiled != 0) {
    report(diags, path, "cannot read: multi-part, deep and tiled EXR files are not supported",
           "save it as a single-part scanline image");
    return std::nullopt;
  }
  ExrHeaderOwner header;
  ExrError error;
  if (ParseEXRHeaderFromMemory(&header.header, &version, bytes.data(), bytes.size(), &error.text) != TINYEXR_SUCCESS) {
    report(diags, path, "cannot read: corrupt or truncated EXR header: " + error.str());
    return std::nullopt;
  }
  EXRHeader& h = header.header;
  const std::int64_t width = std::int64_t{h.data_window.max_x} - h.data_window.min_x + 1;
  const std::int64_t height = std::int64_t{h.data_window.max_y} - h.data_window.min_y + 1;
  if (width <= 0 || height <= 0 || h.num_channels <= 0) {
    report(diags, path, "cannot read: corrupt EXR header (empty data window or no channels)");
    return std::nullopt;
  }
  if (max_pixels != 0 && static_cast<std::uint64_t>(width) > max_pixels / static_cast<std::uint64_t>(height)) {
    report_too_many_pixels(diags, path, static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height),
                           max_pixels);
    return std::nullopt;
  }
  if (width > kMaxReadSamples / height || width * height > kMaxReadSamples / h.num_channels) {
    report(diags, path,
           "cannot read: EXR data window " + std::to_string(width) + "x" + std::to_string(height) + " with " +
               std::to_string(h.num_channels) + " channels is too large (or the header is corrupt)");
    return std::nullopt;
  }
  // What a file this size can hold: no EXR compression expands data more than deflate's ~1032:1,
  // so a data window needing far more samples than that is a corrupt (or hostile) header, refused
  // before the decoder allocates for it. Small files may still describe up to 2^24 samples.
  constexpr std::int64_t kMaxExpansion = 2048, kSmallSamples = std::int64_t{1} << 24;
  const std::int64_t samples = width * height * h.num_channels;
  const std::int64_t holdable =
      std::max<std::int64_t>(kSmallSamples, static_cast<std::int64_t>(bytes.size()) * kMaxExpansion / 2);
  if (samples > holdable) {
    report(diags, path,
           "cannot read: EXR data window " + std::to_string(width) + "x" + std::to_string(height) + " with " +
               std::to_string(h.num_channels) + " channels needs more pixel data than a file of " +
               std::to_string(bytes.size()) + " bytes can hold (the header is corrupt or the file truncated)");
    return std::nullopt;
  }
  // tinyexr sizes a scanline file's offset table from its `chunkCount` attribute as it stands. A
  // chunk holds at least one line and takes an 8-byte entry in the table, so a count beyond either
  // bound is a corrupt header, refused before the table is allocated.
  if (h.chunk_count > 0 && (h.chunk_count > height || static_cast<std::uint64_t>(h.chunk_count) > bytes.size() / 8)) {
    report(diags, path,
           "cannot read: EXR header claims " + std::to_string(h.chunk_count) + " chunks for " + std::to_string(height) +
               " lines in a file of " + std::to_string(bytes.size()) + " bytes (the header is corrupt)");
    return std::nullopt;
  }
  const std::vector<int> picked = pick_channels(h);
  if (picked.empty()) {
    report(diags, path, "cannot read: no R, G, B, A or Y channel in the EXR (found: " + channel_list(h) + ")",
           "layered files ('diffuse.R') are not supported");
    return std::nullopt;
  }
  for (int c : picked) {
    if (c >= 0 && (h.channels[c].x_sampling != 1 || h.channels[c].y_sampling != 1)) {
      report(diags, path, std::string("cannot read: EXR channel '") + h.channels[c].name + "' is subsampled",
             "only full-resolution channels are supported");
      return std::nullopt;
    }
  }
  for (int c = 0; c < h.num_channels; ++c) {
    // Ask for float so every channel comes back in one type; half widens exactly.
    if (h.pixel_types[c] == TINYEXR_PIXELTYPE_HALF) h.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
  }
  // tinyexr's PIZ decoder copies a chunk's bitmap (up to 8 KiB) and reads the Huffman length
  // after it before it checks them against the chunk's size, so a corrupt chunk at the end of the
  // file makes it read past the file. A PIZ file is decoded from a copy with zeros after it that
  // those reads land in; its own check then refuses the chunk.
  std::vector<std::uint8_t> padded;
  if (h.compression_type == TINYEXR_COMPRESSIONTYPE_PIZ) {
    padded.reserve(bytes.size() + kPizReadPast);
    padded.assign(bytes.begin(), bytes.end());
    padded.resize(bytes.size() + kPizReadPast, 0);
  }
  const std::uint8_t* data = padded.empty() ? bytes.data() : padded.data();
  ExrImageOwner exr;
  // tinyexr sets num_channels only on success, so its own cleanup after a failed decode frees the
  // plane array but not the planes; presetting it lets that cleanup free everything.
  exr.image.num_channels = h.num_channels;
  ExrError load_error;
  if (LoadEXRImageFromMemory(&exr.image, &h, data, bytes.size(), &load_error.text) != TINYEXR_SUCCESS) {
    report(diags, path, "cannot read: corrupt or truncated EXR pixel data: " + load_error.str());
    return std::nullopt;
  }
  exr.loaded = true;
  if (exr.image.images == nullptr || exr.image.width <= 0 || exr.image.height <= 0 ||
      exr.image.num_channels != h.num_channels) {
    report(diags, path, "cannot read: EXR decoded to no pixels");
    return std::nullopt;
  }
  warn_ignored(path, h, picked, diags);
  if (alpha_only)
    *alpha_only = picked.size() == 1 && picked[0] >= 0 && std::strcmp(h.channels[picked[0]].name, "A") == 0;
  return interleave(exr.image, h, picked);
}

}  // namespace detail

}  // namespace fg::io
