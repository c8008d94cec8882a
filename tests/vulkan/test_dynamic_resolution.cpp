// Dynamic resolution on lavapipe, with validation and synchronization validation on: a graph
// allocated for its largest render scale renders any lower one into the part of its render-size
// images that scale covers, exactly as a graph compiled for that scale does, and changing the
// scale between frames allocates nothing and keeps the display-size history. Both the temporal
// upscaler alone (graphs/taa_upscale.yaml) and the upscaled default graph (graphs/upscale.yaml:
// Hi-Z, SSR, the reflections' reprojection and the composite at the render size too).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/truth/reference.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace dynamic_resolution_test {

constexpr Extent2D kDisplay{320, 180};

GraphDesc upscale_graph(float scale, float largest) {
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_upscale.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  if (!g) return {};
  g->render_scale = scale;
  g->max_render_scale = largest;
  g->outputs = {"ldr", "taa_out"};
  return *g;
}

std::string file_text(const std::string& path) {
  std::ifstream f(std::string(FG_SOURCE_DIR) + "/" + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// graphs/upscale.yaml allocated for `largest` (0: for `scale`) and starting at `scale`, its
// reflections found by `method` (depth_history binds depth@prev, which makes depth a history).
// Its render-size images are outputs too, so that they can be read after a frame.
GraphDesc default_upscaled(float scale, float largest, const std::string& method = "candidates") {
  std::string text = file_text("graphs/upscale.yaml");
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "graphs/upscale.yaml no longer has: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("method: candidates", "method: " + method);
  if (method == "depth_history") {
    replace("depth:      { resolution: render, format: d32f }",
            "depth: { resolution: render, format: d32f, history: true }");
    replace("      history: reflection@prev\n", "      history: reflection@prev\n      depth_history: depth@prev\n");
  }
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_string(text, "graphs/upscale.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  if (!g) return {};
  g->render_scale = scale;
  g->max_render_scale = largest;
  g->outputs = {"ldr", "taa_out", "hiz", "ssr_hit", "reflection", "lit", "reflection_blend"};
  return *g;
}

// The render-size images of graphs/upscale.yaml a frame writes (hiz: its mip 0).
const char* const kRenderSize[] = {"hiz", "ssr_hit", "reflection", "lit", "reflection_blend"};

struct Scene {
  scene::Runtime rt;
  explicit Scene(const std::string& camera) {
    Diagnostics d;
    rt.scene = *scene::make_builtin_scene("room", d);
    rt.path = *scene::camera_path(camera, rt.scene, d);
  }
};

std::unique_ptr<vk::GpuGraph> build(const GraphDesc& g, Scene& s, Diagnostics& d) {
  vk::GpuGraphOptions o;
  o.compile.output_size = kDisplay;
  o.runtime = &s.rt;
  return std::make_unique<vk::GpuGraph>(test::vk_context(), g, passes::builtin_pass_library(), o, d);
}

std::vector<std::uint8_t> bytes_of(vk::GpuGraph& g, const std::string& name, std::uint64_t frame) {
  const auto r = g.read(name, frame);
  EXPECT_TRUE(r.has_value()) << name;
  return r ? r->bytes : std::vector<std::uint8_t>{};
}

// How many texels of the two equal-sized byte images differ, of `texel` bytes each.
std::size_t texels_differing(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                             std::size_t texel) {
  if (a.size() != b.size()) return std::max(a.size(), b.size()) / texel;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); i += texel)
    if (!std::equal(a.begin() + static_cast<std::ptrdiff_t>(i), a.begin() + static_cast<std::ptrdiff_t>(i + texel),
                    b.begin() + static_cast<std::ptrdiff_t>(i)))
      ++n;
  return n;
}

// Every render-size image of graphs/upscale.yaml after `frame`, byte for byte against `fixed`'s
// (allocated for that scale): `dynamic`'s images are larger, and read() gives the part its scale
// covers. `display` compares the display-size outputs too. What differs is reported as a count of
// texels.
void expect_same_render_size(vk::GpuGraph& dynamic, vk::GpuGraph& fixed, std::uint64_t frame, const std::string& what,
                             bool display) {
  for (const char* name : kRenderSize) {
    const auto a = dynamic.read(name, frame), b = fixed.read(name, frame);
    ASSERT_TRUE(a && b) << name;
    ASSERT_EQ(a->extent, b->extent) << name << ", " << what << ", frame " << frame;
    const std::size_t texel = b->bytes.size() / (static_cast<std::size_t>(b->extent.width) * b->extent.height);
    EXPECT_EQ(texels_differing(a->bytes, b->bytes, texel), 0u)
        << name << " (" << b->extent.width << "x" << b->extent.height << "), " << what << ", frame " << frame;
  }
  if (!display) return;
  for (const char* name : {"taa_out", "ldr"}) {
    const auto a = dynamic.read(name, frame), b = fixed.read(name, frame);
    ASSERT_TRUE(a && b) << name;
    const std::size_t texel = b->bytes.size() / (static_cast<std::size_t>(b->extent.width) * b->extent.height);
    EXPECT_EQ(texels_differing(a->bytes, b->bytes, texel), 0u) << name << ", " << what << ", frame " << frame;
  }
}

// At 0.5, 0.6 and 0.83, `graph(1, 1)` allocated for 1.0 and set to the scale against
// `graph(scale, 0)` compiled for it, four frames each from the first on (each pass sees the same
// sizes, so every byte matches, though the dynamic graph's render-size images are larger):
// `compare(dynamic, fixed, frame, scale)` after each frame.
template <class MakeGraph, class Compare>
void at_lower_scales_as_compiled(MakeGraph graph, Compare compare) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const float scale : {0.5f, 0.6f, 0.83f}) {
    Scene a("translating"), b("translating");
    Diagnostics d;
    auto dynamic = build(graph(1.0f, 1.0f), a, d);
    auto fixed = build(graph(scale, 0.0f), b, d);
    ASSERT_TRUE(dynamic->ok() && fixed->ok()) << d.format();
    std::string why;
    ASSERT_TRUE(dynamic->set_render_scale(scale, &why)) << why;
    vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 4; ++f) {
      run.run_frame(*dynamic, f);
      run.run_frame(*fixed, f);
      compare(*dynamic, *fixed, f, scale);
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkDynamicResolution, ALowerScaleRendersAsAGraphCompiledForIt) {
  at_lower_scales_as_compiled(upscale_graph, [](vk::GpuGraph& dynamic, vk::GpuGraph& fixed, std::uint64_t f,
                                                float scale) {
    EXPECT_EQ(bytes_of(dynamic, "ldr", f), bytes_of(fixed, "ldr", f)) << "scale " << scale << ", frame " << f;
    EXPECT_EQ(bytes_of(dynamic, "taa_out", f), bytes_of(fixed, "taa_out", f)) << "scale " << scale << ", frame " << f;
  });
}

