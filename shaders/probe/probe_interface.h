// What the probe passes hand their shaders, included by passes/probe/*_vk.cpp and shaders/probe/*.
// Cube faces are in Vulkan's order (+X, -X, +Y, -Y, +Z, -Z) and orientation.
#ifndef FG_PROBE_INTERFACE_H
#define FG_PROBE_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// probe.capture: per face and object (push constants).
struct CapturePush {
  mat4 face_clip;  // world to this face's clip space (reverse-Z, 90 degrees, from the probe)
  vec4 eye;        // xyz: the probe's position, world metres
  ivec4 index;     // x: the object's index into the object buffer
};
FG_CHECK_SIZE(CapturePush, 96)
FG_CHECK_OFFSET(CapturePush, eye, 64)
FG_CHECK_OFFSET(CapturePush, index, 80)

// probe.capture: the light (uniform buffer, set 0 binding 0).
struct CaptureLight {
  vec4 light_dir;    // xyz: unit direction towards the light, world space
  vec4 light_color;  // rgb: radiance scale times intensity
  vec4 ambient;      // rgb: ambient term
};
FG_CHECK_SIZE(CaptureLight, 48)
FG_CHECK_OFFSET(CaptureLight, ambient, 32)

// probe.capture: one drawn object (set 0 binding 1, indexed by CapturePush::index).
struct CaptureObject {
  mat4 model;
  vec4 base_color;
  vec4 material;  // x: roughness, y: metalness
};
FG_CHECK_SIZE(CaptureObject, 96)
FG_CHECK_OFFSET(CaptureObject, material, 80)

// probe.prefilter: one mip of the output.
struct PrefilterPush {
  ivec4 counts;  // x: the mip's face size in texels, y: samples, z: the mip, w: unused
  vec4 params;   // x: perceptual roughness of this mip, y: source face size in texels
};
FG_CHECK_SIZE(PrefilterPush, 32)
FG_CHECK_OFFSET(PrefilterPush, params, 16)

// probe.brdf_lut.
struct BrdfLutPush {
  ivec4 counts;  // x: samples
};
FG_CHECK_SIZE(BrdfLutPush, 16)

FG_GPU_END

#endif
