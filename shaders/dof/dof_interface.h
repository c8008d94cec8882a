// What the depth-of-field passes hand their shaders: one uniform block per frame, flags and enum
// values. Included by passes/dof/dof_vk.cpp, shaders/dof/* and the tests' CPU reference.
#ifndef FG_DOF_INTERFACE_H
#define FG_DOF_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// dof.gather's `separation`: how samples are sorted into the near and the far layer.
FG_CONST(int, kDofSignedCoc, 0)  // by the sign of the sample's CoC (in front of the focal plane: near)
FG_CONST(int, kDofTileDepth, 1)  // by depth against the tile's closest depth (Jimenez), over background_range
// `tile_sampling`: how the tile maps are read at a pixel.
FG_CONST(int, kDofTilePoint, 0)
FG_CONST(int, kDofTileLinear, 1)
// dof.naive's `normalization`: what each layer is divided by.
FG_CONST(int, kDofByWeight, 0)       // its own weight sum (foreground / foreground.a), as written
FG_CONST(int, kDofBySampleCount, 1)  // the number of samples (foreground / SAMPLE_COUNT)
// dof.naive's `coc_sign`.
FG_CONST(int, kDofAbsCoc, 0)  // abs(coc), as written
FG_CONST(int, kDofSigned, 1)  // the signed CoC sorts near from far

FG_CONST(int, kDofSpread, 1)       // a sample counts only where its CoC reaches the pixel
FG_CONST(int, kDofMedian, 2)       // 3x3 median of the gathered layers
FG_CONST(int, kDofHalfRes, 4)      // gather at half resolution
FG_CONST(int, kDofDilate, 8)       // read the 3x3-dilated tile map (dof.naive: optional)
FG_CONST(int, kDofCountGuards, 16)  // count the pixels where a layer's weights sum to 0 (`guards` bound)
FG_CONST(int, kDofBackgroundFill, 32)  // dof.gather: behind a blurred near pixel, background samples count unspread

// dof.gather's ring kernel: the centre, then 8 r samples on ring r for r = 1..rings (at most 8).
FG_CONST(int, kDofMaxKernel, 289)

struct DofUniforms {
  vec4 lens;    // x: K, the CoC in pixels is K (1 - z_f / z) for view depth z; y: z_f (m); z: max_coc (px);
                // w: the document's COC_SIZE_IN_PIXELS (dof.naive)
  vec4 depth;   // view depth (m) of reverse-Z d: x / (d y + z); w: 1 / tile size
  vec4 size;    // full-resolution width, height, 1 / width, 1 / height
  ivec4 tiles;  // x: tile size (px), y, z: tiles across and down, w: rings (gather) or NUM_SAMPLES (naive)
  ivec4 modes;  // x: separation or coc_sign, y: tile sampling, z: kDof* flags, w: normalization (naive)
  vec4 params;  // x: background_range (m), y: alpha_scale, z: 1 / NUM_SAMPLES (naive), w: kernel size
  // dof.gather: the ring kernel in units of the gather radius, (x, y, distance, 0) each, made on
  // the host so the shader and the CPU reference place every sample on the very same texel.
  vec4 kernel[kDofMaxKernel];
};
FG_CHECK_SIZE(DofUniforms, 96 + 16 * 289)
FG_CHECK_OFFSET(DofUniforms, tiles, 48)
FG_CHECK_OFFSET(DofUniforms, params, 80)
FG_CHECK_OFFSET(DofUniforms, kernel, 96)

FG_GPU_END

#endif
