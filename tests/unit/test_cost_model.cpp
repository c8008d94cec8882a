// The cost model's arithmetic (framegraph/cost): the roofline per dispatch, the loops re-weighed
// by their trips, a small dispatch paying a wave's latency, and the GPU table.
#include <gtest/gtest.h>

#include "framegraph/cost/gpu_model.hpp"
#include "framegraph/cost/model.hpp"

namespace fg::cost {
namespace {
namespace cost_model_test {

// A made-up GPU with round figures: 10 CUs x 2 SIMDs at 1000 MHz, 100 GB/s, 10 ROPs.
GpuModel round_gpu() {
  GpuModel g;
  g.id = "test";
  g.compute_units = 10;
  g.simds_per_cu = 2;
  g.clock_mhz = 1000;
  g.bandwidth_gbs = 100;
  g.rops = 10;
  return g;
}

StageWork stage(double invocations, double busy, double latency, std::uint64_t occupancy) {
  StageWork s;
  s.stats.stage = "compute";
  s.stats.wave_size = 64;
  s.stats.inv_throughput = busy;
  s.stats.latency = latency;
  s.stats.waves_per_simd = occupancy;
  s.invocations = invocations;
  return s;
}

TEST(CostModel, AluTimeIsWavesPerSimdTimesCyclesPerWaveOverTheClock) {
  Work w;
  // 64 000 invocations: 1000 waves over 20 SIMDs, 50 each, at 200 cycles: 10 000 cycles, 10 us.
  w.stages.push_back(stage(64000, 200, 1000, 10));
  const WorkCost c = model_work(w, round_gpu());
  EXPECT_DOUBLE_EQ(c.waves, 1000);
  EXPECT_NEAR(c.alu_ms, 0.010, 1e-12);
  EXPECT_DOUBLE_EQ(c.memory_ms, 0);
  EXPECT_EQ(c.bound, "alu");
  EXPECT_DOUBLE_EQ(c.ms, c.alu_ms);
}

TEST(CostModel, MemoryTimeIsTheBytesOverTheBandwidth) {
  Work w;
  w.stages.push_back(stage(64000, 10, 100, 10));
  w.bytes_read = 1e6;
  w.bytes_written = 1e6;  // 2 MB at 100 GB/s: 20 us
  const WorkCost c = model_work(w, round_gpu());
  EXPECT_NEAR(c.memory_ms, 0.020, 1e-12);
  EXPECT_EQ(c.bound, "memory");
  EXPECT_DOUBLE_EQ(c.ms, c.memory_ms);
}

TEST(CostModel, AFewWavesPayOneWavesLatency) {
  Work w;
  // One wave: no SIMD is full, so its 5000 cycles of latency show, not its 100 busy cycles.
  w.stages.push_back(stage(64, 100, 5000, 10));
  const WorkCost c = model_work(w, round_gpu());
  EXPECT_NEAR(c.alu_ms, 0.005, 1e-12);
}

TEST(CostModel, ExportTimeIsThePixelsOverTheRops) {
  Work w;
  w.stages.push_back(stage(64, 1, 1, 10));
  w.pixels_exported = 1e5;  // at 10 per clock: 10 000 cycles
  const WorkCost c = model_work(w, round_gpu());
  EXPECT_NEAR(c.export_ms, 0.010, 1e-12);
  EXPECT_EQ(c.bound, "export");
}

TEST(CostModel, ALoopsShareFollowsItsMeasuredTrips) {
  StageWork s = stage(64000, 300, 3000, 10);
  LoopWeight l;
  l.own_throughput = 200;  // of the 300 busy cycles, at the 8 trips the estimate assumed
  l.own_latency = 2000;
  l.assumed = 8;
  s.loops.push_back(l);
  auto busy_at = [&](double trips) {
    StageWork t = s;
    t.loops[0].trips = trips;
    return scale_loops(t).inv_throughput;
  };
  EXPECT_DOUBLE_EQ(busy_at(8), 300) << "at the assumed trips the estimate stands";
  EXPECT_DOUBLE_EQ(busy_at(16), 500) << "twice the trips, twice the loop's share";
  EXPECT_DOUBLE_EQ(busy_at(0), 100) << "no trips, none of it";
  EXPECT_DOUBLE_EQ(scale_loops(s).inv_throughput, 300) << "not measured: as the compiler assumed";
  // Linear: every 8 trips add the same.
  EXPECT_DOUBLE_EQ(busy_at(64) - busy_at(56), busy_at(16) - busy_at(8));
  // The latency moves too, and the inverse throughput is never below the latency spread over the
  // waves that hide it.
  StageWork t = s;
  t.loops[0].trips = 80;
  const ScaledStage sc = scale_loops(t);
  EXPECT_DOUBLE_EQ(sc.latency, 3000 + 2000 * 9);
  EXPECT_GE(sc.inv_throughput, sc.latency / 10);
}

TEST(CostModel, NestedLoopsAreWeighedByTheirOwnTrips) {
  StageWork s = stage(64000, 1000, 10000, 10);
  LoopWeight outer, inner;
  outer.id = 0;
  outer.own_throughput = 100;
  outer.assumed = 4;
  outer.trips = 8;  // twice: +100
  inner.id = 1;
  inner.parent = 0;
  inner.own_throughput = 600;
  inner.assumed = 16;
  inner.trips = 64;  // four times: +1800
  s.loops = {outer, inner};
  EXPECT_DOUBLE_EQ(scale_loops(s).inv_throughput, 1000 + 100 + 1800);
}

TEST(CostModel, TheGpuTableHasTheDefaultFirstAndPublishedFigures) {
  ASSERT_GE(gpu_models().size(), 2u);
  EXPECT_EQ(gpu_models().front().id, "navi21");
  const GpuModel* n = find_gpu_model("NAVI21");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->simds(), 160);
  EXPECT_DOUBLE_EQ(n->bandwidth_gbs, 512.0);  // 16 Gbps on 256 bits
  const GpuModel* v = find_gpu_model("vega10");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->simds(), 256);  // GCN: 4 SIMD16 per CU
  EXPECT_EQ(find_gpu_model("navi99"), nullptr);
  for (const auto& m : gpu_models()) {
    SCOPED_TRACE(m.id);
    EXPECT_GT(m.compute_units, 0);
    EXPECT_GT(m.clock_mhz, 0);
    EXPECT_GT(m.bandwidth_gbs, 0);
    EXPECT_FALSE(m.source.empty());
  }
}

}  // namespace cost_model_test
}  // namespace
}  // namespace fg::cost
