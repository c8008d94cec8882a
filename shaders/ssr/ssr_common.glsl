// What both SSR tracers share: bindings, view-space reconstruction, ray generation (GGX visible
// normals, jittered per frame), confidence, and the main loop over a pixel's rays. The includer
// defines `bool trace(vec3 origin, vec3 dir, float offset, out vec2 hit_px, out vec3 hit_view)`
// before including this file's main (FG_SSR_MAIN).
//
// Units: view space in metres (right-handed, looking down -z); pixels with the origin at the top
// left and centres at +0.5; depth reverse-Z (1 near, 0 far or sky). Output per ray, layer r of
// `hit`: xy the hit's uv (where along the ray it is, sub-pixel, / size), z confidence in [0, 1]
// (0: miss), w the ray's length in view-space metres.
#ifndef FG_SSR_COMMON_GLSL
#define FG_SSR_COMMON_GLSL

#include "common/cost.glsl"
#include "common/ggx.glsl"
#include "common/random.glsl"
#include "ssr/ssr_interface.h"

FG_LOOP(0, -1)  // a pixel's rays; the tracers' march is loop 1, in it

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth_tex;   // reverse-Z
layout(set = 0, binding = 1) uniform sampler2D normal_tex;  // view-space normal, perceptual roughness
layout(set = 0, binding = 2) writeonly uniform image2DArray hit_img;
layout(set = 0, binding = 3) uniform UBlock { SsrUniforms u; };

// Below this alpha (roughness 0.03) a surface is a mirror: every ray is the mirror direction.
const float kMirrorAlpha = 1e-3;

ivec2 screen_size() { return ivec2(u.size.xy); }

// View-space position of the point at `pixel` (continuous) with reverse-Z depth `depth`.
vec3 view_position(vec2 pixel, float depth) {
  const vec4 h = u.inv_proj * vec4(pixel * u.size.zw * 2.0 - 1.0, depth, 1.0);
  return h.xyz / h.w;
}

// View-space z (negative in front) of reverse-Z depth `depth`; the jitter only shears x and y.
float view_z(float depth) { return (u.depth_to_z.x * depth + u.depth_to_z.y) / (u.depth_to_z.z * depth + u.depth_to_z.w); }

// (pixel x, pixel y, reverse-Z depth) of a view-space point in front of the camera.
vec3 project(vec3 v) {
  const vec4 c = u.proj * vec4(v, 1.0);
  return vec3((c.xy / c.w * 0.5 + 0.5) * u.size.xy, c.z / c.w);
}

// How far a ray from `origin` along `dir` may go: max_distance, cut where it would cross the
// near plane (rays towards the camera).
float ray_length_limit(vec3 origin, vec3 dir) {
  const float near_z = -u.march.y;
  float len = u.ray.y;
  if (origin.z + dir.z * len > near_z) len = (near_z - origin.z) / dir.z;
  return max(len, 0.0);
}

// Confidence of a hit at `pixel`: fades to 0 over edge_fade of the screen at its borders, and 0
// for a hit on a surface seen from behind (its normal facing along the ray).
float hit_confidence(vec2 pixel, vec3 dir) {
  const vec2 uv = pixel * u.size.zw;
  const vec2 edge = min(uv, 1.0 - uv);
  const float fade = u.ray.z > 0.0 ? clamp(min(edge.x, edge.y) / u.ray.z, 0.0, 1.0) : 1.0;
  const vec3 n = texelFetch(normal_tex, ivec2(pixel), 0).xyz;
  if (dot(n, dir) > 0.0) return 0.0;
  return fade;
}

#endif

#ifdef FG_SSR_MAIN
void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = screen_size();
  if (any(greaterThanEqual(p, size))) return;
  const int rays = u.counts.y;
  const float depth = texelFetch(depth_tex, p, 0).r;
  const vec4 nr = texelFetch(normal_tex, p, 0);
  const float roughness = clamp(nr.w, 0.0, 1.0);
  const vec3 origin = view_position(vec2(p) + 0.5, depth);
  const vec3 v = normalize(-origin);
  const vec3 n = dot(nr.xyz, nr.xyz) > 0.0 ? normalize(nr.xyz) : vec3(0.0, 0.0, 1.0);
  // No ray from the sky, from surfaces rougher than the cutoff, or from a normal facing away.
  const bool traced = depth > 0.0 && roughness <= u.ray.w && dot(n, v) > 0.0 && !any(isnan(origin));
  const bool jitter = (u.counts.w & kSsrJitter) != 0;
  for (int r = 0; FG_LOOP_ON(0) && r < rays; ++r) {
    FG_TRIP(0);
    vec4 result = vec4(0.0);
    if (traced) {
      const uint frame = uint(u.counts.z);  // the frame (0 without jitter) plus the seed
      const vec2 xi = random2(uvec2(p), frame, uint(r));
      const vec3 dir = sample_reflection(n, v, roughness * roughness, xi, kMirrorAlpha);
      const float offset = jitter ? random2(uvec2(p), frame, uint(r + 64)).x : 0.5;
      vec2 hit_px;
      vec3 hit_view;
      if (dot(dir, n) > 0.0 && trace(origin, dir, offset, hit_px, hit_view)) {
        const float c = hit_confidence(hit_px, dir);
        if (c > 0.0) result = vec4(hit_px * u.size.zw, c, length(hit_view - origin));
      }
    }
    imageStore(hit_img, ivec3(p, r), result);
  }
}
#endif
