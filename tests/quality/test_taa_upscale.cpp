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
    std::printf("%s camera, scale %.3f, %-8s: %.2f dB FLIP %.4f temporal error %.5f\n", camera.c_str(), scale, name,
                s.psnr, s.flip, s.temporal_error);
  return m;
}

// Measured at 320x180, 32 frames, scale 0.667, textures with mips and the upscaler's LOD bias
// (native / upscaled / bilinear, dB): static 43.46 / 43.48 / 34.36, translating 40.29 / 40.54 /
// 33.69, rotating 39.60 / 38.74 / 33.24; temporal error upscaled / native 0.44, 0.86, 0.88.
// Rotating, the upscaler is short of native by more than half a decibel (passes/taa/README.md
// has 1280x720): the bounds below hold what it does.
void expect_close_to_native(const std::string& camera, double within_db) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Measured m = measure(camera, 0.667f);
  ASSERT_TRUE(m.ok);
  EXPECT_GT(m.upscaled.psnr, m.native.psnr - within_db);
  EXPECT_LT(m.upscaled.flip, m.native.flip + 0.01);
  EXPECT_GT(m.upscaled.psnr, m.bilinear.psnr + 2.0) << "no better than resizing a lower-resolution TAA";
  EXPECT_LT(m.upscaled.temporal_error, 1.2 * m.native.temporal_error);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(QualityTaaUpscale, AtRestTwoThirdsOfTheSizeIsWithinHalfADecibelOfNative) { expect_close_to_native("static", 0.5); }
TEST(QualityTaaUpscale, TranslatingItIsWithinHalfADecibelOfNative) {
  expect_close_to_native("translating", 0.5);
}
TEST(QualityTaaUpscale, RotatingItIsWithinOneDecibelOfNative) { expect_close_to_native("rotating", 1.0); }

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
// 3x3 box six wide), with the defaults (motion_box 2.5, edge_box 1.5) against motion_box 0: 39.35
// against 38.95 dB at 640x360 (at 1280x720 -3.36 against -4.71 dB from native; at 320x180, too
// coarse for it, 0.2 dB). Where history lands on pixel centres (nothing moves there) the box is the
// 3x3 one either way.
TEST(QualityTaaUpscale, HoldingMovedHistoryToTheNearestSamplesGainsAtHalfTheSize) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("rotating", {640, 360});
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.5f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.5f, {{"motion_box", 0.0}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("rotating, scale 0.5, 640x360: motion_box 2.5 %.2f dB, 0 %.2f dB\n", with->psnr, without->psnr);
  EXPECT_GT(with->psnr, without->psnr + 0.2);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// `edge_box`: where history moves across a depth edge, the near samples' box is 1.5 standard
// deviations instead of motion_box's 2.5 (the closest depth's motion moves the farther surface's
// history wrongly there). Rotating at 0.667, 640x360: 41.83 against 41.60 dB with edge_box 0
// (at 1280x720 -1.59 against -1.83 from native).
TEST(QualityTaaUpscale, HoldingHistoryTighterAcrossDepthEdgesGainsRotating) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("rotating", {640, 360});
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.667f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.667f, {{"edge_box", 0.0}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("rotating, scale 0.667, 640x360: edge_box 1.5 %.2f dB (temporal %.5f), 0 %.2f dB (%.5f)\n", with->psnr,
              with->temporal_error, without->psnr, without->temporal_error);
  EXPECT_GT(with->psnr, without->psnr + 0.1);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The earlier frames' render samples (graphs/taa_upscale.yaml binds hdr@prev, hdr@prev2, hdr@prev3,
// motion@prev and motion@prev2), gathered again where they lie this frame, count beside this
// frame's. At 0.667, 320x180, with all three, with the last two (third_back_weight 0), last
// frame's alone (before_last_weight 0 too) and without them (previous_weight 0 as well, and
// motion_blend 0.5, its best without them): translating 40.54, 40.27, 39.87 and 39.36 dB,
// rotating 38.74, 38.48, 38.06 and 37.74 (native 40.29 and 39.60), with less flicker (temporal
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
  const auto without = upscaled(*s->camera, 0.667f,
                                {{"previous_weight", 0.0}, {"before_last_weight", 0.0}, {"third_back_weight", 0.0},
                                 {"motion_blend", 0.5}},
                                s->d);
  ASSERT_TRUE(with && two && last_only && without) << s->d.format();
  std::printf("%s, scale 0.667: with the three earlier frames' samples %.2f dB (temporal %.5f), the last two's %.2f dB "
              "(%.5f), last frame's alone %.2f dB (%.5f), without %.2f dB (%.5f)\n",
              path.c_str(), with->psnr, with->temporal_error, two->psnr, two->temporal_error, last_only->psnr,
              last_only->temporal_error, without->psnr, without->temporal_error);
  EXPECT_GT(with->psnr, without->psnr + db_all);
  EXPECT_GT(two->psnr, last_only->psnr + db_before_last);
  EXPECT_GT(with->psnr, two->psnr + db_third);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_LT(with->temporal_error, without->temporal_error * 1.05);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}
TEST(QualityTaaUpscale, EarlierFramesSamplesGainTranslating) { expect_earlier_samples_gain("translating", 0.6, 0.2, 0.15); }
TEST(QualityTaaUpscale, EarlierFramesSamplesGainRotating) { expect_earlier_samples_gain("rotating", 0.5, 0.2, 0.15); }

// `still_blend`: where nothing moves, history keeps twice `blend`'s samples (1 / 0.05 - 1 against
// 1 / 0.1 - 1). At rest, 0.667, 320x180: 43.47 dB against 43.24 with still_blend at `blend`'s
// 0.1 (native 43.46), and less flicker (temporal error 0.00016 against 0.00023).
TEST(QualityTaaUpscale, AtRestALongerHistoryGains) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto s = study_of("static");
  ASSERT_TRUE(s->camera->ok());
  const auto with = upscaled(*s->camera, 0.667f, {}, s->d);
  const auto without = upscaled(*s->camera, 0.667f, {{"still_blend", 0.1}}, s->d);
  ASSERT_TRUE(with && without) << s->d.format();
  std::printf("static, scale 0.667: still_blend 0.05 %.2f dB (temporal %.5f), 0.1 %.2f dB (%.5f)\n", with->psnr,
              with->temporal_error, without->psnr, without->temporal_error);
  EXPECT_GT(with->psnr, without->psnr + 0.1);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_LT(with->temporal_error, without->temporal_error);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
