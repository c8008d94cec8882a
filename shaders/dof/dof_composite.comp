#version 450
// dof.gather, step 6: the layers over the sharp frame. The far layer replaces the frame where the
// pixel itself is blurred (its own |CoC| from half a pixel to a pixel and a half), so in-focus
// pixels stay sharp and no blurred background bleeds over them; the near layer goes on top by its
// alpha. Half-resolution layers are upsampled bilinearly.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D color_tex;
layout(set = 0, binding = 2, r16f) readonly uniform image2D coc_img;
layout(set = 0, binding = 3, rgba16f) readonly uniform image2DArray layers_img;
layout(set = 0, binding = 4) writeonly uniform image2D dst;

vec4 layer_at(ivec2 p, int layer) {
  if ((u.modes.z & kDofHalfRes) == 0) return imageLoad(layers_img, ivec3(p, layer));
  const ivec2 size = max(full_size() / 2, ivec2(1));
  const vec2 t = (vec2(p) + 0.5) * 0.5 - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  vec4 c[4];
  for (int k = 0; k < 4; ++k)
    c[k] = imageLoad(layers_img, ivec3(clamp(i + ivec2(k & 1, k >> 1), ivec2(0), size - 1), layer));
  return mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, full_size()))) return;
  const vec3 sharp = min(finite_or_zero(texelFetch(color_tex, p, 0).rgb), vec3(65504.0));
  const float own = abs(imageLoad(coc_img, p).r);
  const vec4 near = layer_at(p, 0), far = layer_at(p, 1);
  const vec3 base = mix(sharp, far.rgb, smoothstep(0.5, 1.5, own));
  const vec3 result = mix(base, near.rgb, clamp(near.a, 0.0, 1.0));
  imageStore(dst, p, vec4(finite_or_zero(result), 1.0));
}
