// The reprojection methods of reflect.reproject, on the bindings, uniforms and method() /
// ray_vectors() reproject.comp declares. Each returns the vector (pixels) from this pixel to where its reflection was last
// frame, and whether the method held (false: it fell back to the surface motion vector).
#ifndef FG_REPROJECT_METHODS_GLSL
#define FG_REPROJECT_METHODS_GLSL
#include "common/cost.glsl"

const float kPlaneEpsilon = 1e-4;  // metres: d0 + d1 below this is a degenerate plane solve
const float kConsistency = 0.05;   // last frame's point may be this far from this frame's, relative to its distance

int rays() { return textureSize(hit_tex, 0).z; }

FG_LOOP(0, 7)   // resolve()'s rays; clamped, in the tile load (common/tile.glsl's loop 7)
FG_LOOP(1, -1)  // reprojection_vector()'s rays

// The world point at `pixel` (continuous) and reverse-Z `depth` through the clip-to-world `inv_vp`.
vec3 world_at(mat4 inv_vp, vec2 pixel, float depth) {
  const vec2 ndc = pixel * u.size.zw * 2.0 - 1.0;
  const vec4 h = inv_vp * vec4(ndc, depth, 1.0);
  return h.xyz / h.w;
}

// Last frame's pixel (unjittered) of a world point (w = 1) or direction (w = 0); false behind
// the camera.
bool prev_pixel(vec4 x, out vec2 px) {
  const vec4 c = u.prev_view_proj * x;
  px = vec2(0.0);
  if (c.w <= 1e-6) return false;
  px = (c.xy / c.w * 0.5 + 0.5) * u.size.xy;
  return true;
}

// Where the point pixel p sampled (its centre, drawn with this frame's jitter) is without jitter:
// the position motion vectors and history are measured from. Vectors go from here.
vec2 unjittered(ivec2 p) { return vec2(p) + 0.5 - u.jitter.xy; }

bool inside(vec2 px) { return all(greaterThanEqual(px, vec2(0.0))) && all(lessThan(px, u.size.xy)); }

vec2 motion_at(ivec2 t) { return texelFetch(motion_tex, clamp(t, ivec2(0), ivec2(u.size.xy) - 1), 0).xy; }

// This frame's reflection of pixel q, premultiplied by confidence.
vec4 resolve(ivec2 q) {
  vec4 sum = vec4(0.0);
  const int n = rays();
  for (int r = 0; FG_LOOP_ON(0) && r < n; ++r) {
    FG_TRIP(0);
    const vec4 h = texelFetch(hit_tex, ivec3(q, r), 0);
    if (!(h.z > 0.0)) continue;
    const ivec2 at = clamp(ivec2(floor(h.xy * u.size.xy)), ivec2(0), ivec2(u.size.xy) - 1);
    vec3 c = texelFetch(color_tex, at, 0).rgb;
    if (any(isnan(c)) || any(isinf(c))) c = vec3(0.0);
    const float w = min(h.z, 1.0);
    sum += vec4(c * w, w);
  }
  return sum / float(max(n, 1));
}

// Last frame's depth at `pixel` (continuous): bilinear in reverse-Z over the 2x2 texels around it
// (exact on any plane, as reverse-Z depth is affine in screen space), or the texel that holds
// `pixel` where those four disagree by more than 5 % (a silhouette: do not blend two surfaces).
// 0 where any of them is sky.
float depth_history_at(vec2 pixel) {
  const vec2 t = pixel - 0.5;
  const ivec2 i = ivec2(floor(t));
  const vec2 f = t - vec2(i);
  const ivec2 last = ivec2(u.size.xy) - 1;
  const float d00 = texelFetch(depth_history_tex, clamp(i, ivec2(0), last), 0).r;
  const float d10 = texelFetch(depth_history_tex, clamp(i + ivec2(1, 0), ivec2(0), last), 0).r;
  const float d01 = texelFetch(depth_history_tex, clamp(i + ivec2(0, 1), ivec2(0), last), 0).r;
  const float d11 = texelFetch(depth_history_tex, clamp(i + ivec2(1, 1), ivec2(0), last), 0).r;
  const float lo = min(min(d00, d10), min(d01, d11)), hi = max(max(d00, d10), max(d01, d11));
  if (!(lo > 0.0)) return 0.0;
  if (hi > lo * 1.05) return texelFetch(depth_history_tex, clamp(ivec2(floor(pixel)), ivec2(0), last), 0).r;
  return mix(mix(d00, d10, f.x), mix(d01, d11, f.x), f.y);
}

