// taa.upscale against the display-space supersampled reference of the TAA study (64 samples per
// pixel, box-filtered, each tonemapped), beside native TAA at the display size and native TAA at
// the render size resized bilinearly: on the room at 320x180, three camera paths, render scale
// 0.667 (FSR 2's quality mode).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/taa/study.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

GraphDesc graph(const std::string& file) {
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/" + file, reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return g ? *g : GraphDesc{};
}

struct Measured {
  passes::taa_study::Scores native, upscaled, bilinear;
  bool ok = false;
};

Measured measure(const std::string& camera, float scale) {
  auto& ctx = test::vk_context();
  Diagnostics d;
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  rt.path = *scene::camera_path(camera, rt.scene, d);
  passes::taa_study::Options o;
  o.size = {320, 180};
  const GraphDesc native = graph("taa_only.yaml");
  GraphDesc upscale = graph("taa_upscale.yaml");
  upscale.render_scale = scale;
  passes::taa_study::Camera study(ctx, native, rt, o, d);
  Measured m;
  EXPECT_TRUE(study.ok()) << d.format();
  if (!study.ok()) return m;
  const auto lib = passes::builtin_pass_library();
  const auto n = study.score(native, lib, d);
  const auto u = study.score(upscale, lib, d);
  const auto b = study.score_resized(native, render_size_of(o.size, scale), lib, d);
  EXPECT_TRUE(n && u && b) << d.format();
  if (!n || !u || !b) return m;
  m = {*n, *u, *b, true};
  for (const auto& [name, s] : {std::pair{"native", m.native}, {"upscaled", m.upscaled}, {"bilinear", m.bilinear}})
    std::printf("%s camera, scale %.3f, %-8s: %.2f dB (last 8 frames %.2f) FLIP %.4f temporal error %.5f\n",
                camera.c_str(), scale, name, s.psnr, s.psnr_window, s.flip, s.temporal_error);
  return m;
}

// Scored over the last 8 frames (Scores::psnr_window: their mean squared error), not the last
// frame alone, whose PSNR hangs on where its jitter fell (at 1280x720, rotating, the last frame's
// upscaled - native is -2.65, -1.43 and -1.18 dB after 29, 32 and 35 frames; over the last 8,
// -1.55, -1.60 and -1.65). Measured at 320x180, 32 frames, scale 0.667, textures with mips and
// the upscaler's LOD bias (native / upscaled / bilinear, dB over the last 8 frames): static
// 43.58 / 43.32 / 34.47, translating 41.24 / 39.99 / 33.90, rotating 40.24 / 38.86 / 33.33;
// temporal error upscaled / native 0.44, 0.86, 0.88. At this size (a render size of 213x120)
// the upscaler is further from native under motion than at 1280x720 (passes/taa/README.md: -0.13
// translating, -1.60 rotating); the bounds below hold what it does here.
void expect_close_to_native(const std::string& camera, double within_db) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Measured m = measure(camera, 0.667f);
  ASSERT_TRUE(m.ok);
  EXPECT_GT(m.upscaled.psnr_window, m.native.psnr_window - within_db);
  EXPECT_LT(m.upscaled.flip, m.native.flip + 0.01);
  EXPECT_GT(m.upscaled.psnr_window, m.bilinear.psnr_window + 2.0) << "no better than resizing a lower-resolution TAA";
  EXPECT_LT(m.upscaled.temporal_error, 1.2 * m.native.temporal_error);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(QualityTaaUpscale, AtRestTwoThirdsOfTheSizeIsWithinHalfADecibelOfNative) { expect_close_to_native("static", 0.5); }
TEST(QualityTaaUpscale, TranslatingItIsWithinOneAndAHalfDecibelsOfNative) {
  expect_close_to_native("translating", 1.5);
}
TEST(QualityTaaUpscale, RotatingItIsWithinOneAndAHalfDecibelsOfNative) { expect_close_to_native("rotating", 1.5); }

// graphs/taa_upscale.yaml at `scale` with the upscaler's params set, scored by `study`.
std::optional<passes::taa_study::Scores> upscaled(passes::taa_study::Camera& study, float scale,
                                                  const std::map<std::string, double>& params, Diagnostics& d) {
  GraphDesc g = graph("taa_upscale.yaml");
  g.render_scale = scale;
  int set = 0;
  for (auto& p : g.passes)
    if (p.type == "taa.upscale") {
      for (const auto& [name, value] : params) p.params[name] = ParamValue{value, {}};
      ++set;
    }
  EXPECT_EQ(set, 1);
  return study.score(g, passes::builtin_pass_library(), d);
}

struct Study {
  Diagnostics d;
  scene::Runtime rt;
  std::optional<passes::taa_study::Camera> camera;
};

std::unique_ptr<Study> study_of(const std::string& path, Extent2D size = {320, 180}) {
  auto s = std::make_unique<Study>();
  s->rt.scene = *scene::make_builtin_scene("room", s->d);
  s->rt.path = *scene::camera_path(path, s->rt.scene, s->d);
  passes::taa_study::Options o;
  o.size = size;
  s->camera.emplace(test::vk_context(), graph("taa_only.yaml"), s->rt, o, s->d);
  EXPECT_TRUE(s->camera->ok()) << s->d.format();
  return s;
}

