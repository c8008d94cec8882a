// Reading the tile map at a full-resolution position: point (the tile holding it) or linear
// (bilinear between tile centres, as the document samples it). The includer declares
// `tiles_img`, rg32f, layered: layer 0 the tiles, layer 1 their 3x3 dilation.
#ifndef FG_DOF_TILES_READ_GLSL
#define FG_DOF_TILES_READ_GLSL

vec2 tile_texel(ivec2 t, int layer) {
  return imageLoad(tiles_img, ivec3(clamp(t, ivec2(0), tile_count() - 1), layer)).rg;
}

// `precise` and the mixes written out: the CPU reference does the same float operations in the
// same order, so a gather radius read from here is bit for bit the one it computes.
vec2 tile_at(vec2 pos, int layer, int sampling) {
  precise const vec2 t = pos * u.depth.w;  // 1 / tile size, from the host
  if (sampling == kDofTilePoint) return tile_texel(ivec2(floor(t)), layer);
  precise const vec2 s = t - 0.5;
  const ivec2 i = ivec2(floor(s));
  precise const vec2 f = s - vec2(i);
  const vec2 a = tile_texel(i, layer), b = tile_texel(i + ivec2(1, 0), layer);
  const vec2 c = tile_texel(i + ivec2(0, 1), layer), d = tile_texel(i + ivec2(1, 1), layer);
  precise const vec2 top = a + (b - a) * f.x;
  precise const vec2 bottom = c + (d - c) * f.x;
  precise const vec2 v = top + (bottom - top) * f.y;
  return v;
}

#endif
