// Hash-based random numbers for per-pixel, per-frame sampling: the same (pixel, frame, index)
// always gives the same numbers, on every device (integer arithmetic only until the last step).
#ifndef FG_COMMON_RANDOM_GLSL
#define FG_COMMON_RANDOM_GLSL

// PCG's output permutation on a 32-bit state (Jarzynski and Olano 2020, "Hash Functions for GPU
// Rendering").
uint pcg_hash(uint v) {
  const uint state = v * 747796405u + 2891336453u;
  const uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Two numbers in [0, 1) for sample `index` of `pixel` in `frame`.
vec2 random2(uvec2 pixel, uint frame, uint index) {
  uint h = pcg_hash(pixel.x + pcg_hash(pixel.y + pcg_hash(frame + pcg_hash(index))));
  const uint a = h;
  h = pcg_hash(h);
  return vec2(float(a >> 8u), float(h >> 8u)) * (1.0 / 16777216.0);
}

#endif
