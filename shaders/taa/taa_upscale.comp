#version 450
// taa.upscale: temporal upscaling. This frame's colour, depth and motion are at the render size
// and jittered; the output and its history (taa_out@prev) are at the display size. Each display
// pixel takes this frame's render samples around its centre, weighted by their distance to it
// (the jitter moves them a little each frame, so over the jitter sequence every display pixel is
// covered), and accumulates them into its reprojected, rectified history. History's alpha holds
// the weight it has accumulated, capped so that at rest this frame counts for about `still_blend` (`blend` once
// the pixel moves).
// With last frame's render-size colour bound (color_history), its samples, gathered again where
// they lie this frame, count beside this frame's; with the frame before last's colour and last
// frame's motion (color_history2, motion_history), that frame's too; with three frames back's
// colour and the frame before last's motion (color_history3, motion_history2), that one's.
//
// Units: motion in render pixels (history of a texel i is at i + motion); the jitter in render
// pixels (a scene point at x is drawn at x + jitter, so texel i holds the point at i + 0.5 -
// jitter). The render size comes with the push constants: at a lower render scale the render-size
// images are written only in part.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 8, local_size_y = 8) in;

#include "taa/taa_interface.h"
layout(push_constant) uniform PushBlock { TaaUpscalePush pc; };

#define FG_TAA_NO_TILE
#define FG_TAA_SIZE ivec2(pc.render_size)
#include "taa/taa_common.glsl"

layout(set = 0, binding = 6) writeonly uniform image2D depth_dst;  // display size; unused without kTaaWriteDepth
layout(set = 0, binding = 7) uniform sampler2D color_history_tex;   // last frame's colour, render size; unused without kTaaHasColorHistory
layout(set = 0, binding = 8) uniform sampler2D color_history2_tex;  // the frame before last's; unused without kTaaHasColorHistory2
layout(set = 0, binding = 9) uniform sampler2D motion_history_tex;  // last frame's motion; unused without kTaaHasColorHistory2
layout(set = 0, binding = 10) uniform sampler2D color_history3_tex;  // three frames back's; unused without kTaaHasColorHistory3
layout(set = 0, binding = 11) uniform sampler2D motion_history2_tex;  // the frame before last's motion; unused without kTaaHasColorHistory3
// Specialization constants 1 to 3: kernel, rectification and history filter (kTaa* values); -1, unspecialised,
// reads them from the push constants.
layout(constant_id = 1) const int kSpecKernel = -1;
layout(constant_id = 2) const int kSpecRectification = -1;
layout(constant_id = 3) const int kSpecHistoryFilter = -1;
int kernel() { return kSpecKernel >= 0 ? kSpecKernel : pc.kernel; }
int rectification() { return kSpecRectification >= 0 ? kSpecRectification : pc.rectification; }
int history_filter() { return kSpecHistoryFilter >= 0 ? kSpecHistoryFilter : pc.history_filter; }

const float kPi = 3.14159265358979;

// Lanczos 2 at distance x (texels): sinc(x) sinc(x / 2) within 2, else 0.
float lanczos2(float x) {
  x = abs(x);
  if (x < 1e-4) return 1.0;
  if (x >= 2.0) return 0.0;
  const float a = kPi * x;
  return 2.0 * sin(a) * sin(0.5 * a) / (a * a);
}

// The render samples of an earlier frame (`tex`, drawn with `jitter`) around `at` (render
// pixels, in that frame) weighted by the Gaussian (the box with the box kernel) of their
// distance in display pixels: their weighted sum, in perceptual YCoCg, and their weight. Texels
// that are not finite are left out.
// The box kernel's weight of a sample `d_display` display pixels from the pixel's centre: 1 inside
// the pixel, its edges softened by a tenth of a pixel.
float box_weight(vec2 d_display) {
  const vec2 inside = clamp((0.55 - abs(d_display)) * 10.0, 0.0, 1.0);
  return inside.x * inside.y;
}

void gather_earlier(sampler2D tex, vec2 at, vec2 jitter, vec2 per_display, ivec2 render, float inv_two_sigma2, bool luma,
                    inout vec3 sum, inout float weight) {
  const vec2 j = clamp(jitter, vec2(-0.5), vec2(0.5));
  const ivec2 base = ivec2(floor(at + j - 0.5));
  // The outer ring of the 4x4 lies more than a render pixel from `at` on an axis: where the
  // Gaussian weighs that distance below 1e-3 (at 0.667 and the default sigma, e^-12.5), the
  // 2x2 around `at` is all that counts; the box kernel takes only the pixel's own samples.
  const vec2 ring = 1.0 / per_display;  // a render pixel, in display pixels
  const bool inner = kernel() == kTaaKernelBox ? ring.x > 0.55 && ring.y > 0.55
                                                : min(ring.x, ring.y) * min(ring.x, ring.y) * inv_two_sigma2 > 6.9;
  const int lo = inner ? 0 : -1, hi = inner ? 1 : 2;
  for (int y = lo; y <= hi; ++y)
    for (int x = lo; x <= hi; ++x) {
      const ivec2 t = base + ivec2(x, y);
      if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, render))) continue;
      const vec3 c = texelFetch(tex, t, 0).rgb;
      if (!all_finite(c)) continue;
      const vec2 d_display = (vec2(t) + 0.5 - j - at) / per_display;
      const float g = kernel() == kTaaKernelBox ? box_weight(d_display) : exp(-dot(d_display, d_display) * inv_two_sigma2);
      sum += g * rgb_to_ycocg(to_perceptual(clamp(c, vec3(0.0), vec3(kHalfMax)), luma));
      weight += g;
    }
}

