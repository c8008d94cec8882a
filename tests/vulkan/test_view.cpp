// The frame's view on the device: view.convert turns every depth and motion convention into the
// internal ones exactly as the CPU maps do, the G-buffer publishes the view its images were drawn
// with (the one path every pass reads), GpuGraph::set_view refuses a broken view, and a pass that
// needs a view and finds none says so.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "framegraph/core/builder.hpp"
#include "framegraph/plugin/fg_plugin.h"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace view_test {

constexpr std::uint32_t kW = 19, kH = 11;

template <typename T>
std::span<const std::uint8_t> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T)};
}

// A graph of one view.convert over imported depth (r32f) and motion (rgba32f, last frame's depth
// in the third channel).
struct ConvertGraph {
  vk::Texture2D depth, motion;
  std::unique_ptr<vk::GpuGraph> graph;
};

ConvertGraph convert_graph(vk::Context& ctx, const std::vector<float>& depth, const std::vector<glm::vec4>& motion) {
  ConvertGraph c;
  c.depth = vk::Texture2D(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, bytes_of(depth));
  c.motion = vk::Texture2D(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(motion));
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  b.texture("engine_depth", Format::r32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("engine_motion", Format::rgba32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("depth", Format::r32f);
  b.texture("motion", Format::rgba32f);
  b.pass("convert", "view.convert")
      .read("engine_depth", Access::sampled, "depth")
      .read("engine_motion", Access::sampled, "motion")
      .write("depth", Access::storage_write, "depth")
      .write("motion", Access::storage_write, "motion");
  b.output("depth").output("motion");
  vk::GpuGraphOptions o;
  o.imports["engine_depth"] = {c.depth.image(), c.depth.view(), {kW, kH}, 1};
  o.imports["engine_motion"] = {c.motion.image(), c.motion.view(), {kW, kH}, 1};
  Diagnostics d;
  c.graph = std::make_unique<vk::GpuGraph>(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
  EXPECT_TRUE(c.graph->ok()) << d.format();
  return c;
}

TEST(VkView, ConvertMatchesTheCpuMapsForEveryConvention) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const std::size_t n = std::size_t{kW} * kH;
  const DepthConvention depths[] = {{DepthDirection::reverse, DepthRange::zero_to_one},
                                    {DepthDirection::forward, DepthRange::zero_to_one},
                                    {DepthDirection::reverse, DepthRange::minus_one_to_one},
                                    {DepthDirection::forward, DepthRange::minus_one_to_one}};
  const MotionConvention motions[] = {{MotionUnits::uv, MotionDirection::previous_to_current, {1.0f, -1.0f}},
                                      {MotionUnits::pixels, MotionDirection::current_to_previous, {2.0f, 0.5f}}};
  int cases = 0;
  for (const DepthConvention dc : depths)
    for (const MotionConvention mc : motions) {
      std::vector<float> depth(n);
      std::vector<glm::vec4> motion(n);
      for (std::size_t i = 0; i < n; ++i) {
        depth[i] = u(rng);
        motion[i] = {u(rng) * 0.1f, u(rng) * 0.1f, u(rng), 0.0f};
      }
      ConvertGraph c = convert_graph(ctx, depth, motion);
      ASSERT_TRUE(c.graph->ok());
      View v;
      v.size = {kW, kH};
      v.depth = dc;
      v.motion = mc;
      c.graph->set_view(v);
      vk::Runner run(ctx);
      run.run_frame(*c.graph, 0);
      const auto got_depth = c.graph->read("depth", 0), got_motion = c.graph->read("motion", 0);
      ASSERT_TRUE(got_depth && got_motion);
      const DepthMap dm = depth_to_internal(dc);
      const auto ms = motion_to_internal(mc, v.size);
      int wrong = 0;
      for (std::size_t i = 0; i < n; ++i) {
        float d = 0;
        glm::vec4 m;
        std::memcpy(&d, got_depth->bytes.data() + i * 4, 4);
        std::memcpy(&m, got_motion->bytes.data() + i * 16, 16);
        const float want[4] = {dm(depth[i]), ms[0] * motion[i].x, ms[1] * motion[i].y, dm(motion[i].z)};
        const float have[4] = {d, m.x, m.y, m.z};
        for (int k = 0; k < 4; ++k)
          if (!(std::abs(have[k] - want[k]) <= 1e-6f * std::max(1.0f, std::abs(want[k]))) && wrong++ < 3)
            ADD_FAILURE() << "texel " << i << " channel " << k << ": " << have[k] << ", CPU " << want[k];
      }
      EXPECT_EQ(wrong, 0);
      ++cases;
    }
  EXPECT_EQ(cases, 8);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkView, ConvertWithoutAViewIsAnErrorNamingThePass) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const std::size_t n = std::size_t{kW} * kH;
  ConvertGraph c = convert_graph(ctx, std::vector<float>(n, 0.5f), std::vector<glm::vec4>(n, glm::vec4(0.0f)));
  ASSERT_TRUE(c.graph->ok());
  std::string message;
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    try {
      c.graph->record(cmd, 0);
    } catch (const vk::Error& e) {
      message = e.what();
    }
  });
  EXPECT_NE(message.find("'convert'"), std::string::npos) << message;
  EXPECT_NE(message.find("has no view"), std::string::npos) << message;
  // A broken view is refused when it is set, saying what is wrong.
  View v;
  v.size = {kW, kH};
  v.near = -1.0f;
  try {
    c.graph->set_view(v);
    ADD_FAILURE() << "a view with near -1 was taken";
  } catch (const vk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("near"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The default graph: each frame ends with the view the G-buffer drew with (make_view of its
// cameras), bit for bit, and the G-buffer's replaces one an engine set.
TEST(VkView, TheGBufferPublishesTheViewItDrewWith) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Registry reg = passes::builtin_registry();
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, d);
  ASSERT_TRUE(g.has_value()) << d.format();
  scene::Runtime rt;
  auto sc = scene::make_builtin_scene("room", d);
  ASSERT_TRUE(sc.has_value()) << d.format();
  rt.scene = std::move(*sc);
  auto path = scene::camera_path("rotating", rt.scene, d);
  ASSERT_TRUE(path.has_value()) << d.format();
  rt.path = *path;
  vk::GpuGraphOptions o;
  o.compile.output_size = Extent2D{64, 36};
  o.runtime = &rt;
  vk::GpuGraph gpu(ctx, *g, passes::builtin_pass_library(), o, d);
  ASSERT_TRUE(gpu.ok()) << d.format();
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 3; ++f) {
    if (f == 1) {
      View engine;
      engine.size = {64, 36};
      engine.jitter_px = {0.25f, 0.25f};
      gpu.set_view(engine);
    }
    run.run_frame(gpu, f);
    ASSERT_NE(gpu.last_view(), nullptr);
    const View want = scene::make_view(rt.drawn.cur, rt.drawn.prev);
    const View& got = *gpu.last_view();
    EXPECT_EQ(got.view, want.view) << "frame " << f;
    EXPECT_EQ(got.proj, want.proj) << "frame " << f;
    EXPECT_EQ(got.prev_view, want.prev_view) << "frame " << f;
    EXPECT_EQ(got.prev_proj, want.prev_proj) << "frame " << f;
    EXPECT_EQ(got.jitter_px, want.jitter_px) << "frame " << f;
    EXPECT_EQ(got.prev_jitter_px, want.prev_jitter_px) << "frame " << f;
    EXPECT_EQ(got.eye, want.eye) << "frame " << f;
    EXPECT_EQ(got.size, (Extent2D{64, 36}));
    EXPECT_TRUE(internal_conventions(got));
    if (f > 0) {
      EXPECT_NE(got.view, got.prev_view) << "the rotating camera moves";
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A plugin's record gets the frame's view as FgView, every field as the engine set it.
TEST(VkView, PluginsGetTheFramesViewInTheirRecordInfo) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const std::string path = std::string(FG_BINARY_DIR) + "/plugins/fg_test_plugin_view_probe_1.so";
  Registry reg = passes::builtin_registry();
  vk::PluginHost host;
  Diagnostics d;
  ASSERT_TRUE(host.load(path, reg, d)) << d.format();
  vk::PassLibrary lib = passes::builtin_pass_library();
  host.add_to(lib);
  GraphBuilder b({kW, kH});
  b.texture("out", Format::r32f);
  b.pass("probe", "test.view_probe").write("out", Access::storage_write, "out");
  b.output("out");
  vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  View v;
  for (int i = 0; i < 16; ++i) {
    v.view[static_cast<std::size_t>(i)] = static_cast<float>(i);
    v.prev_proj[static_cast<std::size_t>(i)] = static_cast<float>(-i);
  }
  v.jitter_px = {0.3f, -0.2f};
  v.prev_eye = {1.0f, 2.0f, 3.0f};
  v.near = 0.5f;
  v.size = {kW, kH};
  v.depth = {DepthDirection::forward, DepthRange::minus_one_to_one};
  v.motion = {MotionUnits::uv, MotionDirection::previous_to_current, {1.0f, -1.0f}};
  g.set_view(v);
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  void* lib_handle = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(lib_handle, nullptr) << "the plugin is loaded";
  using Last = int (*)(FgView*);
  const auto last = reinterpret_cast<Last>(dlsym(lib_handle, "fg_test_view_probe_last"));
  ASSERT_NE(last, nullptr);
  FgView got{};
  ASSERT_EQ(last(&got), 1) << "the record got no view";
  EXPECT_EQ(got.struct_size, sizeof(FgView));
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(got.view[i], v.view[i]);
    EXPECT_EQ(got.prev_proj[i], v.prev_proj[i]);
    EXPECT_EQ(got.proj[i], v.proj[i]);
  }
  EXPECT_EQ(got.jitter_px[0], 0.3f);
  EXPECT_EQ(got.jitter_px[1], -0.2f);
  EXPECT_EQ(got.prev_eye[2], 3.0f);
  EXPECT_EQ(got.near_plane, 0.5f);
  EXPECT_TRUE(std::isinf(got.far_plane));
  EXPECT_EQ(got.width, kW);
  EXPECT_EQ(got.height, kH);
  EXPECT_EQ(got.depth_direction, FG_DEPTH_FORWARD);
  EXPECT_EQ(got.depth_range, FG_DEPTH_MINUS_ONE_TO_ONE);
  EXPECT_EQ(got.motion_units, FG_MOTION_UV);
  EXPECT_EQ(got.motion_direction, FG_MOTION_PREVIOUS_TO_CURRENT);
  EXPECT_EQ(got.motion_scale[1], -1.0f);
  dlclose(lib_handle);  // the RTLD_NOLOAD reference; the host keeps its own
  // A frame without a view gives the plugin none.
  run.run_frame(g, 1);
  EXPECT_EQ(last(&got), 0);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace view_test
}  // namespace
}  // namespace fg
