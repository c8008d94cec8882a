#pragma once
// fg::View and the glm cameras the passes compute with: our G-buffer's cameras as a View (the
// one path every pass reads its camera from), and a View's cameras in the internal conventions
// (reverse-Z projections, the jittered matrices made from the unjittered ones and the jitter).

#include <glm/glm.hpp>

#include "framegraph/core/view.hpp"
#include "framegraph/scene/projection.hpp"

namespace fg::scene {

/// A Mat4 as glm holds it (both column-major), and back.
glm::mat4 to_glm(const Mat4& m);
Mat4 from_glm(const glm::mat4& m);

/// The view our G-buffer draws `cur` with, `prev` being last frame's camera: internal
/// conventions, cur.size, cur's planes.
View make_view(const FrameCamera& cur, const FrameCamera& prev);

/// One frame's camera of a View in the internal conventions.
struct ViewCamera {
  glm::mat4 view{1.0f};                ///< world to view
  glm::mat4 proj{1.0f};                ///< unjittered, reverse-Z [0, 1]
  glm::mat4 proj_jittered{1.0f};       ///< proj with jitter_px applied on View::size
  glm::mat4 view_proj{1.0f};           ///< proj * view
  glm::mat4 view_proj_jittered{1.0f};  ///< proj_jittered * view: what the G-buffer was drawn with
  glm::vec2 jitter_px{0.0f};
  glm::vec3 eye{0.0f};
};

/// This frame's (prev false) or last frame's camera of `v`. For a view make_view made, the
/// matrices are bit for bit those of the FrameCameras it was made from.
ViewCamera view_camera(const View& v, bool prev = false);

}  // namespace fg::scene
