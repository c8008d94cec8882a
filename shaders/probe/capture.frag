#version 450
// probe.capture's fragment stage: the scene's lit colour seen from the probe, by the shading of
// scene.lighting (common/lit_shading.glsl) with the view direction towards the probe. The base
// colour and metalness go through 8 bits and the roughness through 16-bit float as the
// G-buffer stores them, so a surface shades here as it does on screen. Alpha holds the distance
// from the probe, which composite's lookups march against.
#extension GL_GOOGLE_include_directive : require
#include "common/lit_shading.glsl"
#include "probe/probe_interface.h"

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec2 v_uv;
layout(location = 2) in vec3 v_world;

layout(set = 0, binding = 0) uniform LightBlock { CaptureLight light; };
layout(std430, set = 0, binding = 1) readonly buffer Objects { CaptureObject objects[]; };
layout(push_constant) uniform Push { CapturePush pc; };
layout(set = 1, binding = 0) uniform sampler2D base_color_tex;   // sRGB view: sampled as linear
layout(set = 1, binding = 1) uniform sampler2D metal_rough_tex;  // G roughness, B metalness

layout(location = 0) out vec4 out_color;

void main() {
  const vec3 v = normalize(pc.eye.xyz - v_world);
  // Both faces are shaded, as in the G-buffer: the normal faces the probe.
  vec3 ng = cross(dFdx(v_world), dFdy(v_world));
  ng = dot(ng, ng) > 0.0 ? normalize(ng) : v;
  if (dot(ng, v) < 0.0) ng = -ng;
  vec3 n = normalize(v_normal);
  if (dot(n, ng) < 0.0) n = -n;
  const vec4 mr = texture(metal_rough_tex, v_uv);
  const vec4 base = objects[pc.index.x].base_color * texture(base_color_tex, v_uv);
  const vec3 base8 = round(clamp(base.rgb, 0.0, 1.0) * 255.0) / 255.0;
  const float metal8 = round(clamp(objects[pc.index.x].material.y * mr.b, 0.0, 1.0) * 255.0) / 255.0;
  const float roughness = unpackHalf2x16(packHalf2x16(vec2(clamp(objects[pc.index.x].material.x * mr.g, 0.0, 1.0), 0.0))).x;
  const vec3 color = lit_shading(n, v, normalize(light.light_dir.xyz), roughness, base8, metal8, light.light_color.rgb,
                                 light.ambient.rgb);
  out_color = vec4(color, length(v_world - pc.eye.xyz));  // alpha: metres to the probe
}
