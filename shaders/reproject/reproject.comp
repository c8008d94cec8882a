#version 450
// reflect.reproject: resolves each pixel's SSR hits into reflected colour and accumulates it over
// frames on graph-owned history (reflection@prev), finding last frame's reflection by one of the
// origin document's methods (reproject_methods.glsl). Values are premultiplied by confidence:
// rgb = mean over the pixel's rays of confidence * colour at the hit, a = mean confidence.
//
// Units: pixels with centres at +0.5, motion in pixels (history of p is at p + motion), world
// space in metres. Every lookup is a texelFetch with explicit weights, so the CPU reference in
// tests/vulkan/reproject_reference.hpp can match it exactly.
#extension GL_GOOGLE_include_directive : require
#include "reproject/reproject_interface.h"

#define FG_TILE_GROUP_X 8
#define FG_TILE_GROUP_Y 8
#define FG_TILE_APRON 1  // the 3x3 neighbourhood the clamps read
layout(local_size_x = FG_TILE_GROUP_X, local_size_y = FG_TILE_GROUP_Y) in;
layout(set = 0, binding = 0) uniform sampler2DArray hit_tex;  // per ray: uv, confidence, length
layout(set = 0, binding = 1) uniform sampler2D color_tex;     // HDR colour the hits look up
layout(set = 0, binding = 2) uniform sampler2D depth_tex;     // reverse-Z, this frame
layout(set = 0, binding = 3) uniform sampler2D normal_tex;    // view-space normal + roughness
layout(set = 0, binding = 4) uniform sampler2D motion_tex;    // pixels
layout(set = 0, binding = 5) uniform sampler2D history_tex;   // reflection@prev, premultiplied
layout(set = 0, binding = 6) uniform sampler2D depth_history_tex;  // reverse-Z, last frame
layout(set = 0, binding = 7) writeonly uniform image2D dst;
layout(set = 0, binding = 8) writeonly uniform image2D vector_img;  // rg: vector, b: 1 when the method held
layout(set = 0, binding = 9) uniform UBlock { ReprojectUniforms u; };

// Specialization constants, set from the pass's params when it is created (-1, unspecialised:
// read from the uniforms), so the shader holds only the method and clamp it runs.
layout(constant_id = 0) const int kSpecMethod = -1;      // kReproject*
layout(constant_id = 1) const int kSpecClamp = -1;       // kClamp*
layout(constant_id = 2) const int kSpecRayVectors = -1;  // kRayVectors*
layout(constant_id = 3) const int kSpecWriteVector = -1;  // 1: the vector output is bound
int method() { return kSpecMethod >= 0 ? kSpecMethod : u.modes.x; }
int clamp_mode() { return kSpecClamp >= 0 ? kSpecClamp : u.modes.y; }
int ray_vectors() { return kSpecRayVectors >= 0 ? kSpecRayVectors : u.modes.z; }
bool write_vector() { return kSpecWriteVector >= 0 ? kSpecWriteVector != 0 : (u.modes.w & kReprojectWriteVector) != 0; }

#include "reproject/reproject_methods.glsl"

// This frame's resolved reflection over the workgroup and its 3x3 apron, in shared memory: each
// pixel resolved once, where the clamps would resolve each neighbour again (9 resolves per pixel).
#define FG_TILE_TYPE vec4
vec4 fg_tile_fetch(ivec2 q) { return resolve(clamp(q, ivec2(0), ivec2(u.size.xy) - 1)); }
#include "common/tile.glsl"

bool finite4(vec4 v) { return !any(isnan(v)) && !any(isinf(v)); }

// Bilinear from four texelFetches of last frame's reflection; `ok` false when the footprint has
// a non-finite texel (NaN poured into history is dropped, not spread).
vec4 history_at(vec2 pos, out bool ok) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  const ivec2 size = ivec2(u.size.xy);  // this frame's part of the image, which valid history shares
  vec4 c[4];
  ok = true;
  for (int k = 0; k < 4; ++k) {
    c[k] = texelFetch(history_tex, clamp(i + ivec2(k & 1, k >> 1), ivec2(0), size - 1), 0);
    ok = ok && finite4(c[k]);
  }
  return mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y);
}

void main() {
  const bool clamped = clamp_mode() != kClampNone;
  if (clamped) fg_tile_load();  // uniform: every invocation, before any returns
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = ivec2(u.size.xy);
  if (any(greaterThanEqual(p, size))) return;
  const vec4 current = clamped ? fg_tile_at(p) : resolve(p);

  // Where last frame's reflection of this pixel is.
  bool held;
  const vec2 v = reprojection_vector(p, held);
  const vec2 pos = vec2(p) + 0.5 + v;
  const bool on_screen = all(greaterThanEqual(pos, vec2(0.0))) && all(lessThanEqual(pos, vec2(size)));
  bool finite;
  vec4 h = history_at(pos, finite);
  const bool valid = (u.modes.w & kReprojectHistoryValid) != 0 && on_screen && finite;

  vec4 result = current;
  if (valid) {
    if (clamped) {
      vec4 lo = current, hi = current, m1 = vec4(0.0), m2 = vec4(0.0);
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const vec4 c = fg_tile_at(p + ivec2(x, y));  // the centre is `current`
          lo = min(lo, c);
          hi = max(hi, c);
          m1 += c;
          m2 += c * c;
        }
      if (clamp_mode() == kClampVariance) {
        const vec4 mu = m1 / 9.0;
        const vec4 sigma = sqrt(max(m2 / 9.0 - mu * mu, vec4(0.0)));
        lo = mu - u.params.y * sigma;
        hi = mu + u.params.y * sigma;
      }
      h = clamp(h, lo, hi);
    }
    result = mix(current, h, clamp(u.params.x, 0.0, 1.0));
  }
  imageStore(dst, p, finite4(result) ? min(result, vec4(65504.0)) : current);
  if (write_vector()) imageStore(vector_img, p, vec4(v, held ? 1.0 : 0.0, 0.0));
}
