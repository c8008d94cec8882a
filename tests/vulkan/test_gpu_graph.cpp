// The Vulkan backend on lavapipe: aliasing that really shares memory, barriers that really
// synchronise (and validation that fires when one is broken), history that really swaps (and,
// read as `@prev2`, rotates through three copies).
#include <gtest/gtest.h>

#include <cstring>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/callback_pass.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/runner.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace gpu_graph_test {

vk::PassLibrary test_library() { return test::test_pass_library(); }

constexpr std::uint32_t kW = 64, kH = 48;

float pattern(std::uint32_t x, std::uint32_t y, float base) {
  return base + static_cast<float>(x) * 0.5f + static_cast<float>(y) * 0.25f;
}

// a = fill(1); b = 2a; c = b + 3; d = c / 2 + 1. `a` is dead once b exists, so c can take its memory.
GraphDesc chain_graph() {
  GraphBuilder b({kW, kH});
  for (const char* n : {"a", "b", "c", "d"}) b.texture(n, Format::r32f);
  b.pass("fill", "test.fill").param("base", {1.0, {}}).write("a", Access::storage_write, "out");
  b.pass("double", "test.mad")
      .param("scale", {2.0, {}})
      .param("offset", {0.0, {}})
      .read("a", Access::sampled, "in")
      .write("b", Access::storage_write, "out");
  b.pass("shift", "test.mad")
      .param("scale", {1.0, {}})
      .param("offset", {3.0, {}})
      .read("b", Access::sampled, "in")
      .write("c", Access::storage_write, "out");
  b.pass("halve", "test.mad")
      .param("scale", {0.5, {}})
      .param("offset", {1.0, {}})
      .read("c", Access::sampled, "in")
      .write("d", Access::storage_write, "out");
  b.output("d");
  return std::move(b).build();
}

void expect_chain_result(vk::GpuGraph& g, std::uint64_t frame) {
  auto r = g.read("d", frame);
  ASSERT_TRUE(r.has_value());
  const auto v = test::floats_of(*r);
  ASSERT_EQ(v.size(), std::size_t{kW} * kH);
  int wrong = 0;
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const float want = pattern(x, y, 1.0f) + 2.5f;  // ((f * 2) + 3) / 2 + 1
      if (std::abs(v[y * kW + x] - want) > 1e-5f && wrong++ < 5)
        ADD_FAILURE() << "d(" << x << ", " << y << ") = " << v[y * kW + x] << ", want " << want;
    }
  EXPECT_EQ(wrong, 0) << "frame " << frame;
}

TEST(VkGpuGraph, AliasedResourcesProduceCorrectResultsInSequence) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, chain_graph(), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  // The test means something only if the plan really aliases: c reuses a's memory.
  const auto* pa = g.plan().placement("a");
  const auto* pc = g.plan().placement("c");
  ASSERT_TRUE(pa && pc);
  ASSERT_EQ(pa->heap, pc->heap);
  ASSERT_EQ(pa->offset, pc->offset) << "expected c to alias a";
  EXPECT_LT(g.plan().memory.aliased_bytes, g.plan().memory.unaliased_bytes);
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 3; ++f) {
    run.run_frame(g, f);
    expect_chain_result(g, f);
  }
  const auto ms = g.pass_milliseconds();
  EXPECT_EQ(ms.size(), 4u);
  for (double m : ms) EXPECT_GE(m, 0.0);
  // Each parity keeps its own timestamps: the previous frame's stay readable, without waiting.
  for (std::uint64_t f : {1u, 2u}) {
    const auto t = g.try_pass_milliseconds(f, false);
    ASSERT_TRUE(t.has_value()) << "frame " << f;
    EXPECT_EQ(t->size(), 4u);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkGpuGraph, UnaliasedPlanGivesTheSameResult) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  vk::GpuGraphOptions o;
  o.compile.alias = false;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, chain_graph(), lib, o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  EXPECT_NE(g.plan().placement("a")->offset, g.plan().placement("c")->offset);
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  expect_chain_result(g, 0);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Proof that the check can fail: drop the dependency that makes `double`'s write of b visible
// to `shift`'s read, and synchronization validation must report a hazard.
TEST(VkGpuGraph, BrokenBarrierIsCaughtBySynchronizationValidation) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, chain_graph(), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  auto& plan = g.plan_for_testing();
  const int shift = plan.position_of("shift");
  const int b = plan.physical_index("b");
  bool broke = false;
  for (auto& barrier : plan.barriers.before_pass[static_cast<std::size_t>(shift)]) {
    if (barrier.resource != b) continue;
    barrier.src_stages = kStageNone;
    barrier.src_access = kAccessNone;
    broke = true;
  }
  ASSERT_TRUE(broke);
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  const auto counts = ctx.validation_counts();
  EXPECT_GT(counts.errors, 0);
  EXPECT_NE(test::validation_text(ctx).find("SYNC-HAZARD"), std::string::npos) << test::validation_text(ctx);
  ctx.reset_validation_counts();
}

