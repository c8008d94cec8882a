#pragma once
// glTF 2.0 (.gltf with external or data-URI buffers, and .glb) to a Scene, through tinygltf.
//
// What is read: the default scene (or scene 0) and its node hierarchy (matrix or TRS), triangle
// primitives with POSITION, NORMAL (flat normals are computed when absent, as glTF requires),
// TEXCOORD_0 and u8/u16/u32 indices (or none), and each material's base colour and
// metallic/roughness factors and textures (decoded to RGBA8; samplers and texCoord sets other
// than 0 are ignored). Each glTF primitive becomes one Mesh, and each (node, primitive) pair one
// Object with no motion. Cameras, lights, skins, morph targets and animations are ignored.
//
// Every broken input is an error in Diagnostics naming the file and what is wrong (missing or
// unreadable file, parse errors, missing buffer files, out-of-range accessors, bufferViews and
// indices, non-finite positions, wrong accessor types, non-triangle primitives, an empty scene,
// unsupported required extensions); nothing throws out of load_gltf and nothing is read out of
// bounds.

#include <optional>
#include <string>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// Loads `path` (.gltf or .glb; the container is detected from the file's first bytes). On any
/// error returns nullopt with the errors in `diags`; repairs that were made are warnings.
std::optional<Scene> load_gltf(const std::string& path, Diagnostics& diags);

}  // namespace fg::scene
