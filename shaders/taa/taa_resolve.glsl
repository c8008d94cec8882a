// The TAA resolve for one pixel, shared by the shader and mirrored by the CPU reference in
// tests/vulkan/taa_reference.hpp. Colours are linear HDR; rectification runs in YCoCg on
// "perceptual" values c / (1 + luma(c)), which keeps bright samples from dominating (fireflies).
// All history filtering uses texelFetch and explicit weights, so the CPU can match it exactly.
#ifndef FG_TAA_RESOLVE_GLSL
#define FG_TAA_RESOLVE_GLSL

#include "common/color.glsl"

const float kHalfMax = 65504.0;

vec3 rgb_to_ycocg(vec3 c) {
  return vec3(0.25 * c.r + 0.5 * c.g + 0.25 * c.b, 0.5 * c.r - 0.5 * c.b, -0.25 * c.r + 0.5 * c.g - 0.25 * c.b);
}
vec3 ycocg_to_rgb(vec3 c) { return vec3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z); }

vec3 to_perceptual(vec3 c, bool on) { return on ? c / (1.0 + luminance(c)) : c; }
vec3 from_perceptual(vec3 c, bool on) { return on ? c / max(1.0 - luminance(c), 1e-4) : c; }

bool all_finite(vec3 c) { return !(any(isnan(c)) || any(isinf(c))); }

// Clips `h` towards `centre` until it lies inside the box [lo, hi] (Playdead's clip).
vec3 clip_to_box(vec3 h, vec3 centre, vec3 lo, vec3 hi) {
  const vec3 extent = max((hi - lo) * 0.5, vec3(1e-6));
  const vec3 d = h - centre;
  const vec3 unit = abs(d / extent);
  const float m = max(unit.x, max(unit.y, unit.z));
  return m > 1.0 ? centre + d / m : h;
}

#endif
