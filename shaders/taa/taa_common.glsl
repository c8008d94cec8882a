// What both TAA types share: their bindings, the workgroup's tile of this frame's colour (in
// perceptual YCoCg) and depth in shared memory, history fetches that reject non-finite texels,
// bilinear and Catmull-Rom history filters, and the depth disocclusion test. The includer
// declares its push constants first, as `pc` with `flags` (kTaa* bits of taa/taa_interface.h)
// and `disocclusion`, and defines FG_TILE_GROUP_X, FG_TILE_GROUP_Y (its workgroup size) and
// FG_TILE_APRON (how far around a pixel it reads this frame's colour and depth).
#ifndef FG_TAA_COMMON_GLSL
#define FG_TAA_COMMON_GLSL

#include "taa/taa_interface.h"
#include "taa/taa_resolve.glsl"

// Specialization constant 0: the flags known when the pass is created (kTaaStaticFlags bits);
// -1, unspecialised, reads every flag from the push constants.
layout(constant_id = 0) const int kSpecStaticFlags = -1;
int taa_flags() {
  if (kSpecStaticFlags < 0) return pc.flags;
  const int runtime = kTaaHistoryValid | ((kSpecStaticFlags & kTaaDepthHistoryBound) != 0 ? kTaaHasDepthHistory : 0) |
                      ((kSpecStaticFlags & kTaaColorHistoryBound) != 0 ? kTaaHasColorHistory : 0) |
                      ((kSpecStaticFlags & kTaaColorHistory2Bound) != 0 ? kTaaHasColorHistory2 : 0) |
                      ((kSpecStaticFlags & kTaaColorHistory3Bound) != 0 ? kTaaHasColorHistory3 : 0);
  return (kSpecStaticFlags & kTaaStaticFlags) | (pc.flags & runtime);
}

layout(set = 0, binding = 0) uniform sampler2D color_tex;
layout(set = 0, binding = 1) uniform sampler2D history_tex;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;   // reverse-Z; unused without has_depth
layout(set = 0, binding = 3) uniform sampler2D motion_tex;  // pixels; unused without has_motion
layout(set = 0, binding = 4) writeonly uniform image2D dst;
layout(set = 0, binding = 5) uniform sampler2D depth_history_tex;  // reverse-Z, last frame; unused without kTaaHasDepthHistory

// This frame's size: the colour's extent, or the includer's FG_TAA_SIZE (an upscaler's render
// size, which may cover part of the images).
#ifdef FG_TAA_SIZE
ivec2 size_of() { return FG_TAA_SIZE; }
#else
ivec2 size_of() { return textureSize(color_tex, 0); }
#endif
vec3 fetch_color(ivec2 p) { return finite_or_zero(texelFetch(color_tex, clamp(p, ivec2(0), size_of() - 1), 0).rgb); }

// This frame at pixel p (clamped to the image): its colour in perceptual YCoCg, and its depth
// where motion is dilated to the closest depth (0 otherwise).
bool dilating() { return (taa_flags() & (kTaaDilate | kTaaHasDepth)) == (kTaaDilate | kTaaHasDepth); }
vec4 current_texel(ivec2 p) {
  const vec3 c = rgb_to_ycocg(to_perceptual(max(fetch_color(p), vec3(0.0)), (taa_flags() & kTaaLuma) != 0));
  const float d = dilating() ? texelFetch(depth_tex, clamp(p, ivec2(0), size_of() - 1), 0).r : 0.0;
  return vec4(c, d);
}
#ifndef FG_TAA_NO_TILE  // an includer whose workgroups do not map to this frame's texels
#define FG_TILE_TYPE vec4
vec4 fg_tile_fetch(ivec2 p) { return current_texel(p); }
#include "common/tile.glsl"
#endif
// Any non-finite texel in the history footprint makes the history invalid for this pixel, so a
// NaN written once is replaced by this frame's colour and gone by the next frame.
bool g_history_bad = false;
vec3 fetch_history(ivec2 p) {
  const vec3 h = texelFetch(history_tex, clamp(p, ivec2(0), textureSize(history_tex, 0) - 1), 0).rgb;
  if (!all_finite(h)) {
    g_history_bad = true;
    return vec3(0.0);
  }
  return h;
}

// Bilinear from four texelFetches (texel centres at integer + 0.5).
vec3 history_bilinear(vec2 pos) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  return mix(mix(fetch_history(i), fetch_history(i + ivec2(1, 0)), f.x),
             mix(fetch_history(i + ivec2(0, 1)), fetch_history(i + ivec2(1, 1)), f.x), f.y);
}

// The cubic convolution kernel of Keys with parameter a (a = -0.5: Catmull-Rom; more negative:
// sharper), at distance x >= 0 from the sample.
vec2 keys_cubic(vec2 x, float a) {
  const vec2 near = ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0;
  const vec2 far = ((a * x - 5.0 * a) * x + 8.0 * a) * x - 4.0 * a;
  return mix(near, far, step(1.0, x));
}

