#version 450
// probe.prefilter: one mip of the prefiltered cube. Texel direction N is the mirror direction
// of a surface seen along it (the split sum's N = V = R); the mip's perceptual roughness sets
// the GGX lobe that importance-samples the captured cube about N, each sample weighted by N.L.
// Mip 0 (roughness 0) copies the capture. Alpha (the distance from the probe) is filtered alike.
#extension GL_GOOGLE_include_directive : require
#include "common/cost.glsl"
#include "common/ggx.glsl"
#include "common/split_sum.glsl"
#include "probe/cube.glsl"
#include "probe/probe_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform samplerCube src;  // the capture, linear HDR
layout(set = 0, binding = 1, rgba16f) writeonly uniform image2DArray dst;
layout(push_constant) uniform PushBlock { PrefilterPush pc; };

FG_LOOP(0, -1)

void main() {
  const ivec3 p = ivec3(gl_GlobalInvocationID.xyz);
  const int size = pc.counts.x;
  if (p.x >= size || p.y >= size || p.z >= 6) return;
  const vec3 n = cube_direction(p.z, (vec2(p.xy) + 0.5) / float(size));
  const float roughness = pc.params.x;
  if (roughness <= 0.0) {
    imageStore(dst, p, textureLod(src, n, 0.0));
    return;
  }
  const float alpha = roughness * roughness;
  vec3 t, b;
  orthonormal_basis(n, t, b);
  vec4 sum = vec4(0.0);
  float weight = 0.0;
  const uint count = uint(max(pc.counts.y, 1));
  for (uint i = 0u; FG_LOOP_ON(0) && i < count; ++i) {
    FG_TRIP(0);
    const vec3 hl = ggx_half_vector(hammersley(i, count), alpha);
    const vec3 h = hl.x * t + hl.y * b + hl.z * n;
    const vec3 l = 2.0 * dot(n, h) * h - n;
    const float n_dot_l = dot(n, l);
    if (n_dot_l > 0.0) {
      sum += textureLod(src, l, 0.0) * n_dot_l;
      weight += n_dot_l;
    }
  }
  imageStore(dst, p, sum / max(weight, 1e-6));
}
