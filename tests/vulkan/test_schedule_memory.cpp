// `schedule: memory` reorders independent passes, never what they compute: the same graph run
// in both orders on the device gives byte-identical outputs, with no validation error.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace schedule_memory_test {

struct Ran {
  std::vector<int> order;
  std::vector<std::vector<std::uint8_t>> outputs;  ///< each output's bytes at the last frame
};

std::optional<Ran> run_in(Schedule schedule) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Registry reg = passes::builtin_registry();
  scene::Runtime rt;
  Diagnostics d;
  auto sc = scene::make_builtin_scene("room", d);
  if (!sc) return std::nullopt;
  rt.scene = std::move(*sc);
  auto path = scene::camera_path("rotating", rt.scene, d);
  if (!path) return std::nullopt;
  rt.path = *path;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/tests/data/schedule_two_chains.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  if (!g) return std::nullopt;
  vk::GpuGraphOptions o;
  o.compile.output_size = Extent2D{320, 180};
  o.compile.schedule = schedule;
  o.runtime = &rt;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph gpu(ctx, *g, lib, o, d);
  EXPECT_TRUE(gpu.ok()) << d.format();
  if (!gpu.ok()) return std::nullopt;
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 4; ++f) run.run_frame(gpu, f);
  Ran r{gpu.plan().order, {}};
  for (const auto& name : g->outputs) {
    const auto out = gpu.read(name, 3);
    EXPECT_TRUE(out.has_value()) << name;
    if (!out) return std::nullopt;
    r.outputs.push_back(out->bytes);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  EXPECT_EQ(ctx.validation_counts().warnings, 0) << test::validation_text(ctx);
  return r;
}

TEST(VkScheduleMemory, ReorderedPassesGiveTheSameImages) {
  const auto decl = run_in(Schedule::declaration);
  const auto mem = run_in(Schedule::memory);
  ASSERT_TRUE(decl && mem);
  EXPECT_NE(decl->order, mem->order) << "the test graph must give the memory schedule something to reorder";
  ASSERT_EQ(decl->outputs.size(), 2u);
  ASSERT_EQ(mem->outputs.size(), 2u);
  for (std::size_t i = 0; i < decl->outputs.size(); ++i) {
    EXPECT_FALSE(decl->outputs[i].empty());
    EXPECT_TRUE(decl->outputs[i] == mem->outputs[i]) << "output " << i << " differs";
  }
}

}  // namespace schedule_memory_test
}  // namespace
}  // namespace fg
