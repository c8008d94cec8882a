// G-buffer fragment stage: view-space normal + roughness, base colour + metalness, and motion in
// pixels = (pixel last frame) - (pixel this frame), both unjittered. A motion target with a third
// channel also gets this surface point's reverse-Z depth last frame (two-channel targets drop it),
// so temporal passes can tell a disocclusion from the depth change of a surface under motion.
layout(location = 0) in vec3 v_normal_view;
layout(location = 1) in vec2 v_uv;
layout(location = 2) in vec4 v_clip;
layout(location = 3) in vec4 v_prev_clip;
layout(location = 4) in vec3 v_world;

#include "scene/scene_interface.h"
layout(set = 0, binding = 0) uniform FrameBlock { GBufferFrame frame; };
layout(std430, set = 0, binding = 1) readonly buffer Objects { GBufferObject objects[]; };
layout(push_constant) uniform Push { uint index; } pc;

layout(set = 1, binding = 0) uniform sampler2D base_color_tex;   // sRGB view: sampled as linear
layout(set = 1, binding = 1) uniform sampler2D metal_rough_tex;  // G roughness, B metalness

layout(location = 0) out vec4 out_normal;
layout(location = 1) out vec4 out_albedo;
#ifndef FG_GBUFFER_NO_MOTION
layout(location = 2) out vec4 out_motion;
#endif

vec2 to_pixels(vec4 clip) { return (clip.xy / max(abs(clip.w), 1e-8) * sign(clip.w) * 0.5 + 0.5) * frame.size.xy; }

void main() {
  // The mirror ground truth draws only what lies in front of the mirror plane.
  if (dot(frame.clip_plane.xyz, frame.clip_plane.xyz) > 0.0 && dot(frame.clip_plane.xyz, v_world) + frame.clip_plane.w < 1e-3)
    discard;
  vec3 n = normalize(v_normal_view);
  const bool front = gl_FrontFacing != (frame.flags.x > 0.5);  // a mirrored view flips the winding
  if (!front) n = -n;
  // Trilinear with the frame's bias added to the level the derivatives pick: an upscaler's negative
  // bias keeps texture detail at the sharpness of the display rather than of the render.
  const float lod_bias = frame.sampling.x;
  const vec4 mr = texture(metal_rough_tex, v_uv, lod_bias);
  const vec4 base = objects[pc.index].base_color * texture(base_color_tex, v_uv, lod_bias);
  out_normal = vec4(n, clamp(objects[pc.index].material.x * mr.g, 0.0, 1.0));
  out_albedo = vec4(base.rgb, clamp(objects[pc.index].material.y * mr.b, 0.0, 1.0));
#ifndef FG_GBUFFER_NO_MOTION
  out_motion = vec4(to_pixels(v_prev_clip) - to_pixels(v_clip), v_prev_clip.z / v_prev_clip.w, 0.0);
#endif
}
