// Conversions between a view's depth and motion conventions and the internal ones
// (framegraph/core/view.hpp).
#include "framegraph/core/view.hpp"

namespace fg {

DepthMap depth_to_internal(DepthConvention from) {
  // Each convention's NDC depth of a point at view depth z is an affine function of the internal
  // value r = near (far - z) / (z (far - near)) (or near / z with far infinite): forward [0, 1]
  // is 1 - r, reverse [-1, 1] is 2 r - 1, forward [-1, 1] is 1 - 2 r. Inverting gives the map.
  const bool reverse = from.direction == DepthDirection::reverse;
  if (from.range == DepthRange::zero_to_one) return reverse ? DepthMap{1.0f, 0.0f} : DepthMap{-1.0f, 1.0f};
  return reverse ? DepthMap{0.5f, 0.5f} : DepthMap{-0.5f, 0.5f};
}

DepthMap depth_from_internal(DepthConvention to) {
  const DepthMap m = depth_to_internal(to);  // r = s d + o, so d = r / s - o / s (s is never 0)
  return {1.0f / m.scale, -m.offset / m.scale};
}

Mat4 internal_projection(const Mat4& proj, DepthConvention from) {
  const DepthMap m = depth_to_internal(from);
  if (m.scale == 1.0f && m.offset == 0.0f) return proj;
  // NDC depth z / w maps to s z / w + o, which is (s z + o w) / w: clip z becomes s z + o w.
  Mat4 out = proj;
  for (int c = 0; c < 4; ++c) out[c * 4 + 2] = m.scale * proj[c * 4 + 2] + m.offset * proj[c * 4 + 3];
  return out;
}

std::array<float, 2> motion_to_internal(const MotionConvention& from, Extent2D size) {
  const float sign = from.direction == MotionDirection::current_to_previous ? 1.0f : -1.0f;
  std::array<float, 2> s{sign * from.scale[0], sign * from.scale[1]};
  if (from.units == MotionUnits::uv) {
    s[0] *= static_cast<float>(size.width);
    s[1] *= static_cast<float>(size.height);
  }
  return s;
}

float internal_depth_to_distance(float reverse_z, float near, float far) {
  if (std::isinf(far)) return reverse_z > 0.0f ? near / reverse_z : far;
  const float denom = reverse_z * (far - near) + near;
  return denom > 0.0f ? near * far / denom : far;
}

namespace {
bool finite(const Mat4& m) {
  for (float x : m)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

std::string view_problem(const View& v) {
  if (!(v.near > 0.0f) || !std::isfinite(v.near))
    return "near is " + std::to_string(v.near) + "; it must be a finite distance > 0 (metres)";
  if (!(v.far > v.near))
    return "far (" + std::to_string(v.far) + ") must be beyond near (" + std::to_string(v.near) + ")";
  if (v.size.width == 0 || v.size.height == 0) return "size is 0: give the image the jitter and motion are measured on";
  if (v.motion.scale[0] == 0.0f || v.motion.scale[1] == 0.0f) return "a motion scale is 0";
  if (!finite(v.view) || !finite(v.proj) || !finite(v.prev_view) || !finite(v.prev_proj))
    return "a matrix has a non-finite entry";
  for (float j : {v.jitter_px[0], v.jitter_px[1], v.prev_jitter_px[0], v.prev_jitter_px[1]})
    if (!std::isfinite(j)) return "a jitter is not finite";
  return {};
}

}  // namespace fg
