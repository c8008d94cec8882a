// What the TAA passes hand their shaders: push constants, flag bits and enum values, included by
// passes/taa/taa_vk.cpp and by shaders/taa/*.comp.
#ifndef FG_TAA_INTERFACE_H
#define FG_TAA_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// Flags both types' push constants carry.
FG_CONST(int, kTaaLuma, 1)            // weight by 1 / (1 + luma)
FG_CONST(int, kTaaDilate, 2)          // take motion from the closest depth in the neighbourhood
FG_CONST(int, kTaaHistoryValid, 4)    // history holds last frame's output (not the first frame)
FG_CONST(int, kTaaHasDepth, 8)
FG_CONST(int, kTaaHasMotion, 16)
FG_CONST(int, kTaaHasDepthHistory, 32)  // bound, and last frame's depth is valid
FG_CONST(int, kTaaMotionDepth, 64)      // motion.b holds the surface's reverse-Z depth last frame
FG_CONST(int, kTaaDepthHistoryBound, 128)  // a last-frame depth is bound (specialization only)
// The bits known when the pass is created, which it folds into the shader as specialization
// constant 0 (the others come with the push constants each frame).
FG_CONST(int, kTaaStaticFlags, 1 | 2 | 8 | 16 | 64 | 128 | 256 | 512 | 2048 | 8192)

// taa's `history_filter`.
FG_CONST(int, kTaaFilterBilinear, 0)
FG_CONST(int, kTaaFilterCatmullRom, 1)  // 5 taps
// taa's `reconstruction`.
FG_CONST(int, kTaaReconCentre, 0)    // this frame's texel as it is
FG_CONST(int, kTaaReconUnjitter, 1)  // moving: this frame resampled (Catmull-Rom) at the pixel's unjittered centre
// taa's `rectification`.
FG_CONST(int, kTaaRectNone, 0)
FG_CONST(int, kTaaRectAabbClamp, 1)
FG_CONST(int, kTaaRectAabbClip, 2)
FG_CONST(int, kTaaRectVarianceClip, 3)
// taa.upscale: the motion (display pixels per frame) from which history's cap is `blend`'s; below
// it, down to rest, it nears `still_blend`'s.
FG_CONST(float, kTaaStillSpeed, 0.5)
// taa.upscale's `history_filter`.
FG_CONST(int, kTaaUpscaleFilterLanczos3, 0)  // 6x6 display pixels
FG_CONST(int, kTaaUpscaleFilterCubic, 1)     // 4x4 without corners, the cubic of cubic_a
// taa.upscale: the 3x3 render texels span a depth edge where their reverse-Z depths differ by more
// than this fraction of the closest.
FG_CONST(float, kTaaEdgeDepth, 0.03f)

struct TaaPush {
  int history_filter;  // kTaaFilter*
  int rectification;   // kTaaRect*
  float gamma;         // variance box half-width in standard deviations
  float blend;         // weight of the current frame
  int flags;           // kTaa* bits
  float disocclusion;  // relative reverse-Z tolerance of the disocclusion test
  vec2 jitter;         // this frame's sub-pixel offset in pixels: a scene point at x is drawn at x + jitter
  int reconstruction;  // kTaaRecon*
  float motion_blend;  // the current frame's weight where resampled history is most blurred
  float cubic_a;       // the history cubic's parameter (-0.5: Catmull-Rom)
  float pad0;
};
FG_CHECK_SIZE(TaaPush, 48)
FG_CHECK_OFFSET(TaaPush, flags, 16)
FG_CHECK_OFFSET(TaaPush, disocclusion, 20)
FG_CHECK_OFFSET(TaaPush, jitter, 24)
FG_CHECK_OFFSET(TaaPush, motion_blend, 36)
FG_CHECK_OFFSET(TaaPush, cubic_a, 40)

struct TaaFastPush {
  float feedback_min;  // history weight where history and this frame differ most
  float feedback_max;  // history weight where they agree
  int flags;           // kTaa* bits
  float disocclusion;  // relative reverse-Z tolerance of the disocclusion test
};
FG_CHECK_SIZE(TaaFastPush, 16)
FG_CHECK_OFFSET(TaaFastPush, flags, 8)
FG_CHECK_OFFSET(TaaFastPush, disocclusion, 12)

