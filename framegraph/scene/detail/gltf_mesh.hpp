#pragma once
// glTF mesh primitives to fg::scene::Mesh. Internal to the glTF loader.

#include <optional>
#include <string>

#include <tiny_gltf.h>

#include "framegraph/scene/scene_data.hpp"

namespace fg::scene::detail {

/// What converting one primitive produced: the mesh, or the first thing wrong with it.
struct PrimitiveResult {
  std::optional<Mesh> mesh;
  std::string error;    ///< set when mesh is empty: one sentence, no location prefix
  std::string warning;  ///< a repair that was made (e.g. recomputed normals); may be empty
};

/// Converts a triangle-list primitive: POSITION (VEC3 float, finite), NORMAL (VEC3 float; flat
/// normals are computed when absent, as glTF requires), TEXCOORD_0 (VEC2 float or normalised
/// u8/u16), indices (u8/u16/u32, each < vertex count) or none. `material` is stored as given.
PrimitiveResult convert_primitive(const tinygltf::Model& model, const tinygltf::Primitive& prim, int material);

}  // namespace fg::scene::detail
