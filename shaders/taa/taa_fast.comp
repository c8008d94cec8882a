#version 450
// taa.fast: the cheap temporal anti-aliasing. Against `taa` it reads a 5-texel cross instead of
// the 3x3 neighbourhood (colour and depth), filters history bilinearly (4 texels), always clamps
// history to the cross's YCoCg box, and sets the history weight per pixel from the luminance
// difference of the clamped history and this frame (high where they agree, low where they do
// not), as Playdead's INSIDE TAA does. Same bindings, flags and rejection rules as `taa`.
#extension GL_GOOGLE_include_directive : require

// The workgroup (the dispatch reads it from the SPIR-V), which the tile of this frame is made for:
// 8x8 measured 3 to 7 % faster than 16x16 on lavapipe (fg_bench_taa --baseline-shaders).
#define FG_TILE_GROUP_X 8
#define FG_TILE_GROUP_Y 8
#define FG_TILE_APRON 1  // the 5-texel cross
layout(local_size_x = FG_TILE_GROUP_X, local_size_y = FG_TILE_GROUP_Y) in;

#include "taa/taa_interface.h"
layout(push_constant) uniform PushBlock { TaaFastPush pc; };

#include "taa/taa_common.glsl"

const ivec2 kCross[5] = ivec2[5](ivec2(0, 0), ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));

void main() {
  fg_tile_load();  // every invocation, before any returns
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const bool luma = (taa_flags() & kTaaLuma) != 0;

  vec3 lo = vec3(1e30), hi = vec3(-1e30), centre = vec3(0.0), filtered = vec3(0.0);
  float closest = -1.0;
  ivec2 closest_at = p;
  for (int k = 0; k < 5; ++k) {
    const ivec2 q = p + kCross[k];
    const vec4 t = fg_tile_at(q);
    const vec3 c = t.rgb;
    if (k == 0) centre = c;
    filtered += c * (k == 0 ? 4.0 : 2.0);  // the 3x3 tent restricted to the cross
    lo = min(lo, c);
    hi = max(hi, c);
    if (dilating()) {
      if (t.w > closest) {
        closest = t.w;
        closest_at = clamp(q, ivec2(0), size - 1);
      }
    }
  }
  const vec4 motion_texel = (taa_flags() & kTaaHasMotion) != 0 ? texelFetch(motion_tex, closest_at, 0) : vec4(0.0);
  const vec2 hist_pos = vec2(p) + 0.5 + motion_texel.xy;
  const bool on_screen = all(greaterThanEqual(hist_pos, vec2(0.0))) && all(lessThanEqual(hist_pos, vec2(size)));
  const vec3 h = history_bilinear(hist_pos);
  const bool disoccluded = on_screen && history_disoccluded(closest_at, motion_texel);
  const bool valid = (taa_flags() & kTaaHistoryValid) != 0 && on_screen && !g_history_bad && !disoccluded && all_finite(h);

  vec3 result = disoccluded ? filtered / 12.0 : centre;
  if (valid) {
    const vec3 hc = clamp(rgb_to_ycocg(to_perceptual(clamp(h, vec3(0.0), vec3(kHalfMax)), luma)), lo, hi);
    // Unbiased luminance difference: relative, with a floor so dark pixels do not flicker.
    const float diff = abs(centre.x - hc.x) / max(max(centre.x, hc.x), 0.2);
    const float agree = (1.0 - diff) * (1.0 - diff);
    const float feedback = clamp(mix(pc.feedback_min, pc.feedback_max, agree), 0.0, 1.0);
    result = mix(centre, hc, feedback);
  }
  const vec3 rgb = from_perceptual(max(ycocg_to_rgb(result), vec3(0.0)), luma);
  imageStore(dst, p, vec4(min(finite_or_zero(rgb), vec3(kHalfMax)), 1.0));
}
