#version 450
// view.convert: an engine's depth and motion to the internal conventions, pixel for pixel.
// Depth: reverse-Z in [0, 1] (1 near, 0 far), an affine map of the engine's NDC depth. Motion:
// pixels, from this frame's pixel to last frame's, a scale per axis of the stored vector (units,
// direction, the engine's own scale and sign). Non-finite inputs are written as they come: the
// passes that read them treat them as invalid.
#extension GL_GOOGLE_include_directive : require
#include "view/view_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth_in;
layout(set = 0, binding = 1) uniform sampler2D motion_in;
layout(set = 0, binding = 2) writeonly uniform image2D depth_out;
layout(set = 0, binding = 3) writeonly uniform image2D motion_out;
layout(push_constant) uniform PushBlock { ViewConvertPush pc; };

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (all(lessThan(p, imageSize(depth_out)))) {
    const float d = texelFetch(depth_in, p, 0).r;
    imageStore(depth_out, p, vec4(pc.depth_scale * d + pc.depth_offset, 0.0, 0.0, 0.0));
  }
  if (all(lessThan(p, imageSize(motion_out)))) {
    const vec4 m = texelFetch(motion_in, p, 0);
    const float prev_depth = pc.motion_depth != 0 ? pc.depth_scale * m.z + pc.depth_offset : m.z;
    imageStore(motion_out, p, vec4(pc.motion_scale * m.xy, prev_depth, 0.0));
  }
}
