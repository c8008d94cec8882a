// TAA against a supersampled ground truth (64 stratified sub-pixel renders of the scene passes,
// box-filtered), on scripted cameras of the built-in room, at small sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/truth/reference.hpp"
#include "passes/taa/study.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

constexpr Extent2D kSize{160, 90};

struct Setup {
  GraphDesc graph;
  scene::Runtime rt;
};

Setup setup(const std::string& camera, const std::string& rectification) {
  Setup s;
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  s.graph = *g;
  s.graph.outputs.push_back("hdr");  // keep this frame's jittered colour readable
  for (auto& p : s.graph.passes)
    if (p.type == "taa") p.params["rectification"] = {rectification, {}};
  s.rt.scene = *scene::make_builtin_scene("room", d);
  s.rt.path = *scene::camera_path(camera, s.rt.scene, d);
  return s;
}

// The rectification and ghosting tests below compare classic `taa` settings with each other
// (passes::taa_study::with_classic_taa): motion-adaptive feedback would hide the ghosts they look for.

// The graph of `s` on the device at `size`, with the built-in pass implementations.
std::unique_ptr<vk::GpuGraph> build(Setup& s, Extent2D size, Diagnostics& d) {
  vk::GpuGraphOptions o;
  o.compile.output_size = size;
  o.runtime = &s.rt;
  return std::make_unique<vk::GpuGraph>(test::vk_context(), s.graph, passes::builtin_pass_library(), o, d);
}

io::Image hdr_of(vk::GpuGraph& g, const std::string& name, std::uint64_t frame) {
  const auto r = g.read(name, frame);
  EXPECT_TRUE(r.has_value()) << name;
  return r ? truth::hdr_image(*r) : io::Image{};
}

struct Errors {
  double psnr, flip;
};
Errors errors(const io::Image& test, const io::Image& reference) {
  const auto a = metrics::display_encode(test), b = metrics::display_encode(reference);
  return {metrics::psnr(a, b), metrics::flip(b, a)};
}

