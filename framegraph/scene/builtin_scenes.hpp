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
  /// true: add_mirror_floor, before the options above (floor_roughness then applies to it).
  bool mirror_floor = false;
  /// scale_scene by this, first of all: a model drawn in millimetres is 0.001 from metres.
  std::optional<float> scale;
};

/// The keys parse_scene_option accepts.
std::vector<std::string> scene_option_names();

/// Parses one `KEY=VALUE` into `opts` (floor_roughness and min_roughness in [0, 1],
/// moving_objects and mirror_floor true or false, scale a positive number); false with an error
/// in `diags` otherwise.
bool parse_scene_option(const std::string& text, SceneOptions& opts, Diagnostics& diags);

/// Scales `scene` about the origin by `factor` (> 0): every object, its motion's offsets, the
/// bounds, the camera home and views, the probes and the mirror plane, so it looks the same from
/// the scaled viewpoints. For a model whose units are not metres (glTF's): the camera's near and
/// far planes (0.1 and 200 m) and the passes' lengths (SSR's thickness) are in metres.
void scale_scene(Scene& scene, float factor);

/// Puts `scene` (a glTF model, say) on a mirror floor: a square quad "floor" of material
/// "floor_mirror" (the room's: roughness 0.02, metal) in the plane of the bottom of its bounds,
/// centred under them, kMirrorFloorScale times their larger horizontal half-size wide each way
/// (at least their height); the quad's plane becomes the mirror plane, the bounds grow to hold
/// it, and the camera home stays the one that frames the model. The scene's probes become one:
/// boxed by the new bounds (the floor and the model's height), placed outside the model's own
/// bounds (a capture from inside a model sees its inside): where the line from their centre to
/// the camera home's eye leaves them, a tenth of their half-diagonal further. An error in
/// `diags` for a scene that has a mirror plane already or whose bounds are empty.
bool add_mirror_floor(Scene& scene, Diagnostics& diags);

/// How far the mirror floor reaches: this many of the model's horizontal half-sizes from its centre.
inline constexpr float kMirrorFloorScale = 6.0f;

/// Applies `opts` to `scene`. A floor roughness for a scene with no floor material is an error.
bool apply_scene_options(Scene& scene, const SceneOptions& opts, Diagnostics& diags);

/// The lowest perceptual roughness of any material a drawn object uses (the roughness factor
/// times the smallest value of its roughness texture); nullopt for a scene that draws nothing.
std::optional<double> smoothest_roughness(const Scene& scene);

}  // namespace fg::scene
