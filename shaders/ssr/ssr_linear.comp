#version 450
// ssr.linear: a screen-space DDA march along the reflected ray, perspective-correct (McGuire and
// Mara 2014, "Efficient GPU Screen-Space Ray Tracing"): the ray's end points are projected, and
// the march steps `stride` pixels along the major axis while interpolating view-space z / w and
// 1 / w linearly in screen space. A sample hits where the ray's depth span over the step overlaps
// [scene depth - thickness, scene depth]; the hit is then refined by bisection to the first point
// behind the surface.
#extension GL_GOOGLE_include_directive : require
#include "ssr/ssr_common.glsl"

// The scene's view-space z at `pixel`; -inf on the sky and off the screen, so no ray hits there.
float scene_z(ivec2 pixel) {
  if (any(lessThan(pixel, ivec2(0))) || any(greaterThanEqual(pixel, screen_size()))) return -1e30;
  const float d = texelFetch(depth_tex, pixel, 0).r;
  return d > 0.0 ? view_z(d) : -1e30;
}

FG_LOOP(1, 0)  // the march, in the rays' loop

bool trace(vec3 origin, vec3 dir, float offset, out vec2 hit_px, out vec3 hit_view) {
  hit_px = vec2(0.0);
  hit_view = vec3(0.0);
  const float len = ray_length_limit(origin, dir);
  if (len <= 0.0) return false;
  const vec3 end = origin + dir * len;
  const vec4 h0 = u.proj * vec4(origin, 1.0), h1 = u.proj * vec4(end, 1.0);
  const float k0 = 1.0 / h0.w, k1 = 1.0 / h1.w;
  const vec3 q0 = origin * k0, q1 = end * k1;
  const vec2 p0 = (h0.xy * k0 * 0.5 + 0.5) * u.size.xy;
  vec2 p1 = (h1.xy * k1 * 0.5 + 0.5) * u.size.xy;
  if (dot(p1 - p0, p1 - p0) < 1e-4) p1 += vec2(0.01);  // at least a hundredth of a pixel
  vec2 delta = p1 - p0;
  // March along the major axis: swap x and y when the ray is steep.
  const bool steep = abs(delta.x) < abs(delta.y);
  vec2 pp0 = p0;
  if (steep) {
    delta = delta.yx;
    pp0 = pp0.yx;
  }
  const float step_dir = sign(delta.x);
  const float inv_dx = step_dir / delta.x;
  const float stride = max(u.march.x, 1.0);
  const vec3 dq = (q1 - q0) * inv_dx * stride;
  const float dk = (k1 - k0) * inv_dx * stride;
  const vec2 dp = vec2(step_dir, delta.y * inv_dx) * stride;
  const float steps_to_end = abs(delta.x) / stride;
  // Start one step out (off the surface itself), jittered within the step.
  const float t0 = 1.0 + offset;
  vec2 pos = pp0 + dp * t0;
  vec3 q = q0 + dq * t0;
  float k = k0 + dk * t0;
  float prev_z = origin.z;
  const ivec2 size = screen_size();
  for (int i = 0; FG_LOOP_ON(1) && i < u.counts.x && float(i) + t0 <= steps_to_end + 1.0; ++i) {
    FG_TRIP(1);
    const vec2 px = steep ? pos.yx : pos;
    if (any(lessThan(px, vec2(0.0))) || any(greaterThanEqual(px, vec2(size)))) return false;
    // The ray's z over this step: from where the last step ended to half a step further.
    float z_lo = prev_z;
    float z_hi = (q.z + dq.z * 0.5) / (k + dk * 0.5);
    prev_z = z_hi;
    if (z_lo > z_hi) {
      const float t = z_lo;
      z_lo = z_hi;
      z_hi = t;
    }
    const float sz = scene_z(ivec2(px));
    if (z_lo <= sz && z_hi >= sz - u.ray.x) {
      // The ray passes behind the surface somewhere between the last sample and the next one:
      // find where by bisection, taking the first point behind it.
      vec2 lo_pos = pos - dp, hi_pos = pos + dp;
      vec3 lo_q = q - dq, hi_q = q + dq;
      float lo_k = k - dk, hi_k = k + dk;
      for (int j = 0; j < 5; ++j) {
        const vec2 mid_pos = 0.5 * (lo_pos + hi_pos);
        const vec3 mid_q = 0.5 * (lo_q + hi_q);
        const float mid_k = 0.5 * (lo_k + hi_k);
        const vec2 mpx = steep ? mid_pos.yx : mid_pos;
        if (mid_q.z / mid_k <= scene_z(ivec2(mpx))) {
          hi_pos = mid_pos;
          hi_q = mid_q;
          hi_k = mid_k;
        } else {
          lo_pos = mid_pos;
          lo_q = mid_q;
          lo_k = mid_k;
        }
      }
      hit_px = clamp(steep ? hi_pos.yx : hi_pos, vec2(0.0), vec2(size) - 1e-3);
      hit_view = hi_q / hi_k;
      return true;
    }
    pos += dp;
    q += dq;
    k += dk;
  }
  return false;
}

#define FG_SSR_MAIN
#include "ssr/ssr_common.glsl"