TEST(QualityTaa, StaticCameraConvergesTowardsTheSupersampledReference) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = setup("static", "variance_clip");
  Diagnostics d;
  const auto built = build(s, kSize, d);
  ASSERT_TRUE(built->ok()) << d.format();
  auto& g = *built;
  vk::Runner run(ctx);
  std::vector<io::Image> late;
  const std::uint64_t last = 31;
  for (std::uint64_t f = 0; f <= last; ++f) {
    run.run_frame(g, f);
    if (f >= last - 7) late.push_back(metrics::display_encode(hdr_of(g, "taa_out", f)));
  }
  const auto reference = truth::render_reference(ctx, passes::builtin_pass_library(), s.graph, "hdr", s.rt, last, 64, kSize, d);
  ASSERT_TRUE(reference.has_value()) << d.format();
  const auto taa = errors(hdr_of(g, "taa_out", last), *reference);
  const auto single = errors(hdr_of(g, "hdr", last), *reference);
  std::printf("static camera, 32 frames: TAA PSNR %.2f dB FLIP %.4f; single jittered frame PSNR %.2f dB FLIP %.4f\n",
              taa.psnr, taa.flip, single.psnr, single.flip);
  // Measured on lavapipe at 160x90: TAA 44.52 dB / FLIP 0.0077 against 31.04 dB / 0.0217 for
  // the single jittered frame (40.96 dB / 0.0081 with the classic setting). The margins leave room
  // for small changes, not for a broken TAA.
  EXPECT_GT(taa.psnr, single.psnr + 5.0) << "TAA should be measurably closer to the reference";
  EXPECT_LT(taa.flip, single.flip * 0.6);
  const double instability = metrics::temporal_instability(late);
  std::printf("temporal instability over the last 8 frames: %.5f\n", instability);
  EXPECT_LT(instability, 0.01);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(QualityTaa, VarianceClipGhostsLessThanNoRectificationUnderMotion) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const std::string camera : {"translating", "rotating"}) {
    double psnr[2] = {0, 0};
    int k = 0;
    for (const std::string rect : {"none", "variance_clip"}) {
      auto s = setup(camera, rect);
      s.graph = passes::taa_study::with_classic_taa(s.graph);
      // Faster than the scripted defaults, so edges uncover background every frame: that is
      // where history that is not rectified ghosts.
      s.rt.path.amplitude *= 2.0f;
      s.rt.path.angular_frequency *= 8.0f;
      s.rt.path.angular_speed *= 6.0f;
      Diagnostics d;
      const auto built = build(s, kSize, d);
      ASSERT_TRUE(built->ok()) << d.format();
      auto& g = *built;
      vk::Runner run(ctx);
      const std::uint64_t last = 40;
      for (std::uint64_t f = 0; f <= last; ++f) run.run_frame(g, f);
      const auto reference = truth::render_reference(ctx, passes::builtin_pass_library(), s.graph, "hdr", s.rt, last, 16, kSize, d);
      ASSERT_TRUE(reference.has_value()) << d.format();
      psnr[k++] = errors(hdr_of(g, "taa_out", last), *reference).psnr;
    }
    std::printf("%s camera: PSNR vs per-frame reference: none %.2f dB, variance_clip %.2f dB\n", camera.c_str(),
                psnr[0], psnr[1]);
    EXPECT_GT(psnr[1], psnr[0]) << camera;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Swaps `taa` for taa.fast with its default params (the slots are the same).
void use_taa_fast(Setup& s) {
  for (auto& p : s.graph.passes)
    if (p.type == "taa") {
      p.type = "taa.fast";
      p.params.clear();
    }
}

// Turns on the depth disocclusion test: depth kept as history and read as depth@prev, and
// motion widened to rgba16f so it carries each surface's depth last frame.
void enable_disocclusion(Setup& s) {
  for (auto& r : s.graph.resources) {
    if (r.name == "depth") r.history = true;
    if (r.name == "motion") r.format = Format::rgba16f;
  }
  for (auto& p : s.graph.passes)
    if (p.type == "taa") p.reads.push_back({"depth", Access::sampled, true, -1, "depth_history", {}});
}

// Mean PSNR of taa_out against the per-frame reference over frames 32, 34, ..., 40.
double mean_psnr_late(Setup& s) {
  auto& ctx = test::vk_context();
  Diagnostics d;
  const auto built = build(s, kSize, d);
  EXPECT_TRUE(built->ok()) << d.format();
  if (!built->ok()) return 0;
  vk::Runner run(ctx);
  double sum = 0;
  int n = 0;
  for (std::uint64_t f = 0; f <= 40; ++f) {
    run.run_frame(*built, f);
    if (f < 32 || f % 2 != 0) continue;
    const auto reference = truth::render_reference(ctx, passes::builtin_pass_library(), s.graph, "hdr", s.rt, f, 16, kSize, d);
    EXPECT_TRUE(reference.has_value()) << d.format();
    if (!reference) return 0;
    sum += errors(hdr_of(*built, "taa_out", f), *reference).psnr;
    ++n;
  }
  return sum / n;
}

// A fast object in front of a static camera uncovers background every frame. Without
// rectification its history ghosts there; the depth test (last frame's depth against the depth
// the surface had last frame) rejects it. Measured on lavapipe at 160x90 with the default knobs:
// 42.07 dB without the test, 44.32 dB with it; with variance clip, 43.59 and 43.74 dB (the clip
// already removes most of the ghost, and the test costs nothing where it has nothing to find).
TEST(QualityTaa, DepthDisocclusionTestRemovesTheGhostOfAFastObject) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  double psnr[2][2] = {};
  const std::string rects[2] = {"none", "variance_clip"};
  for (int r = 0; r < 2; ++r)
    for (int with = 0; with < 2; ++with) {
      auto s = setup("static", rects[r]);
      for (auto& o : s.rt.scene.objects) o.motion.angular_frequency *= 8.0f;
      if (with) enable_disocclusion(s);
      psnr[r][with] = mean_psnr_late(s);
    }
  std::printf("fast object, static camera: none %.2f -> %.2f dB with the depth test; variance_clip %.2f -> %.2f dB\n",
              psnr[0][0], psnr[0][1], psnr[1][0], psnr[1][1]);
  EXPECT_GT(psnr[0][1], psnr[0][0] + 1.0) << "the test should remove most of the ghost";
  EXPECT_GT(psnr[1][1], psnr[1][0] - 0.2) << "the test should not cost accuracy where clipping already works";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Under camera motion the test must not reject history that is still good: the surfaces' depths
// change from frame to frame, and the test compares them with last frame's depth the surface had.
TEST(QualityTaa, DepthDisocclusionTestKeepsGoodHistoryUnderCameraMotion) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const std::string camera : {"translating", "rotating"}) {
    double psnr[2] = {};
    for (int with = 0; with < 2; ++with) {
      auto s = setup(camera, "variance_clip");
      s.rt.path.amplitude *= 2.0f;
      s.rt.path.angular_frequency *= 8.0f;
      s.rt.path.angular_speed *= 6.0f;
      if (with) enable_disocclusion(s);
      psnr[with] = mean_psnr_late(s);
    }
    std::printf("%s camera, variance_clip: %.2f dB without the depth test, %.2f dB with it\n", camera.c_str(), psnr[0],
                psnr[1]);
    EXPECT_GT(psnr[1], psnr[0] - 0.2) << camera;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// taa.fast swapped in by editing the YAML alone: the pass's `type:` and `params:` lines change,
// nothing else in the graph does. After 32 frames of a static camera it is measurably closer to
// the reference than one jittered frame, and it ghosts less behind a fast object than classic `taa`
// without rectification. Measured on lavapipe at 160x90: 44.25 dB / FLIP 0.0086 against
// 31.04 dB / 0.0217 for the single frame; 43.52 dB against 40.28 dB behind the fast object.
std::string taa_fast_yaml() {
  std::ifstream in(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string from =
      "    type: taa\n    params: { history_filter: catmull_rom, rectification: variance_clip, blend: 0.1 }\n";
  const std::string to = "    type: taa.fast\n    params: { feedback_min: 0.88, feedback_max: 0.97 }\n";
  std::string yaml = text.str();
  const auto at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << "graphs/taa_only.yaml changed: update this test's edit";
  if (at != std::string::npos) yaml.replace(at, from.size(), to);
  return yaml;
}

TEST(QualityTaa, TaaFastSwappedInByYamlConvergesAndRectifies) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  const auto swapped = yaml::load_graph_string(taa_fast_yaml(), "taa_only.yaml", reg, d);
  ASSERT_TRUE(swapped.has_value()) << d.format();
  ASSERT_FALSE(d.has_errors()) << d.format();

  auto s = setup("static", "variance_clip");
  s.graph = *swapped;
  s.graph.outputs.push_back("hdr");
  const auto built = build(s, kSize, d);
  ASSERT_TRUE(built->ok()) << d.format();
  vk::Runner run(ctx);
  const std::uint64_t last = 31;
  for (std::uint64_t f = 0; f <= last; ++f) run.run_frame(*built, f);
  const auto reference = truth::render_reference(ctx, passes::builtin_pass_library(), s.graph, "hdr", s.rt, last, 64, kSize, d);
  ASSERT_TRUE(reference.has_value()) << d.format();
  const auto fast = errors(hdr_of(*built, "taa_out", last), *reference);
  const auto single = errors(hdr_of(*built, "hdr", last), *reference);
  std::printf("taa.fast, static camera, 32 frames: PSNR %.2f dB FLIP %.4f; single jittered frame %.2f dB FLIP %.4f\n",
              fast.psnr, fast.flip, single.psnr, single.flip);
  EXPECT_GT(fast.psnr, single.psnr + 8.0);
  EXPECT_LT(fast.flip, single.flip * 0.6);

  double psnr[2] = {};
  for (int k = 0; k < 2; ++k) {
    auto m = setup("static", "none");
    m.graph = passes::taa_study::with_classic_taa(m.graph);
    if (k == 1) {
      m.graph = *swapped;
      m.graph.outputs.push_back("hdr");
    }
    for (auto& o : m.rt.scene.objects) o.motion.angular_frequency *= 8.0f;
    psnr[k] = mean_psnr_late(m);
  }
  std::printf("fast object: taa without rectification %.2f dB, taa.fast %.2f dB\n", psnr[0], psnr[1]);
  EXPECT_GT(psnr[1], psnr[0] + 1.5) << "taa.fast clamps history to the neighbourhood";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// NaN written into the history for one frame is gone two frames later (in fact at once: the
// resolve treats non-finite history as invalid).
// On the first frame there is no history, so the output is this frame's colour, also with the
// depth disocclusion test on: last frame's depth holds nothing yet and must not be consulted
// (rejected pixels would otherwise take the filtered colour).
TEST(QualityTaa, FirstFrameIsThisFramesColourWithTheDepthTestOn) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const bool fast : {false, true}) {
    auto s = setup("rotating", "variance_clip");
    if (fast) use_taa_fast(s);
    enable_disocclusion(s);
    Diagnostics d;
    const auto built = build(s, kSize, d);
    ASSERT_TRUE(built->ok()) << d.format();
    vk::Runner run(ctx);
    run.run_frame(*built, 0);
    const auto out = hdr_of(*built, "taa_out", 0), hdr = hdr_of(*built, "hdr", 0);
    ASSERT_EQ(out.pixels.size(), hdr.pixels.size());
    double worst = 0;
    for (std::size_t i = 0; i < out.pixels.size(); ++i)
      if (i % 4 != 3)
        worst = std::max(worst, std::abs(static_cast<double>(out.pixels[i]) - hdr.pixels[i]) /
                                    std::max(std::abs(static_cast<double>(hdr.pixels[i])), 1e-2));
    EXPECT_LT(worst, 2e-3) << (fast ? "taa.fast" : "taa") << ": largest relative difference from this frame's colour";
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

void nan_in_history_is_gone(bool fast);

TEST(QualityTaa, NanInHistoryLeavesNoNanTwoFramesLater) {
  for (const bool fast : {false, true}) {
    SCOPED_TRACE(fast ? "taa.fast" : "taa");
    nan_in_history_is_gone(fast);
  }
}

void nan_in_history_is_gone(bool fast) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = setup("static", "variance_clip");
  if (fast) use_taa_fast(s);
  Diagnostics d;
  const auto built = build(s, kSize, d);
  ASSERT_TRUE(built->ok()) << d.format();
  auto& g = *built;
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 8; ++f) run.run_frame(g, f);
  // Poison frame 7's output, which frame 8 reads as taa_out@prev.
  const auto* img = g.image("taa_out", 7);
  ASSERT_NE(img, nullptr);
  const VkImageLayout layout =
      vk::to_vk(g.plan().barriers.final_layout[static_cast<std::size_t>(g.plan().physical_index("taa_out"))]);
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT);
    const VkClearColorValue nan{{std::nanf(""), std::nanf(""), std::nanf(""), 1.0f}};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &nan, 1, &range);
    vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, layout,
                      VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
  });
  EXPECT_GT(metrics::non_finite(hdr_of(g, "taa_out", 7)), 0u) << "the poison should be in place";
  run.run_frame(g, 8);
  run.run_frame(g, 9);
  EXPECT_EQ(metrics::non_finite(hdr_of(g, "taa_out", 8)), 0u);
  EXPECT_EQ(metrics::non_finite(hdr_of(g, "taa_out", 9)), 0u);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(QualityTaa, TinyTargetsStayFinite) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const bool fast : {false, true})
    for (const Extent2D size : {Extent2D{1, 1}, Extent2D{3, 3}}) {
      auto s = setup("rotating", "variance_clip");
      if (fast) use_taa_fast(s);
      Diagnostics d;
      const auto built = build(s, size, d);
      ASSERT_TRUE(built->ok()) << d.format();
      auto& g = *built;
      vk::Runner run(ctx);
      for (std::uint64_t f = 0; f < 4; ++f) run.run_frame(g, f);
      EXPECT_EQ(metrics::non_finite(hdr_of(g, "taa_out", 3)), 0u)
          << (fast ? "taa.fast " : "taa ") << size.width << "x" << size.height;
    }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
