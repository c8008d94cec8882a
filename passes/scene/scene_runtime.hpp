#pragma once
// What the scene passes share during a run: the scene, the scripted camera and its optics. The
// runner owns one and hands it to every pass factory (CreateContext::user).

#include <optional>

#include "passes/scene/camera_path.hpp"
#include "passes/scene/projection.hpp"
#include "passes/scene/scene_data.hpp"

namespace fg::passes {

struct SceneRuntime {
  scene::Scene scene;
  scene::CameraPath path;
  float fov_y_radians = 1.0471976f;  ///< 60 degrees
  float near = 0.1f;                 ///< metres (depth 1)
  float far = 200.0f;                ///< metres (depth 0)
  /// Replaces the Halton jitter with this sub-pixel offset (pixels, same sign convention), for
  /// supersampled references that place their samples themselves.
  std::optional<glm::vec2> jitter_override;

  /// The camera at `frame` for an image of `size`.
  scene::FrameCamera camera(std::uint64_t frame, Extent2D size, bool jitter, int phases) const {
    auto cam = scene::frame_camera(path, static_cast<int>(frame), size, fov_y_radians, near, far, jitter, phases);
    if (jitter_override) {
      cam.jitter_px = *jitter_override;
      cam.proj_jittered = scene::jitter_projection(cam.proj, cam.jitter_px, size);
      cam.view_proj_jittered = cam.proj_jittered * cam.view;
    }
    return cam;
  }
};

}  // namespace fg::passes
