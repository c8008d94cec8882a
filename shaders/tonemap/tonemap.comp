#version 450
// HDR (linear, scene-referred) to display sRGB: exposure in EV stops, then a tone curve, then the
// sRGB transfer function. The output is stored as UNORM with the curve applied by the shader.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
#include "tonemap/tonemap_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1) writeonly uniform image2D dst;
layout(push_constant) uniform PushBlock { TonemapPush pc; };

vec3 aces(vec3 x) {  // Narkowicz's fit of the ACES reference rendering transform
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}
vec3 hable_curve(vec3 x) {
  const float a = 0.15, b = 0.50, c = 0.10, d = 0.20, e = 0.02, f = 0.30;
  return ((x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f)) - e / f;
}
vec3 hable(vec3 x) { return hable_curve(2.0 * x) / hable_curve(vec3(11.2)); }

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  vec3 c = finite_or_zero(textureLod(src, (vec2(p) + 0.5) / vec2(size), 0.0).rgb);
  c = max(c, vec3(0.0)) * pc.exposure_scale;
  if (pc.op == kTonemapAces) c = aces(c);
  else if (pc.op == kTonemapReinhard) c = c / (1.0 + c);
  else if (pc.op == kTonemapHable) c = hable(c);
  imageStore(dst, p, vec4(linear_to_srgb(c), 1.0));
}
