#pragma once
// Encoded image bytes (PNG, JPEG, ...) to an RGBA8 Texture through stb_image. Internal to the
// glTF loader, which decodes images itself so it can bounds-check where their bytes come from.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "framegraph/scene/scene_data.hpp"

namespace fg::scene::detail {

/// Largest width or height accepted, so a crafted header cannot demand gigabytes.
inline constexpr int kMaxImageDimension = 16384;

/// The width and height in the image's header, checked against kMaxImageDimension; nullopt with
/// `error` set when the header cannot be read or is too large.
std::optional<std::pair<std::uint32_t, std::uint32_t>> image_extent(const std::uint8_t* bytes, std::size_t size,
                                                                    std::string& error);

/// Decodes `size` bytes at `bytes` to RGBA8 (any channel count or bit depth is converted), or sets
/// `error` and returns nullopt.
std::optional<Texture> decode_image_rgba8(const std::uint8_t* bytes, std::size_t size, std::string& error);

}  // namespace fg::scene::detail
