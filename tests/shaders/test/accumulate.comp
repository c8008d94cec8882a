#version 450
// x = x@prev + 1 when last frame's value is valid, else `reset`.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D prev;
layout(set = 0, binding = 1, r32f) writeonly uniform image2D dst;
layout(push_constant) uniform Push { float valid; float reset; } pc;

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(dst)))) return;
  const float v = pc.valid > 0.5 ? texelFetch(prev, p, 0).r + 1.0 : pc.reset;
  imageStore(dst, p, vec4(v));
}
