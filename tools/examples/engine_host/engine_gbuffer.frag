#version 450
// The example engine's own G-buffer, fragment stage: view-space normal and roughness, base colour
// and metalness, and motion in uv from last frame's position to this frame's (unjittered).
layout(location = 0) in vec3 v_normal_view;
layout(location = 1) in vec4 v_clip;
layout(location = 2) in vec4 v_prev_clip;

struct Object {
  mat4 model;
  mat4 prev_model;
  vec4 base_color;
  vec4 material;
};
layout(std430, set = 0, binding = 1) readonly buffer Objects { Object objects[]; };
layout(push_constant) uniform Push { uint index; } pc;

layout(location = 0) out vec4 out_normal;
layout(location = 1) out vec4 out_albedo;
layout(location = 2) out vec2 out_motion;

vec2 to_uv(vec4 clip) { return clip.xy / max(abs(clip.w), 1e-8) * sign(clip.w) * 0.5 + 0.5; }

void main() {
  vec3 n = normalize(v_normal_view);
  if (!gl_FrontFacing) n = -n;  // both faces are drawn; the back one faces the other way
  const Object o = objects[pc.index];
  out_normal = vec4(n, clamp(o.material.x, 0.0, 1.0));
  out_albedo = vec4(o.base_color.rgb, clamp(o.material.y, 0.0, 1.0));
  out_motion = to_uv(v_clip) - to_uv(v_prev_clip);
}