// Lanczos 3 at distance x (pixels): sinc(x) sinc(x / 3) within 3, else 0.
float lanczos3(float x) {
  x = abs(x);
  if (x < 1e-4) return 1.0;
  if (x >= 3.0) return 0.0;
  const float a = kPi * x;
  return 3.0 * sin(a) * sin(a / 3.0) / (a * a);
}

// History at `pos` (display pixels) by Lanczos 3 over the 6x6 pixels around, held within the
// 2x2 around it as the cubic is (its rings would otherwise come back as overshoot). Resampled
// every frame where the pixel moves, it blurs history less than the cubic.
vec3 history_lanczos3(vec2 pos) {
  const vec2 f = pos - 0.5;
  const ivec2 base = ivec2(floor(f));
  const vec2 t = f - vec2(base);
  float wx[6];
  for (int x = 0; x < 6; ++x) wx[x] = lanczos3(float(x - 2) - t.x);
  vec3 sum = vec3(0.0), lo = vec3(1e30), hi = vec3(-1e30);
  float wsum = 0.0;
  for (int y = -2; y <= 3; ++y) {
    const float wy = lanczos3(float(y) - t.y);
    for (int x = -2; x <= 3; ++x) {
      const float wt = wx[x + 2] * wy;
      const vec3 c = fetch_history(base + ivec2(x, y));
      sum += wt * c;
      wsum += wt;
      if ((x == 0 || x == 1) && (y == 0 || y == 1)) {
        lo = min(lo, c);
        hi = max(hi, c);
      }
    }
  }
  return clamp(sum / (abs(wsum) > 1e-6 ? wsum : 1.0), lo, hi);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 display = ivec2(pc.display_size);
  if (any(greaterThanEqual(p, display))) return;
  const bool luma = (taa_flags() & kTaaLuma) != 0;
  const ivec2 render = size_of();

  // The display pixel's centre in render pixels, and the render texels whose samples lie within
  // two render pixels of it on each axis (texel i's sample is at i + 0.5 - jitter).
  const vec2 per_display = pc.render_size / pc.display_size;  // render pixels per display pixel
  const vec2 q = (vec2(p) + 0.5) * per_display;
  const vec2 jitter = clamp(pc.jitter, vec2(-0.5), vec2(0.5));
  const ivec2 base = ivec2(floor(q + jitter - 0.5));
  const ivec2 nearest = clamp(ivec2(floor(q + jitter)), ivec2(0), render - 1);
  const float inv_two_sigma2 = 0.5 / max(pc.sigma * pc.sigma, 1e-6);
  // The samples near the pixel, for the box history is held to where it moves: a Gaussian twice
  // the kernel's width, so that it takes the nearest few render samples whatever the jitter.
  const float inv_two_near2 = 0.125 / max(pc.sigma * pc.sigma, 1e-6);

  vec3 sum = vec3(0.0), lo = vec3(1e30), hi = vec3(-1e30), m1 = vec3(0.0), m2 = vec3(0.0);
  float wsum = 0.0, confidence = 0.0, closest = -1.0, neighbours = 0.0, spatial_w = 0.0;
  vec3 spatial = vec3(0.0);
  vec3 near1 = vec3(0.0), near2 = vec3(0.0);  // the near samples' weighted moments
  float near_w = 0.0;
  float z_far = 1e30, z_near = -1e30;  // the 3x3 texels' farthest and closest reverse-Z depths
  ivec2 closest_at = nearest;
  for (int y = -1; y <= 2; ++y)
    for (int x = -1; x <= 2; ++x) {
      const ivec2 i = base + ivec2(x, y);
      if (any(lessThan(i, ivec2(0))) || any(greaterThanEqual(i, render))) continue;
      const vec4 t = current_texel(i);  // perceptual YCoCg, reverse-Z depth
      const vec2 d_render = vec2(i) + 0.5 - jitter - q;
      const vec2 d_display = d_render / per_display;
      const float g = exp(-dot(d_display, d_display) * inv_two_sigma2);
      // The box: the samples inside the display pixel (edges softened by a tenth of a pixel), as
      // the pixel's box filter at rest takes them.
      const float b = box_weight(d_display);
      const float w = kernel() == kTaaKernelLanczos2 ? lanczos2(d_render.x) * lanczos2(d_render.y)
                      : kernel() == kTaaKernelBox    ? b
                                                     : g;
      const float c = kernel() == kTaaKernelBox ? b : g;
      sum += w * t.rgb;
      wsum += w;
      confidence += c;
      // Where no sample falls inside the pixel, this frame's estimate is the Gaussian's.
      spatial += g * t.rgb;
      spatial_w += g;
      // The 3x3 texels around the nearest: the neighbourhood history is rectified against, and
      // where motion is taken from (the closest depth).
      if (all(lessThanEqual(abs(i - nearest), ivec2(1)))) {
        lo = min(lo, t.rgb);
        hi = max(hi, t.rgb);
        m1 += t.rgb;
        m2 += t.rgb * t.rgb;
        neighbours += 1.0;
        const float n = exp(-dot(d_display, d_display) * inv_two_near2);
        near1 += n * t.rgb;
        near2 += n * t.rgb * t.rgb;
        near_w += n;
        z_far = min(z_far, t.w);
        z_near = max(z_near, t.w);
        if (dilating() && t.w > closest) {  // reverse-Z: closest is largest
          closest = t.w;
          closest_at = i;
        }
      }
    }
  const vec3 centre = current_texel(nearest).rgb;
  // This frame's estimate at the pixel, kept within its neighbourhood (Lanczos rings).
  const vec3 estimate = abs(wsum) > 1e-4     ? clamp(sum / wsum, lo, hi)
                        : spatial_w > 1e-6 ? spatial / spatial_w
                                           : centre;

  const vec4 motion_texel = (taa_flags() & kTaaHasMotion) != 0 ? texelFetch(motion_tex, closest_at, 0) : vec4(0.0);
  const vec2 hist_pos = vec2(p) + 0.5 + motion_texel.xy / per_display;
  const bool on_screen = all(greaterThanEqual(hist_pos, vec2(0.0))) && all(lessThanEqual(hist_pos, vec2(display)));
  const vec3 h = history_filter() == kTaaUpscaleFilterLanczos3 ? history_lanczos3(hist_pos)
                                                               : history_catmull_rom(hist_pos, pc.cubic_a);
  const float h_weight = texelFetch(history_tex, clamp(ivec2(floor(hist_pos)), ivec2(0), display - 1), 0).a;
  const bool disoccluded = on_screen && history_disoccluded(closest_at, motion_texel);
  const bool valid = (taa_flags() & kTaaHistoryValid) != 0 && on_screen && !g_history_bad && !disoccluded &&
                     all_finite(h) && !(isnan(h_weight) || isinf(h_weight));

  // How much resampling blurs history here: 0 where it lands on display pixel centres (at rest),
  // 1 at half-pixel offsets on both axes.
  const vec2 frac_pos = fract(hist_pos - 0.5);
  const vec2 blur = frac_pos * (1.0 - frac_pos);
  const float moving = clamp(4.0 * (blur.x + blur.y), 0.0, 1.0);

  vec3 result = estimate;
  float weight = confidence;
  if (valid) {
    // Last frame's render samples (color_history), gathered again where they lie this frame:
    // the texels around where the pixel was last frame (its centre moved by its motion), each at
    // its own jittered position then (texel j held the scene at j + 0.5 - last frame's jitter),
    // weighted as this frame's count (the Gaussian; with the box kernel, the box). History holds
    // them too, but blurred by its resampling; these are not. With color_history2 and
    // motion_history, the frame before last's as well. Only where history is valid, the only
    // place they are used (on screen, not disoccluded).
    vec3 prev_sum = vec3(0.0);
    float prev_w = 0.0;
    if ((taa_flags() & kTaaHasColorHistory) != 0) {
      const vec2 qp = q + motion_texel.xy;
      if (pc.previous_weight > 0.0) {
        vec3 s1 = vec3(0.0);
        float w1 = 0.0;
        gather_earlier(color_history_tex, qp, pc.prev_jitter, per_display, render, inv_two_sigma2, luma, s1, w1);
        prev_sum += s1 * pc.previous_weight;
        prev_w += w1 * pc.previous_weight;
      }
      // The frame before last's: from where the pixel was last frame, by last frame's motion there;
      // three frames back's from where it was the frame before last, by that frame's motion there.
      const bool third = (taa_flags() & kTaaHasColorHistory3) != 0 && pc.third_back_weight > 0.0;
      if ((taa_flags() & kTaaHasColorHistory2) != 0 && (pc.before_last_weight > 0.0 || third)) {
        const vec2 m2 = texelFetch(motion_history_tex, clamp(ivec2(floor(qp)), ivec2(0), render - 1), 0).xy;
        if (all(lessThan(abs(m2), vec2(1e4)))) {
          const vec2 qp2 = qp + m2;
          if (pc.before_last_weight > 0.0) {
            vec3 s2 = vec3(0.0);
            float w2 = 0.0;
            gather_earlier(color_history2_tex, qp2, pc.prev2_jitter, per_display, render, inv_two_sigma2, luma, s2, w2);
            prev_sum += s2 * pc.before_last_weight;
            prev_w += w2 * pc.before_last_weight;
          }
          const vec2 m3 = third ? texelFetch(motion_history2_tex, clamp(ivec2(floor(qp2)), ivec2(0), render - 1), 0).xy
                                : vec2(1e30);
          if (all(lessThan(abs(m3), vec2(1e4)))) {
            vec3 s3 = vec3(0.0);
            float w3 = 0.0;
            gather_earlier(color_history3_tex, qp2 + m3, pc.prev3_jitter, per_display, render, inv_two_sigma2, luma, s3, w3);
            prev_sum += s3 * pc.third_back_weight;
            prev_w += w3 * pc.third_back_weight;
          }
        }
      }
    }

    vec3 hc = rgb_to_ycocg(to_perceptual(clamp(h, vec3(0.0), vec3(kHalfMax)), luma));
    // The earlier frames' samples are rectified as history is: they are earlier frames' too.
    vec3 pe = prev_w > 1e-6 ? prev_sum / prev_w : vec3(0.0);
    if (rectification() == kTaaRectAabbClamp) {
      // Moving, the 3x3 box (4.5 display pixels wide at 0.667) lets through what history
      // smeared across an edge: history is also held within `motion_box` standard deviations of
      // the samples near the pixel, inside the box, as far as it moves. Across a depth edge,
      // where the closest depth's motion (dilation) moves the farther surface's history wrongly,
      // within `edge_box`.
      vec3 box_lo = lo, box_hi = hi;
      if (pc.motion_box > 0.0 && near_w > 1e-6) {
        const vec3 mu = near1 / near_w;
        const vec3 sd = sqrt(max(near2 / near_w - mu * mu, vec3(0.0)));
        const bool edge = pc.edge_box > 0.0 && z_near - z_far > kTaaEdgeDepth * z_near;
        const float k = edge ? pc.edge_box : pc.motion_box;
        box_lo = mix(lo, max(lo, mu - k * sd), moving);
        box_hi = mix(hi, min(hi, mu + k * sd), moving);
      }
      hc = clamp(hc, box_lo, box_hi);
      pe = clamp(pe, box_lo, box_hi);
    } else if (rectification() == kTaaRectAabbClip) {
      hc = clip_to_box(hc, 0.5 * (lo + hi), lo, hi);
      pe = clip_to_box(pe, 0.5 * (lo + hi), lo, hi);
    } else if (rectification() == kTaaRectVarianceClip) {
      const vec3 mu = m1 / max(neighbours, 1.0);
      const vec3 sigma = sqrt(max(m2 / max(neighbours, 1.0) - mu * mu, vec3(0.0)));
      hc = clip_to_box(hc, mu, mu - pc.gamma * sigma, mu + pc.gamma * sigma);
      pe = clip_to_box(pe, mu, mu - pc.gamma * sigma, mu + pc.gamma * sigma);
    }
    // History keeps at most (1 / share - 1) samples' weight. Where the pixel does not move this
    // frame's share is `still_blend`, rising to `blend` as its motion reaches half a display pixel
    // (what history holds of a moving pixel came from elsewhere: a long one lags); where history
    // is resampled between pixels (moving), which blurs it, the share rises towards `motion_blend`.
    const float speed = length(motion_texel.xy / per_display);  // display pixels per frame
    const float rest = mix(pc.still_blend, pc.blend, clamp(speed / kTaaStillSpeed, 0.0, 1.0));
    const float share = clamp(mix(rest, max(rest, pc.motion_blend), moving), 1e-3, 1.0);
    // The earlier frames' samples count beside this frame's; history's cap does not include them.
    const float kept = clamp(h_weight, 0.0, (1.0 / share - 1.0) * pc.frame_weight);
    result = (hc * kept + estimate * confidence + pe * prev_w) / max(kept + confidence + prev_w, 1e-6);
    weight = kept + confidence + prev_w;
  }
  const vec3 rgb = from_perceptual(max(ycocg_to_rgb(result), vec3(0.0)), luma);
  imageStore(dst, p, vec4(min(finite_or_zero(rgb), vec3(kHalfMax)), min(weight, kHalfMax)));
  if ((taa_flags() & kTaaWriteDepth) != 0) imageStore(depth_dst, p, vec4(texelFetch(depth_tex, nearest, 0).r));
}
