// What reflect.reproject hands its shader: one uniform block per frame, methods, clamps, flags.
// Included by passes/reproject/reproject_vk.cpp, shaders/reproject/reproject.comp and the CPU
// reference of the tests.
#ifndef FG_REPROJECT_INTERFACE_H
#define FG_REPROJECT_INTERFACE_H

#include "../common/interface.h"

FG_GPU_BEGIN

// `method`: how last frame's reflection is found.
FG_CONST(int, kReprojectSurface, 0)             // the incidence point's own motion vector
FG_CONST(int, kReprojectDepthHistory, 1)        // the exact 10 steps with last frame's depth
FG_CONST(int, kReprojectCandidates, 2)          // smallest of the vectors right under camera rotation,
                                                // camera translation and object motion
FG_CONST(int, kReprojectParallaxCandidates, 3)  // smallest of 4: incidence, hit, each parallax-corrected
// `clamp`: how history is held to this frame's neighbourhood.
FG_CONST(int, kClampNone, 0)
FG_CONST(int, kClampAabb, 1)
FG_CONST(int, kClampVariance, 2)
// `ray_vectors`: with several rays, how their vectors make one.
FG_CONST(int, kRayVectorsAverage, 0)  // the mean of the successful rays' vectors
FG_CONST(int, kRayVectorsFirst, 1)    // the first successful ray's

FG_CONST(int, kReprojectHistoryValid, 1)       // reflection@prev holds last frame's output
FG_CONST(int, kReprojectDepthHistoryValid, 2)  // depth@prev is bound and holds last frame's depth
FG_CONST(int, kReprojectWriteVector, 4)        // the `vector` output is bound

struct ReprojectUniforms {
  mat4 inv_view_proj;       // this frame's jittered clip to world (reconstructs from depth)
  mat4 prev_view_proj;      // last frame's unjittered world to clip (where history is)
  mat4 prev_inv_view_proj;  // last frame's unjittered clip to world (rebuilds from depth@prev where
                            // motion says a point was)
  mat4 view;                // this frame's world to view (its rotation turns normals to world)
  vec4 eye;                 // this frame's eye, world space (xyz)
  vec4 prev_eye;            // last frame's eye, world space (xyz)
  vec4 size;                // width, height, 1 / width, 1 / height (pixels)
  vec4 params;              // x: blend (history weight), y: variance_gamma, z: parallax_k (1 / m), w: unused
  ivec4 modes;              // x: kReproject* method, y: kClamp*, z: kRayVectors*, w: kReproject* flags
  vec4 jitter;              // xy: this frame's sub-pixel jitter, zw: last frame's (pixels)
};
FG_CHECK_SIZE(ReprojectUniforms, 352)
FG_CHECK_OFFSET(ReprojectUniforms, jitter, 336)
FG_CHECK_OFFSET(ReprojectUniforms, eye, 256)
FG_CHECK_OFFSET(ReprojectUniforms, params, 304)
FG_CHECK_OFFSET(ReprojectUniforms, modes, 320)

FG_GPU_END

#endif
