// TAA against the plain aliased frame (one unjittered sample per pixel, no TAA) and against a
// display-space reference (64 samples per pixel, each tonemapped by the graph's own tonemap
// before the box filter, at the same frame time): the measure no TAA setting can tune to, on
// the room's static, translating and rotating camera paths at 320x180, after 32 frames.
//
// The default `taa` (its motion-adaptive knobs on) is compared with the aliased frame and with
// the classic setting (knobs off, variance box 1.25), which is what this project's TAA was before
// them. Margins are set from measurement on lavapipe (the numbers are in the comments and in
// passes/taa/README.md); they leave room for small changes, not for losing the gains.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/taa/study.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

GraphDesc taa_only() {
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return g ? *g : GraphDesc{};
}


struct Measured {
  passes::taa_study::Scores aliased, taa, classic;
};

Measured measure(const std::string& camera) {
  auto& ctx = test::vk_context();
  Diagnostics d;
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  rt.path = *scene::camera_path(camera, rt.scene, d);
  passes::taa_study::Options o;
  o.size = {320, 180};
  const GraphDesc graph = taa_only();
  passes::taa_study::Camera study(ctx, graph, rt, o, d);
  EXPECT_TRUE(study.ok()) << d.format();
  Measured m;
  if (!study.ok()) return m;
  const auto lib = passes::builtin_pass_library();
  const auto taa = study.score(graph, lib, d), old = study.score(passes::taa_study::with_classic_taa(graph), lib, d);
  EXPECT_TRUE(taa && old) << d.format();
  if (!taa || !old) return m;
  m.aliased = study.aliased();
  m.taa = *taa;
  m.classic = *old;
  for (const auto& [name, s] : std::map<std::string, passes::taa_study::Scores>{
           {"aliased", m.aliased}, {"taa", m.taa}, {"classic", m.classic}})
    std::printf("%s camera, %-7s: %.2f dB FLIP %.4f, HDR-ref %.2f dB, temporal error %.5f, instability %.5f\n",
                camera.c_str(), name.c_str(), s.psnr, s.flip, s.psnr_hdr, s.temporal_error, s.instability);
  return m;
}

// Measured at 320x180: aliased 37.82 dB / FLIP 0.0117; taa 43.46 dB / 0.0092 (+5.64 dB); the
// classic setting 40.72 dB / 0.0098. Temporal error: taa 0.00036, classic 0.00044. Before the
// scene's textures had mips the aliased frame was 35.13 dB and taa 41.42 (+6.29): the mips took
// the aliasing out of the minified checker in the aliased frame too, 2.7 dB of what taa removed.
TEST(QualityTaaMotion, AtRestTaaGainsMoreThanFiveDecibelsOverTheAliasedFrame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto m = measure("static");
  EXPECT_GT(m.taa.psnr, m.aliased.psnr + 5.3);
  EXPECT_LT(m.taa.flip, m.aliased.flip * 0.85);
  EXPECT_GT(m.taa.psnr, m.classic.psnr + 1.5) << "the wider variance box keeps converged history";
  EXPECT_LT(m.taa.temporal_error, m.classic.temporal_error * 1.05) << "no more flicker than before";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Measured at 320x180: aliased 38.11 dB / FLIP 0.0115; taa 40.29 dB / 0.0106 (+2.18 dB); the
// classic setting 37.13 dB / 0.0123, below the aliased frame. Temporal error: taa 0.00087,
// classic 0.00085, aliased 0.00086. Before the textures had mips the aliased frame's was 0.00138,
// most of it the minified checker shimmering, and taa's 0.00113: now both are what is left on
// silhouettes and highlights, and taa is held to no more flicker than the aliased frame within 5 %.
TEST(QualityTaaMotion, TranslatingTaaBeatsTheAliasedFrame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto m = measure("translating");
  EXPECT_GT(m.taa.psnr, m.aliased.psnr + 0.9);
  EXPECT_LT(m.taa.flip, m.aliased.flip * 0.95);
  EXPECT_GT(m.taa.psnr, m.classic.psnr + 1.3);
  EXPECT_LT(m.taa.temporal_error, m.classic.temporal_error * 1.05);
  EXPECT_LT(m.taa.temporal_error, m.aliased.temporal_error * 1.05);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Measured at 320x180: aliased 38.61 dB / FLIP 0.0096; taa 39.60 dB / 0.0123 (+0.99 dB, and a
// FLIP still above the aliased frame's: the orbit's specular highlights and the checker lag);
// the classic setting 35.95 dB / 0.0149. Temporal error: taa 0.00115, classic 0.00119. (Before
// the textures had mips: aliased 36.62 dB, taa 37.13, classic 34.36.)
TEST(QualityTaaMotion, RotatingTaaRecoversWhatTheClassicSettingLost) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto m = measure("rotating");
  EXPECT_GT(m.taa.psnr, m.aliased.psnr + 0.3);
  EXPECT_GT(m.taa.psnr, m.classic.psnr + 2.3);
  EXPECT_LT(m.taa.flip, m.classic.flip * 0.9);
  EXPECT_LT(m.taa.temporal_error, m.classic.temporal_error * 1.05);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