// `motion_box`: where history moves, it is held to the render samples nearest the pixel as well
// as the 3x3 box. At half the size, rotating (where a render texel is two display pixels and the
// 3x3 box six wide), with the defaults (motion_box 2.5, edge_box 1.5) against motion_box 0: 39.91
// against 39.34 dB at 640x360 over the last 8 frames (the last frame alone at 1280x720: -3.36
// against -4.71 dB from native; at 320x180, too coarse for it, 0.2 dB). Where history lands on
// pixel centres (nothing moves there) the box is the 3x3 one either way.
TEST(QualityTaaUpscale, HoldingMovedHistoryToTheNearestSamplesGainsAtHalfTheSize) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("rotating", {640, 360});
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.5f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.5f, {{"motion_box", 0.0}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("rotating, scale 0.5, 640x360: motion_box 2.5 %.2f dB, 0 %.2f dB\n", with->psnr_window,
              without->psnr_window);
  EXPECT_GT(with->psnr_window, without->psnr_window + 0.2);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// `edge_box`: where history moves across a depth edge, the near samples' box is 1.5 standard
// deviations instead of motion_box's 2.5 (the closest depth's motion moves the farther surface's
// history wrongly there). Rotating at 0.667, 640x360, over the last 8 frames: 41.67 against
// 41.48 dB with edge_box 0 (the last frame alone at 1280x720: -1.59 against -1.83 from native).
TEST(QualityTaaUpscale, HoldingHistoryTighterAcrossDepthEdgesGainsRotating) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("rotating", {640, 360});
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.667f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.667f, {{"edge_box", 0.0}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("rotating, scale 0.667, 640x360: edge_box 1.5 %.2f dB (temporal %.5f), 0 %.2f dB (%.5f)\n",
              with->psnr_window, with->temporal_error, without->psnr_window, without->temporal_error);
  EXPECT_GT(with->psnr_window, without->psnr_window + 0.1);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The earlier frames' render samples (graphs/taa_upscale.yaml binds hdr@prev, hdr@prev2, hdr@prev3,
// motion@prev and motion@prev2), gathered again where they lie this frame, count beside this
// frame's. At 0.667, 320x180, with all three, with the last two (third_back_weight 0), last
// frame's alone (before_last_weight 0 too) and without them (previous_weight 0 as well, and
// motion_blend 0.5, its best without them), over the last 8 frames: translating 39.99, 39.76,
// 39.46 and 39.09 dB, rotating 38.86, 38.52, 38.14 and 37.79 (native 41.24 and 40.24), with less
// flicker (temporal
// error 0.00075, 0.00074, 0.00079, 0.00097 translating; 0.00101, 0.00103, 0.00109, 0.00133
// rotating).
void expect_earlier_samples_gain(const std::string& path, double db_all, double db_before_last, double db_third) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of(path);
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.667f, {}, s->d);
  const auto two = upscaled(*s->camera, 0.667f, {{"third_back_weight", 0.0}}, s->d);
  const auto last_only = upscaled(*s->camera, 0.667f, {{"before_last_weight", 0.0}, {"third_back_weight", 0.0}}, s->d);
  const auto without = upscaled(
      *s->camera, 0.667f,
      {{"previous_weight", 0.0}, {"before_last_weight", 0.0}, {"third_back_weight", 0.0}, {"motion_blend", 0.5}}, s->d);
  ASSERT_TRUE(with && two && last_only && without) << s->d.format();
  std::printf(
      "%s, scale 0.667: with the three earlier frames' samples %.2f dB (temporal %.5f), the last two's %.2f dB "
      "(%.5f), last frame's alone %.2f dB (%.5f), without %.2f dB (%.5f)\n",
      path.c_str(), with->psnr_window, with->temporal_error, two->psnr_window, two->temporal_error,
      last_only->psnr_window, last_only->temporal_error, without->psnr_window, without->temporal_error);
  EXPECT_GT(with->psnr_window, without->psnr_window + db_all);
  EXPECT_GT(two->psnr_window, last_only->psnr_window + db_before_last);
  EXPECT_GT(with->psnr_window, two->psnr_window + db_third);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_LT(with->temporal_error, without->temporal_error * 1.05);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}
TEST(QualityTaaUpscale, EarlierFramesSamplesGainTranslating) {
  expect_earlier_samples_gain("translating", 0.6, 0.2, 0.15);
}
TEST(QualityTaaUpscale, EarlierFramesSamplesGainRotating) { expect_earlier_samples_gain("rotating", 0.5, 0.2, 0.15); }

// `still_blend`: where nothing moves, history keeps twice `blend`'s samples (1 / 0.05 - 1 against
// 1 / 0.1 - 1). At rest, 0.667, 320x180, over the last 8 frames: 43.32 dB against 43.04 with
// still_blend at `blend`'s 0.1 (native 43.58), and less flicker (temporal error 0.00016 against
// 0.00023).
TEST(QualityTaaUpscale, AtRestALongerHistoryGains) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("static");
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.667f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.667f, {{"still_blend", 0.1}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("static, scale 0.667: still_blend 0.05 %.2f dB (temporal %.5f), 0.1 %.2f dB (%.5f)\n", with->psnr_window,
              with->temporal_error, without->psnr_window, without->temporal_error);
  EXPECT_GT(with->psnr_window, without->psnr_window + 0.1);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_LT(with->temporal_error, without->temporal_error);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