GraphDesc history_graph(FirstFrame policy) {
  GraphBuilder b({kW, kH});
  b.texture("x", Format::r32f).history(policy);
  b.pass("acc", "test.accumulate").read_prev("x", Access::sampled, "prev").write("x", Access::storage_write, "out");
  b.output("x");
  return std::move(b).build();
}

float uniform_value(vk::GpuGraph& g, const std::string& name, std::uint64_t frame) {
  auto r = g.read(name, frame);
  EXPECT_TRUE(r.has_value());
  if (!r) return -1;
  const auto v = test::floats_of(*r);
  for (float x : v)
    if (x != v.front()) {
      ADD_FAILURE() << name << " is not uniform after frame " << frame;
      break;
    }
  return v.front();
}

TEST(VkGpuGraph, HistoryReadsExactlyThePreviousFrameAndSwapsWithoutCopies) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, history_graph(FirstFrame::clear), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  ASSERT_NE(g.plan().physical("x@prev"), nullptr);
  // The two copies trade places: this frame's x is next frame's x@prev, the same image.
  EXPECT_EQ(g.image("x", 0)->image, g.image("x@prev", 1)->image);
  EXPECT_EQ(g.image("x", 1)->image, g.image("x@prev", 0)->image);
  EXPECT_NE(g.image("x", 0)->image, g.image("x", 1)->image);
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 6; ++f) {
    run.run_frame(g, f);
    EXPECT_EQ(uniform_value(g, "x", f), static_cast<float>(f + 1)) << "frame " << f;
    EXPECT_EQ(uniform_value(g, "x@prev", f), static_cast<float>(f)) << "frame " << f;  // cleared on frame 0
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// x (64x40) is written late; `big` (64x48) lives before, where x's current slot is dead, and is
// larger than the slot: the placer grows x's two slots to hold it, and the memory beyond x's copy
// goes round with them from frame to frame, without touching the history.
TEST(VkGpuGraph, ATransientInGrownHistorySlotsLeavesTheHistoryIntact) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  GraphBuilder b({kW, kH});
  b.texture("x", Format::r32f).history(FirstFrame::clear).extent(kW, 40);
  for (const char* n : {"big", "c", "out"}) b.texture(n, Format::r32f);
  b.texture("a", Format::r32f).extent(kW, 40);
  b.pass("acc", "test.accumulate").read_prev("x", Access::sampled, "prev").write("a", Access::storage_write, "out");
  b.pass("fill", "test.fill").param("base", {5.0, {}}).write("big", Access::storage_write, "out");
  b.pass("copy", "test.mad").read("big", Access::sampled, "in").write("c", Access::storage_write, "out");
  b.pass("keep", "test.mad").read("a", Access::sampled, "in").write("x", Access::storage_write, "out");
  b.pass("last", "test.mad").read("c", Access::sampled, "in").write("out", Access::storage_write, "out");
  b.output("out");
  b.output("x");
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  const auto& plan = g.plan();
  const auto* big = plan.placement("big");
  const auto* x = plan.placement("x");
  ASSERT_NE(big, nullptr);
  ASSERT_NE(x, nullptr);
  const auto& heap = plan.memory.heaps[static_cast<std::size_t>(big->heap)];
  ASSERT_GT(heap.copies, 0) << "big is not in a history slot";
  ASSERT_GT(heap.bytes, x->size) << "the slot did not grow";
  EXPECT_EQ(plan.memory.heaps[static_cast<std::size_t>(x->heap)].bytes, heap.bytes);
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 6; ++f) {
    run.run_frame(g, f);
    EXPECT_EQ(uniform_value(g, "x", f), static_cast<float>(f + 1)) << "frame " << f;
    EXPECT_EQ(uniform_value(g, "x@prev", f), static_cast<float>(f)) << "frame " << f;
    auto r = g.read("out", f);
    ASSERT_TRUE(r.has_value());
    const auto v = test::floats_of(*r);
    ASSERT_EQ(v.size(), std::size_t{kW} * kH);
    int wrong = 0;
    for (std::uint32_t y = 0; y < kH; ++y)
      for (std::uint32_t px = 0; px < kW; ++px)
        if (v[y * kW + px] != pattern(px, y, 5.0f) && wrong++ < 5)
          ADD_FAILURE() << "out(" << px << ", " << y << ") = " << v[y * kW + px] << " on frame " << f;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkGpuGraph, InvalidFirstFrameHistoryMakesTheReaderReset) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, history_graph(FirstFrame::invalid), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 4; ++f) {
    run.run_frame(g, f);
    EXPECT_EQ(uniform_value(g, "x", f), 100.0f + static_cast<float>(f)) << "frame " << f;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A graph whose first recorded frame is not frame 0 (an engine's frame counter, a reference
// rendered at frame 40) starts its history there: invalid on that frame, valid after.
TEST(VkGpuGraph, HistoryStartsAtTheFirstFrameRecordedWhateverItsNumber) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const FirstFrame policy : {FirstFrame::invalid, FirstFrame::clear}) {
    Diagnostics d;
    const auto lib = test_library();
    vk::GpuGraph g(ctx, history_graph(policy), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    vk::Runner run(ctx);
    const float first = policy == FirstFrame::invalid ? 100.0f : 1.0f;  // reset, or 0 (cleared) + 1
    for (std::uint64_t f = 41; f < 44; ++f) {
      run.run_frame(g, f);
      EXPECT_EQ(uniform_value(g, "x", f), first + static_cast<float>(f - 41)) << "frame " << f;
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// x is cleared to frame + 1 each frame (a transfer); `back2` accumulates x@prev2 (x@prev`depth`)
// into `seen`: seen = x@prev2 + 1 when that copy holds a frame, else 100. With `read_prev`, `back1` does the
// same with x@prev into `seen1`, so x@prev is read (and leaves its layout to x@prev2) too, and
// `count` accumulates y from y@prev: a two-copy history beside the three-copy one (six phases).
GraphDesc prev2_graph(vk::PassLibrary& lib, FirstFrame policy, bool read_prev, std::uint32_t depth = 2) {
  GraphBuilder b({kW, kH});
  b.texture("x", Format::r32f).history(policy);
  b.texture("seen", Format::r32f);
  b.texture("seen1", Format::r32f);
  vk::add_callback_pass(b, lib, "stamp", {}, {{"dst", "x", Access::transfer_dst}}, [](vk::CreateContext& cc) {
    const vk::SlotRef dst = cc.output("dst");
    return vk::RecordFn([dst](vk::RecordContext& rc) {
      const VkClearColorValue value{{static_cast<float>(rc.frame.index + 1), 0, 0, 0}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(rc.cmd, rc.res.image(dst, rc.frame.phase)->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           &value, 1, &range);
    });
  });
  b.pass("back2", "test.accumulate")
      .read_prev("x", depth, Access::sampled, "prev")
      .write("seen", Access::storage_write, "out");
  b.output("seen");
  if (read_prev) {
    b.pass("back1", "test.accumulate")
        .read_prev("x", Access::sampled, "prev")
        .write("seen1", Access::storage_write, "out");
    b.output("seen1");
    b.texture("y", Format::r32f).history(policy);
    b.pass("count", "test.accumulate").read_prev("y", Access::sampled, "prev").write("y", Access::storage_write, "out");
    b.output("y");
  }
  return std::move(b).build();
}

TEST(VkGpuGraph, Prev2ReadsExactlyTheFrameBeforeLastThroughThreeRotatingCopies) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const bool read_prev : {false, true})
    for (const FirstFrame policy : {FirstFrame::clear, FirstFrame::invalid}) {
      const std::string what = std::string(read_prev ? "with" : "without") + " an @prev read, first frame " +
                               (policy == FirstFrame::clear ? "clear" : "invalid");
      Diagnostics d;
      auto lib = test_library();
      vk::GpuGraph g(ctx, prev2_graph(lib, policy, read_prev), lib, {}, d);
      ASSERT_TRUE(g.ok()) << d.format();
      ASSERT_NE(g.plan().physical("x@prev2"), nullptr) << what;
      // Three images that take turns, none copied: this frame's x is next frame's x@prev and the
      // frame after's x@prev2.
      for (std::uint64_t f = 0; f < 6; ++f) {
        EXPECT_EQ(g.image("x", f)->image, g.image("x@prev", f + 1)->image) << what;
        EXPECT_EQ(g.image("x", f)->image, g.image("x@prev2", f + 2)->image) << what;
        EXPECT_NE(g.image("x", f)->image, g.image("x", f + 1)->image) << what;
        EXPECT_NE(g.image("x", f)->image, g.image("x", f + 2)->image) << what;
        EXPECT_EQ(g.image("x", f)->image, g.image("x", f + 3)->image) << what;
      }
      vk::Runner run(ctx);
      // The first frames find the first-frame policy in copies no frame wrote yet: cleared to 0,
      // or invalid (the reader resets to 100).
      const float unwritten = policy == FirstFrame::clear ? 1.0f : 100.0f;
      for (std::uint64_t f = 0; f < 8; ++f) {
        run.run_frame(g, f);
        const float fv = static_cast<float>(f);
        EXPECT_EQ(uniform_value(g, "x", f), fv + 1) << what << ", frame " << f;
        EXPECT_EQ(uniform_value(g, "seen", f), f >= 2 ? fv : unwritten) << what << ", frame " << f;
        if (f >= 2) {
          EXPECT_EQ(uniform_value(g, "x@prev2", f), fv - 1) << what << ", frame " << f;
        }
        if (!read_prev) continue;
        EXPECT_EQ(uniform_value(g, "seen1", f), f >= 1 ? fv + 1 : unwritten) << what << ", frame " << f;
        EXPECT_EQ(uniform_value(g, "y", f), unwritten + fv) << what << ", frame " << f;
      }
    }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The deepest history, x@prev3: four copies (two of them alive all frame, read by nobody), four
// phases, and the frame three back on every frame from the fourth.
TEST(VkGpuGraph, Prev3ReadsTheFrameThreeBackThroughFourRotatingCopies) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const FirstFrame policy : {FirstFrame::clear, FirstFrame::invalid}) {
    Diagnostics d;
    auto lib = test_library();
    vk::GpuGraph g(ctx, prev2_graph(lib, policy, false, 3), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    ASSERT_NE(g.plan().physical("x@prev3"), nullptr);
    for (std::uint64_t f = 0; f < 4; ++f) {
      EXPECT_EQ(g.image("x", f)->image, g.image("x@prev3", f + 3)->image);
      EXPECT_EQ(g.image("x", f)->image, g.image("x", f + 4)->image);
      for (std::uint64_t k = 1; k < 4; ++k) EXPECT_NE(g.image("x", f)->image, g.image("x", f + k)->image);
    }
    vk::Runner run(ctx);
    const float unwritten = policy == FirstFrame::clear ? 1.0f : 100.0f;
    for (std::uint64_t f = 0; f < 9; ++f) {
      run.run_frame(g, f);
      EXPECT_EQ(uniform_value(g, "seen", f), f >= 3 ? static_cast<float>(f) - 1 : unwritten) << "frame " << f;
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkGpuGraph, AbstractPassesAreRefused) {
  auto& ctx = test::vk_context();
  GraphBuilder b({kW, kH});
  b.texture("a", Format::r32f);
  b.pass("model").write("a", Access::storage_write);
  b.output("a");
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
  EXPECT_FALSE(g.ok());
  EXPECT_NE(d.format().find("abstract"), std::string::npos) << d.format();
}

}  // namespace gpu_graph_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace gpu_graph_test {

TEST(VkGpuGraph, APlanLargerThanDeviceMemoryIsRefusedBeforeAnyAllocation) {
  // 256 outputs of 1 GiB each, all alive at the end of the frame: 256 GiB, more than any device
  // local heap; the error names the need and the device's largest heap instead of failing inside
  // an allocation.
  auto& ctx = test::vk_context();
  GraphBuilder b({16384, 16384});
  for (int i = 0; i < 256; ++i) {
    const std::string name = 't' + std::to_string(i);
    b.texture(name, Format::r32f);
    b.pass("fill" + std::to_string(i), "test.fill").param("base", {1.0, {}}).write(name, Access::storage_write, "out");
    b.output(name);
  }
  Diagnostics d;
  const auto lib = test_library();
  vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
  EXPECT_FALSE(g.ok());
  EXPECT_NE(d.format().find("bytes of device memory, but " + ctx.device_name() + " has"), std::string::npos)
      << d.format();
  EXPECT_EQ(g.allocated_bytes(), 0u);
}

}  // namespace gpu_graph_test
}  // namespace
}  // namespace fg
