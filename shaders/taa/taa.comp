#version 450
// Temporal anti-aliasing: this frame's jittered colour blended with last frame's output,
// reprojected through motion (dilated to the closest depth in 3x3) and rectified against the
// current 3x3 neighbourhood. Units: motion in pixels (history of p is at p + motion).
#extension GL_GOOGLE_include_directive : require
#include "taa/taa_resolve.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D color_tex;
layout(set = 0, binding = 1) uniform sampler2D history_tex;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;   // reverse-Z; unused without has_depth
layout(set = 0, binding = 3) uniform sampler2D motion_tex;  // pixels; unused without has_motion
layout(set = 0, binding = 4) writeonly uniform image2D dst;
layout(set = 0, binding = 5) uniform sampler2D depth_history_tex;  // reverse-Z, last frame; unused without flag 32

layout(push_constant) uniform Push {
  int history_filter;  // 0 bilinear, 1 Catmull-Rom (5 taps)
  int rectification;   // 0 none, 1 aabb_clamp, 2 aabb_clip, 3 variance_clip
  float gamma;         // variance box half-width in standard deviations
  float blend;         // weight of the current frame
  int flags;           // 1 luma weighting, 2 dilate motion, 4 history valid, 8 has depth, 16 has motion,
                       // 32 has depth history, 64 motion.b holds the surface's reverse-Z depth last frame
  float disocclusion;  // relative reverse-Z tolerance of the disocclusion test
} pc;

ivec2 size_of() { return textureSize(color_tex, 0); }
vec3 fetch_color(ivec2 p) { return finite_or_zero(texelFetch(color_tex, clamp(p, ivec2(0), size_of() - 1), 0).rgb); }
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