// taa.upscale's `kernel`: how this frame's render samples are weighted at a display pixel.
FG_CONST(int, kTaaKernelGaussian, 0)
FG_CONST(int, kTaaKernelLanczos2, 1)
FG_CONST(int, kTaaKernelBox, 2)
// taa.upscale's flags beyond the shared ones.
FG_CONST(int, kTaaWriteDepth, 256)  // the display-size depth output is bound
FG_CONST(int, kTaaColorHistoryBound, 512)  // last frame's render-size colour is bound (specialization only)
FG_CONST(int, kTaaHasColorHistory, 1024)   // bound, and it holds last frame
FG_CONST(int, kTaaColorHistory2Bound, 2048)  // the frame before last's colour and last frame's motion are bound (specialization only)
FG_CONST(int, kTaaHasColorHistory2, 4096)    // bound, both hold their frames, and that frame's jitter is known
FG_CONST(int, kTaaColorHistory3Bound, 8192)   // three frames back's colour and the frame before last's motion are bound too (specialization only)
FG_CONST(int, kTaaHasColorHistory3, 16384)    // bound, both hold their frames, and that frame's jitter is known

struct TaaUpscalePush {
  vec2 jitter;        // render pixels: a scene point at x is drawn at x + jitter
  vec2 render_size;   // the render size this frame (of the render-size images, the part written)
  vec2 display_size;  // the output's size
  int flags;          // kTaa* bits
  float disocclusion; // relative reverse-Z tolerance of the disocclusion test
  int rectification;  // kTaaRect*
  float gamma;        // variance box half-width in standard deviations
  float blend;        // the current frame's weight at rest, once history is full, where the pixel moves
  float cubic_a;      // the history cubic's parameter (-0.5: Catmull-Rom)
  int kernel;         // kTaaKernel*
  float sigma;        // the Gaussian's standard deviation, display pixels
  float frame_weight;  // the weight of one sample per display pixel: the kernel's integral
  float motion_blend;  // this frame's share where resampled history is most blurred (half-pixel offsets)
  float motion_box;    // moving: history also within this many standard deviations of the samples near the pixel; 0: off
  float previous_weight;  // how much last frame's regathered render samples count (with kTaaHasColorHistory)
  vec2 prev_jitter;       // last frame's jitter, render pixels
  vec2 prev2_jitter;      // the frame before last's
  float before_last_weight;  // how much the frame before last's samples count (with kTaaHasColorHistory2)
  float still_blend;  // the current frame's weight at rest where the pixel does not move (blend from kTaaStillSpeed)
  int history_filter;  // kTaaUpscaleFilter*
  float edge_box;      // moving across a depth edge: motion_box's width there; 0: motion_box's
  vec2 prev3_jitter;   // three frames back's jitter
  float third_back_weight;  // how much three frames back's samples count (with kTaaHasColorHistory3)
  float pad0;
  vec2 pad1;
};
FG_CHECK_SIZE(TaaUpscalePush, 128)
FG_CHECK_OFFSET(TaaUpscalePush, flags, 24)
FG_CHECK_OFFSET(TaaUpscalePush, sigma, 52)
FG_CHECK_OFFSET(TaaUpscalePush, frame_weight, 56)
FG_CHECK_OFFSET(TaaUpscalePush, motion_blend, 60)
FG_CHECK_OFFSET(TaaUpscalePush, motion_box, 64)
FG_CHECK_OFFSET(TaaUpscalePush, previous_weight, 68)
FG_CHECK_OFFSET(TaaUpscalePush, prev_jitter, 72)
FG_CHECK_OFFSET(TaaUpscalePush, prev2_jitter, 80)
FG_CHECK_OFFSET(TaaUpscalePush, before_last_weight, 88)
FG_CHECK_OFFSET(TaaUpscalePush, history_filter, 96)
FG_CHECK_OFFSET(TaaUpscalePush, prev3_jitter, 104)
FG_CHECK_OFFSET(TaaUpscalePush, third_back_weight, 112)

FG_GPU_END

#endif
