#pragma once
// Procedural meshes for the built-in scenes and for tests: exact normals, counter-clockwise front
// faces, and no degenerate triangles (the sphere's poles use single triangles, not collapsed quads).

#include <cstdint>

#include <glm/glm.hpp>

#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// A box centred on the origin with the given half extents: 24 vertices (flat per-face normals),
/// 36 indices, each face's uv spanning [0, 1].
Mesh make_box(glm::vec3 half_extents, int material);

/// A UV sphere centred on the origin: `slices` around Y (>= 3), `stacks` pole to pole (>= 2).
/// u runs once around (seam duplicated), v runs 0 at +Y to 1 at -Y; normals are exact.
Mesh make_uv_sphere(float radius, int slices, int stacks, int material);

/// The parallelogram centre +- u +- v: one quad, 4 vertices, 6 indices, front face (and normal)
/// along cross(u, v), uv spanning [0, uv_repeat].
Mesh make_quad(glm::vec3 centre, glm::vec3 u, glm::vec3 v, glm::vec2 uv_repeat, int material);

/// A `size` x `size` RGBA8 checkerboard of `cells` x `cells` squares in colours a and b.
Texture make_checker_texture(std::uint32_t size, std::uint32_t cells, glm::u8vec4 a, glm::u8vec4 b);

}  // namespace fg::scene
