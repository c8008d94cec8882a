#version 450
// composite: the lit colour plus the resolved reflection, weighted by Schlick's Fresnel from the
// material (F0 = 0.04 for dielectrics, the base colour for metals, mixed by metalness) at the
// angle between the view direction and the normal, and faded out with roughness. The reflection
// is premultiplied by its confidence, so where SSR missed it adds nothing and the lighting
// pass's own ambient specular is what remains.
#extension GL_GOOGLE_include_directive : require
#include "composite/composite_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D color_tex;       // lit HDR colour
layout(set = 0, binding = 1) uniform sampler2D reflection_tex;  // premultiplied reflection
layout(set = 0, binding = 2) uniform sampler2D normal_tex;      // view-space normal + roughness
layout(set = 0, binding = 3) uniform sampler2D albedo_tex;      // base colour + metalness
layout(set = 0, binding = 4) writeonly uniform image2D dst;
layout(push_constant) uniform PushBlock { CompositePush pc; };

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = pc.size.xy;
  if (any(greaterThanEqual(p, size))) return;
  const vec3 lit = texelFetch(color_tex, p, 0).rgb;
  const vec4 refl = texelFetch(reflection_tex, p, 0);
  const vec4 nr = texelFetch(normal_tex, p, 0);
  const vec4 am = texelFetch(albedo_tex, p, 0);
  vec3 result = lit;
  if (dot(nr.xyz, nr.xyz) > 0.0 && !any(isnan(refl)) && !any(isinf(refl))) {
    const vec3 n = normalize(nr.xyz);
    const vec2 ndc = (vec2(p) + 0.5) / vec2(size) * 2.0 - 1.0;
    const vec4 h = pc.inv_proj * vec4(ndc, 1.0, 1.0);
    const vec3 v = -normalize(h.xyz / h.w);
    const float cos_theta = clamp(dot(n, v), 0.0, 1.0);
    const vec3 f0 = mix(vec3(0.04), am.rgb, clamp(am.a, 0.0, 1.0));
    const vec3 fresnel = f0 + (1.0 - f0) * pow(1.0 - cos_theta, 5.0);
    const float fade = 1.0 - smoothstep(pc.params.y, max(pc.params.z, pc.params.y + 1e-4), clamp(nr.w, 0.0, 1.0));
    result = lit + pc.params.x * fade * fresnel * max(refl.rgb, vec3(0.0));
  }
  imageStore(dst, p, vec4(min(result, vec3(65504.0)), 1.0));
}
