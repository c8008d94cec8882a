// The scene's shading model, shared by scene.lighting and the probe capture so that what a probe
// sees is the lit colour the camera sees: Lambert diffuse for the dielectric part, a normalised
// Blinn-Phong lobe whose width follows roughness for the specular, a directional light and a
// uniform ambient. Any one space for the directions (unit vectors): n the normal, v towards the
// eye, l towards the light. Radiance in linear HDR units.
#ifndef FG_COMMON_LIT_SHADING_GLSL
#define FG_COMMON_LIT_SHADING_GLSL

#include "common/color.glsl"

// What a pixel with no surface shows: a dim sky.
vec3 sky_radiance(vec3 ambient) { return ambient * vec3(0.6, 0.75, 1.0); }

// The lit colour of a surface of perceptual `roughness_in`, base colour `base` and metalness
// `metal_in` (both clamped here, as the G-buffer's channels are read).
vec3 lit_shading(vec3 n, vec3 v, vec3 l, float roughness_in, vec3 base, float metal_in, vec3 light_color,
                 vec3 ambient) {
  const float roughness = clamp(roughness_in, 0.02, 1.0);
  const float metal = clamp(metal_in, 0.0, 1.0);
  const float ndl = max(dot(n, l), 0.0);
  const vec3 half_vec = normalize(l + v);
  const float shininess = 2.0 / max(roughness * roughness * roughness * roughness, 1e-4) - 2.0;
  const float spec = (shininess + 8.0) / 25.1327 * pow(max(dot(n, half_vec), 0.0), shininess);
  const vec3 f0 = mix(vec3(0.04), base, metal);
  const vec3 diffuse = base * (1.0 - metal);
  const vec3 color = (diffuse * (1.0 / 3.14159265) + f0 * spec) * light_color * ndl + ambient * (diffuse + f0 * 0.5);
  return finite_or_zero(color);
}

#endif
