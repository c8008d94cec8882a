// Cube-map texel directions in Vulkan's face order (+X, -X, +Y, -Y, +Z, -Z) and orientation: the
// inverse of the lookup a samplerCube does, for passes that write faces texel by texel.
#ifndef FG_PROBE_CUBE_GLSL
#define FG_PROBE_CUBE_GLSL

// The unit direction through `st` (in [0, 1]^2, t down the face's rows) of face `face`.
vec3 cube_direction(int face, vec2 st) {
  const vec2 c = st * 2.0 - 1.0;  // sc, tc over |major| = 1
  vec3 d;
  if (face == 0) d = vec3(1.0, -c.y, -c.x);
  else if (face == 1) d = vec3(-1.0, -c.y, c.x);
  else if (face == 2) d = vec3(c.x, 1.0, c.y);
  else if (face == 3) d = vec3(c.x, -1.0, -c.y);
  else if (face == 4) d = vec3(c.x, -c.y, 1.0);
  else d = vec3(-c.x, -c.y, -1.0);
  return normalize(d);
}

#endif
