#version 450
// A directional light and ambient over the G-buffer, into linear HDR. Lambert diffuse for the
// dielectric part, a normalised Blinn-Phong lobe whose width follows roughness for the specular.
// Directions in view space; the view vector is rebuilt from reverse-Z depth.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
#include "scene/scene_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth_tex;   // reverse-Z, 0 = far (sky)
layout(set = 0, binding = 1) uniform sampler2D normal_tex;  // view-space normal, roughness
layout(set = 0, binding = 2) uniform sampler2D albedo_tex;  // base colour, metalness
layout(set = 0, binding = 3, rgba16f) writeonly uniform image2D dst;

layout(push_constant) uniform PushBlock { LightingPush pc; };

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const float depth = texelFetch(depth_tex, p, 0).r;
  if (depth <= 0.0) {  // nothing drawn: a dim sky
    imageStore(dst, p, vec4(pc.ambient.rgb * vec3(0.6, 0.75, 1.0), 1.0));
    return;
  }
  const vec4 nr = texelFetch(normal_tex, p, 0);
  const vec4 am = texelFetch(albedo_tex, p, 0);
  const vec3 n = normalize(nr.xyz);
  const float roughness = clamp(nr.w, 0.02, 1.0);
  const float metal = clamp(am.w, 0.0, 1.0);
  const vec2 ndc = (vec2(p) + 0.5) / vec2(size) * 2.0 - 1.0;
  const vec4 h = pc.inv_proj * vec4(ndc, depth, 1.0);
  const vec3 pos = h.xyz / h.w;
  const vec3 v = normalize(-pos);
  const vec3 l = normalize(pc.light_dir.xyz);
  const float ndl = max(dot(n, l), 0.0);
  const vec3 half_vec = normalize(l + v);
  const float shininess = 2.0 / max(roughness * roughness * roughness * roughness, 1e-4) - 2.0;
  const float spec = (shininess + 8.0) / 25.1327 * pow(max(dot(n, half_vec), 0.0), shininess);
  const vec3 f0 = mix(vec3(0.04), am.rgb, metal);
  const vec3 diffuse = am.rgb * (1.0 - metal);
  const vec3 color = (diffuse * (1.0 / 3.14159265) + f0 * spec) * pc.light_color.rgb * ndl +
                     pc.ambient.rgb * (diffuse + f0 * 0.5);
  imageStore(dst, p, vec4(finite_or_zero(color), 1.0));
}
