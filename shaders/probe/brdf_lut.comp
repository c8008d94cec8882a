#version 450
// probe.brdf_lut: the split sum's second factor. Texel (x, y) holds, for cos(theta_v) = x and
// perceptual roughness y at its centre, the scale A and bias B with which the GGX specular's
// directional albedo is F0 * A + B (Schlick Fresnel, Smith masking with k = alpha / 2),
// integrated by importance sampling the GGX normal distribution.
#extension GL_GOOGLE_include_directive : require
#include "common/cost.glsl"
#include "common/split_sum.glsl"
#include "probe/probe_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) writeonly uniform image2D dst;
layout(push_constant) uniform PushBlock { BrdfLutPush pc; };

FG_LOOP(0, -1)

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const float n_dot_v = (float(p.x) + 0.5) / float(size.x);
  const float roughness = (float(p.y) + 0.5) / float(size.y);
  const float alpha = roughness * roughness;
  const vec3 v = vec3(sqrt(max(1.0 - n_dot_v * n_dot_v, 0.0)), 0.0, n_dot_v);
  float a = 0.0, b = 0.0;
  const uint count = uint(max(pc.counts.x, 1));
  for (uint i = 0u; FG_LOOP_ON(0) && i < count; ++i) {
    FG_TRIP(0);
    const vec3 h = ggx_half_vector(hammersley(i, count), alpha);
    const float v_dot_h = dot(v, h);
    const vec3 l = 2.0 * v_dot_h * h - v;
    if (l.z > 0.0 && v_dot_h > 0.0) {
      const float vis = smith_ggx_ibl(n_dot_v, l.z, alpha) * v_dot_h / max(h.z * n_dot_v, 1e-6);
      const float fc = pow(1.0 - v_dot_h, 5.0);
      a += (1.0 - fc) * vis;
      b += fc * vis;
    }
  }
  imageStore(dst, p, vec4(a / float(count), b / float(count), 0.0, 1.0));
}
