#version 450
// One mip of a cube map into six layers of a 2D array, for readback: layer f, texel (x, y) is the
// cube's face-f texel (x, y) of lod `mip`, sampled at its centre (Vulkan's face orientation).
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform samplerCube src;
layout(set = 0, binding = 1, rgba32f) writeonly uniform image2DArray dst;
layout(push_constant) uniform Push { float mip; } pc;

vec3 cube_direction(int face, vec2 st) {
  const vec2 c = st * 2.0 - 1.0;
  if (face == 0) return vec3(1.0, -c.y, -c.x);
  if (face == 1) return vec3(-1.0, -c.y, c.x);
  if (face == 2) return vec3(c.x, 1.0, c.y);
  if (face == 3) return vec3(c.x, -1.0, -c.y);
  if (face == 4) return vec3(c.x, -c.y, 1.0);
  return vec3(-c.x, -c.y, -1.0);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst).xy;
  if (any(greaterThanEqual(p, size))) return;
  for (int face = 0; face < 6; ++face)
    imageStore(dst, ivec3(p, face), textureLod(src, cube_direction(face, (vec2(p) + 0.5) / vec2(size)), pc.mip));
}