TEST(VkDynamicResolution, TheUpscaledDefaultGraphAtALowerScaleRendersAsOneCompiledForIt) {
  at_lower_scales_as_compiled([](float scale, float largest) { return default_upscaled(scale, largest); },
                              [](vk::GpuGraph& dynamic, vk::GpuGraph& fixed, std::uint64_t f, float scale) {
                                expect_same_render_size(dynamic, fixed, f, "scale " + std::to_string(scale), true);
                              });
}

// The texels beyond a lower scale's part of the images hold what a larger scale wrote: a pass
// that read there (a size taken from the image, a uv over the whole image, a clamp to its edge)
// would differ from a graph compiled for the lower scale. Two frames at 1.0 seen from another
// camera (near the floor, so what they leave differs the most), three at the lower scale (the
// first with the reflection history invalid, the others on history of that scale, as a graph
// compiled for it starting there has), two back at 1.0; each reprojection method.
TEST(VkDynamicResolution, TheUpscaledDefaultGraphNeverReadsWhatALargerScaleLeft) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  struct Case {
    const char* method;
    float scale;
  };
  const Case cases[] = {{"candidates", 0.5f},    {"candidates", 0.6f},          {"candidates", 0.83f},
                        {"surface", 0.6f},       {"depth_history", 0.6f},       {"parallax_candidates", 0.6f},
                        {"depth_history", 0.5f}, {"parallax_candidates", 0.83f}};
  for (const Case& c : cases) {
    const std::string what = std::string(c.method) + " at " + std::to_string(c.scale);
    Scene a("grazing"), b("translating"), e("translating");
    Diagnostics d;
    auto dynamic = build(default_upscaled(1.0f, 1.0f, c.method), a, d);
    auto lower = build(default_upscaled(c.scale, 0.0f, c.method), b, d);
    auto full = build(default_upscaled(1.0f, 0.0f, c.method), e, d);
    ASSERT_TRUE(dynamic->ok() && lower->ok() && full->ok()) << d.format();
    vk::Runner run(ctx);
    std::uint64_t f = 0;
    for (; f < 2; ++f) run.run_frame(*dynamic, f);
    a.rt.path = b.rt.path;  // from frame 2 on, the camera the others see
    ASSERT_TRUE(dynamic->set_render_scale(c.scale));
    for (; f < 5; ++f) {
      run.run_frame(*dynamic, f);
      run.run_frame(*lower, f);
      expect_same_render_size(*dynamic, *lower, f, what, false);
    }
    // What is compared holds reflections: SSR hit, and the reprojection accumulated them.
    const auto r = lower->read("reflection", f - 1);
    ASSERT_TRUE(r);
    const std::vector<std::uint8_t> zero(8, 0);
    std::size_t lit = 0;
    for (std::size_t i = 0; i + 8 <= r->bytes.size(); i += 8)
      lit += std::equal(zero.begin(), zero.end(), r->bytes.begin() + static_cast<std::ptrdiff_t>(i)) ? 0 : 1;
    EXPECT_GT(lit, r->bytes.size() / 8 / 20) << what << ": fewer than 1 in 20 texels reflect";
    ASSERT_TRUE(dynamic->set_render_scale(1.0f));
    for (; f < 7; ++f) {
      run.run_frame(*dynamic, f);
      run.run_frame(*full, f);
      expect_same_render_size(*dynamic, *full, f, what + ", back at 1.0", false);
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkDynamicResolution, ASineOfScalesOnTheUpscaledDefaultGraphAllocatesNothing) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Scene s("translating"), t("translating");
  Diagnostics d;
  auto g = build(default_upscaled(1.0f, 1.0f), s, d);
  ASSERT_TRUE(g->ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(*g, 0);
  const std::uint64_t allocations = ctx.memory_allocations();
  constexpr std::uint64_t kFrames = 120;
  for (std::uint64_t f = 1; f < kFrames; ++f) {
    // A sine between 0.5 and 1.0, a period of 30 frames, a new scale every frame.
    const float scale = 0.75f + 0.25f * std::sin(static_cast<float>(f) * 0.20944f);
    ASSERT_TRUE(g->set_render_scale(scale));
    run.run_frame(*g, f);
  }
  EXPECT_EQ(ctx.memory_allocations(), allocations) << "a frame after the first allocated device memory";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);

  // After every scale of the sine has left its texels behind, three frames at 0.5 are those of a
  // graph compiled for 0.5 starting there.
  auto fixed = build(default_upscaled(0.5f, 0.0f), t, d);
  ASSERT_TRUE(fixed->ok()) << d.format();
  ASSERT_TRUE(g->set_render_scale(0.5f));
  for (std::uint64_t f = kFrames; f < kFrames + 3; ++f) {
    run.run_frame(*g, f);
    run.run_frame(*fixed, f);
    expect_same_render_size(*g, *fixed, f, "0.5 after the sine", false);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkDynamicResolution, ASineOfScalesAllocatesNothingAndKeepsDisplayHistory) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Scene s("static"), t("static");
  Diagnostics d;
  auto g = build(upscale_graph(1.0f, 1.0f), s, d);
  ASSERT_TRUE(g->ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(*g, 0);
  const std::uint64_t allocations = ctx.memory_allocations();
  double slowest_ms = 0;
  constexpr std::uint64_t kFrames = 300;
  for (std::uint64_t f = 1; f < kFrames; ++f) {
    // A sine between 0.5 and 1.0, a period of 60 frames; the last 24 frames at 0.667.
    const float scale = f + 24 >= kFrames ? 0.667f : 0.75f + 0.25f * std::sin(static_cast<float>(f) * 0.10472f);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(g->set_render_scale(scale));
    slowest_ms =
        std::max(slowest_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_FLOAT_EQ(g->render_scale(), scale);
    run.run_frame(*g, f);
  }
  EXPECT_EQ(ctx.memory_allocations(), allocations) << "a frame after the first allocated device memory";
  std::printf("slowest set_render_scale: %.4f ms\n", slowest_ms);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);

  // The display-size history came through every change: 24 frames after the last one the image
  // is the one a graph at 0.667 converges to (run from frame 200 on, the same jitter phases).
  auto fixed = build(upscale_graph(0.667f, 0.0f), t, d);
  ASSERT_TRUE(fixed->ok()) << d.format();
  for (std::uint64_t f = kFrames - 100; f < kFrames; ++f) run.run_frame(*fixed, f);
  const auto a = truth::display_image(*g->read("ldr", kFrames - 1));
  const auto b = truth::display_image(*fixed->read("ldr", kFrames - 1));
  const double psnr = metrics::psnr(a, b);
  std::printf("after the sine, against 300 frames at 0.667: %.2f dB\n", psnr);
  EXPECT_GT(psnr, 40.0);
}

// read() of a render-size image below the largest scale gives the part the frame that wrote it
// covered: this frame's copy at this frame's size, `lit@prev` at last frame's, `lit@prev2` at the
// frame before last's, across two changes of scale; display-size images stay whole. (That the
// part holds what a graph compiled for the scale writes, byte for byte, is the tests above.)
TEST(VkDynamicResolution, ReadGivesEachCopyThePartItsFrameWrote) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Scene a("translating");
  Diagnostics d;
  auto g = build(default_upscaled(1.0f, 1.0f), a, d);
  ASSERT_TRUE(g->ok()) << d.format();
  const float scales[] = {1.0f, 0.5f, 0.6f, 0.6f};
  const auto size_at = [](float s) { return render_size_of(kDisplay, s); };
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < std::size(scales); ++f) {
    ASSERT_TRUE(g->set_render_scale(scales[f]));
    run.run_frame(*g, f);
    const auto lit = g->read("lit", f);
    ASSERT_TRUE(lit);
    EXPECT_EQ(lit->extent, size_at(scales[f])) << "frame " << f;
    EXPECT_EQ(lit->bytes.size(), std::size_t{8} * lit->extent.width * lit->extent.height) << "frame " << f;
    if (f >= 1) {
      const auto prev = g->read("lit@prev", f);
      ASSERT_TRUE(prev);
      EXPECT_EQ(prev->extent, size_at(scales[f - 1])) << "frame " << f;
    }
    if (f >= 2) {
      const auto prev2 = g->read("lit@prev2", f);
      ASSERT_TRUE(prev2);
      EXPECT_EQ(prev2->extent, size_at(scales[f - 2])) << "frame " << f;
    }
    const auto out = g->read("taa_out", f);
    ASSERT_TRUE(out);
    EXPECT_EQ(out->extent, kDisplay) << "frame " << f;
  }
  // Back at the largest scale: this frame's copy whole, last frame's (at 0.6) the bytes it read as.
  const auto part = g->read("lit", 3);
  ASSERT_TRUE(g->set_render_scale(1.0f));
  run.run_frame(*g, 4);
  const auto whole = g->read("lit@prev", 4);
  ASSERT_TRUE(part && whole);
  EXPECT_EQ(whole->extent, size_at(0.6f)) << "lit@prev holds the frame at 0.6";
  const auto now = g->read("lit", 4);
  ASSERT_TRUE(now);
  EXPECT_EQ(now->extent, size_at(1.0f));
  EXPECT_EQ(part->bytes, whole->bytes);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkDynamicResolution, ScalesOutsideTheAllocationAndPassesThatCannotAreRefused) {
  Scene s("static");
  Diagnostics d;
  auto g = build(upscale_graph(0.5f, 0.8f), s, d);
  ASSERT_TRUE(g->ok()) << d.format();
  std::string why;
  EXPECT_FALSE(g->set_render_scale(0.9f, &why));
  EXPECT_NE(why.find("outside (0, 0.8"), std::string::npos) << why;
  EXPECT_FALSE(g->set_render_scale(0.0f, &why));
  EXPECT_FLOAT_EQ(g->render_scale(), 0.5f);
  EXPECT_TRUE(g->set_render_scale(0.8f, &why)) << why;

  // A pass on render-size images whose type renders only at the largest scale (tonemap, here on
  // the render-size colour as a preview): at render_scale 1 the graph builds, and refuses any
  // other scale, naming it.
  const Registry reg = passes::builtin_registry();
  std::string text = file_text("graphs/taa_upscale.yaml");
  text.replace(text.find("  ldr:"), 0, "  preview: { format: rgba8, resolution: render }\n");
  text.replace(text.find("\noutputs:"), 0,
               "  - name: preview\n    type: tonemap\n    inputs: { color: hdr }\n    outputs: { color: preview }\n");
  auto fixed = yaml::load_graph_string(text, "taa_upscale_preview.yaml", reg, d);
  ASSERT_TRUE(fixed.has_value()) << d.format() << text;
  fixed->outputs = {"ldr", "preview"};
  fixed->max_render_scale = 0;
  Scene s2("static");
  auto full = build(*fixed, s2, d);
  ASSERT_TRUE(full->ok()) << d.format();
  EXPECT_FALSE(full->set_render_scale(0.5f, &why));
  EXPECT_NE(why.find("preview (tonemap)"), std::string::npos) << why;
  // Asked to start below its largest, it does not build.
  fixed->max_render_scale = 1.0f;
  Diagnostics d2;
  auto below = build(*fixed, s2, d2);
  EXPECT_FALSE(below->ok());
  EXPECT_NE(d2.format().find("render only at the largest"), std::string::npos) << d2.format();

  // graphs/upscale.yaml has none: every scale up to its allocation is taken.
  auto def = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/upscale.yaml", reg, d);
  ASSERT_TRUE(def.has_value()) << d.format();
  def->max_render_scale = 1.0f;
  auto upscaled = build(*def, s2, d);
  ASSERT_TRUE(upscaled->ok()) << d.format();
  EXPECT_TRUE(upscaled->set_render_scale(0.5f, &why)) << why;
}

}  // namespace dynamic_resolution_test
}  // namespace
// `fg run --render-scale-path`: each frame at the path's scale, the render-size images allocated
// once for the largest (the same bytes as a run at that scale alone), no validation error, and
// report.json lists the scales.
TEST(VkDynamicResolution, FgRunFollowsARenderScalePath) {
  const std::string out = ::testing::TempDir() + "fg_run_scale_path";
  const std::string graph = std::string(FG_SOURCE_DIR) + "/graphs/upscale.yaml --size 96x54 --validate";
  auto report = [&out] {
    std::ifstream in(out + "/report.json");
    return nlohmann::json::parse(in);
  };
  std::string text;
  ASSERT_EQ(test::run_fg("run " + graph + " --frames 10 --render-scale-path sine:0.5:1:8 --out " + out, &text), 0)
      << text;
  const auto r = report();
  ASSERT_EQ(r["render_scales"].size(), 10u) << r.dump();
  for (int f = 0; f < 10; ++f) {
    const double want = 0.5 + 0.5 * (0.5 - 0.5 * std::cos(2.0 * 3.14159265358979 * (f % 8) / 8.0));
    EXPECT_NEAR(r["render_scales"][f].get<double>(), want, 1e-6) << "frame " << f;
  }
  EXPECT_EQ(r["validation"]["errors"], 0) << r.dump();
  const auto allocated = r["memory"]["allocated_bytes"].get<std::uint64_t>();
  ASSERT_EQ(test::run_fg("run " + graph + " --frames 1 --set graph.render_scale=1 --out " + out, &text), 0) << text;
  EXPECT_EQ(allocated, report()["memory"]["allocated_bytes"].get<std::uint64_t>())
      << "the path's images are allocated for its largest scale, once";
  EXPECT_FALSE(report().contains("render_scales"));

  // A render-size image written out is the part its last frame covered: at 0.5 of 96x54, 48x27
  // of the 72x40 allocated for 0.75.
  ASSERT_EQ(test::run_fg("run " + graph + " --frames 4 --render-scale-path 0.75,0.5 --dump hdr --out " + out, &text),
            0)
      << text;
  EXPECT_EQ(report()["render_scales"], nlohmann::json({0.75, 0.5, 0.75, 0.5}));
  EXPECT_EQ(report()["validation"]["errors"], 0);
  Diagnostics d;
  const auto hdr = io::read_image(out + "/hdr.exr", d);
  ASSERT_TRUE(hdr) << d.format();
  EXPECT_EQ(hdr->width, 48u);
  EXPECT_EQ(hdr->height, 27u);
}

