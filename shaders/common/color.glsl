// Colour helpers shared by passes. Inputs are linear RGB unless a name says otherwise.
#ifndef FG_COMMON_COLOR_GLSL
#define FG_COMMON_COLOR_GLSL

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// Linear [0, 1] to the sRGB transfer curve, per channel.
vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

// Non-finite values become zero, so one bad texel cannot poison a neighbourhood.
vec3 finite_or_zero(vec3 c) {
  return vec3(isnan(c.x) || isinf(c.x) ? 0.0 : c.x, isnan(c.y) || isinf(c.y) ? 0.0 : c.y,
              isnan(c.z) || isinf(c.z) ? 0.0 : c.z);
}

#endif
