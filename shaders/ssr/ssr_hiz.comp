#version 450
// ssr.hiz: the reflected ray traversed through the Hi-Z pyramid (hiz.build: each texel holds the
// closest reverse-Z depth of its footprint). The ray is a straight line in (pixel x, pixel y,
// reverse-Z depth): a projective map keeps lines straight. At each step the ray either crosses
// the current cell (it stays in front of the cell's closest depth: go up a level) or dips to that
// depth inside the cell (go down a level); at level 0 a sample behind the surface is a hit unless
// it is more than `thickness` behind it, in which case the march goes on past that texel.
// Crossings move a little past the boundary on the axis crossed only, so a ray never sticks on a
// cell edge; the last cell of each level reaches the screen's edge, as hiz.build covers odd sizes.
#extension GL_GOOGLE_include_directive : require
#include "ssr/ssr_common.glsl"

layout(set = 0, binding = 4) uniform sampler2D hiz_tex;  // r: closest reverse-Z depth, every mip

// A level's size in cells, by Vulkan's mip rule on the screen's size (which the pyramid has).
// Computed, not queried: textureSize with a level that differs between invocations is not
// reliable on every driver (lavapipe answers with one invocation's level for all).
ivec2 level_size(int level) { return max(screen_size() >> level, ivec2(1)); }

// Where the ray leaves the cell `cell` of `level`: x the parameter at the boundary, y the
// parameter a hundredth of a pixel past it on the axis crossed only (so the next cell is the
// neighbour whatever the rounding, and the ray does not drift on the other axis).
vec2 cell_exit(vec3 s, vec3 d, ivec2 cell, int level, ivec2 size) {
  const float cs = float(1 << level);
  const ivec2 cells = level_size(level);
  vec2 lo = vec2(cell) * cs;
  vec2 hi = vec2(cell + 1) * cs;
  // The last cell of a level covers the rest of the screen.
  if (cell.x == cells.x - 1) hi.x = float(size.x);
  if (cell.y == cells.y - 1) hi.y = float(size.y);
  const vec2 dir = vec2(d.x > 0.0 ? 1.0 : -1.0, d.y > 0.0 ? 1.0 : -1.0);
  const vec2 bound = vec2(d.x > 0.0 ? hi.x : lo.x, d.y > 0.0 ? hi.y : lo.y);
  const vec2 t = vec2(abs(d.x) > 1e-8 ? (bound.x - s.x) / d.x : 1e30, abs(d.y) > 1e-8 ? (bound.y - s.y) / d.y : 1e30);
  const vec2 past = vec2(abs(d.x) > 1e-8 ? (bound.x + 0.01 * dir.x - s.x) / d.x : 1e30,
                         abs(d.y) > 1e-8 ? (bound.y + 0.01 * dir.y - s.y) / d.y : 1e30);
  return t.x < t.y ? vec2(t.x, past.x) : vec2(t.y, past.y);
}

ivec2 cell_of(vec2 px, int level) {
  return min(ivec2(floor(px)) >> level, level_size(level) - 1);
}

FG_LOOP(1, 0)  // the walk, in the rays' loop

bool trace(vec3 origin, vec3 dir, float offset, out vec2 hit_px, out vec3 hit_view) {
  hit_px = vec2(0.0);
  hit_view = vec3(0.0);
  const float len = ray_length_limit(origin, dir);
  if (len <= 0.0) return false;
  const ivec2 size = screen_size();
  const vec3 s = vec3(project(origin).xy, project(origin).z);
  const vec3 e = project(origin + dir * len);
  const vec3 d = e - s;  // t in [0, 1] spans the ray
  if (dot(d.xy, d.xy) < 1e-8) return false;
  const int levels = u.hiz.y;
  const int top = levels - 1;
  // Start where the ray leaves its own pixel, plus a jittered fraction of a pixel.
  const float per_pixel = 1.0 / max(abs(d.x), abs(d.y));
  float t = cell_exit(s, d, ivec2(floor(s.xy)), 0, size).y + offset * per_pixel;
  int level = clamp(u.hiz.x, 0, top);
  for (int i = 0; FG_LOOP_ON(1) && i < u.counts.x; ++i) {
    FG_TRIP(1);
    if (t > 1.0) return false;
    const vec3 pos = s + d * t;
    if (any(lessThan(pos.xy, vec2(0.0))) || any(greaterThanEqual(pos.xy, vec2(size)))) return false;
    const ivec2 cell = cell_of(pos.xy, level);
    const float closest = texelFetch(hiz_tex, cell, level).r;
    const vec2 exit = cell_exit(s, d, cell, level, size);
    const float t_cell = exit.x;
    if (pos.z > closest) {
      // In front of everything in this cell. Moving away from the camera (depth decreasing), the
      // ray may reach the cell's closest depth before it leaves the cell.
      const float t_depth = d.z < 0.0 ? (closest - s.z) / d.z : 1e30;
      if (t_depth < t_cell) {
        t = max(t_depth, t);
        if (level == 0) {  // the ray reaches this texel's surface inside the texel: a hit
          const vec3 at = s + d * t;
          hit_px = at.xy;
          hit_view = view_position(at.xy, at.z);
          return true;
        }
        --level;
      } else {
        t = exit.y;
        level = min(level + 1, top);
      }
      continue;
    }
    if (level > 0) {  // at or behind the cell's closest depth: look closer
      --level;
      continue;
    }
    // Level 0: behind this texel's surface. A hit unless the surface is thinner than the gap.
    const float surface = texelFetch(depth_tex, ivec2(floor(pos.xy)), 0).r;
    if (surface > 0.0 && view_z(surface) - view_z(pos.z) <= u.ray.x) {
      hit_px = pos.xy;
      hit_view = view_position(pos.xy, pos.z);
      return true;
    }
    t = exit.y;
  }
  return false;
}

#define FG_SSR_MAIN
#include "ssr/ssr_common.glsl"
