// What view.convert hands its shader, included by passes/view/view_vk.cpp and by
// shaders/view/convert.comp.
#ifndef FG_VIEW_INTERFACE_H
#define FG_VIEW_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

struct ViewConvertPush {
  vec2 motion_scale;  // internal motion (pixels, current to previous) = motion_scale * stored
  float depth_scale;  // internal depth (reverse-Z, [0, 1]) = depth_scale * stored + depth_offset
  float depth_offset;
  int motion_depth;  // 1: the motion input's third channel is last frame's depth, converted too
  int pad0, pad1, pad2;
};
FG_CHECK_SIZE(ViewConvertPush, 32)
FG_CHECK_OFFSET(ViewConvertPush, depth_scale, 8)
FG_CHECK_OFFSET(ViewConvertPush, motion_depth, 16)

FG_GPU_END

#endif
