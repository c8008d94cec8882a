// Cached resources on lavapipe, with validation and synchronization validation on: the writer
// and the pass feeding it run only on the frames where the resource is stale (the first, after an
// invalidation, by the update policy), the reader sees the kept contents on every frame, and
// neither the frames that write it nor those that skip the write raise a validation error.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/observer.hpp"
#include "framegraph/vk/runner.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace cached_test {

constexpr std::uint32_t kW = 32, kH = 24;

// Counts the passes the recorder really records, by name.
class PassCounter : public vk::Observer {
 public:
  std::map<std::string, int> recorded;
  bool counting() const override { return false; }
  void compute_program(VkPipeline, VkPipelineLayout, const vk::ComputeRecipe&) override {}
  void graphics_program(VkPipeline, const vk::GraphicsRecipe&) override {}
  void descriptor_set(VkDescriptorSet, std::vector<vk::BoundBytes>) override {}
  void frame_begin(VkCommandBuffer, std::uint64_t) override {}
  void pass_begin(VkCommandBuffer, const vk::PassInfo& pass) override { ++recorded[pass.name]; }
  void pass_end(VkCommandBuffer) override {}
  void frame_end(VkCommandBuffer) override {}
  void bound(VkCommandBuffer, VkPipeline, VkDescriptorSet) override {}
  void bound_graphics(VkCommandBuffer, VkPipeline) override {}
  void dispatch(VkCommandBuffer, std::uint32_t, std::uint32_t, std::uint32_t) override {}
};

// capture = pattern(1); probe = 3 capture (cached, written by a compute pass); out = 2 probe + 1
// every frame, beside a pass of its own each frame (fresh = pattern(5), read by the output too).
GraphDesc cached_graph(CacheUpdate update, std::uint32_t every = 0) {
  GraphBuilder b({kW, kH});
  b.texture("capture", Format::r32f);
  b.texture("probe", Format::r32f).cached(update, every);
  b.texture("fresh", Format::r32f);
  b.texture("lit", Format::r32f);
  b.texture("out", Format::r32f);
  b.pass("capture", "test.fill").param("base", {1.0, {}}).write("capture", Access::storage_write, "out");
  b.pass("prefilter", "test.mad")
      .param("scale", {3.0, {}})
      .param("offset", {0.0, {}})
      .read("capture", Access::sampled, "in")
      .write("probe", Access::storage_write, "out");
  b.pass("scene", "test.fill").param("base", {5.0, {}}).write("fresh", Access::storage_write, "out");
  b.pass("light", "test.mad")
      .param("scale", {2.0, {}})
      .param("offset", {1.0, {}})
      .read("probe", Access::sampled, "in")
      .write("lit", Access::storage_write, "out");
  b.pass("show", "test.mad")
      .param("scale", {1.0, {}})
      .param("offset", {0.0, {}})
      .read("lit", Access::sampled, "in")
      .write("out", Access::storage_write, "out");
  b.pass("scene_use", "test.mad")
      .param("scale", {1.0, {}})
      .param("offset", {0.0, {}})
      .read("fresh", Access::sampled, "in")
      .write("lit2", Access::storage_write, "out");
  b.texture("lit2", Format::r32f);
  b.output("out");
  b.output("lit2");
  return std::move(b).build();
}

float pattern(std::uint32_t x, std::uint32_t y, float base) {
  return base + static_cast<float>(x) * 0.5f + static_cast<float>(y) * 0.25f;
}

// Every texel of `out` after frame `f` is 2 (3 pattern(1)) + 1.
void expect_output(vk::GpuGraph& g, std::uint64_t f) {
  auto r = g.read("out", f);
  ASSERT_TRUE(r.has_value());
  const auto v = test::floats_of(*r);
  ASSERT_EQ(v.size(), std::size_t{kW} * kH);
  int wrong = 0;
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const float want = 2.0f * 3.0f * pattern(x, y, 1.0f) + 1.0f;
      if (std::abs(v[y * kW + x] - want) > 1e-4f && wrong++ < 4)
        ADD_FAILURE() << "frame " << f << ": out(" << x << ", " << y << ") = " << v[y * kW + x] << ", want " << want;
    }
  EXPECT_EQ(wrong, 0) << "frame " << f;
}

struct Frames {
  std::vector<int> capture_ran;   // per frame: 1 when the capture was recorded
  std::vector<int> prefilter_ran;
  std::vector<std::string> reasons;  // per frame: the prefilter's reason
};

