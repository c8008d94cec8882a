// What the scene passes hand their shaders: the G-buffer's per-frame uniforms and per-object
// storage, and the lighting pass's push constants. Included by passes/scene/gbuffer_vk.cpp and by
// shaders/scene/*.
#ifndef FG_SCENE_INTERFACE_H
#define FG_SCENE_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// The G-buffer's uniform buffer (set 0, binding 0).
struct GBufferFrame {
  mat4 view;
  mat4 view_proj_jittered;  // what the rasteriser uses
  mat4 view_proj;           // unjittered, this frame (motion)
  mat4 prev_view_proj;      // unjittered, last frame (motion)
  vec4 size;                // width, height, 1 / width, 1 / height in pixels
  vec4 clip_plane;          // world (n, d): fragments with dot(n, x) + d below 1 mm are dropped; 0: none
  vec4 flags;               // x: 1 when the view is mirrored (triangles' facing flips)
  vec4 sampling;            // x: LOD bias of the material textures, log2 texels (negative sharpens)
};
FG_CHECK_SIZE(GBufferFrame, 320)
FG_CHECK_OFFSET(GBufferFrame, size, 256)
FG_CHECK_OFFSET(GBufferFrame, clip_plane, 272)
FG_CHECK_OFFSET(GBufferFrame, flags, 288)
FG_CHECK_OFFSET(GBufferFrame, sampling, 304)

// One drawn object (set 0, binding 1: an array indexed by the push constant).
struct GBufferObject {
  mat4 model;
  mat4 prev_model;  // equal to model when object motion is off
  vec4 base_color;
  vec4 material;  // roughness, metalness
};
FG_CHECK_SIZE(GBufferObject, 160)
FG_CHECK_OFFSET(GBufferObject, base_color, 128)
FG_CHECK_OFFSET(GBufferObject, material, 144)

struct LightingPush {
  mat4 inv_proj;
  vec4 light_dir;    // xyz: unit direction towards the light, view space
  vec4 light_color;  // rgb: radiance scale times intensity
  vec4 ambient;      // rgb: ambient term; w unused
  vec4 size;         // xy: the texels this frame covers (below the largest render scale, part of the images)
};
FG_CHECK_SIZE(LightingPush, 128)
FG_CHECK_OFFSET(LightingPush, light_dir, 64)
FG_CHECK_OFFSET(LightingPush, ambient, 96)

FG_GPU_END

#endif
