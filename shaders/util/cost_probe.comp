#version 450
// The cost model's calibration (framegraph/vk/cost.cpp): the probe of common/cost.glsl outside
// any loop, where the compiler's estimate counts it once. Its cost inside a marked loop over its
// cost here is how many times the estimate assumed that loop's body runs.
#extension GL_GOOGLE_include_directive : require
#ifndef FG_COUNT_LOOPS
#define FG_COUNT_LOOPS
#endif
#include "common/cost.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

void main() {
  if (kFgProbe == 0) fg_probe();
}
