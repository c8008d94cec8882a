// What hiz.build hands its shaders, included by passes/hiz/hiz_vk.cpp and shaders/hiz/*.comp.
#ifndef FG_HIZ_INTERFACE_H
#define FG_HIZ_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// One level of the pyramid from the level below (or from the depth buffer for level 0). The sizes
// are the part of each level the frame covers (below the largest render scale, a part of the
// image's level), never the image's own.
struct HizPush {
  ivec4 src;  // xy: size of the level read (texels); zw: size of the level written
};
FG_CHECK_SIZE(HizPush, 16)

FG_GPU_END

#endif