// The origin document's exact method, for one ray whose hit is at `hit` (pixels, in texel `hp`):
//  1-2. the incidence point moved by its own motion vector ms; 3. rebuilt as v1 from last frame's
//  depth; 4-6. the reflected point moved by its motion mr and rebuilt as p1 the same way; 7. the
//  surface normal n1 (this frame's, turned to world space); 8. last frame's eye and p1 projected
//  onto the plane (n1, v1), at distances d0 and d1; 9. the mirror point r on the plane between the
//  projections, at d1 / (d0 + d1) of the way from projected p1 to projected eye (similar
//  triangles); 10. r through last frame's view-projection. Added to the document's steps: the
//  points rebuilt from last frame's depth must lie near this frame's (else motion crossed a
//  silhouette), and a degenerate plane falls back to the surface vector.
bool depth_history_vector(ivec2 p, vec2 hit, ivec2 hp, vec3 v0, vec3 n_world, out vec2 v) {
  v = vec2(0.0);
  if ((u.modes.w & kReprojectDepthHistoryValid) == 0) return false;
  const vec2 here = unjittered(p);
  const vec2 inc_prev = here + motion_at(p);
  const vec2 hit_prev = hit - u.jitter.xy + motion_at(hp);
  if (!inside(inc_prev) || !inside(hit_prev)) return false;
  // Last frame's depth was drawn with last frame's jitter.
  const float di = depth_history_at(inc_prev + u.jitter.zw), dh = depth_history_at(hit_prev + u.jitter.zw);
  if (!(di > 0.0) || !(dh > 0.0)) return false;
  // Each rebuilt where it was last frame (sub-pixel), with last frame's depth there.
  const vec3 v1 = world_at(u.prev_inv_view_proj, inc_prev, di);
  const vec3 p1 = world_at(u.prev_inv_view_proj, hit_prev, dh);
  // Last frame's points must be this frame's, moved a little: where motion leads across a
  // silhouette, last frame's depth there is another surface's, and the solve would be wild.
  const float dp = texelFetch(depth_tex, hp, 0).r;
  const vec3 p0 = world_at(u.inv_view_proj, vec2(hp) + 0.5, dp);
  if (distance(p1, p0) > kConsistency * distance(p0, u.eye.xyz) ||
      distance(v1, v0) > kConsistency * distance(v0, u.eye.xyz))
    return false;
  const vec3 n1 = n_world;
  const vec3 e = u.prev_eye.xyz;
  const float d0 = dot(e - v1, n1), d1 = dot(p1 - v1, n1);
  // Eye and reflected point must both be in front of the plane, and not both on it.
  if (d0 < 0.0 || d1 < 0.0 || d0 + d1 < kPlaneEpsilon) return false;
  const vec3 e_on = e - d0 * n1, p_on = p1 - d1 * n1;
  const vec3 r = p_on + (e_on - p_on) * (d1 / (d0 + d1));
  vec2 px;
  if (!prev_pixel(vec4(r, 1.0), px)) return false;
  v = px - here;
  return true;
}

// The document's three candidates for one ray of length `len` hitting pixel `hp` from the
// incidence point `v0` (world), each the vector that is right under one kind of motion: camera
// rotation (the surface's own motion vector: under a pure rotation every point moves alike, its
// reflection included), camera translation (the motion of the reflection's virtual point, the view
// ray extended by the ray length: exact for a planar mirror under any camera motion), and object
// motion (the motion vector at the hit). The smallest wins.
bool candidates_vector(ivec2 p, ivec2 hp, vec3 v0, float len, out vec2 v) {
  const vec2 here = unjittered(p);
  const vec3 to = v0 - u.eye.xyz;
  const float dist = length(to);
  v = motion_at(p);  // camera rotation
  if (!(dist > 0.0)) return false;
  const vec2 object = motion_at(hp);
  if (dot(object, object) < dot(v, v)) v = object;
  vec2 px;
  if (prev_pixel(vec4(u.eye.xyz + to / dist * (dist + len), 1.0), px) && dot(px - here, px - here) < dot(v, v))
    v = px - here;  // camera translation
  return true;
}

// The published follow-up's four candidates: the motion at the incidence point and at the hit,
// and each scaled by saturate(1 - len * k) (parallax correction). The smallest wins.
bool parallax_candidates_vector(ivec2 p, ivec2 hp, float len, out vec2 v) {
  const vec2 ms = motion_at(p), mr = motion_at(hp);
  const float f = clamp(1.0 - len * u.params.z, 0.0, 1.0);
  v = ms;
  if (dot(mr, mr) < dot(v, v)) v = mr;
  if (dot(ms * f, ms * f) < dot(v, v)) v = ms * f;
  if (dot(mr * f, mr * f) < dot(v, v)) v = mr * f;
  return true;
}

// The vector from pixel p to its reflection last frame: the chosen method per successful ray,
// then averaged over those rays (or the first taken). `held` is false when no ray hit or the
// method fell back to the surface motion for every ray.
vec2 reprojection_vector(ivec2 p, out bool held) {
  const vec2 surface = motion_at(p);
  held = false;
  if (method() == kReprojectSurface) {
    held = true;
    return surface;
  }
  const float depth = texelFetch(depth_tex, p, 0).r;
  if (!(depth > 0.0)) return surface;
  const vec3 v0 = world_at(u.inv_view_proj, vec2(p) + 0.5, depth);
  const vec3 nv = texelFetch(normal_tex, p, 0).xyz;
  const vec3 n_world = dot(nv, nv) > 0.0 ? normalize(transpose(mat3(u.view)) * nv) : vec3(0.0, 1.0, 0.0);
  vec2 sum = vec2(0.0);
  int count = 0;
  const int n = rays();
  for (int r = 0; FG_LOOP_ON(1) && r < n; ++r) {
    FG_TRIP(1);
    const vec4 h = texelFetch(hit_tex, ivec3(p, r), 0);
    if (!(h.z > 0.0)) continue;
    const ivec2 hp = clamp(ivec2(floor(h.xy * u.size.xy)), ivec2(0), ivec2(u.size.xy) - 1);
    vec2 v;
    bool ok;
    if (method() == kReprojectDepthHistory) ok = depth_history_vector(p, h.xy * u.size.xy, hp, v0, n_world, v);
    else if (method() == kReprojectCandidates) ok = candidates_vector(p, hp, v0, h.w, v);
    else ok = parallax_candidates_vector(p, hp, h.w, v);
    if (!ok) v = surface;
    held = held || ok;
    sum += v;
    ++count;
    if (ray_vectors() == kRayVectorsFirst) break;
  }
  return count > 0 ? sum / float(count) : surface;
}

#endif
