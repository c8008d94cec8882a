#version 450
// Depth of field, step 2: the tile map, one invocation per tile of tile_size x tile_size pixels:
// r the largest |CoC| in the tile, g its closest view depth (the last row and column of tiles
// take what is left at the image's edge).
#extension GL_GOOGLE_include_directive : require
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2, r16f) readonly uniform image2D coc_img;
layout(set = 0, binding = 3) writeonly uniform image2DArray tiles_img;  // layer 0

FG_LOOP(0, -1)  // the tile's rows
FG_LOOP(1, 0)   // its columns

void main() {
  const ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(t, tile_count()))) return;
  const ivec2 lo = t * u.tiles.x;
  const ivec2 hi = ivec2(t.x == tile_count().x - 1 ? full_size().x : lo.x + u.tiles.x,
                         t.y == tile_count().y - 1 ? full_size().y : lo.y + u.tiles.x);
  float max_coc = 0.0, closest = 1e30;
  for (int y = lo.y; FG_LOOP_ON(0) && y < hi.y; ++y) {
    FG_TRIP(0);
    for (int x = lo.x; FG_LOOP_ON(1) && x < hi.x; ++x) {
      FG_TRIP(1);
      max_coc = max(max_coc, abs(imageLoad(coc_img, ivec2(x, y)).r));
      closest = min(closest, view_depth(texelFetch(depth_tex, ivec2(x, y), 0).r));
    }
  }
  imageStore(tiles_img, ivec3(t, 0), vec4(max_coc, closest, 0.0, 0.0));
}
