#pragma once
// Mip chains for the scene's textures, made once on the CPU when a scene is loaded: what the
// G-buffer and the probe capture sample minified surfaces from, so a far texture shows its average
// instead of aliasing, and what a negative LOD bias (a temporal upscaler's) sharpens towards.
//
// Level n is max(1, floor(size_0 / 2^n)) on each axis, as Vulkan sizes an image's levels, down to
// 1x1. Each texel of level n + 1 is the box average of its footprint on level n, separably: for a
// level of w texels made from one of W, texel i covers [i W / w, (i + 1) W / w) of the level above,
// so an odd size weighs the texel its footprint splits by the part it covers (5 -> 2: weights 1, 1,
// 1/2 and 1/2, 1, 1, over 5/2). The chain is filtered without rounding and rounded to 8 bits per
// level, so rounding never accumulates down the chain.

#include <cstdint>
#include <span>
#include <vector>

#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// How a texture's bytes encode what they hold, which decides how its levels are filtered.
enum class TextureEncoding {
  srgb,    ///< colour: RGB filtered in linear light and re-encoded with the sRGB curve; alpha linear
  linear,  ///< data (metal-roughness): every channel filtered as stored
};

/// Levels of the full chain of a width x height image: floor(log2(max(width, height))) + 1; 0 for
/// an empty image.
std::uint32_t mip_level_count(std::uint32_t width, std::uint32_t height);

/// Levels 1 to 1x1 of the chain of an RGBA8 image (`rgba8` holds width * height * 4 bytes; level 0
/// is the image itself, not repeated). Empty for a 1x1 image, or when the bytes do not match the size.
std::vector<MipLevel> make_mip_chain(std::uint32_t width, std::uint32_t height, std::span<const std::uint8_t> rgba8,
                                     TextureEncoding encoding);

/// The chain `texture` holds for `encoding` (srgb_mips or linear_mips) when it is whole: every level
/// there, at the size the rule gives, with its bytes. Otherwise nullptr (make it with make_mip_chain).
const std::vector<MipLevel>* stored_mip_chain(const Texture& texture, TextureEncoding encoding);

/// Makes every chain the scene's materials sample and the textures do not hold yet: the sRGB chain
/// of each base colour texture, the linear chain of each metal-roughness texture.
void generate_mips(Scene& scene);

}  // namespace fg::scene
