#pragma once
// glTF 2.0 (.gltf with external or data-URI buffers, and .glb) to a Scene, through tinygltf.
//
// What is read: the default scene (or scene 0) and its node hierarchy (matrix or TRS), triangle
// primitives with POSITION, NORMAL (flat normals are computed when absent, as glTF requires),
// TEXCOORD_0 and u8/u16/u32 indices (or none), and each material's base colour and
// metallic/roughness factors and textures (decoded to RGBA8; samplers and texCoord sets other
// than 0 are ignored). Each glTF primitive becomes one Mesh, and each (node, primitive) pair one
// Object with no motion. The scene gets its bounds, a camera home framing them and one reflection
// probe (default_probe: at the centre of the bounds, boxed by them). Cameras, lights, skins, morph
// targets and animations are ignored.
//
// Every broken input is an error in Diagnostics naming the file and what is wrong (missing or
// unreadable file, parse errors, missing buffer files, out-of-range accessors, bufferViews and
// indices, non-finite positions, wrong accessor types, non-triangle primitives, an empty scene,
// unsupported required extensions, JSON nested deeper than kMaxGltfJsonDepth, URIs that leave the
// model's folder); nothing throws out of load_gltf, nothing is read out of bounds, and no message
// quotes the bytes of a buffer or image file. Before tinygltf reads it, the JSON is checked against
// the glTF 2.0 schema (a property of the wrong type, a negative or dangling index, a float count:
// each an error naming the field and its JSON pointer), and a glTF 1.0 file is refused as such.
//
// Every file read (the model, its buffers and images) must be a regular file, checked on the open
// descriptor (a FIFO or a link to /dev/zero is refused without blocking), and is read with a bound:
// a buffer only as far as its byteLength (a shorter file is an error), an image file up to 512 MiB,
// the model up to 4 GiB. Decoded textures share a budget (GltfOptions::max_texture_bytes, 2 GiB by
// default) checked from each image's header before it is decoded.

#include <optional>
#include <span>
#include <string>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// The deepest JSON nesting a glTF file may have (arrays and objects, `extras` included); deeper
/// files are refused before they are parsed, since the parser recurses.
inline constexpr int kMaxGltfJsonDepth = 128;

/// The most RGBA8 texture data one scene may decode (2 GiB: two 16384 x 16384 images, or 128 at
/// 2048 x 2048), checked from each image's header before it is decoded, so a scene that would
/// exhaust memory (CPU or GPU) is refused naming the image that goes over.
inline constexpr std::uint64_t kMaxGltfTextureBytes = std::uint64_t{2} << 30;

struct GltfOptions {
  /// The folder every buffer and image URI must stay inside (after `..` and symbolic links are
  /// resolved). Empty: the model's own folder.
  std::string root;
  /// The texture budget: the sum of width x height x 4 over the scene's decoded images.
  std::uint64_t max_texture_bytes = kMaxGltfTextureBytes;
};

/// Loads `path` (.gltf or .glb; the container is detected from the file's first bytes). On any
/// error returns nullopt with the errors in `diags`, each naming the file; repairs that were made
/// are warnings. A URI that leaves `options.root` is an error naming the URI, and the file it
/// points at is not read.
std::optional<Scene> load_gltf(const std::string& path, Diagnostics& diags, const GltfOptions& options = {});

/// As load_gltf, from bytes already in memory (a .gltf's text or a whole .glb); `name` is what
/// messages call it. External URIs resolve against `options.root`; with no root, only data URIs
/// and the GLB's own buffer can be read.
std::optional<Scene> load_gltf_memory(std::span<const unsigned char> bytes, const std::string& name, Diagnostics& diags,
                                      const GltfOptions& options = {});

}  // namespace fg::scene
