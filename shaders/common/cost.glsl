// Marks for the cost model (`fg cost`, framegraph/vk/cost.hpp). A real GPU compiler's static
// estimate weighs every loop as if it ran a fixed number of times; the model weighs each loop by
// the trips it makes on the scene instead. So every loop whose trip count depends on data or on
// a param (any loop the compiler does not unroll) is marked, in a compute shader:
//
//   FG_LOOP(k, parent)   at global scope, once per loop: loop k (0..7) of this shader, nested in
//                        marked loop `parent` (-1: in none). It declares the boolean
//                        specialization constant that turns the loop off (constant_id
//                        200 + 8 * (parent + 1) + k). It is true in every pipeline that renders,
//                        where the compiler folds it away; the cost model compiles the shader
//                        with it false to see what the loop costs.
//   FG_LOOP_ON(k) &&     at the start of the loop's condition.
//   FG_TRIP(k);          the first statement of the loop's body.
//
// The build compiles every compute shader a second time with FG_COUNT_LOOPS defined: that
// variant counts, per wave of 64 and of 32 invocations, the most trips any invocation of the wave
// made through each loop (a wave runs a loop until its last invocation leaves it), into the
// storage buffer at set 1 (kFgCount), and can run a fixed probe in one loop's body (kFgProbe),
// which tells the cost model how many executions of that body the static estimate assumed.
// Frame results do not change.

#ifndef FG_COST_GLSL
#define FG_COST_GLSL

#define FG_LOOP(k, parent) layout(constant_id = 200 + 8 * ((parent) + 1) + (k)) const bool kFgLoopOn##k = true;
#define FG_LOOP_ON(k) kFgLoopOn##k

#ifdef FG_COUNT_LOOPS

layout(set = 1, binding = 0, std430) buffer FgLoopCounts { uint fg_loop_counts[]; };
layout(constant_id = 197) const uint kFgLocalSize = 64u;  // invocations per workgroup, set with the counting pipeline
layout(constant_id = 198) const bool kFgCount = true;
layout(constant_id = 199) const int kFgProbe = -1;

uint fg_trips[8] = uint[8](0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u);
float fg_probe_value = 0.0;

// Sixteen independent transcendentals and a store that never happens, carried from one
// execution to the next so the compiler can neither fold nor hoist it.
void fg_probe() {
  const float x = fg_probe_value + float(gl_LocalInvocationIndex);
  float s = 0.0;
  for (int j = 0; j < 16; ++j) s += sin(x * float(j + 2) + float(j));
  fg_probe_value = s;
  if (fg_probe_value == 1234.5) fg_loop_counts[0] = 1u;
}

// The buffer holds, per loop k, the waves of 64 of the dispatch then its waves of 32.
void fg_trip(int k) {
  if (kFgCount) {
    const uint t = ++fg_trips[k];
    const uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z;
    const uint group = (gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    // gl_WorkGroupSize is folded where this is parsed, which may be before the shader declares its
    // size: the pipeline gives it instead.
    const uint local = kFgLocalSize;
    const uint w64 = (local + 63u) / 64u, w32 = (local + 31u) / 32u;
    const uint base = uint(k) * groups * (w64 + w32);
    const uint i64 = base + group * w64 + gl_LocalInvocationIndex / 64u;
    const uint i32 = base + groups * w64 + group * w32 + gl_LocalInvocationIndex / 32u;
    if (i32 < uint(fg_loop_counts.length())) {
      atomicMax(fg_loop_counts[i64], t);
      atomicMax(fg_loop_counts[i32], t);
    }
  }
  if (kFgProbe == k) fg_probe();
}
#define FG_TRIP(k) fg_trip(k)

#else
#define FG_TRIP(k)
#endif

#endif
