// The cost model's capture on lavapipe and its compiles on RADV's compiler-only device: what a
// shader says about itself (reflection), the trips counted per wave against loops whose trips
// are known, the modelled cost following them, and `fg cost` printing the same numbers twice.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "fg_vk_shaders.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/vk/cost.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/shader_variants.hpp"
#include "framegraph/vk/spirv.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace cost_test {

TEST(VkSpirv, ReflectsBindingsTheirAccessAndTheWorkgroup) {
  const auto info = vk::reflect_spirv(shaders::util::copy_comp());
  ASSERT_TRUE(info);
  EXPECT_EQ(info->stage, vk::SpirvInfo::Stage::compute);
  EXPECT_EQ(info->local_size[0], 8u);
  EXPECT_EQ(info->local_size[1], 8u);
  ASSERT_EQ(info->bindings.size(), 2u);
  EXPECT_EQ(info->bindings[0].kind, vk::SpirvBinding::Kind::sampled_image);
  EXPECT_TRUE(info->bindings[0].reads);
  EXPECT_FALSE(info->bindings[0].writes);
  EXPECT_EQ(info->bindings[1].kind, vk::SpirvBinding::Kind::storage_image);
  EXPECT_FALSE(info->bindings[1].reads) << "declared writeonly";
  EXPECT_TRUE(info->bindings[1].writes);
  EXPECT_FALSE(vk::reflect_spirv(std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6}));
}

GraphDesc loop_graph(int trips, bool by_lane) {
  GraphBuilder b({64, 64});  // whole workgroups: every wave is full
  b.texture("out", Format::r32f);
  b.pass("loop", "test.loop")
      .param("trips", {std::int64_t{trips}, {}})
      .param("by_lane", {by_lane, {}})
      .write("out", Access::storage_write, "out");
  b.output("out");
  return std::move(b).build();
}

// One frame of the loop graph under a counting capture.
vk::CapturedFrame capture(int trips, bool by_lane, std::vector<float>* values = nullptr) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto lib = test::test_pass_library();
  vk::CapturedFrame frame;
  vk::CostCapture cap(ctx, true);
  Diagnostics d;
  vk::GpuGraph g(ctx, loop_graph(trips, by_lane), lib, {}, d);
  EXPECT_TRUE(g.ok()) << d.format();
  if (!g.ok()) return frame;
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  EXPECT_TRUE(cap.read_frame(frame));
  if (values) *values = test::floats_of(*g.read("out", 0));
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  return frame;
}

TEST(VkCost, CountsEachWavesMostTrips) {
  const auto uniform = capture(13, false);
  ASSERT_EQ(uniform.passes.size(), 1u);
  ASSERT_EQ(uniform.passes[0].dispatches.size(), 1u);
  const auto& d = uniform.passes[0].dispatches[0];
  EXPECT_EQ(d.groups[0], 8u);
  EXPECT_EQ(d.groups[1], 8u);
  ASSERT_EQ(d.trips64.size(), 1u);
  EXPECT_DOUBLE_EQ(d.trips64[0], 13.0);
  EXPECT_DOUBLE_EQ(d.trips32[0], 13.0);
  EXPECT_EQ(d.bytes_written, 64u * 64u * 4u) << "the output, written whole";
  EXPECT_EQ(d.bytes_read, 0u) << "a writeonly image is not read";
  EXPECT_EQ(uniform.passes[0].compute_invocations, 64u * 64u) << "the pass's pipeline statistics";
  // One more trip than the lane's index: a wave of 64 runs 64 trips; of the waves of 32, the
  // first runs 32 and the second 64.
  const auto lanes = capture(0, true);
  const auto& l = lanes.passes[0].dispatches[0];
  EXPECT_DOUBLE_EQ(l.trips64[0], 64.0);
  EXPECT_DOUBLE_EQ(l.trips32[0], 48.0);
}

TEST(VkCost, TheLoopMarksAndTheCountingVariantAreTheShadersOwn) {
  const auto frame = capture(3, false);
  ASSERT_EQ(frame.programs.size(), 1u);
  const auto& p = frame.programs[0];
  EXPECT_EQ(p.shader, "test/loop.comp");
  EXPECT_TRUE(p.compute.counting) << "made from its counting variant while the capture counts";
  ASSERT_EQ(p.info.loops.size(), 1u);
  EXPECT_EQ(p.info.loops[0].id, 0);
  EXPECT_EQ(p.info.loops[0].parent, -1);
  EXPECT_EQ(p.info.loops[0].spec_id, vk::kSpecLoopFirst);
  EXPECT_FALSE(vk::counting_variant(p.compute.spirv).empty());
  EXPECT_TRUE(vk::counting_variant(shaders::util::copy_comp()).empty()) << "no loops, no variant";
  EXPECT_EQ(vk::built_shader_name(shaders::util::copy_comp()), "util/copy.comp");
}

