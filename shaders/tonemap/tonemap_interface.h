// What the tonemap pass hands its shader, included by passes/tonemap/tonemap_vk.cpp and by
// shaders/tonemap/tonemap.comp.
#ifndef FG_TONEMAP_INTERFACE_H
#define FG_TONEMAP_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// `operator`.
FG_CONST(int, kTonemapAces, 0)
FG_CONST(int, kTonemapReinhard, 1)
FG_CONST(int, kTonemapHable, 2)
FG_CONST(int, kTonemapClamp, 3)

struct TonemapPush {
  float exposure_scale;  // 2^EV
  int op;                // kTonemap*
};
FG_CHECK_SIZE(TonemapPush, 8)
FG_CHECK_OFFSET(TonemapPush, op, 4)

FG_GPU_END

#endif
