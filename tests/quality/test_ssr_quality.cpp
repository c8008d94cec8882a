// The origin document's claims about reprojecting reflections, as measurements on the room at
// 160x90: ghosting (the accumulated reflection against each frame's planar mirror, or against a
// converged many-ray render on the glossy floor) under scripted camera and object motion.
// Margins are set from what was measured on lavapipe (numbers in passes/reproject/README.md);
// where a claim turned out false, the test asserts what was measured.
#include <gtest/gtest.h>

#include <map>

#include "passes/reproject/study.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

namespace study = passes::study;

constexpr int kFrames = 14, kWarmup = 6;

const vk::PassLibrary& library() {
  static const vk::PassLibrary lib = passes::builtin_pass_library();
  return lib;
}

study::Settings motion(const std::string& camera, bool moving_objects, float speed, Extent2D size = {160, 90}) {
  study::Settings s;
  s.size = size;
  s.camera = camera;
  s.camera_speed = speed;
  s.scene.moving_objects = moving_objects;
  s.max_steps = 128;
  s.stride = 2.0;
  return s;
}

// Each motion's planar-mirror truths for the measured frames (the same for every method).
const std::vector<study::MirrorTruth::Frame>& truths(const study::Settings& s) {
  static std::map<std::string, std::vector<study::MirrorTruth::Frame>> cache;
  const std::string key = s.camera + (s.scene.moving_objects ? "+objects" : "") + std::to_string(s.camera_speed) +
                          std::to_string(s.size.width);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto& out = cache[key];
  Diagnostics d;
  study::Pipeline p(test::vk_context(), s, d, library());
  EXPECT_TRUE(p.ok()) << d.format();
  study::MirrorTruth mt(test::vk_context(), p, d);
  for (int f = 0; f < kFrames; ++f) {
    p.frame();
    if (f >= kWarmup) out.push_back(mt.render(d));
  }
  return out;
}

// The mean over the measured frames of the reflection's PSNR against the planar mirror (dB;
// higher ghosts less).
double ghosting_psnr(const study::Settings& s) {
  const auto& t = truths(s);
  Diagnostics d;
  study::Pipeline p(test::vk_context(), s, d, library());
  EXPECT_TRUE(p.ok()) << d.format();
  double sum = 0;
  for (int f = 0; f < kFrames; ++f) {
    p.frame();
    if (f < kWarmup) continue;
    const auto& truth = t[static_cast<std::size_t>(f - kWarmup)];
    sum += study::compare(p.rgba("reflection"), truth.color, truth.mask, s.size).psnr;
  }
  return sum / (kFrames - kWarmup);
}

double with_method(study::Settings s, const std::string& method) {
  s.method = method;
  const double psnr = ghosting_psnr(s);
  std::printf("  %s / %s, clamp %s: %.2f dB\n", s.camera.c_str(), method.c_str(), s.clamp.c_str(), psnr);
  return psnr;
}

// Measured at 320x180 (at 160x90 the three are within 0.3 dB, the surface vector ahead: a
// frame's motion is then under two pixels and the resampling blur of the accumulation dominates).
TEST(QualitySsr, UnderCameraStrafeTheExactMethodGhostsLeastAndTheSurfaceVectorMost) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto s = motion("translating", false, 4.0f, {320, 180});
  // Measured: 32.23, 32.00 and 31.29 dB.
  const double exact = with_method(s, "depth_history"), candidates = with_method(s, "candidates"),
               surface = with_method(s, "surface");
  EXPECT_GT(exact, candidates + 0.1);
  EXPECT_GT(candidates, surface + 0.35);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Along the view direction the exact method still ghosts least, but the candidates are no
// better than the surface vector: the document's order holds only in part.
TEST(QualitySsr, UnderCameraDollyTheExactMethodGhostsLeastAndTheCandidatesMatchTheSurfaceVector) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto s = motion("dolly", false, 4.0f, {320, 180});
  // Measured: 28.77, 28.02 and 28.08 dB.
  const double exact = with_method(s, "depth_history"), candidates = with_method(s, "candidates"),
               surface = with_method(s, "surface");
  EXPECT_GT(exact, std::max(candidates, surface) + 0.35);
  EXPECT_NEAR(candidates, surface, 0.2);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(QualitySsr, UnderObjectMotionTheCandidatesDoNotBeatTheSurfaceVector) {
  // The document claims they do. With the camera still, the camera-rotation candidate (the
  // surface's own motion) is zero everywhere and the smallest vector wins, so the candidates pick
  // what the surface vector picks, and the moving sphere's reflection ghosts alike.
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto s = motion("static", true, 1.0f);
  // Measured: 29.36 and 29.37 dB.
  const double candidates = with_method(s, "candidates"), surface = with_method(s, "surface");
  EXPECT_NEAR(candidates, surface, 0.15);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// With the exact method each ray's vector carries its own reconstruction error, and their mean
// is much better than one of them; with the candidates the rays mostly pick alike, and the mean
// is no worse.
TEST(QualitySsr, OnAGlossyFloorAveragingTheRaysVectorsBeatsPickingOne) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  study::Settings s = motion("translating", false, 4.0f);
  s.scene.floor_roughness = 0.3f;
  s.rays = 4;
  Diagnostics d;
  // A converged 256-ray render of each measured frame, on the floor (no history: the same for
  // every method).
  std::vector<std::vector<glm::vec4>> refs;
  std::vector<std::vector<std::uint8_t>> masks;
  const int measured = 3;
  for (int k = 0; k < measured; ++k) {
    auto t = study::converged_truth(ctx, s, static_cast<std::uint64_t>(kFrames - measured + k), 16, d, library());
    ASSERT_FALSE(t.color.empty()) << d.format();
    refs.push_back(std::move(t.color));
    masks.push_back(std::move(t.mask));
  }
  for (const std::string method : {"candidates", "depth_history"}) {
    SCOPED_TRACE(method);
    s.method = method;
    std::map<std::string, double> psnr;
    for (const std::string rv : {"average", "first"}) {
      s.ray_vectors = rv;
      study::Pipeline p(ctx, s, d, library());
      ASSERT_TRUE(p.ok()) << d.format();
      for (int f = 0; f < kFrames; ++f) {
        p.frame();
        const int k = f - (kFrames - measured);
        if (k < 0) continue;
        const auto floor = study::floor_mask(p, p.depth());
        std::vector<std::uint8_t> mask = masks[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = mask[i] && floor[i];
        psnr[rv] +=
            study::compare(p.rgba("reflection"), refs[static_cast<std::size_t>(k)], mask, s.size).psnr / measured;
      }
      std::printf("  glossy floor, 4 rays, %s, %s vectors: %.2f dB\n", method.c_str(), rv.c_str(), psnr[rv]);
    }
    // Measured: candidates 33.06 against 32.99 dB, depth_history 29.15 against 27.14 dB.
    if (method == "depth_history")
      EXPECT_GT(psnr["average"], psnr["first"] + 1.0);
    else
      EXPECT_GE(psnr["average"], psnr["first"] - 0.03);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