// What --render-scale-path cannot do is refused before a frame is written: a malformed path (exit
// 2), a graph with one size, a graph whose passes render only at its largest scale (exit 1).
TEST(VkDynamicResolution, FgRunRefusesRenderScalePathsItCannotFollow) {
  const std::string out = ::testing::TempDir() + "fg_run_scale_path_refused";
  std::filesystem::remove_all(out);
  const std::string upscale = std::string(FG_SOURCE_DIR) + "/graphs/upscale.yaml --size 64x36 --out " + out;
  std::string text;
  for (const char* bad : {"0.5,x", "5", "0", "sine:0.5", "sine:1:0.5", "sine:0.5:1:1", "sine:0.5:1:z"}) {
    SCOPED_TRACE(bad);
    EXPECT_EQ(test::run_fg("run " + upscale + " --render-scale-path '" + bad + "'", &text), 2) << text;
  }
  EXPECT_EQ(test::run_fg("run " + upscale + " --render-scale-path sine:1:0.5", &text), 2);
  EXPECT_NE(text.find("LO <= HI"), std::string::npos) << text;
  EXPECT_EQ(test::run_fg("run " + std::string(FG_SOURCE_DIR) + "/graphs/default.yaml --size 64x36 --out " + out +
                             " --render-scale-path 0.5",
                         &text),
            1);
  EXPECT_NE(text.find("no render-size images"), std::string::npos) << text;

  // A tonemap preview of the render-size colour renders only at the largest scale: starting
  // below it the graph does not build, starting at it the second frame's scale is refused.
  std::string yaml = dynamic_resolution_test::file_text("graphs/taa_upscale.yaml");
  yaml.replace(yaml.find("  ldr:"), 0, "  preview: { format: rgba8, resolution: render }\n");
  yaml.replace(yaml.find("\noutputs:"), 0,
               "  - name: preview\n    type: tonemap\n    inputs: { color: hdr }\n    outputs: { color: preview }\n");
  const std::string path = ::testing::TempDir() + "taa_upscale_preview.yaml";
  std::ofstream(path) << yaml;
  const std::string preview = path + " --size 64x36 --frames 3 --dump preview --out " + out;
  EXPECT_EQ(test::run_fg("run " + preview + " --render-scale-path 0.5,1", &text), 1);
  EXPECT_NE(text.find("render only at the largest"), std::string::npos) << text;
  EXPECT_EQ(test::run_fg("run " + preview + " --render-scale-path 1,0.5", &text), 1);
  EXPECT_NE(text.find("frame 1: render scale 0.5"), std::string::npos) << text;
  EXPECT_NE(text.find("preview (tonemap)"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out + "/report.json")) << "nothing is written by a refused run";
}

}  // namespace fg
