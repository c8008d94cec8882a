#pragma once
// What the scene passes share during a run: the scene, the scripted camera and its optics. The
// runner owns one and hands it to every pass factory (CreateContext::user).

#include <optional>

#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/projection.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// The cameras one frame was drawn with: the G-buffer publishes them when it records, so later
/// passes of the frame (the reflection passes) use exactly its matrices, jitter included.
struct DrawnFrame {
  std::uint64_t frame = ~std::uint64_t{0};  ///< the frame index; none drawn yet: all ones
  FrameCamera cur;                          ///< this frame's camera
  FrameCamera prev;                         ///< last frame's, as the G-buffer's motion vectors use it
};

/// A run's scene, scripted camera path and lens, handed to the passes that draw it.
struct Runtime {
  Scene scene;
  CameraPath path;
  float fov_y_radians = 1.0471976f;  ///< 60 degrees
  float near = 0.1f;                 ///< metres (depth 1)
  float far = 200.0f;                ///< metres (depth 0)
  /// Replaces the Halton jitter with this sub-pixel offset (pixels, same sign convention), for
  /// supersampled references that place their samples themselves.
  std::optional<glm::vec2> jitter_override;
  /// Renders the scene reflected about this plane ((n, d), dot(n, x) + d = 0): the camera's view
  /// becomes view * R with R the reflection, and the G-buffer drops what lies on or behind the
  /// plane. What the camera then sees at a pixel is what a perfect mirror in that plane shows
  /// there: the planar-reflection ground truth for SSR.
  std::optional<glm::vec4> mirror;
  /// One sample of a thin lens for a depth-of-field reference: the centre of projection moved
  /// by `offset` (view-space metres in the lens plane) with the frustum sheared so the plane at
  /// `focus` metres stays put (apply_lens_offset).
  struct LensSample {
    glm::vec2 offset{0.0f};
    float focus = 1.0f;
  };
  std::optional<LensSample> lens;
  /// Replaces scene.gbuffer's `lod_bias` param for the frames recorded while set (log2 texels,
  /// negative sharpens): how a host drives the bias each frame, as an upscaler sets
  /// log2(render width / display width) when its ratio changes.
  std::optional<float> lod_bias_override;
  /// Set by the G-buffer pass as it records each frame (see DrawnFrame).
  DrawnFrame drawn;

  /// The cameras of `frame` when the G-buffer has drawn it, else nullptr.
  const DrawnFrame* drawn_for(std::uint64_t frame) const { return drawn.frame == frame ? &drawn : nullptr; }

  /// The camera at `frame` for an image of `size` (of aspect `aspect` when > 0: frame_camera).
  FrameCamera camera(std::uint64_t frame, Extent2D size, bool jitter, int phases, float aspect = 0.0f) const {
    auto cam = frame_camera(path, static_cast<int>(frame), size, fov_y_radians, near, far, jitter, phases, aspect);
    if (jitter_override) {
      cam.jitter_px = *jitter_override;
      cam.proj_jittered = jitter_projection(cam.proj, cam.jitter_px, size);
    }
    if (mirror) cam.view = cam.view * reflection_matrix(*mirror);
    if (lens) apply_lens_offset(cam, lens->offset, lens->focus);
    cam.view_proj = cam.proj * cam.view;
    cam.view_proj_jittered = cam.proj_jittered * cam.view;
    return cam;
  }
};

}  // namespace fg::scene
