#pragma once
// Built-in scenes: procedural, deterministic, and small enough to build every frame in a test.
//
// "room"  A 10 m x 10 m room with 3 m walls and an open top: a mirror-like metal floor at y = 0
//         (roughness 0.02, metalness 1: the scene's reflective surface, for SSR), white, red and
//         green walls, three boxes and three UV spheres with roughness from 0.05 to 0.9, one of
//         them checker-textured, and exactly one moving object: "sphere_moving", which translates
//         sinusoidally along world X (1 m amplitude, 1 rad/s). The camera home stands inside the
//         room at (0, 1.7, 4) looking at (0, 0.8, 0).
// "plane" One 200 m x 200 m horizontal quad at y = 0, normal +Y, roughness 0.5, for analytic depth
//         and normal tests; the camera home is (0, 2, 5) looking at the origin.

#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// The names make_builtin_scene() accepts, in a stable order.
std::vector<std::string> builtin_scene_names();

/// Builds the built-in scene `name`; an unknown name is an error in `diags` listing the valid ones.
std::optional<Scene> make_builtin_scene(const std::string& name, Diagnostics& diags);

}  // namespace fg::scene
