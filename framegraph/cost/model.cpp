#include "framegraph/cost/model.hpp"

#include <algorithm>
#include <cmath>

namespace fg::cost {

ScaledStage scale_loops(const StageWork& s) {
  double latency = s.stats.latency, busy = s.stats.inv_throughput;
  for (const auto& l : s.loops) {
    if (!l.measured()) continue;
    const double factor = l.trips / l.assumed;
    latency += l.own_latency * (factor - 1.0);
    busy += l.own_throughput * (factor - 1.0);
  }
  // A loop that runs less than the estimate assumed takes its share away; what is left of the
  // shader still issues.
  latency = std::max(latency, 1.0);
  busy = std::max(busy, 1.0);
  // The inverse throughput is the larger of the busiest unit's cycles and the latency spread over
  // the waves that hide it; the loops move both.
  const double waves = static_cast<double>(std::max<std::uint64_t>(s.stats.waves_per_simd, 1));
  return {latency, std::max(busy, latency / waves)};
}

WorkCost model_work(const Work& w, const GpuModel& gpu) {
  WorkCost c;
  const double simds = std::max(1, gpu.simds());
  const double cycles_per_ms = gpu.clock_mhz * 1e3;
  double cycles = 0;
  for (const auto& st : w.stages) {
    const double size = std::max<std::uint32_t>(st.stats.wave_size, 1);
    const double waves = st.waves > 0 ? st.waves : std::ceil(st.invocations / size);
    if (waves <= 0) continue;
    const ScaledStage s = scale_loops(st);
    const double waves64 = waves * size / 64.0;
    const double occupancy = static_cast<double>(std::max<std::uint64_t>(st.stats.waves_per_simd, 1));
    // Full SIMDs: the busy cycles; SIMDs holding fewer waves than fit: their latency shows.
    const double busy = waves64 / simds * s.inv_throughput;
    const double exposed = std::ceil(std::ceil(waves / simds) / occupancy) * s.latency;
    cycles += std::max(busy, exposed);
    c.waves += waves;
    c.cycles_per_wave = std::max(c.cycles_per_wave, s.inv_throughput);
  }
  c.alu_ms = cycles / cycles_per_ms;
  c.memory_ms = (w.bytes_read + w.bytes_written) / (gpu.bandwidth_gbs * 1e6);
  c.export_ms = gpu.rops > 0 ? w.pixels_exported / (gpu.rops * cycles_per_ms) : 0.0;
  c.ms = std::max({c.alu_ms, c.memory_ms, c.export_ms});
  c.bound = c.ms == c.alu_ms ? "alu" : c.ms == c.memory_ms ? "memory" : "export";
  return c;
}

std::string model_statement() {
  return "Per dispatch or draw, the largest of: ALU time, the waves per SIMD times the compiler's cycles per wave "
         "(its inverse throughput, each marked loop re-weighed from the trips the compiler assumed to the trips "
         "measured on the scene) over the clock, or one wave's latency where a SIMD holds fewer waves than fit at "
         "once; memory time, the bytes read and written (every mip and layer a binding shows, once) over DRAM "
         "bandwidth; and for draws, export time, the colour pixels written over ROPs times the clock. Dispatches "
         "run one after another; caches, compression, barriers and overlap are not modelled.";
}

}  // namespace fg::cost
