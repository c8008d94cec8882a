#pragma once
// Built-in scenes: procedural, deterministic, and small enough to build every frame in a test.
//
// "room"  A 10 m x 10 m room with 3 m walls and an open top: a mirror-like metal floor at y = 0
//         (roughness 0.02, metalness 1: the scene's reflective surface, for SSR), white, red and
//         green walls, three boxes and three UV spheres with roughness from 0.05 to 0.9, one of
//         them checker-textured, and exactly one moving object: "sphere_moving", which translates
//         sinusoidally along world X (1 m amplitude, 1 rad/s). The camera home stands inside the
//         room at (0, 1.7, 4) looking at (0, 0.8, 0). Its mirror plane is the floor, y = 0.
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

/// Changes to a scene once built or loaded (`fg run --scene-option KEY=VALUE`).
struct SceneOptions {
  std::optional<float> floor_roughness;  ///< the roughness of every material named floor*
  std::optional<float> min_roughness;    ///< every material at least this rough
  bool moving_objects = true;            ///< false: every object holds its rest pose
};

/// The keys parse_scene_option accepts.
std::vector<std::string> scene_option_names();

/// Parses one `KEY=VALUE` into `opts` (floor_roughness and min_roughness in [0, 1],
/// moving_objects true or false); false with an error in `diags` otherwise.
bool parse_scene_option(const std::string& text, SceneOptions& opts, Diagnostics& diags);

/// Applies `opts` to `scene`. A floor roughness for a scene with no floor material is an error.
bool apply_scene_options(Scene& scene, const SceneOptions& opts, Diagnostics& diags);

/// The lowest perceptual roughness of any material a drawn object uses (the roughness factor
/// times the smallest value of its roughness texture); nullopt for a scene that draws nothing.
std::optional<double> smoothest_roughness(const Scene& scene);

}  // namespace fg::scene
