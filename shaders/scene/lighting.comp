#version 450
// A directional light and ambient over the G-buffer, into linear HDR, by the shading model of
// common/lit_shading.glsl. Directions in view space; the view vector is rebuilt from reverse-Z
// depth.
#extension GL_GOOGLE_include_directive : require
#include "common/lit_shading.glsl"
#include "scene/scene_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth_tex;   // reverse-Z, 0 = far (sky)
layout(set = 0, binding = 1) uniform sampler2D normal_tex;  // view-space normal, roughness
layout(set = 0, binding = 2) uniform sampler2D albedo_tex;  // base colour, metalness
layout(set = 0, binding = 3, rgba16f) writeonly uniform image2D dst;

layout(push_constant) uniform PushBlock { LightingPush pc; };

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = ivec2(pc.size.xy);
  if (any(greaterThanEqual(p, size))) return;
  const float depth = texelFetch(depth_tex, p, 0).r;
  if (depth <= 0.0) {  // nothing drawn: a dim sky
    imageStore(dst, p, vec4(sky_radiance(pc.ambient.rgb), 1.0));
    return;
  }
  const vec4 nr = texelFetch(normal_tex, p, 0);
  const vec4 am = texelFetch(albedo_tex, p, 0);
  const vec2 ndc = (vec2(p) + 0.5) / vec2(size) * 2.0 - 1.0;
  const vec4 h = pc.inv_proj * vec4(ndc, depth, 1.0);
  const vec3 pos = h.xyz / h.w;
  const vec3 color = lit_shading(normalize(nr.xyz), normalize(-pos), normalize(pc.light_dir.xyz), nr.w, am.rgb, am.w,
                                 pc.light_color.rgb, pc.ambient.rgb);
  imageStore(dst, p, vec4(color, 1.0));
}
