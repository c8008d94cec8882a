#version 450
// Hi-Z level 0: the reverse-Z depth buffer copied into the pyramid (depth formats cannot be
// storage images). r keeps the closest depth, g (when the pyramid has it) the farthest; at level
// 0 both are the texel's own depth.
#extension GL_GOOGLE_include_directive : require
#include "hiz/hiz_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth_tex;  // reverse-Z: 1 near, 0 far
layout(set = 0, binding = 1) writeonly uniform image2D dst;  // mip 0
layout(push_constant) uniform PushBlock { HizPush pc; };

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.src.zw))) return;
  const float d = texelFetch(depth_tex, p, 0).r;
  imageStore(dst, p, vec4(d, d, 0.0, 0.0));
}
