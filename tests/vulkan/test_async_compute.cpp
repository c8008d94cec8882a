// Async compute on the device: graphs/async.yaml (Hi-Z and depth of field on the compute queue)
// submitted batch by batch with timeline semaphores renders exactly what graphs/default.yaml
// renders on one queue, with no validation error. On a device with one queue family (lavapipe)
// the batches run in plan order on one queue; with a compute-only family, on two queues.
#include <gtest/gtest.h>

#include <string>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace async_compute_test {

scene::Runtime room_runtime() {
  scene::Runtime rt;
  Diagnostics sd;
  auto sc = scene::make_builtin_scene("room", sd);
  EXPECT_TRUE(sc.has_value()) << sd.format();
  if (sc) rt.scene = std::move(*sc);
  auto path = scene::camera_path("rotating", rt.scene, sd);
  EXPECT_TRUE(path.has_value()) << sd.format();
  if (path) rt.path = *path;
  return rt;
}

GraphDesc load(const std::string& name) {
  static const Registry reg = passes::builtin_registry();
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/" + name, reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return g ? *g : GraphDesc{};
}

struct Rendered {
  std::vector<std::uint8_t> ldr, hiz, dof;
  bool batched = false, split = false;
};

Rendered render(vk::Context& ctx, const GraphDesc& g, int frames, bool split_barriers = false) {
  auto rt = room_runtime();
  vk::GpuGraphOptions o;
  o.compile.output_size = Extent2D{320, 180};
  o.runtime = &rt;
  Diagnostics d;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph gpu(ctx, g, lib, o, d);
  Rendered out;
  EXPECT_TRUE(gpu.ok()) << d.format();
  if (!gpu.ok()) return out;
  vk::Runner run(ctx);
  run.split_barriers_for_testing(split_barriers);
  for (int f = 0; f < frames; ++f) run.run_frame(gpu, static_cast<std::uint64_t>(f));
  out.batched = run.last_frame_batched();
  out.split = run.last_frame_split();
  const auto last = static_cast<std::uint64_t>(frames - 1);
  for (auto [name, bytes] : {std::pair{"ldr", &out.ldr}, std::pair{"hiz", &out.hiz}, std::pair{"dof_out", &out.dof}}) {
    auto r = gpu.read(name, last);
    EXPECT_TRUE(r.has_value()) << name;
    if (r) *bytes = std::move(r->bytes);
  }
  return out;
}

TEST(VkAsyncCompute, AsyncGraphRendersTheSameImagesAsTheOneQueuePlan) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto one = render(ctx, load("default.yaml"), 4);
  const auto async = render(ctx, load("async.yaml"), 4);
  EXPECT_FALSE(one.batched);
  ASSERT_TRUE(ctx.timeline_semaphores());
  EXPECT_TRUE(async.batched) << "the async plan is submitted batch by batch";
  EXPECT_EQ(async.split, ctx.has_compute_family());
  ASSERT_FALSE(one.ldr.empty());
  EXPECT_TRUE(one.ldr == async.ldr) << "ldr differs";
  EXPECT_TRUE(one.hiz == async.hiz) << "hiz differs";
  EXPECT_TRUE(one.dof == async.dof) << "dof_out differs";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  EXPECT_EQ(ctx.validation_counts().warnings, 0) << test::validation_text(ctx);
}

// The barriers as the two-queue path records them (compute batches' sources cut to the compute
// queue's stages, cross-queue ones chained after the waits), on lavapipe's one queue, each batch
// its own submission with the plan's semaphores: valid Vulkan with validation on, and the same
// images. (Whether the semaphores cover every dependency the cut barriers leave out is the
// independent checker's job, test_queues.cpp: this layer does not track hazards between
// submissions here.)
TEST(VkAsyncCompute, TwoQueueBarriersOnOneQueueRenderTheSameImages) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto one = render(ctx, load("default.yaml"), 4);
  const auto split = render(ctx, load("async.yaml"), 4, true);
  EXPECT_TRUE(split.batched);
  EXPECT_TRUE(split.split);
  ASSERT_FALSE(one.ldr.empty());
  EXPECT_TRUE(one.ldr == split.ldr) << "ldr differs";
  EXPECT_TRUE(one.hiz == split.hiz) << "hiz differs";
  EXPECT_TRUE(one.dof == split.dof) << "dof_out differs";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  EXPECT_EQ(ctx.validation_counts().warnings, 0) << test::validation_text(ctx);
}

TEST(VkAsyncCompute, BatchesMustBeRecordedInPlanOrder) {
  auto& ctx = test::vk_context();
  auto rt = room_runtime();
  vk::GpuGraphOptions o;
  o.compile.output_size = Extent2D{64, 36};
  o.runtime = &rt;
  Diagnostics d;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph gpu(ctx, load("async.yaml"), lib, o, d);
  ASSERT_TRUE(gpu.ok()) << d.format();
  ASSERT_GE(gpu.plan().queues.batches.size(), 3u);
  // Nothing is recorded before the order is checked, so a null command buffer never reaches Vulkan.
  EXPECT_THROW(gpu.record_batch(VK_NULL_HANDLE, 0, 2, false), vk::Error);
  vk::GpuGraph one(ctx, load("default.yaml"), lib, o, d);
  ASSERT_TRUE(one.ok()) << d.format();
  EXPECT_THROW(one.record_batch(VK_NULL_HANDLE, 0, 0, false), vk::Error);
}

}  // namespace async_compute_test
}  // namespace
}  // namespace fg
