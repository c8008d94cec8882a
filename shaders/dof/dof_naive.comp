#version 450
// dof.naive: the origin document's gather shader as written, as a baseline. A square grid of
// (2 NUM_SAMPLES + 1)^2 samples scaled by the tile's largest CoC (tiles of tile_size pixels,
// sampled linearly, the CoC limited to COC_SIZE_IN_PIXELS), every lookup bilinear, weights from
// SampleAlpha(abs(coc)) and DepthCmp2 against the tile's closest depth over BACKGROUND_RANGE,
// alpha = saturate(2 / SAMPLE_COUNT / SampleAlpha(tileMaxCoc) * foreground.a), and
// lerp(background / background.a, foreground / foreground.a, alpha). Only a division that would
// give NaN is guarded (a layer with no weight contributes 0), and each time it is, a counter is
// raised. Params flip the document's choices one at a time, to answer its questions: the spread
// term, the normalisation, point tile sampling, the 3x3 tile dilation, a signed CoC.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D color_tex;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;
layout(set = 0, binding = 3, r16f) readonly uniform image2D coc_img;
layout(set = 0, binding = 4, rg32f) readonly uniform image2DArray tiles_img;
layout(set = 0, binding = 5) writeonly uniform image2D dst;
layout(std430, set = 0, binding = 6) buffer Guards { uint background_guards; uint foreground_guards; } guards;

#include "dof/dof_tiles_read.glsl"

// Bilinear lookups by hand (texel centres at integer + 0.5), clamped at the edges.
vec4 bilinear_color(vec2 pos) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  vec3 c[4];
  for (int k = 0; k < 4; ++k)
    c[k] = min(finite_or_zero(texelFetch(color_tex, clamp(i + ivec2(k & 1, k >> 1), ivec2(0), full_size() - 1), 0).rgb),
               vec3(65504.0));
  return vec4(mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y), 1.0);
}
float bilinear_coc(vec2 pos) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  float c[4];
  for (int k = 0; k < 4; ++k) c[k] = imageLoad(coc_img, clamp(i + ivec2(k & 1, k >> 1), ivec2(0), full_size() - 1)).r;
  return mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y);
}
float bilinear_depth(vec2 pos) {
  const vec2 t = pos - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  float c[4];
  for (int k = 0; k < 4; ++k)
    c[k] = texelFetch(depth_tex, clamp(i + ivec2(k & 1, k >> 1), ivec2(0), full_size() - 1), 0).r;
  return mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y);
}

FG_LOOP(0, -1)  // the grid's columns
FG_LOOP(1, 0)   // its rows

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, full_size()))) return;
  const vec2 centre = vec2(p) + 0.5;
  const float coc_size = u.lens.w;
  const vec2 tile = tile_at(centre, (u.modes.z & kDofDilate) != 0 ? 1 : 0, u.modes.y);
  const float tile_max_coc = min(tile.r, coc_size);
  const float closest = tile.g;
  const int n = max(u.tiles.w, 1);
  vec4 background = vec4(0.0), foreground = vec4(0.0);
  float sample_count = 0.0;
  for (int x = -n; FG_LOOP_ON(0) && x <= n; ++x) {
    FG_TRIP(0);
    for (int y = -n; FG_LOOP_ON(1) && y <= n; ++y) {
      FG_TRIP(1);
      precise const vec2 offset = vec2(x, y) * (tile_max_coc * u.params.z);  // z: 1 / NUM_SAMPLES
      precise const vec2 pos = centre + offset;
      const vec4 col = bilinear_color(pos);
      const float raw = bilinear_coc(pos);
      const float coc = u.modes.x == kDofAbsCoc ? min(abs(raw), coc_size) : clamp(raw, -coc_size, coc_size);
      float back;
      if (u.modes.x == kDofAbsCoc) {  // DepthCmp2
        const float d = clamp((view_depth(bilinear_depth(pos)) - closest) / u.params.x, 0.0, 1.0);
        back = smoothstep(0.0, 1.0, d);
      } else {  // the sign sorts: in front of the focal plane is foreground
        back = 1.0 - clamp(-coc, 0.0, 1.0);
      }
      const float spread = (u.modes.z & kDofSpread) != 0 ? clamp(abs(coc) - length(offset) + 1.0, 0.0, 1.0) : 1.0;
      const float w = sample_alpha(abs(coc)) * spread;
      background += w * back * col;
      foreground += w * (1.0 - back) * col;
      sample_count += 1.0;
    }
  }
  const float alpha = clamp(u.params.y * (1.0 / sample_count) * (1.0 / sample_alpha(tile_max_coc)) * foreground.a, 0.0, 1.0);
  vec3 bg, fg;
  if (u.modes.w == kDofBySampleCount) {
    bg = background.rgb / sample_count;
    fg = foreground.rgb / sample_count;
  } else {
    bg = background.rgb / background.a;
    fg = foreground.rgb / foreground.a;
    const bool count = (u.modes.z & kDofCountGuards) != 0;
    if (!(background.a > 0.0)) {
      bg = vec3(0.0);
      if (count) atomicAdd(guards.background_guards, 1u);
    }
    if (!(foreground.a > 0.0)) {
      fg = vec3(0.0);
      if (count) atomicAdd(guards.foreground_guards, 1u);
    }
  }
  imageStore(dst, p, vec4(finite_or_zero(mix(bg, fg, alpha)), 1.0));
}