// Catmull-Rom over the 4x4 footprint without its four corners: the texels the usual 5-tap
// bilinear version covers, here fetched one by one so the weights are exact. Weights are
// renormalised, then the result is clamped to the 2x2 texels around the sample (anti-ringing).
vec3 history_catmull_rom(vec2 pos) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  vec2 w[4];
  w[0] = f * (-0.5 + f * (1.0 - 0.5 * f));
  w[1] = 1.0 + f * f * (-2.5 + 1.5 * f);
  w[2] = f * (0.5 + f * (2.0 - 1.5 * f));
  w[3] = f * f * (-0.5 + 0.5 * f);
  vec3 sum = vec3(0.0);
  float wsum = 0.0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      if ((x == 0 || x == 3) && (y == 0 || y == 3)) continue;
      const float wt = w[x].x * w[y].y;
      sum += wt * fetch_history(i + ivec2(x - 1, y - 1));
      wsum += wt;
    }
  const vec3 r = sum / (abs(wsum) > 1e-6 ? wsum : 1.0);
  vec3 lo = fetch_history(i), hi = lo;
  for (int k = 1; k < 4; ++k) {
    const vec3 c = fetch_history(i + ivec2(k & 1, k >> 1));
    lo = min(lo, c);
    hi = max(hi, c);
  }
  return clamp(r, lo, hi);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const bool luma = (pc.flags & 1) != 0;

  // Neighbourhood statistics in perceptual YCoCg.
  vec3 lo = vec3(1e30), hi = vec3(-1e30), m1 = vec3(0.0), m2 = vec3(0.0);
  vec3 centre = vec3(0.0);
  vec3 filtered = vec3(0.0);
  float closest = -1.0;
  ivec2 closest_at = p;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const ivec2 q = p + ivec2(x, y);
      const vec3 c = rgb_to_ycocg(to_perceptual(max(fetch_color(q), vec3(0.0)), luma));
      if (x == 0 && y == 0) centre = c;
      filtered += c * float((2 - abs(x)) * (2 - abs(y)));
      lo = min(lo, c);
      hi = max(hi, c);
      m1 += c;
      m2 += c * c;
      if ((pc.flags & 10) == 10) {  // dilate and has depth: reverse-Z, so the closest is the largest
        const float d = texelFetch(depth_tex, clamp(q, ivec2(0), size - 1), 0).r;
        if (d > closest) {
          closest = d;
          closest_at = clamp(q, ivec2(0), size - 1);
        }
      }
    }
  const vec4 motion_texel = (pc.flags & 16) != 0 ? texelFetch(motion_tex, closest_at, 0) : vec4(0.0);
  const vec2 motion = motion_texel.xy;
  const vec2 hist_pos = vec2(p) + 0.5 + motion;
  const bool on_screen = all(greaterThanEqual(hist_pos, vec2(0.0))) && all(lessThanEqual(hist_pos, vec2(size)));
  vec3 h = pc.history_filter == 1 ? history_catmull_rom(hist_pos) : history_bilinear(hist_pos);
  // Disocclusion: last frame's depth around the history position is not the depth the surface
  // followed here had last frame. That expected depth is motion.b when the motion target carries
  // it (exact under any camera or object motion); otherwise this frame's depth stands in for it,
  // which is right only while the surface's distance to the camera does not change. The surface
  // followed is the one the motion came from (the closest in 3x3 with dilation), so a background
  // pixel next to a moving silhouette is not rejected for taking the silhouette's motion.
  // Reverse-Z depth is proportional to 1 / distance (far plane at infinity), so its relative
  // difference is the relative difference of distances.
  bool disoccluded = false;
  if ((pc.flags & 40) == 40 && on_screen) {
    const float z_expected = (pc.flags & 80) == 80 ? motion_texel.z : texelFetch(depth_tex, closest_at, 0).r;
    // Last frame's depth was rendered with last frame's jitter, up to a pixel away from this
    // frame's, and it interpolates continuously within a surface; so a surface seen last frame
    // has its expected depth within the range of the 3x3 texels around the history position
    // (give or take the relative tolerance). Outside that range, none of them held this surface.
    // The window is centred where the followed texel (closest_at) was, not where p was: at a
    // one-pixel silhouette the surface may sit only in closest_at's row or column.
    const ivec2 centre_texel = ivec2(floor(vec2(closest_at) + 0.5 + motion));
    float z_lo = 1e30, z_hi = -1e30;
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) {
        const float z_then = texelFetch(depth_history_tex, clamp(centre_texel + ivec2(x, y), ivec2(0), size - 1), 0).r;
        z_lo = min(z_lo, z_then);
        z_hi = max(z_hi, z_then);
      }
    disoccluded = z_expected < z_lo * (1.0 - pc.disocclusion) || z_expected > z_hi * (1.0 + pc.disocclusion);
  }
  const bool valid = (pc.flags & 4) != 0 && on_screen && !g_history_bad && !disoccluded && all_finite(h);

  vec3 result = centre;
  if (disoccluded) result = filtered / 16.0;
  if (valid) {
    vec3 hc = rgb_to_ycocg(to_perceptual(clamp(h, vec3(0.0), vec3(kHalfMax)), luma));
    if (pc.rectification == 1) {
      hc = clamp(hc, lo, hi);
    } else if (pc.rectification == 2) {
      hc = clip_to_box(hc, 0.5 * (lo + hi), lo, hi);
    } else if (pc.rectification == 3) {
      const vec3 mu = m1 / 9.0;
      const vec3 sigma = sqrt(max(m2 / 9.0 - mu * mu, vec3(0.0)));
      hc = clip_to_box(hc, mu, mu - pc.gamma * sigma, mu + pc.gamma * sigma);
    }
    result = mix(hc, centre, clamp(pc.blend, 0.0, 1.0));
  }
  const vec3 rgb = from_perceptual(max(ycocg_to_rgb(result), vec3(0.0)), luma);
  imageStore(dst, p, vec4(min(finite_or_zero(rgb), vec3(kHalfMax)), 1.0));
}
