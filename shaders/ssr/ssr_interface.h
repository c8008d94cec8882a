// What the SSR tracers hand their shaders: one uniform block per frame, flag bits. Included by
// passes/ssr/ssr_vk.cpp and shaders/ssr/*.
#ifndef FG_SSR_INTERFACE_H
#define FG_SSR_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

FG_CONST(int, kSsrJitter, 1)  // new ray directions and start offsets every frame

// Uniforms of both tracers (set 0, binding 3).
struct SsrUniforms {
  mat4 proj;      // view to clip: this frame's jittered projection, the one the depth was drawn with
  mat4 inv_proj;  // its inverse
  vec4 size;      // width, height, 1 / width, 1 / height (pixels)
  vec4 ray;       // x: thickness (view-space metres), y: max_distance (m), z: edge_fade (fraction of
                  // the screen), w: max_roughness
  vec4 march;     // x: stride (pixels, ssr.linear), y: near plane distance (m), zw unused
  ivec4 counts;   // x: max_steps, y: rays_per_pixel, z: the frame that
                  // draws the rays (0 without jitter) plus the seed, w: kSsr* flags
  ivec4 hiz;      // x: start level, y: number of levels, zw unused
  vec4 depth_to_z;  // view-space z of reverse-Z depth d is (x d + y) / (z d + w): inv_proj's third
                    // and fourth rows on (0, 0, d, 1), one division instead of a matrix a sample
};
FG_CHECK_SIZE(SsrUniforms, 224)
FG_CHECK_OFFSET(SsrUniforms, depth_to_z, 208)
FG_CHECK_OFFSET(SsrUniforms, size, 128)
FG_CHECK_OFFSET(SsrUniforms, counts, 176)
FG_CHECK_OFFSET(SsrUniforms, hiz, 192)

FG_GPU_END

#endif
