#version 450
// dof.gather, step 5 (optional): a 3x3 median of each gathered layer, channel by channel, which
// removes the speckles of a sparse ring kernel without blurring the layers' edges.
#extension GL_GOOGLE_include_directive : require
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1, rgba16f) readonly uniform image2DArray layers_img;
layout(set = 0, binding = 2) writeonly uniform image2DArray filtered_img;

// The median of nine by partial sorting (exchanges of a known network, Paeth 1990).
#define FG_SWAP(a, b) { const vec4 lo = min(v[a], v[b]); v[b] = max(v[a], v[b]); v[a] = lo; }

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const bool half_res = (u.modes.z & kDofHalfRes) != 0;
  const ivec2 size = half_res ? max(full_size() / 2, ivec2(1)) : full_size();
  if (any(greaterThanEqual(p, size))) return;
  for (int layer = 0; layer < 2; ++layer) {
    vec4 v[9];
    for (int k = 0; k < 9; ++k)
      v[k] = imageLoad(layers_img, ivec3(clamp(p + ivec2(k % 3 - 1, k / 3 - 1), ivec2(0), size - 1), layer));
    FG_SWAP(1, 2) FG_SWAP(4, 5) FG_SWAP(7, 8) FG_SWAP(0, 1) FG_SWAP(3, 4) FG_SWAP(6, 7) FG_SWAP(1, 2)
    FG_SWAP(4, 5) FG_SWAP(7, 8) FG_SWAP(0, 3) FG_SWAP(5, 8) FG_SWAP(4, 7) FG_SWAP(3, 6) FG_SWAP(1, 4)
    FG_SWAP(2, 5) FG_SWAP(4, 7) FG_SWAP(4, 2) FG_SWAP(6, 4) FG_SWAP(4, 2)
    imageStore(filtered_img, ivec3(p, layer), v[4]);
  }
}
