#version 450
// Temporal anti-aliasing: this frame's jittered colour blended with last frame's output,
// reprojected through motion (dilated to the closest depth in 3x3) and rectified against the
// current 3x3 neighbourhood. Units: motion in pixels (history of p is at p + motion).
#extension GL_GOOGLE_include_directive : require

// The workgroup (the dispatch reads it from the SPIR-V), which the tile of this frame is made for:
// 8x8 measured 3 to 7 % faster than 16x16 on lavapipe (fg_bench_taa --baseline-shaders).
#define FG_TILE_GROUP_X 8
#define FG_TILE_GROUP_Y 8
#define FG_TILE_APRON 2  // the 3x3 neighbourhood, and the unjittered cubic's 4x4 around p + jitter
layout(local_size_x = FG_TILE_GROUP_X, local_size_y = FG_TILE_GROUP_Y) in;

#include "taa/taa_interface.h"
layout(push_constant) uniform PushBlock { TaaPush pc; };

#include "taa/taa_common.glsl"

// Specialization constants 1 to 3: history_filter, rectification and reconstruction (kTaa*
// values); -1, unspecialised, reads them from the push constants.
layout(constant_id = 1) const int kSpecHistoryFilter = -1;
layout(constant_id = 2) const int kSpecRectification = -1;
layout(constant_id = 3) const int kSpecReconstruction = -1;
int history_filter() { return kSpecHistoryFilter >= 0 ? kSpecHistoryFilter : pc.history_filter; }
int rectification() { return kSpecRectification >= 0 ? kSpecRectification : pc.rectification; }
int reconstruction() { return kSpecReconstruction >= 0 ? kSpecReconstruction : pc.reconstruction; }

void main() {
  fg_tile_load();  // every invocation, before any returns
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const bool luma = (taa_flags() & kTaaLuma) != 0;

  // Neighbourhood statistics in perceptual YCoCg.
  vec3 lo = vec3(1e30), hi = vec3(-1e30), m1 = vec3(0.0), m2 = vec3(0.0);
  vec3 centre = vec3(0.0);
  vec3 filtered = vec3(0.0);
  float closest = -1.0;
  ivec2 closest_at = p;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const ivec2 q = p + ivec2(x, y);
      const vec4 t = fg_tile_at(q);
      const vec3 c = t.rgb;
      if (x == 0 && y == 0) centre = c;
      filtered += c * float((2 - abs(x)) * (2 - abs(y)));
      lo = min(lo, c);
      hi = max(hi, c);
      m1 += c;
      m2 += c * c;
      if (dilating()) {  // reverse-Z: closest is largest
        if (t.w > closest) {
          closest = t.w;
          closest_at = clamp(q, ivec2(0), size - 1);
        }
      }
    }
  const vec4 motion_texel = (taa_flags() & kTaaHasMotion) != 0 ? texelFetch(motion_tex, closest_at, 0) : vec4(0.0);
  const vec2 motion = motion_texel.xy;
  const vec2 hist_pos = vec2(p) + 0.5 + motion;
  const bool on_screen = all(greaterThanEqual(hist_pos, vec2(0.0))) && all(lessThanEqual(hist_pos, vec2(size)));
  vec3 h = history_filter() == kTaaFilterCatmullRom ? history_catmull_rom(hist_pos, pc.cubic_a) : history_bilinear(hist_pos);
  const bool disoccluded = on_screen && history_disoccluded(closest_at, motion_texel);
  const bool valid = (taa_flags() & kTaaHistoryValid) != 0 && on_screen && !g_history_bad && !disoccluded && all_finite(h);

  // How much resampling blurs history here: 0 where it lands on texel centres (at rest), 1 at
  // half-texel offsets on both axes.
  const vec2 frac_pos = fract(hist_pos - 0.5);
  const vec2 blur = frac_pos * (1.0 - frac_pos);
  const float moving = clamp(4.0 * (blur.x + blur.y), 0.0, 1.0);

  // At rest the jittered texels accumulate to the pixel's box filter; moving, history keeps less of
  // them, and this frame's sample is taken registered to the pixel's centre instead (only where
  // history is used: without it, the output is this frame's colour as drawn).
  if (reconstruction() == kTaaReconUnjitter && valid)
    centre = mix(centre, clamp(current_unjittered(p, pc.jitter), lo, hi), moving);
  vec3 result = centre;
  if (disoccluded) result = filtered / 16.0;
  if (valid) {
    vec3 hc = rgb_to_ycocg(to_perceptual(clamp(h, vec3(0.0), vec3(kHalfMax)), luma));
    if (rectification() == kTaaRectAabbClamp) {
      hc = clamp(hc, lo, hi);
    } else if (rectification() == kTaaRectAabbClip) {
      hc = clip_to_box(hc, 0.5 * (lo + hi), lo, hi);
    } else if (rectification() == kTaaRectVarianceClip) {
      const vec3 mu = m1 / 9.0;
      const vec3 sigma = sqrt(max(m2 / 9.0 - mu * mu, vec3(0.0)));
      hc = clip_to_box(hc, mu, mu - pc.gamma * sigma, mu + pc.gamma * sigma);
    }
    // Resampled history is blurred: give this frame more weight where it is.
    const float alpha = mix(pc.blend, max(pc.blend, pc.motion_blend), moving);
    result = mix(hc, centre, clamp(alpha, 0.0, 1.0));
  }
  const vec3 rgb = from_perceptual(max(ycocg_to_rgb(result), vec3(0.0)), luma);
  imageStore(dst, p, vec4(min(finite_or_zero(rgb), vec3(kHalfMax)), 1.0));
}
