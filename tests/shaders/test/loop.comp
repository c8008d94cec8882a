#version 450
// A loop of known trips for the cost model's tests: `trips` per invocation, or (by_lane) one
// more than the invocation's index in its workgroup, so a wave's most is its last invocation's.
#extension GL_GOOGLE_include_directive : require
#include "common/cost.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, r32f) writeonly uniform image2D dst;
layout(push_constant) uniform Push { float trips; float by_lane; } pc;

FG_LOOP(0, -1)

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(dst)))) return;
  const int n = pc.by_lane > 0.5 ? int(gl_LocalInvocationIndex) + 1 : int(pc.trips);
  float s = float(p.x) * 0.01;
  for (int i = 0; FG_LOOP_ON(0) && i < n; ++i) {
    FG_TRIP(0);
    s = sin(s) * 1.3 + cos(s * float(i));
  }
  imageStore(dst, p, vec4(s));
}
