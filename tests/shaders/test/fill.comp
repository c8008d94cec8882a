#version 450
// out = base + x * 0.5 + y * 0.25: a pattern that stale or misplaced data cannot match.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, r32f) writeonly uniform image2D dst;
layout(push_constant) uniform Push { float base; } pc;

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(dst)))) return;
  imageStore(dst, p, vec4(pc.base + float(p.x) * 0.5 + float(p.y) * 0.25));
}
