// What the composite pass hands its shader, included by passes/composite/composite_vk.cpp and
// shaders/composite/composite.comp.
#ifndef FG_COMPOSITE_INTERFACE_H
#define FG_COMPOSITE_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

struct CompositePush {
  mat4 inv_proj;  // this frame's clip to view (jittered): view directions through pixel centres
  vec4 params;    // x: reflection_intensity, y: roughness where the fade starts, z: where it ends, w: unused
  ivec4 size;     // xy: the part of the images this frame covers (texels; below the largest render
                  // scale a part of them), zw unused
};
FG_CHECK_SIZE(CompositePush, 96)
FG_CHECK_OFFSET(CompositePush, params, 64)
FG_CHECK_OFFSET(CompositePush, size, 80)

// composite_probe.comp: the probe fallback (uniform buffer, binding 8).
FG_CONST(int, kCompositeProbeBox, 1)         // the probe has a box: parallax-correct its lookups
FG_CONST(int, kCompositeReflectionOut, 2)    // write the blended reflection term
struct CompositeProbeUniforms {
  mat4 inv_view;   // this frame's view to world
  vec4 position;   // xyz: the probe's position, world metres; w: the cube's mip count
  vec4 box_min;    // xyz: the probe's box, world metres
  vec4 box_max;
  ivec4 flags;     // x: kCompositeProbe* bits, y: distance-march steps (probe_steps)
};
FG_CHECK_SIZE(CompositeProbeUniforms, 128)
FG_CHECK_OFFSET(CompositeProbeUniforms, position, 64)
FG_CHECK_OFFSET(CompositeProbeUniforms, flags, 112)

FG_GPU_END

#endif
