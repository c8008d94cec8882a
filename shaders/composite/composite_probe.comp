#version 450
// composite with a probe: as composite.comp, plus the probe where SSR is not confident. The
// reflection input is premultiplied by SSR's confidence c; the probe fills the rest, (1 - c) of
// it: its prefiltered cube read along the reflected ray at the mip of the surface's roughness,
// box-projected (the ray from the surface meets the probe's box; the cube is read towards that
// point from the probe) when the probe has a box. In the colour the probe's term is weighted by
// the split sum's F0 * A + B instead of Schlick's Fresnel, both faded by roughness alike.
#extension GL_GOOGLE_include_directive : require
#include "common/cost.glsl"
#include "composite/composite_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D color_tex;       // lit HDR colour
layout(set = 0, binding = 1) uniform sampler2D reflection_tex;  // premultiplied reflection
layout(set = 0, binding = 2) uniform sampler2D normal_tex;      // view-space normal + roughness
layout(set = 0, binding = 3) uniform sampler2D albedo_tex;      // base colour + metalness
layout(set = 0, binding = 4) writeonly uniform image2D dst;
layout(set = 0, binding = 5) uniform samplerCube probe_tex;     // prefiltered, linear HDR
layout(set = 0, binding = 6) uniform sampler2D lut_tex;         // split sum: scale, bias
layout(set = 0, binding = 7) uniform sampler2D depth_tex;       // reverse-Z
layout(set = 0, binding = 8) uniform ProbeBlock { CompositeProbeUniforms probe; };
layout(set = 0, binding = 9) writeonly uniform image2D reflection_dst;
layout(push_constant) uniform PushBlock { CompositePush pc; };

FG_LOOP(0, -1)

// Where the probe's cube is read for a ray from `pos` along `dir` (world): towards where the ray
// leaves the probe's box, from the probe; the direction itself where there is no box or the
// surface lies outside it. With march steps, the ray is first marched through the cube's
// distances (alpha: metres from the probe to what it sees): the first step that passes behind
// a surface the probe sees, by less than a step, found the surface the ray meets, and the
// crossing is interpolated between the last two steps. A larger jump is the ray passing behind
// an occluder, and the march goes on.
vec3 probe_direction(vec3 pos, vec3 dir) {
  if ((probe.flags.x & kCompositeProbeBox) == 0) return dir;
  if (any(lessThan(pos, probe.box_min.xyz - 1e-3)) || any(greaterThan(pos, probe.box_max.xyz + 1e-3))) return dir;
  const vec3 safe = mix(vec3(1e-6), vec3(-1e-6), lessThan(dir, vec3(0.0)));
  const vec3 d = mix(dir, safe, lessThan(abs(dir), vec3(1e-6)));
  const vec3 t_far = max((probe.box_max.xyz - pos) / d, (probe.box_min.xyz - pos) / d);
  const float t_box = max(min(min(t_far.x, t_far.y), t_far.z), 0.0);
  const vec3 from = pos - probe.position.xyz;
  const int steps = probe.flags.y;
  const float step_len = t_box / float(max(steps, 1));
  float t_prev = 0.0, gap_prev = -1.0;
  for (int i = 1; FG_LOOP_ON(0) && i <= steps; ++i) {
    FG_TRIP(0);
    const float t = step_len * float(i);
    const vec3 q = from + t * dir;
    const float len = length(q);
    const float gap = len - textureLod(probe_tex, q, 0.0).a;  // > 0: behind what the probe sees
    const float bias = 0.01 + 0.004 * len;                    // rgba16f distances
    if (gap > bias && gap < step_len + bias && gap_prev <= bias) {
      const float s = clamp(gap_prev / min(gap_prev - gap, -1e-6), 0.0, 1.0);
      return from + mix(t_prev, t, s) * dir;
    }
    t_prev = t;
    gap_prev = gap;
  }
  const vec3 to = from + t_box * dir;
  return dot(to, to) > 1e-12 ? to : dir;
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = pc.size.xy;
  if (any(greaterThanEqual(p, size))) return;
  const vec3 lit = texelFetch(color_tex, p, 0).rgb;
  const vec4 refl = texelFetch(reflection_tex, p, 0);
  const vec4 nr = texelFetch(normal_tex, p, 0);
  const vec4 am = texelFetch(albedo_tex, p, 0);
  const float depth = texelFetch(depth_tex, p, 0).r;
  vec3 result = lit;
  vec4 blended = refl;
  if (dot(nr.xyz, nr.xyz) > 0.0 && depth > 0.0 && !any(isnan(refl)) && !any(isinf(refl))) {
    const vec3 n = normalize(nr.xyz);
    const vec2 ndc = (vec2(p) + 0.5) / vec2(size) * 2.0 - 1.0;
    const vec4 h = pc.inv_proj * vec4(ndc, 1.0, 1.0);
    const vec3 v = -normalize(h.xyz / h.w);
    const float cos_theta = clamp(dot(n, v), 0.0, 1.0);
    const vec3 f0 = mix(vec3(0.04), am.rgb, clamp(am.a, 0.0, 1.0));
    const vec3 fresnel = f0 + (1.0 - f0) * pow(1.0 - cos_theta, 5.0);
    const float roughness = clamp(nr.w, 0.0, 1.0);
    const float fade = 1.0 - smoothstep(pc.params.y, max(pc.params.z, pc.params.y + 1e-4), roughness);
    // The surface in world space: its position from depth, the mirror direction about its normal.
    const vec4 hp = pc.inv_proj * vec4(ndc, depth, 1.0);
    const vec3 pos = (probe.inv_view * vec4(hp.xyz / hp.w, 1.0)).xyz;
    const vec3 r = normalize(mat3(probe.inv_view) * reflect(-v, n));
    // Between the two mips about the roughness's (the compute sampler picks the nearest mip).
    const float top = max(probe.position.w - 1.0, 0.0);
    const float lod = roughness * top, lod0 = floor(lod);
    const vec3 dir = probe_direction(pos, r);
    const vec3 env = max(mix(textureLod(probe_tex, dir, lod0).rgb, textureLod(probe_tex, dir, min(lod0 + 1.0, top)).rgb,
                             lod - lod0),
                         vec3(0.0));
    const vec2 ab = textureLod(lut_tex, vec2(cos_theta, roughness), 0.0).rg;
    const float miss = 1.0 - clamp(refl.a, 0.0, 1.0);
    const vec3 ssr = max(refl.rgb, vec3(0.0));
    result = lit + pc.params.x * fade * (fresnel * ssr + miss * (f0 * ab.x + ab.y) * env);
    blended = vec4(ssr + miss * env, 1.0);
  }
  imageStore(dst, p, vec4(min(result, vec3(65504.0)), 1.0));
  if ((probe.flags.x & kCompositeReflectionOut) != 0) imageStore(reflection_dst, p, min(blended, vec4(65504.0)));
}