TEST(VkCost, TheCountingVariantRendersTheSame) {
  std::vector<float> counted, plain;
  capture(21, false, &counted);
  auto& ctx = test::vk_context();
  const auto lib = test::test_pass_library();
  Diagnostics d;
  vk::GpuGraph g(ctx, loop_graph(21, false), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  plain = test::floats_of(*g.read("out", 0));
  ASSERT_EQ(counted.size(), plain.size());
  EXPECT_EQ(std::memcmp(counted.data(), plain.data(), plain.size() * sizeof(float)), 0);
}

TEST(VkCost, TheModelledCostFollowsTheTrips) {
  vk::CostModeller m(*cost::find_gpu_model("navi21"));
  std::vector<double> alu;
  for (int trips : {4, 16, 64, 256}) {
    const auto frame = capture(trips, false);
    const auto fc = m.model(frame, {64, 64});
    ASSERT_EQ(fc.passes.size(), 1u);
    const auto& p = fc.passes[0];
    ASSERT_TRUE(p.modelled);
    ASSERT_EQ(p.dispatches.size(), 1u);
    const auto& st = p.dispatches[0].work.stages.at(0);
    ASSERT_EQ(st.loops.size(), 1u);
    EXPECT_DOUBLE_EQ(st.loops[0].trips, trips);
    EXPECT_GT(st.loops[0].assumed, 1.0) << "the compiler's estimate weighs a loop as several trips";
    EXPECT_GT(st.loops[0].own_latency, 0.0);
    alu.push_back(p.alu_ms);
  }
  // Linear in the trips: each step of 4x adds 4x what the one before added.
  for (std::size_t i = 2; i < alu.size(); ++i) {
    const double ratio = (alu[i] - alu[i - 1]) / (alu[i - 1] - alu[i - 2]);
    EXPECT_NEAR(ratio, 4.0, 0.2) << "step " << i;
  }
}

TEST(VkCost, TheProbeMeasuresTheWeightTheCompilerAssumed) {
  // The compiler's estimate weighs a loop body by a fixed number of trips (Mesa's ACO: 8 for a
  // loop, less inside branches it guesses are not always taken). Whatever the weight, a loop
  // whose trips are counted costs the same once the model puts the real trips in its place:
  // a shader run for 8 trips, the estimate's guess, is modelled near its static estimate.
  vk::CostModeller m(*cost::find_gpu_model("navi21"));
  const auto frame = capture(8, false);
  const auto& prog = frame.programs.at(static_cast<std::size_t>(frame.passes[0].dispatches[0].program));
  const auto& c = m.compile(prog);
  ASSERT_EQ(c.loops.size(), 1u);
  EXPECT_GT(c.loops[0].assumed, 2.0);
  EXPECT_LT(c.loops[0].assumed, 9.0);
  cost::StageWork st{c.stats, c.loops, 64 * 64, 0};
  st.loops[0].trips = c.loops[0].assumed;
  const auto same = cost::scale_loops(st);
  EXPECT_NEAR(same.latency, c.stats.latency, 1e-6) << "at the assumed trips the static estimate stands";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int sh(const std::string& cmd, std::string* out) {
  const std::string log =
      ::testing::TempDir() + "fg_cost_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  const int status = std::system(("(" + cmd + ") > " + log + " 2>" + log + ".err").c_str());
  if (out) *out = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(FgCost, TheDefaultGraphOnTwoGpusTheSameTwice) {
  const std::string cmd = std::string(FG_BINARY_DIR) + "/fg cost " + FG_SOURCE_DIR +
                          "/graphs/default.yaml --size 160x90 --gpu navi21 --gpu vega10 --json";
  std::string a, b;
  ASSERT_EQ(sh(cmd, &a), 0) << a;
  ASSERT_EQ(sh(cmd, &b), 0) << b;
  EXPECT_EQ(a, b) << "deterministic, byte for byte";
  const auto doc = nlohmann::json::parse(a);
  ASSERT_EQ(doc["gpus"].size(), 2u);
  for (const auto& g : doc["gpus"]) {
    SCOPED_TRACE(g["gpu"]["id"].get<std::string>());
    EXPECT_GT(g["copy_ms"].get<double>(), 0.0);
    double sum = 0;
    bool ssr_counted = false;
    for (const auto& p : g["passes"]) {
      SCOPED_TRACE(p["pass"].get<std::string>());
      EXPECT_TRUE(p["modelled"].get<bool>());
      EXPECT_GT(p["ms"].get<double>(), 0.0);
      EXPECT_GE(p["ms"].get<double>(), std::max(p["alu_ms"].get<double>(), p["memory_ms"].get<double>()) - 1e-12);
      sum += p["ms"].get<double>();
      for (const auto& d : p["dispatches"])
        for (const auto& s : d["stages"]) {
          EXPECT_GT(s["inverse_throughput_cycles"].get<double>(), 0.0);
          EXPECT_GT(s["vgprs"].get<double>(), 0.0);
          EXPECT_LE(s["loops"].size(), s["loops_left"].get<std::size_t>() + 1) << "every loop left is marked";
          EXPECT_EQ(s["loops"].size(), s["loops_left"].get<std::size_t>()) << d["shader"];
          if (p["type"] == "ssr.hiz")
            for (const auto& l : s["loops"]) ssr_counted = ssr_counted || l["trips_per_wave"].get<double>() > 1.0;
        }
    }
    EXPECT_NEAR(g["frame_ms"].get<double>(), sum, 1e-9);
    EXPECT_TRUE(ssr_counted) << "the Hi-Z walk's trips were counted on the scene";
  }
  std::string text;
  ASSERT_EQ(sh(std::string(FG_BINARY_DIR) + "/fg cost " + FG_SOURCE_DIR + "/graphs/default.yaml --size 160x90", &text),
            0);
  EXPECT_NE(text.find("AMD Radeon RX 6900 XT"), std::string::npos) << text;
  EXPECT_NE(text.find("AMD Radeon RX Vega 64"), std::string::npos) << text;
  EXPECT_EQ(sh(std::string(FG_BINARY_DIR) + "/fg cost " + FG_SOURCE_DIR + "/graphs/default.yaml --gpu navi99", &text),
            2);
}

}  // namespace cost_test
}  // namespace
}  // namespace fg
