// The split-sum approximation of image-based GGX specular (Karis 2013): the prefiltered radiance
// with the assumption N = V = R, and the directional albedo as a scale and bias of F0. Roughness
// is perceptual (the G-buffer's); alpha = roughness^2. Shared by the probe passes and by their
// CPU references (tests/vulkan/probe_reference.hpp), which follow the same steps.
#ifndef FG_COMMON_SPLIT_SUM_GLSL
#define FG_COMMON_SPLIT_SUM_GLSL

// Point i of n of the Hammersley set in [0, 1)^2.
vec2 hammersley(uint i, uint n) { return vec2((float(i) + 0.5) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10); }

// A half vector drawn from the GGX distribution of normals (D(h) cos(h)) about +z, for u in [0, 1)^2.
vec3 ggx_half_vector(vec2 u, float alpha) {
  const float a2 = alpha * alpha;
  const float cos_t = sqrt(max((1.0 - u.y) / (1.0 + (a2 - 1.0) * u.y), 0.0));
  const float sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
  const float phi = 6.28318530718 * u.x;
  return vec3(sin_t * cos(phi), sin_t * sin(phi), cos_t);
}

// Smith's masking-shadowing for GGX with Schlick's approximation, k = alpha / 2 (image lighting).
float smith_ggx_ibl(float n_dot_v, float n_dot_l, float alpha) {
  const float k = alpha * 0.5;
  return n_dot_v / max(n_dot_v * (1.0 - k) + k, 1e-6) * n_dot_l / max(n_dot_l * (1.0 - k) + k, 1e-6);
}

#endif
