#version 450
// The example engine's own G-buffer, vertex stage. Its conventions are not the graph's: clip
// depth is forward ([0, 1], 0 at the near plane), and motion goes from last frame's uv to this
// frame's. Positions in object space (metres), vertices as fg::scene::Vertex lays them out.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(set = 0, binding = 0) uniform Frame {
  mat4 view;
  mat4 view_proj_jittered;  // what the rasteriser uses
  mat4 view_proj;           // unjittered, for motion
  mat4 prev_view_proj;      // last frame's, unjittered
} frame;
struct Object {
  mat4 model;
  mat4 prev_model;
  vec4 base_color;  // linear rgb, a
  vec4 material;    // roughness, metalness
};
layout(std430, set = 0, binding = 1) readonly buffer Objects { Object objects[]; };
layout(push_constant) uniform Push { uint index; } pc;

layout(location = 0) out vec3 v_normal_view;
layout(location = 1) out vec4 v_clip;
layout(location = 2) out vec4 v_prev_clip;

void main() {
  const Object o = objects[pc.index];
  const vec4 world = o.model * vec4(in_position, 1.0);
  gl_Position = frame.view_proj_jittered * world;
  v_clip = frame.view_proj * world;
  v_prev_clip = frame.prev_view_proj * (o.prev_model * vec4(in_position, 1.0));
  v_normal_view = transpose(inverse(mat3(frame.view * o.model))) * in_normal;
}
