// GGX microfacet helpers. Roughness is perceptual (the G-buffer's); alpha = roughness^2.
#ifndef FG_COMMON_GGX_GLSL
#define FG_COMMON_GGX_GLSL

// An orthonormal basis (t, b, n) around the unit vector n, without a singularity (Duff et al.
// 2017, "Building an Orthonormal Basis, Revisited").
void orthonormal_basis(vec3 n, out vec3 t, out vec3 b) {
  const float s = n.z >= 0.0 ? 1.0 : -1.0;
  const float a = -1.0 / (s + n.z);
  const float c = n.x * n.y * a;
  t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
  b = vec3(c, s + n.y * n.y * a, -n.y);
}

// A microfacet normal drawn from the distribution of normals visible from `ve` (Heitz 2018,
// "Sampling the GGX Distribution of Visible Normals"). `ve` is the unit direction towards the eye
// in the surface's tangent frame (z = normal), u two uniform numbers in [0, 1).
vec3 sample_ggx_vndf(vec3 ve, float alpha, vec2 u) {
  const vec3 vh = normalize(vec3(alpha * ve.x, alpha * ve.y, ve.z));
  const float len2 = vh.x * vh.x + vh.y * vh.y;
  const vec3 t1 = len2 > 0.0 ? vec3(-vh.y, vh.x, 0.0) * inversesqrt(len2) : vec3(1.0, 0.0, 0.0);
  const vec3 t2 = cross(vh, t1);
  const float r = sqrt(u.x);
  const float phi = 6.28318530718 * u.y;
  const float p1 = r * cos(phi);
  const float s = 0.5 * (1.0 + vh.z);
  const float p2 = mix(sqrt(max(1.0 - p1 * p1, 0.0)), r * sin(phi), s);
  const vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0)) * vh;
  return normalize(vec3(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0)));
}

// A reflection direction for the surface normal `n` seen along -`v` (v: unit, towards the eye),
// view space: the mirror direction for alpha below `mirror_alpha`, else the reflection about a
// GGX visible normal drawn with u.
vec3 sample_reflection(vec3 n, vec3 v, float alpha, vec2 u, float mirror_alpha) {
  if (alpha < mirror_alpha) return reflect(-v, n);
  vec3 t, b;
  orthonormal_basis(n, t, b);
  const vec3 ve = vec3(dot(v, t), dot(v, b), dot(v, n));
  const vec3 m = sample_ggx_vndf(ve, alpha, u);
  const vec3 h = m.x * t + m.y * b + m.z * n;
  return reflect(-v, h);
}

#endif
