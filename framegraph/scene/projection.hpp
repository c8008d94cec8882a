#pragma once
// Camera matrices and the CPU reference of what the G-buffer pass writes: pixel positions,
// reverse-Z depth, view-space normals and motion vectors. GPU tests compare against these, and the
// shaders implement exactly the conventions documented here.
//
// Conventions:
// - View space is right-handed, the camera looks down -Z, +Y is up (glm::lookAtRH).
// - Clip space is Vulkan's: NDC x right, NDC y DOWN (the projection flips y), depth 0..1.
// - Depth is reverse-Z: 1 at the near plane, 0 at the far plane (or at infinity when far is
//   +infinity). Clear depth to 0 and test with VK_COMPARE_OP_GREATER(_OR_EQUAL).
// - Pixel coordinates: origin at the top-left corner of the image, x right, y down, pixel (i, j)
//   covers [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5), the same as gl_FragCoord.xy.
// - Jitter: jitter_px is the offset, in pixels and in the pixel coordinates above, by which the
//   jittered projection moves every projected point: pixel(view_proj_jittered, p) ==
//   pixel(view_proj, p) + jitter_px. A positive x moves the image right, a positive y moves it down.
// - Motion: motion_px = pixel in the previous frame - pixel in the current frame, both from the
//   UNJITTERED view-projections, with the object's model matrix at each frame's time. So the
//   history of the pixel at p is found at p + motion_px (in uv: uv + motion_px / size). A static
//   point under a static camera has motion exactly 0 whatever the jitter.

#include <glm/glm.hpp>

#include "framegraph/core/graph.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// Reverse-Z perspective for Vulkan (see the conventions above). `far` may be +infinity. Maps view
/// depth d = -z_view to NDC depth near * (far - d) / (d * (far - near)), or near / d when infinite.
glm::mat4 reverse_z_perspective(float fov_y_radians, float aspect, float near, float far);

/// The radical inverse of `index` (>= 1) in `base` (>= 2): Halton(1, 2) = 1/2, Halton(2, 3) = 2/3.
/// Returns 0 for index < 1 or base < 2.
float halton(int index, int base);

/// Sub-pixel jitter for `frame`: (halton(i, 2) - 0.5, halton(i, 3) - 0.5) with
/// i = (frame mod phases) + 1 (mod taken non-negative; phases < 1 is treated as 1). Pixels, each
/// component in [-0.5, 0.5); sign as documented at the top of this header.
glm::vec2 halton_jitter(int frame, int phases);

/// `proj` with a screen-space translation of `jitter_px` pixels (x right, y down) applied after it,
/// so every projected point moves by exactly jitter_px on an image of `size`.
glm::mat4 jitter_projection(const glm::mat4& proj, glm::vec2 jitter_px, Extent2D size);

/// Everything one frame's draw needs from the camera.
struct FrameCamera {
  glm::mat4 view{1.0f};                ///< world to view
  glm::mat4 proj{1.0f};                ///< view to clip, unjittered
  glm::mat4 view_proj{1.0f};           ///< proj * view
  glm::mat4 proj_jittered{1.0f};       ///< proj with jitter_px applied (== proj without jitter)
  glm::mat4 view_proj_jittered{1.0f};  ///< proj_jittered * view: what the rasteriser uses
  glm::vec2 jitter_px{0.0f};           ///< pixels, sign as documented above; 0 without jitter
  glm::vec3 position{0.0f};            ///< eye, world space
  float near = 0.1f;                   ///< near plane distance, metres (depth 1)
  float far = 100.0f;                  ///< far plane distance, metres (depth 0); may be +infinity
  Extent2D size{};                     ///< the image the matrices were made for
  int frame = 0;
  double seconds = 0.0;  ///< frame_time(frame)
};

/// The camera of `path` at `frame` (time frame / 60 s) for an image of `size`. `near` must be > 0
/// and `far` > `near` (far may be +infinity); other values are clamped so the matrices stay finite.
/// With `jitter`, jitter_px = halton_jitter(frame, jitter_phases). `aspect` > 0 replaces the
/// image's own (an image at the render size frames what the display size does, whose aspect
/// rounding does not change).
FrameCamera frame_camera(const CameraPath& path, int frame, Extent2D size, float fov_y_radians, float near, float far,
                         bool jitter, int jitter_phases, float aspect = 0.0f);

/// Moves `cam`'s centre of projection by `offset` (view-space metres in the lens plane: x right,
/// y up) and shears its frustum so the plane at view depth `focus` images where it did: the
/// pinhole of one lens sample in a depth-of-field reference. view, position, proj and
/// proj_jittered change (the shear is in proj, the jitter stays on top of it); the caller
/// recomputes view_proj and view_proj_jittered.
void apply_lens_offset(FrameCamera& cam, glm::vec2 offset, float focus);

/// Where `world` lands: (pixel x, pixel y, reverse-Z depth), pixel coordinates as documented above.
/// A point on or behind the camera plane (clip w <= 0) gives NaN in all three components.
glm::vec3 project_to_pixel(const glm::mat4& view_proj, glm::vec3 world, Extent2D size);

/// The reflection about the plane (n, d) (dot(n, x) + d = 0, n unit): x - 2 (dot(n, x) + d) n.
glm::mat4 reflection_matrix(glm::vec4 plane);

/// View-space depth (distance along the view direction, -z_view, not along the ray) of a
/// reverse-Z depth value; inverts reverse_z_perspective. Depth 0 gives `far` (infinity if far is).
float linearize_depth(float reverse_z, float near, float far);

/// Screen motion of the object-space point `object_pos`: its pixel in the previous frame (through
/// prev_model and prev_view_proj) minus its pixel in the current frame. Pass unjittered
/// view-projections; pass cur_model as prev_model for camera-only motion. NaN if either projection
/// is behind the camera.
glm::vec2 motion_px(const glm::mat4& prev_view_proj, const glm::mat4& prev_model, const glm::mat4& cur_view_proj,
                    const glm::mat4& cur_model, glm::vec3 object_pos, Extent2D size);

/// motion_px for `object` between two frame cameras (their unjittered view_proj, their times, and
/// cur.size). With object_motion false the object is held at its current-frame pose.
glm::vec2 motion_px(const FrameCamera& prev, const FrameCamera& cur, const Object& object, glm::vec3 object_pos,
                    bool object_motion = true);

/// The view-space unit normal the G-buffer stores for an object-space normal `n` under `model`
/// (inverse-transpose of view * model, so non-uniform scale is handled).
glm::vec3 view_space_normal(const glm::mat4& view, const glm::mat4& model, glm::vec3 n);

}  // namespace fg::scene
