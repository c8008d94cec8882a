// taa.upscale against the display-space supersampled reference of the TAA study (64 samples per
// pixel, box-filtered, each tonemapped), beside native TAA at the display size and native TAA at
// the render size resized bilinearly: on the room at 320x180, three camera paths, render scale
// 0.667 (FSR 2's quality mode).
#include <gtest/gtest.h>

#include <cstdio>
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
// (native / upscaled / bilinear, dB): static 43.46 / 43.34 / 34.36, translating 40.29 / 39.03 /
// 33.69, rotating 39.60 / 37.43 / 33.24; temporal error upscaled / native 0.61, 1.14, 1.16. Under
// motion the upscaler is short of native by more than half a decibel (passes/taa/README.md has
// 1280x720): the bounds below hold what it does.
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
TEST(QualityTaaUpscale, TranslatingItIsWithinOneAndAHalfDecibelsOfNative) {
  expect_close_to_native("translating", 1.5);
}
TEST(QualityTaaUpscale, RotatingItIsWithinTwoAndAHalfDecibelsOfNative) { expect_close_to_native("rotating", 2.5); }

// `motion_box`: where history moves, it is held to the render samples nearest the pixel as well
// as the 3x3 box. At half the size, rotating (where a render texel is two display pixels and the
// 3x3 box six wide), that measured 0.56 dB closer to the reference than the box alone (-3.83
// against -4.39 dB from native at 320x180; 1.6 dB at 1280x720). Where history lands on pixel
// centres (nothing moves there) the box is the 3x3 one either way.
TEST(QualityTaaUpscale, HoldingMovedHistoryToTheNearestSamplesGainsAtHalfTheSize) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  rt.path = *scene::camera_path("rotating", rt.scene, d);
  passes::taa_study::Options o;
  o.size = {320, 180};
  const GraphDesc native = graph("taa_only.yaml");
  passes::taa_study::Camera study(ctx, native, rt, o, d);
  ASSERT_TRUE(study.ok()) << d.format();
  const auto lib = passes::builtin_pass_library();
  auto upscaled = [&](double motion_box) {
    GraphDesc g = graph("taa_upscale.yaml");
    g.render_scale = 0.5f;
    int set = 0;
    for (auto& p : g.passes)
      if (p.type == "taa.upscale") {
        p.params["motion_box"] = ParamValue{motion_box, {}};
        ++set;
      }
    EXPECT_EQ(set, 1);
    return study.score(g, lib, d);
  };
  const auto with = upscaled(2.0), without = upscaled(0.0);
  ASSERT_TRUE(with && without) << d.format();
  std::printf("rotating, scale 0.5: motion_box 2 %.2f dB, 0 %.2f dB\n", with->psnr, without->psnr);
  EXPECT_GT(with->psnr, without->psnr + 0.3);
  EXPECT_LT(with->flip, without->flip + 0.001);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