// The cubic's footprint around texel-space position t (texel centres at integers): the texel
// `base` at or left/above t, and the weights of the four taps from base - 1 to base + 2 per axis.
void cubic_footprint(vec2 t, float a, out ivec2 base, out vec2 w[4]) {
  base = ivec2(floor(t));
  const vec2 f = t - vec2(base);
  w[0] = keys_cubic(1.0 + f, a);
  w[1] = keys_cubic(f, a);
  w[2] = keys_cubic(1.0 - f, a);
  w[3] = keys_cubic(2.0 - f, a);
}

// A cubic (Catmull-Rom at a = -0.5) over the 4x4 footprint without its four corners: the texels
// the usual 5-tap bilinear version covers, here fetched one by one so the weights are exact.
// Weights are renormalised, then the result is clamped to the 2x2 texels around the sample
// (anti-ringing).
vec3 history_catmull_rom(vec2 pos, float a) {
  ivec2 i;
  vec2 w[4];
  cubic_footprint(pos - 0.5, a, i, w);
  vec3 sum = vec3(0.0);
  float wsum = 0.0;
  vec3 lo = vec3(1e30), hi = vec3(-1e30);  // the 2x2 texels around the sample: the inner taps
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      if ((x == 0 || x == 3) && (y == 0 || y == 3)) continue;
      const float wt = w[x].x * w[y].y;
      const vec3 c = fetch_history(i + ivec2(x - 1, y - 1));
      sum += wt * c;
      wsum += wt;
      if ((x == 1 || x == 2) && (y == 1 || y == 2)) {
        lo = min(lo, c);
        hi = max(hi, c);
      }
    }
  const vec3 r = sum / (abs(wsum) > 1e-6 ? wsum : 1.0);
  return clamp(r, lo, hi);
}

#ifndef FG_TAA_NO_TILE
// This frame's colour resampled at the scene point of the pixel's centre (p + 0.5 + jitter in
// this frame's texels) by the same cubic over 4x4 texels without corners, in perceptual YCoCg:
// the jittered frame registered to the unjittered pixel grid. The jitter is a sub-pixel offset,
// taken within [-0.5, 0.5]; its taps then lie within 2 texels of p, in the tile (apron 2). (On a
// CPU-like driver both sides of a branch run, so a fallback fetch beyond the tile would cost as
// much as not having the tile.)
vec3 current_unjittered(ivec2 p, vec2 jitter) {
  ivec2 i;
  vec2 w[4];
  cubic_footprint(vec2(p) + clamp(jitter, vec2(-0.5), vec2(0.5)), -0.5, i, w);
  vec3 sum = vec3(0.0);
  float wsum = 0.0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      if ((x == 0 || x == 3) && (y == 0 || y == 3)) continue;
      const float wt = w[x].x * w[y].y;
      sum += wt * fg_tile_at(i + ivec2(x - 1, y - 1)).rgb;
      wsum += wt;
    }
  return sum / (abs(wsum) > 1e-6 ? wsum : 1.0);
}
#endif

// Disocclusion: last frame's depth around where the followed texel was is not the depth that
// surface had last frame. The surface followed is the one the motion came from (`from`, the
// closest texel with dilation), so a background pixel next to a moving silhouette is not rejected
// for taking the silhouette's motion. Its expected depth last frame is motion.b when the motion
// target carries it (exact under any camera or object motion); otherwise its depth now stands in,
// which is right only while its distance to the camera does not change.
//
// Last frame's depth was rendered with last frame's jitter, up to a pixel away from this frame's,
// and interpolates continuously within a surface; so a surface seen last frame has its expected
// depth within the range of the 3x3 texels around where it was, give or take the relative
// `tolerance` (reverse-Z depth is proportional to 1 / distance with the far plane at infinity, so
// relative differences of depth are relative differences of distance). Outside that range, none
// of them held this surface. The window is centred on where `from` was, not where the pixel was:
// at a one-pixel silhouette the surface may sit only in from's row or column.
//
// Only history that would be used is tested: without valid history (the first frame) the output
// is this frame's colour whatever last frame's depth holds, and without depth there is no test.
bool history_disoccluded(ivec2 from, vec4 motion_texel) {
  const int tested = kTaaHistoryValid | kTaaHasDepth | kTaaHasDepthHistory;
  if ((taa_flags() & tested) != tested) return false;
  const ivec2 size = size_of();
  const float z_expected = (taa_flags() & (kTaaHasMotion | kTaaMotionDepth)) == (kTaaHasMotion | kTaaMotionDepth)
                               ? motion_texel.z
                               : texelFetch(depth_tex, from, 0).r;
  const ivec2 centre_texel = ivec2(floor(vec2(from) + 0.5 + motion_texel.xy));
  float z_lo = 1e30, z_hi = -1e30;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const float z = texelFetch(depth_history_tex, clamp(centre_texel + ivec2(x, y), ivec2(0), size - 1), 0).r;
      z_lo = min(z_lo, z);
      z_hi = max(z_hi, z);
    }
  return z_expected < z_lo * (1.0 - pc.disocclusion) || z_expected > z_hi * (1.0 + pc.disocclusion);
}

#endif
