// A workgroup's tile in shared memory, for passes that read a neighbourhood around each pixel
// (TAA's 3x3 and 5x5 footprints; DoF gathers, reflection resolves and median filters alike). Each
// workgroup loads its pixels plus an apron of FG_TILE_APRON texels on every side once, cooperatively,
// and every invocation then reads its neighbours from shared memory instead of fetching them again:
// a 3x3 neighbourhood costs (8 + 2)^2 / 64 = 1.6 loads per pixel instead of 9.
//
// The includer defines, before including this file:
//   FG_TILE_GROUP_X, FG_TILE_GROUP_Y  the workgroup size (also used in its local_size layout)
//   FG_TILE_APRON                     texels beyond the workgroup on each side
//   FG_TILE_TYPE                      what one tile texel holds (float, vec2, vec4...)
//   FG_TILE_TYPE fg_tile_fetch(ivec2 p)  the value for pixel p, which may lie outside the image
//                                     (clamp there, or return a border value)
// and calls fg_tile_load() from every invocation of the group before any of them returns (it
// holds a barrier). fg_tile_at(p) then reads pixel p, which must lie within the apron of the
// invocation's workgroup.
#ifndef FG_COMMON_TILE_GLSL
#define FG_COMMON_TILE_GLSL
#include "common/cost.glsl"
FG_LOOP(7, -1)  // the tile load, one or two trips by the invocation's index

const int kFgTileW = FG_TILE_GROUP_X + 2 * FG_TILE_APRON;
const int kFgTileH = FG_TILE_GROUP_Y + 2 * FG_TILE_APRON;
shared FG_TILE_TYPE fg_tile[kFgTileW * kFgTileH];

// The pixel held by the tile's first texel.
ivec2 fg_tile_origin() {
  return ivec2(gl_WorkGroupID.xy) * ivec2(FG_TILE_GROUP_X, FG_TILE_GROUP_Y) - ivec2(FG_TILE_APRON);
}

void fg_tile_load() {
  const ivec2 origin = fg_tile_origin();
  for (int i = int(gl_LocalInvocationIndex); FG_LOOP_ON(7) && i < kFgTileW * kFgTileH;
       i += FG_TILE_GROUP_X * FG_TILE_GROUP_Y) {
    FG_TRIP(7);
    fg_tile[i] = fg_tile_fetch(origin + ivec2(i % kFgTileW, i / kFgTileW));
  }
  memoryBarrierShared();
  barrier();
}

FG_TILE_TYPE fg_tile_at(ivec2 p) {
  const ivec2 t = p - fg_tile_origin();
  return fg_tile[t.y * kFgTileW + t.x];
}

#endif
