#pragma once
// The cost model: what one dispatch (or draw) of a pass costs on a GPU that is not here, from
// what that GPU's own compiler says about its shaders, how many waves it launches, the bytes it
// moves and how often its loops really run. Pure arithmetic, the same on every run.
//
// Per dispatch, the larger of
//   ALU time     waves per SIMD x cycles per wave / clock, where cycles per wave is the
//                compiler's inverse throughput (busy cycles of one wave64 on one SIMD with the
//                SIMD full), its loops re-weighed by their measured trips; when a SIMD holds
//                fewer waves than fit at once, one wave's latency instead;
//   memory time  the bytes the dispatch reads and writes / DRAM bandwidth;
//   export time  (draws) colour pixels written / (ROPs x clock).
// Dispatches of a frame run one after another; caches, compression and overlap between
// dispatches are not modelled.
//
// The loops: the compiler's static estimate (Mesa's ACO) weighs a loop body as if it ran a fixed
// number of times whatever its trip count. For each marked loop (shaders/common/cost.glsl) the
// model has what the body adds to the estimate (the loop compiled out), how many executions of
// the body the estimate assumed (a probe run in the body, against the same probe outside any
// loop) and how many it really makes per wave on the scene (the counting variant run on a real
// device), and replaces the one by the other.

#include <cstdint>
#include <string>
#include <vector>

#include "framegraph/cost/gpu_model.hpp"

namespace fg::cost {

/// What the GPU's compiler reports for one shader stage (VK_KHR_pipeline_executable_properties).
struct ShaderStats {
  std::string stage;             ///< compute, vertex, fragment
  std::uint32_t wave_size = 64;  ///< invocations per wave
  std::uint64_t vgprs = 0;       ///< vector registers per wave
  std::uint64_t sgprs = 0;       ///< scalar registers per wave
  std::uint64_t spilled_vgprs = 0;
  std::uint64_t spilled_sgprs = 0;
  std::uint64_t lds_bytes = 0;      ///< shared memory per workgroup
  std::uint64_t scratch_bytes = 0;  ///< private memory per wave
  std::uint64_t code_bytes = 0;
  std::uint64_t instructions = 0;
  std::uint64_t waves_per_simd = 0;  ///< occupancy: waves in flight on one SIMD
  double latency = 0;                ///< cycles of one wave, issue and stalls, loops weighed as the compiler assumes
  double inv_throughput = 0;         ///< busy cycles of one wave64 on one SIMD when the SIMD is full, likewise
  int loops_left = 0;                ///< loops the compiled code still has (not unrolled)
};

/// One marked loop of a shader.
struct LoopWeight {
  int id = 0;
  int parent = -1;            ///< the marked loop it is nested in; -1: none
  double own_latency = 0;     ///< what the body adds to `latency` at the compiler's weight, nested marked loops apart
  double own_throughput = 0;  ///< the same for `inv_throughput`
  double assumed = 0;         ///< executions of the body per wave the compiler's estimate assumed
  double trips = -1;          ///< executions per wave measured on the scene; negative: not measured
  bool measured() const { return trips >= 0 && assumed > 0; }
};

/// One stage of a dispatch or draw, as it ran.
struct StageWork {
  ShaderStats stats;
  std::vector<LoopWeight> loops;
  double invocations = 0;  ///< shader invocations (compute: groups x group size)
  double waves = 0;        ///< waves launched; 0: the invocations in waves of stats.wave_size
};

/// One dispatch or draw.
struct Work {
  std::string what;  ///< the shader (files), for the report
  std::vector<StageWork> stages;
  double bytes_read = 0;
  double bytes_written = 0;
  double pixels_exported = 0;  ///< draws: colour pixels written (fragments x colour targets)
};

/// A stage's latency and inverse throughput with its loops at their measured trips.
struct ScaledStage {
  double latency = 0;
  double inv_throughput = 0;
};
ScaledStage scale_loops(const StageWork& s);

struct WorkCost {
  double waves = 0;            ///< waves launched (of each stage's own size)
  double cycles_per_wave = 0;  ///< of the costliest stage, loops at their measured trips (wave64)
  double alu_ms = 0;
  double memory_ms = 0;
  double export_ms = 0;
  double ms = 0;      ///< the largest of the three
  std::string bound;  ///< "alu", "memory" or "export"
};

/// The model of one dispatch or draw on `gpu`.
WorkCost model_work(const Work& w, const GpuModel& gpu);

/// The model's statement, for outputs and the README: one paragraph.
std::string model_statement();

}  // namespace fg::cost
