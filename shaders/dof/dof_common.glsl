// What the depth-of-field shaders share: the uniform block (binding 0), view depth from reverse-Z,
// the signed CoC, the per-sample weight, and reads of the scratch images. Units: CoC is a radius
// in full-resolution pixels, negative in front of the focal plane, positive behind; depth in
// view-space metres.
#ifndef FG_DOF_COMMON_GLSL
#define FG_DOF_COMMON_GLSL

#include "common/cost.glsl"
#include "dof/dof_interface.h"

layout(set = 0, binding = 0) uniform UBlock { DofUniforms u; };

const float kPi = 3.14159265;

float view_depth(float d) { return d > 0.0 ? u.depth.x / (d * u.depth.y + u.depth.z) : 1e30; }

// The thin lens's signed CoC of view depth z, clamped to max_coc.
float coc_of(float z) { return clamp(u.lens.x * (1.0 - u.lens.y / z), -u.lens.z, u.lens.z); }

// A sample's share of its own blur disc: 1 / (pi r^2), at most that of a one-pixel disc (the
// document's SampleAlpha).
float sample_alpha(float coc) {
  const float single = 0.70710678;  // length(0.5, 0.5)
  return min(1.0 / (kPi * coc * coc + 1e-12), 1.0 / (kPi * single * single));
}

ivec2 full_size() { return ivec2(u.size.xy); }
ivec2 tile_count() { return u.tiles.yz; }

#endif
