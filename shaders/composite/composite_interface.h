// What the composite pass hands its shader, included by passes/composite/composite_vk.cpp and
// shaders/composite/composite.comp.
#ifndef FG_COMPOSITE_INTERFACE_H
#define FG_COMPOSITE_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

struct CompositePush {
  mat4 inv_proj;  // this frame's clip to view (jittered): view directions through pixel centres
  vec4 params;    // x: reflection_intensity, y: roughness where the fade starts, z: where it ends, w: unused
};
FG_CHECK_SIZE(CompositePush, 80)
FG_CHECK_OFFSET(CompositePush, params, 64)

FG_GPU_END

#endif
