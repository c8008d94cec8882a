#version 450
// probe.capture's vertex stage: object space to world (metres), then to one cube face's clip space.
#extension GL_GOOGLE_include_directive : require
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

#include "probe/probe_interface.h"
layout(std430, set = 0, binding = 1) readonly buffer Objects { CaptureObject objects[]; };
layout(push_constant) uniform Push { CapturePush pc; };

layout(location = 0) out vec3 v_normal;  // world
layout(location = 1) out vec2 v_uv;
layout(location = 2) out vec3 v_world;   // metres

void main() {
  const mat4 model = objects[pc.index.x].model;
  const vec4 world = model * vec4(in_position, 1.0);
  gl_Position = pc.face_clip * world;
  v_normal = transpose(inverse(mat3(model))) * in_normal;
  v_uv = in_uv;
  v_world = world.xyz;
}
