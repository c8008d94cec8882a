#version 450
// Depth of field, step 2: the tile map, one workgroup per tile of tile_size x tile_size pixels:
// r the largest |CoC| in the tile, g its closest view depth (the last row and column of tiles
// take what is left at the image's edge). The group's 64 invocations share the tile's pixels and
// reduce their partial results in shared memory: max and min are exact in any order, so the map
// is the one a single loop over the tile makes.
#extension GL_GOOGLE_include_directive : require
#include "dof/dof_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D depth_tex;
layout(set = 0, binding = 2, r16f) readonly uniform image2D coc_img;
layout(set = 0, binding = 3) writeonly uniform image2DArray tiles_img;  // layer 0

const uint kGroup = 64u;
shared vec2 g_partial[kGroup];  // per invocation: max |CoC|, closest depth

FG_LOOP(0, -1)  // the tile's pixels, a group's worth at a time
FG_LOOP(1, -1)  // the reduction's halvings (the compiler keeps it a loop: it has a barrier)

void main() {
  const ivec2 t = ivec2(gl_WorkGroupID.xy);
  const uint me = gl_LocalInvocationIndex;
  const ivec2 lo = t * u.tiles.x;
  const ivec2 hi = ivec2(t.x == tile_count().x - 1 ? full_size().x : lo.x + u.tiles.x,
                         t.y == tile_count().y - 1 ? full_size().y : lo.y + u.tiles.x);
  const ivec2 span = max(hi - lo, ivec2(0));
  const int n = span.x * span.y;
  float max_coc = 0.0, closest = 1e30;
  for (int i = int(me); FG_LOOP_ON(0) && i < n; i += int(kGroup)) {
    FG_TRIP(0);
    const ivec2 p = lo + ivec2(i % span.x, i / span.x);
    max_coc = max(max_coc, abs(imageLoad(coc_img, p).r));
    closest = min(closest, view_depth(texelFetch(depth_tex, p, 0).r));
  }
  g_partial[me] = vec2(max_coc, closest);
  memoryBarrierShared();
  barrier();
  for (uint s = kGroup / 2u; FG_LOOP_ON(1) && s > 0u; s >>= 1u) {
    FG_TRIP(1);
    if (me < s) {
      const vec2 a = g_partial[me], b = g_partial[me + s];
      g_partial[me] = vec2(max(a.x, b.x), min(a.y, b.y));
    }
    memoryBarrierShared();
    barrier();
  }
  if (me == 0u) imageStore(tiles_img, ivec3(t, 0), vec4(g_partial[0], 0.0, 0.0));
}