// Runs `frames` frames (invalidating before the frames in `invalidate_at`), reading the output
// back after each.
Frames run(vk::GpuGraph& g, int frames, const std::vector<int>& invalidate_at = {}) {
  auto& ctx = test::vk_context();
  PassCounter counter;
  vk::Runner runner(ctx);
  Frames out;
  const int prefilter = g.plan().position_of("prefilter");
  for (int f = 0; f < frames; ++f) {
    if (std::find(invalidate_at.begin(), invalidate_at.end(), f) != invalidate_at.end()) {
      EXPECT_TRUE(g.invalidate_cached("probe", "scene changed"));
    }
    const int before_capture = counter.recorded["capture"], before_prefilter = counter.recorded["prefilter"];
    ctx.set_observer(&counter);
    runner.run_frame(g, static_cast<std::uint64_t>(f));
    ctx.set_observer(nullptr);
    out.capture_ran.push_back(counter.recorded["capture"] - before_capture);
    out.prefilter_ran.push_back(counter.recorded["prefilter"] - before_prefilter);
    const auto& runs = g.last_frame_runs();
    EXPECT_EQ(runs[static_cast<std::size_t>(prefilter)].ran, out.prefilter_ran.back() == 1) << "frame " << f;
    out.reasons.push_back(runs[static_cast<std::size_t>(prefilter)].reason);
    EXPECT_TRUE(runs[static_cast<std::size_t>(g.plan().position_of("light"))].ran);
    EXPECT_TRUE(runs[static_cast<std::size_t>(g.plan().position_of("light"))].reason.empty());
    expect_output(g, static_cast<std::uint64_t>(f));
  }
  return out;
}

vk::PassLibrary library() { return test::test_pass_library(); }

TEST(VkCached, TheWriterRunsOnTheFirstFrameOnlyAndTheReaderSeesItsContentsOnEveryFrame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = library();
  vk::GpuGraph g(ctx, cached_graph(CacheUpdate::on_change), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  ASSERT_EQ(g.plan().physical("probe")->role, Role::cached);
  // One copy for both frame parities.
  EXPECT_EQ(g.image("probe", 0)->image, g.image("probe", 1)->image);
  const Frames f = run(g, 5);
  EXPECT_EQ(f.capture_ran, (std::vector<int>{1, 0, 0, 0, 0}));
  EXPECT_EQ(f.prefilter_ran, (std::vector<int>{1, 0, 0, 0, 0}));
  EXPECT_EQ(f.reasons[0], "cached: 'probe' stale (first frame)");
  EXPECT_EQ(f.reasons[1], "cached: 'probe' up to date (on_change, written on frame 0)");
  // A skipped pass reads 0 ms; the others were timed.
  const auto ms = g.pass_milliseconds();
  EXPECT_EQ(ms[static_cast<std::size_t>(g.plan().position_of("prefilter"))], 0.0);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkCached, AnInvalidationRunsTheWriterOnTheNextFrameOnly) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = library();
  vk::GpuGraph g(ctx, cached_graph(CacheUpdate::on_change), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  EXPECT_FALSE(g.invalidate_cached("lit", "not cached"));
  const Frames f = run(g, 6, {3});
  EXPECT_EQ(f.prefilter_ran, (std::vector<int>{1, 0, 0, 1, 0, 0}));
  EXPECT_EQ(f.capture_ran, (std::vector<int>{1, 0, 0, 1, 0, 0}));
  EXPECT_EQ(f.reasons[3], "cached: 'probe' stale (invalidated: scene changed)");
  EXPECT_EQ(f.reasons[4], "cached: 'probe' up to date (on_change, written on frame 3)");
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkCached, EveryNFramesAndOnce) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto lib = library();
  {
    Diagnostics d;
    vk::GpuGraph g(ctx, cached_graph(CacheUpdate::every, 2), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    const Frames f = run(g, 7);
    EXPECT_EQ(f.prefilter_ran, (std::vector<int>{1, 0, 1, 0, 1, 0, 1}));
    EXPECT_EQ(f.reasons[2], "cached: 'probe' stale (every 2 frames, written on frame 0)");
  }
  {
    Diagnostics d;
    vk::GpuGraph g(ctx, cached_graph(CacheUpdate::once), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    const Frames f = run(g, 6, {4});
    // Never again by itself; an explicit invalidation still rewrites it.
    EXPECT_EQ(f.prefilter_ran, (std::vector<int>{1, 0, 0, 0, 1, 0}));
    EXPECT_EQ(f.reasons[5], "cached: 'probe' up to date (once, written on frame 4)");
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace cached_test
}  // namespace
}  // namespace fg
