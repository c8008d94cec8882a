#version 450
// Extended Reinhard (Reinhard et al. 2002, with a white point): exposure in EV stops, then
// c (1 + c / white^2) / (1 + c), per colour channel or on the luminance with the colour's
// chroma kept, then the sRGB transfer curve. Values at or above `white` map to 1.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1) writeonly uniform image2D dst;
layout(push_constant) uniform Push {
  float exposure_scale;  // 2^exposure
  float inv_white_sq;    // 1 / white^2
  int luminance;         // 0: per channel, 1: on the Rec. 709 luminance
} pc;

float curve(float c) { return c * (1.0 + c * pc.inv_white_sq) / (1.0 + c); }

float srgb(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = imageSize(dst);
  if (any(greaterThanEqual(p, size))) return;
  vec3 c = texelFetch(src, p, 0).rgb;
  if (any(isnan(c)) || any(isinf(c))) c = vec3(0.0);
  c = max(c, vec3(0.0)) * pc.exposure_scale;
  if (pc.luminance != 0) {
    const float y = dot(c, vec3(0.2126, 0.7152, 0.0722));
    c = y > 0.0 ? c * (curve(y) / y) : vec3(0.0);
  } else {
    c = vec3(curve(c.r), curve(c.g), curve(c.b));
  }
  imageStore(dst, p, vec4(srgb(c.r), srgb(c.g), srgb(c.b), 1.0));
}
