#pragma once
// The camera of one frame as the passes see it: this frame's and last frame's view and
// projection, the sub-pixel jitter, the depth planes, and the conventions the G-buffer's depth
// and motion vectors were written in. An engine that draws its own G-buffer hands one to the
// graph each frame (vk::GpuGraph::set_view); our own G-buffer pass fills the same struct. Pure
// C++ (no glm, no Vulkan), so the plugin ABI's FgView and a core-only build share it.
//
// The internal conventions, which every pass works in (framegraph/scene/projection.hpp):
// - clip space is Vulkan's (NDC y down); depth is reverse-Z in [0, 1]: 1 at near, 0 at far;
// - motion is in pixels, pointing from this frame's pixel to last frame's (current to previous):
//   the history of the pixel at p is at p + motion;
// - jitter is in pixels, x right and y down: the jittered projection moves every projected point
//   by jitter_px.
// A view in other conventions is converted to these: depth by an affine map (exact for any
// perspective projection, infinite far included), projections by the same map on clip z, motion
// by a scale per axis (units, direction, and the view's own scale and sign).

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "framegraph/core/graph.hpp"

namespace fg {

/// A 4x4 matrix, column-major (element [c * 4 + r] is column c, row r: glm's layout).
using Mat4 = std::array<float, 16>;

/// The identity matrix.
constexpr Mat4 kIdentity4{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

/// Which way depth runs.
enum class DepthDirection {
  reverse,  ///< 1 (or the range's top) at the near plane, the bottom at the far plane: ours
  forward,  ///< the bottom at the near plane, the top at the far plane
};

/// The range NDC depth covers.
enum class DepthRange {
  zero_to_one,       ///< [0, 1]: Vulkan and D3D clip space, ours
  minus_one_to_one,  ///< [-1, 1]: OpenGL clip space
};

/// How a G-buffer's depth values relate to distance.
struct DepthConvention {
  DepthDirection direction = DepthDirection::reverse;
  DepthRange range = DepthRange::zero_to_one;
  bool operator==(const DepthConvention&) const = default;
};

/// The units a motion vector is in.
enum class MotionUnits {
  pixels,  ///< pixels of the image the view is for (View::size): ours
  uv,      ///< fractions of the image's width and height
};

/// Where a motion vector stored at a pixel of this frame points.
enum class MotionDirection {
  current_to_previous,  ///< to where the surface was last frame: ours
  previous_to_current,  ///< from where it was last frame to here (the negation of ours)
};

/// How a G-buffer's motion vectors are stored. The vector in `units` and `direction` is
/// `scale` times the stored value, per axis: a y scale of -1 is a y-up vector, a scale of 0.5 a
/// vector stored at twice its length.
struct MotionConvention {
  MotionUnits units = MotionUnits::pixels;
  MotionDirection direction = MotionDirection::current_to_previous;
  std::array<float, 2> scale{1.0f, 1.0f};
  bool operator==(const MotionConvention&) const = default;
};

/// One frame's camera and the conventions its G-buffer is in.
struct View {
  Mat4 view = kIdentity4;                           ///< world to view, this frame (right-handed, looking down -Z)
  Mat4 proj = kIdentity4;                           ///< view to clip, this frame, unjittered, in `depth`'s convention
  Mat4 prev_view = kIdentity4;                      ///< last frame's
  Mat4 prev_proj = kIdentity4;                      ///< last frame's, unjittered
  std::array<float, 2> jitter_px{0.0f, 0.0f};       ///< this frame's, pixels (x right, y down)
  std::array<float, 2> prev_jitter_px{0.0f, 0.0f};  ///< last frame's
  std::array<float, 3> eye{0.0f, 0.0f, 0.0f};       ///< the eye this frame, world space (metres)
  std::array<float, 3> prev_eye{0.0f, 0.0f, 0.0f};  ///< last frame's
  float near = 0.1f;                                ///< metres, > 0
  float far = std::numeric_limits<float>::infinity();  ///< metres, > near; +infinity allowed
  Extent2D size{};                                     ///< the image the jitter and pixel motion are measured on
  DepthConvention depth;
  MotionConvention motion;
};

/// d_out = scale * d_in + offset: how depth values map from one convention to another.
struct DepthMap {
  float scale = 1.0f;
  float offset = 0.0f;
  float operator()(float d) const { return scale * d + offset; }
};

/// The map from `from`'s depth values to the internal convention's (reverse-Z, [0, 1]).
DepthMap depth_to_internal(DepthConvention from);
/// The map from the internal convention's depth values to `to`'s.
DepthMap depth_from_internal(DepthConvention to);

/// `proj` (in `from`'s depth convention) turned into the internal one: the same x, y and w, and
/// clip z mapped as depth_to_internal maps NDC depth (z' = scale z + offset w).
Mat4 internal_projection(const Mat4& proj, DepthConvention from);

/// What a stored motion vector is multiplied by, per axis, to give internal motion (pixels,
/// current to previous) on an image of `size`.
std::array<float, 2> motion_to_internal(const MotionConvention& from, Extent2D size);

/// View-space depth (metres along the view direction) of an internal depth value of a
/// perspective projection with planes `near` and `far` (far may be +infinity); depth 0 gives far.
float internal_depth_to_distance(float reverse_z, float near, float far);

/// Whether `v` is in the internal conventions already (no conversion needed).
inline bool internal_conventions(const View& v) {
  return v.depth == DepthConvention{} && v.motion == MotionConvention{};
}

/// What is wrong with `v` (planes out of order or not finite, a zero size or scale, a matrix
/// with a non-finite entry), or empty when nothing is.
std::string view_problem(const View& v);

}  // namespace fg
