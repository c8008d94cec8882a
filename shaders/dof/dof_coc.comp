#version 450
// Depth of field, step 1: each pixel's signed CoC (pixels) from its reverse-Z depth.
#extension GL_GOOGLE_include_directive : require
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2) writeonly uniform image2D coc_img;

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, full_size()))) return;
  const float z = view_depth(texelFetch(depth_tex, p, 0).r);
  imageStore(coc_img, p, vec4(coc_of(z)));
}
