#version 450
// G-buffer vertex stage. Positions in object space (metres); the rasteriser uses the jittered
// view-projection, motion uses the unjittered current and previous ones.
#extension GL_GOOGLE_include_directive : require
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

#include "scene/scene_interface.h"
layout(set = 0, binding = 0) uniform FrameBlock { GBufferFrame frame; };
layout(std430, set = 0, binding = 1) readonly buffer Objects { GBufferObject objects[]; };
layout(push_constant) uniform Push { uint index; } pc;

layout(location = 0) out vec3 v_normal_view;
layout(location = 1) out vec2 v_uv;
layout(location = 2) out vec4 v_clip;       // unjittered, this frame
layout(location = 3) out vec4 v_prev_clip;  // unjittered, last frame
layout(location = 4) out vec3 v_world;      // metres

void main() {
  const vec4 world = objects[pc.index].model * vec4(in_position, 1.0);
  gl_Position = frame.view_proj_jittered * world;
  v_clip = frame.view_proj * world;
  v_prev_clip = frame.prev_view_proj * (objects[pc.index].prev_model * vec4(in_position, 1.0));
  v_normal_view = transpose(inverse(mat3(frame.view * objects[pc.index].model))) * in_normal;
  v_uv = in_uv;
  v_world = world.xyz;
}
