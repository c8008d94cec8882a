#pragma once
// The files a glTF model reads: the .gltf/.glb itself, and the buffers and images its URIs name.
// Every one must be a regular file (checked on the open descriptor, so a link to /dev/zero or a
// FIFO is refused without blocking) inside the folder the model may read, and is read with a
// limit checked while reading: a buffer only as far as its byteLength, an image up to
// kMaxGltfImageFileBytes. Internal to the glTF loader.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <tiny_gltf.h>

#include "framegraph/core/diagnostics.hpp"

namespace fg::scene::detail {

/// The largest .gltf or .glb read: glTF addresses a GLB with 32-bit sizes.
inline constexpr std::uint64_t kMaxGltfFileBytes = 0xffffffffu;
/// The largest external buffer read (its byteLength).
inline constexpr std::uint64_t kMaxGltfBufferBytes = std::uint64_t{4} << 30;
/// The largest image file a URI may name (a 16384 x 16384 PNG compresses to far less).
inline constexpr std::uint64_t kMaxGltfImageFileBytes = std::uint64_t{512} << 20;

/// What the file callbacks know about the model being loaded, and what they found out.
struct GltfFiles {
  std::filesystem::path root;  ///< canonical; every URI must stay inside it
  std::string base;            ///< what tinygltf prefixes to a relative URI, with its trailing '/'
  bool nothing = false;        ///< no folder at all: every external URI is refused
  /// byteLength of each external buffer, by the path tinygltf will ask for (base + decoded URI).
  std::map<std::string, std::uint64_t> buffer_bytes;
  /// Why a URI could not be read, by the URI as the file wrote it (after URL decoding).
  std::map<std::string, std::string> failures;

  /// Records the byteLength of a buffer whose URI is `uri` (as the file wrote it).
  void expect_buffer(const std::string& uri, std::uint64_t byte_length);
  /// Why the image or buffer at `uri` (as the file wrote it) could not be read; empty when unknown.
  std::string failure_for(const std::string& uri) const;
  /// The URI in `path`, without the base prefix.
  std::string uri_of(const std::string& path) const;
};

/// tinygltf's file callbacks bound to `files`: confined, regular files only, bounded reads.
tinygltf::FsCallbacks file_callbacks(GltfFiles& files);

/// The whole .gltf or .glb at `path`, read with kMaxGltfFileBytes as its limit; nullopt with an
/// error naming `path` otherwise (missing, a directory, a FIFO, a device, too large).
std::optional<std::string> read_model(const std::string& path, Diagnostics& diags);

}  // namespace fg::scene::detail
