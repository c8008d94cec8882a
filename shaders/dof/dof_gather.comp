#version 450
// dof.gather, step 4: scatter as gather (Jimenez 2014). Around each pixel, rings of samples out to
// the tile's largest CoC (dilated over 3x3 tiles; the host's kernel, rings of 8 r samples); each sample is weighted by its share of its
// own blur disc, by whether its CoC reaches the pixel (the spread term), and sorted into a near
// (foreground) and a far (background) layer: by the sign of its CoC, or by its depth against
// the tile's closest depth. Each layer is normalised by its own weights; the near layer's alpha
// is how much of the disc the foreground covers. Writes near in layer 0 (rgb, alpha) and far in
// layer 1, at full or half resolution.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D color_tex;
layout(set = 0, binding = 2) uniform sampler2D depth_tex;
layout(set = 0, binding = 3, r16f) readonly uniform image2D coc_img;
layout(set = 0, binding = 4, rg32f) readonly uniform image2DArray tiles_img;
layout(set = 0, binding = 5) writeonly uniform image2DArray layers_img;
layout(std430, set = 0, binding = 6) buffer Guards { uint background_guards; uint foreground_guards; } guards;

#include "dof/dof_tiles_read.glsl"

// Specialization constants, set from the pass's params when it is created (-1, unspecialised:
// read from the uniforms), so each sample runs only the separation the pass uses.
layout(constant_id = 0) const int kSpecSeparation = -1;   // kDofSignedCoc or kDofTileDepth
layout(constant_id = 1) const int kSpecTileSampling = -1;  // kDofTile*
layout(constant_id = 2) const int kSpecFlags = -1;         // kDof* flags
int separation() { return kSpecSeparation >= 0 ? kSpecSeparation : u.modes.x; }
int tile_sampling() { return kSpecTileSampling >= 0 ? kSpecTileSampling : u.modes.y; }
int dof_flags() { return kSpecFlags >= 0 ? kSpecFlags : u.modes.z; }

vec3 color_at(ivec2 q) { return min(finite_or_zero(texelFetch(color_tex, q, 0).rgb), vec3(65504.0)); }

vec4 g_near = vec4(0.0), g_far = vec4(0.0);
float g_count = 0.0;

// `fill`: how far the pixel itself is a blurred near one (0 or 1 but at the focal plane). Behind it
// lies background the frame does not show; the background samples around stand in for it whatever
// their own CoC (background_fill), else the far layer there would be empty and the pixel's own
// sharp colour would show through the near layer's soft edge.
void accumulate(ivec2 q, float dist, float closest, float fill) {
  const float c = imageLoad(coc_img, q).r;
  const float a = abs(c);
  const float spread = (dof_flags() & kDofSpread) != 0 ? clamp(a - dist + 1.0, 0.0, 1.0) : 1.0;
  const float sa = sample_alpha(a);
  float near;
  if (separation() == kDofSignedCoc) {
    near = clamp(-c, 0.0, 1.0);  // a CoC of a pixel or more in front of the focal plane: near
  } else {
    const float d = clamp((view_depth(texelFetch(depth_tex, q, 0).r) - closest) / u.params.x, 0.0, 1.0);
    near = 1.0 - smoothstep(0.0, 1.0, d);
  }
  const vec4 col = vec4(color_at(q), 1.0);
  g_near += sa * spread * near * col;
  g_far += sa * (spread + (1.0 - spread) * fill) * (1.0 - near) * col;
  g_count += 1.0;
}

FG_LOOP(0, -1)  // the kernel's samples (the rings)

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const bool half_res = (dof_flags() & kDofHalfRes) != 0;
  const ivec2 out_size = half_res ? max(full_size() / 2, ivec2(1)) : full_size();
  if (any(greaterThanEqual(p, out_size))) return;
  const vec2 centre = half_res ? vec2(p) * 2.0 + 1.0 : vec2(p) + 0.5;
  const ivec2 cp = clamp(ivec2(centre), ivec2(0), full_size() - 1);
  const vec2 tile = tile_at(centre, 1, tile_sampling());
  const float radius = tile.r;
  if (radius < 0.5) {  // nothing around here blurs
    imageStore(layers_img, ivec3(p, 0), vec4(0.0));
    imageStore(layers_img, ivec3(p, 1), vec4(color_at(cp), 1.0));
    return;
  }
  const float fill = (dof_flags() & kDofBackgroundFill) != 0 ? clamp(-imageLoad(coc_img, cp).r, 0.0, 1.0) : 0.0;
  // The kernel (u.kernel, the centre first) scaled to the radius. `precise`: no fused
  // multiply-add, so the texel each sample lands on is the one the CPU reference computes.
  const int samples = int(u.params.w);
  for (int i = 0; FG_LOOP_ON(0) && i < samples; ++i) {
    FG_TRIP(0);
    const vec4 k = u.kernel[i];
    precise const vec2 pos = centre + radius * k.xy;
    precise const float dist = radius * k.z;
    const ivec2 q = clamp(ivec2(floor(pos)), ivec2(0), full_size() - 1);
    accumulate(q, dist, tile.g, fill);
  }
  const float alpha = clamp(u.params.y / g_count / sample_alpha(radius) * g_near.a, 0.0, 1.0);
  // A layer with no weight (no sample of it reaches the pixel) is guarded: the near layer is then
  // empty, the far layer the pixel's own colour. Counted when asked.
  const vec4 near = g_near.a > 0.0 ? vec4(g_near.rgb / g_near.a, alpha) : vec4(0.0);
  const vec4 far = g_far.a > 0.0 ? vec4(g_far.rgb / g_far.a, 1.0) : vec4(color_at(cp), 1.0);
  if ((dof_flags() & kDofCountGuards) != 0) {
    if (!(g_far.a > 0.0)) atomicAdd(guards.background_guards, 1u);
    if (!(g_near.a > 0.0)) atomicAdd(guards.foreground_guards, 1u);
  }
  imageStore(layers_img, ivec3(p, 0), near);
  imageStore(layers_img, ivec3(p, 1), far);
}
