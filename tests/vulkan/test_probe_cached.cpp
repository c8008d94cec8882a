// The default graph's probe as a cached resource, on lavapipe with synchronization validation on:
// the capture, its prefilter and the split-sum table run on the first frame only, whatever the
// camera does (the probe sees static geometry only), the frames after read what they wrote, and
// an invalidation rewrites the probe and only the probe.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace probe_cached_test {

constexpr Extent2D kSize{160, 96};
const std::vector<std::string> kConditional = {"probe", "probe_filter", "brdf_lut"};

GraphDesc default_graph(const Registry& reg) {
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return g ? *g : GraphDesc{};
}

scene::Runtime room(const std::string& path, bool moving_objects = true) {
  scene::Runtime rt;
  Diagnostics d;
  auto sc = scene::make_builtin_scene("room", d);
  EXPECT_TRUE(sc.has_value()) << d.format();
  rt.scene = std::move(*sc);
  scene::SceneOptions o;
  o.moving_objects = moving_objects;
  EXPECT_TRUE(scene::apply_scene_options(rt.scene, o, d)) << d.format();
  auto p = scene::camera_path(path, rt.scene, d);
  EXPECT_TRUE(p.has_value()) << d.format();
  rt.path = *p;
  return rt;
}

vk::GpuGraphOptions options(scene::Runtime& rt) {
  vk::GpuGraphOptions o;
  o.compile.output_size = kSize;
  o.runtime = &rt;
  return o;
}

// Per frame, whether pass `name` ran.
std::vector<int> ran(const std::vector<std::vector<vk::PassRun>>& frames, const vk::GpuGraph& g,
                     const std::string& name) {
  const int pos = g.plan().position_of(name);
  std::vector<int> out;
  for (const auto& f : frames) out.push_back(pos >= 0 && f[static_cast<std::size_t>(pos)].ran ? 1 : 0);
  return out;
}

// The room's moving objects are left out of the capture, so they do not make it stale either;
// with moving_objects=false nothing moves at all.
TEST(VkProbeCached, TheProbeRunsOnTheFirstFrameOnlyUnderEveryCameraPath) {
  auto& ctx = test::vk_context();
  const Registry reg = passes::builtin_registry();
  const GraphDesc desc = default_graph(reg);
  const auto lib = passes::builtin_pass_library();
  constexpr int kFrames = 5;
  const std::vector<int> first_only = {1, 0, 0, 0, 0}, every = {1, 1, 1, 1, 1};
  for (const bool moving : {true, false})
    for (const auto& path : scene::camera_path_names()) {
      SCOPED_TRACE(path + (moving ? "" : ", moving_objects=false"));
      ctx.reset_validation_counts();
      scene::Runtime rt = room(path, moving);
      Diagnostics d;
      vk::GpuGraph g(ctx, desc, lib, options(rt), d);
      ASSERT_TRUE(g.ok()) << d.format();
      vk::Runner runner(ctx);
      std::vector<std::vector<vk::PassRun>> frames;
      for (int f = 0; f < kFrames; ++f) {
        runner.run_frame(g, static_cast<std::uint64_t>(f));
        frames.push_back(g.last_frame_runs());
      }
      for (const auto& p : kConditional) EXPECT_EQ(ran(frames, g, p), first_only) << p;
      for (const char* p : {"gbuffer", "ssr", "reflections", "composite", "taa"})
        EXPECT_EQ(ran(frames, g, p), every) << p;
      const auto probe = static_cast<std::size_t>(g.plan().position_of("probe"));
      EXPECT_EQ(frames[0][probe].reason, "cached: 'probe' stale (first frame)");
      EXPECT_EQ(frames[3][probe].reason, "cached: 'probe' up to date (on_change, written on frame 0)");
      EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
    }
}

// What the frames that skip the probe show is what they would show if it ran on every frame:
// the same graph with nothing cached, image for image.
TEST(VkProbeCached, FramesThatSkipTheProbeShowWhatRewritingItWouldShow) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Registry reg = passes::builtin_registry();
  GraphDesc cached = default_graph(reg);
  cached.outputs.push_back("reflection_blend");  // kept to the frame's end, to be read back
  GraphDesc uncached = cached;
  for (auto& r : uncached.resources) {
    r.cached = false;
    r.update = CacheUpdate::on_change;
  }
  const auto lib = passes::builtin_pass_library();
  scene::Runtime rt_a = room("rotating"), rt_b = room("rotating");
  Diagnostics d;
  vk::GpuGraph a(ctx, cached, lib, options(rt_a), d), b(ctx, uncached, lib, options(rt_b), d);
  ASSERT_TRUE(a.ok() && b.ok()) << d.format();
  ASSERT_TRUE(b.plan().conditional.cached.empty());
  vk::Runner runner(ctx);
  for (std::uint64_t f = 0; f < 4; ++f) {
    runner.run_frame(a, f);
    runner.run_frame(b, f);
    for (const char* res : {"reflection_blend", "ldr"}) {
      const auto x = a.read(res, f), y = b.read(res, f);
      ASSERT_TRUE(x && y) << res;
      std::size_t differ = 0;
      for (std::size_t i = 0; i < x->bytes.size() && i < y->bytes.size(); ++i) differ += x->bytes[i] != y->bytes[i];
      EXPECT_EQ(differ, 0u) << res << " differs on frame " << f << " (bytes of " << x->bytes.size() << ")";
    }
  }
  EXPECT_FALSE(a.last_frame_runs()[static_cast<std::size_t>(a.plan().position_of("probe"))].ran);
  EXPECT_TRUE(b.last_frame_runs()[static_cast<std::size_t>(b.plan().position_of("probe"))].ran);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// An engine that moves its static geometry says so: the probe and its prefilter run again on the
// next frame, the table (`update: once`, not invalidated) does not.
TEST(VkProbeCached, AnInvalidatedProbeIsRewrittenOnTheNextFrameAndTheTableIsNot) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Registry reg = passes::builtin_registry();
  const auto lib = passes::builtin_pass_library();
  scene::Runtime rt = room("static");
  Diagnostics d;
  vk::GpuGraph g(ctx, default_graph(reg), lib, options(rt), d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner runner(ctx);
  std::vector<std::vector<vk::PassRun>> frames;
  for (int f = 0; f < 5; ++f) {
    if (f == 2) {
      EXPECT_TRUE(g.invalidate_cached("probe", "the scene moved"));
    }
    runner.run_frame(g, static_cast<std::uint64_t>(f));
    frames.push_back(g.last_frame_runs());
  }
  EXPECT_EQ(ran(frames, g, "probe"), (std::vector<int>{1, 0, 1, 0, 0}));
  EXPECT_EQ(ran(frames, g, "probe_filter"), (std::vector<int>{1, 0, 1, 0, 0}));
  EXPECT_EQ(ran(frames, g, "brdf_lut"), (std::vector<int>{1, 0, 0, 0, 0}));
  EXPECT_EQ(frames[2][static_cast<std::size_t>(g.plan().position_of("probe"))].reason,
            "cached: 'probe' stale (invalidated: the scene moved)");
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace probe_cached_test
}  // namespace
}  // namespace fg
