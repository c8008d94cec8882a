#version 450
// Depth of field, step 3: the tile map dilated over 3x3 tiles (layer 1): the largest |CoC| and the
// closest depth of the neighbourhood, so a blur that spills over a tile's edge is gathered from
// the neighbour. With it, the largest CoC a gather can reach is one tile.
#extension GL_GOOGLE_include_directive : require
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1, rg32f) uniform image2DArray tiles_img;  // reads layer 0, writes layer 1

void main() {
  const ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(t, tile_count()))) return;
  float max_coc = 0.0, closest = 1e30;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const vec2 v = imageLoad(tiles_img, ivec3(clamp(t + ivec2(x, y), ivec2(0), tile_count() - 1), 0)).rg;
      max_coc = max(max_coc, v.r);
      closest = min(closest, v.g);
    }
  imageStore(tiles_img, ivec3(t, 1), vec4(max_coc, closest, 0.0, 0.0));
}
