#version 450
// HDR test input: r = x / (w - 1) * range, g = y / (h - 1) * range, b = range / 2.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) writeonly uniform image2D dst;
layout(push_constant) uniform Push { float range; } pc;

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  const vec2 t = vec2(p) / vec2(max(size - 1, ivec2(1)));
  imageStore(dst, p, vec4(t * pc.range, pc.range * 0.5, 1.0));
}
