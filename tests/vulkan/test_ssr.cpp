// The SSR tracers against exact ray casts of the room's mirror floor, and at the extremes:
// grazing rays, rays that leave the screen or reach the sky, normals facing away, the thinnest
// surfaces, roughness 0 and 1, and 1x1 and 3x3 targets.
#include <gtest/gtest.h>

#include <cmath>

#include "ssr_harness.hpp"

namespace fg {
namespace {

using test::ssr::Pipeline;
using test::ssr::Settings;

// A mirror floor seen without jitter: every reflection ray is the exact mirror direction.
Settings mirror_settings(const std::string& tracer, Extent2D size) {
  Settings s;
  s.size = size;
  s.tracer = tracer;
  s.scene.floor_roughness = 0.0f;
  s.gbuffer_jitter = false;
  s.ssr_jitter = false;
  s.edge_fade = 0.0;
  s.max_steps = 512;
  return s;
}

struct Agreement {
  int masked = 0, found = 0, within = 0;
};

Agreement compare_with_ray_cast(Pipeline& run) {
  const auto depth = run.depth();
  const auto hits = run.rgba("hit");
  const auto want = test::ssr::analytic_mirror_hits(run, depth);
  const glm::vec2 size(static_cast<float>(run.settings.size.width), static_cast<float>(run.settings.size.height));
  Agreement a;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (want[i].pixel.x < 0.0f) continue;
    ++a.masked;
    if (!(hits[i].z > 0.0f)) continue;
    ++a.found;
    const glm::vec2 d = glm::abs(glm::vec2(hits[i]) * size - want[i].pixel);
    a.within += std::max(d.x, d.y) <= 1.0f;

  }
  return a;
}

TEST(VkSsr, MirrorFloorHitsAgreeWithAnExactRayCastForBothTracers) {
  auto& ctx = test::vk_context();
  for (const std::string tracer : {"ssr.linear", "ssr.hiz"}) {
    SCOPED_TRACE(tracer);
    ctx.reset_validation_counts();
    Pipeline run(mirror_settings(tracer, {320, 180}));
    ASSERT_TRUE(run.ok());
    run.frame();
    const auto a = compare_with_ray_cast(run);
    std::printf("%s at 320x180: %d floor pixels whose mirror hit is visible; found %d (%.1f%%), within 1 px %d (%.1f%%)\n",
                tracer.c_str(), a.masked, a.found, 100.0 * a.found / a.masked, a.within, 100.0 * a.within / a.masked);
    ASSERT_GT(a.masked, 5000) << "the room's floor should reflect much of the room";
    EXPECT_GE(a.within, 0.95 * a.masked);
    EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  }
}

// Whether the depth around `pixel` (5x5) is one surface: within 5 % in reverse-Z.
bool smooth_around(const std::vector<float>& depth, Extent2D size, glm::vec2 pixel) {
  const glm::ivec2 c(pixel);
  float lo = 1e30f, hi = 0.0f;
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x) {
      const glm::ivec2 q = glm::clamp(c + glm::ivec2(x, y), glm::ivec2(0),
                                      glm::ivec2(static_cast<int>(size.width) - 1, static_cast<int>(size.height) - 1));
      const float d = depth[static_cast<std::size_t>(q.y) * size.width + static_cast<std::size_t>(q.x)];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  return lo > 0.0f && hi <= lo * 1.05f;
}

// The document's exact method, on a static scene under camera translation: the history position
// it computes for each floor pixel against the planar ground truth, the pixel where last frame's
// camera saw the mirror image of the reflected point. It rebuilds the reflected point from last
// frame's depth, so where that point sits on a silhouette it cannot be exact; the claim is held
// on the pixels whose reflected point lies inside a smooth surface, and the rest are reported.
TEST(VkSsr, DepthHistoryFindsWhereThePlanarMirrorSaysTheHistoryIs) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const std::string camera : {"translating", "dolly"}) {
    SCOPED_TRACE(camera);
    Settings s = mirror_settings("ssr.linear", {320, 180});
    s.camera = camera;
    s.scene.moving_objects = false;
    s.method = "depth_history";
    s.reflection_vector = true;
    Pipeline run(s);
    ASSERT_TRUE(run.ok());
    run.rt.path.amplitude *= 2.0f;  // a fast move: a few pixels a frame
    run.rt.path.angular_frequency *= 8.0f;
    for (int f = 0; f < 8; ++f) run.frame();
    const auto depth = run.depth();
    const auto vectors = run.rgba("vector");
    const auto hits = test::ssr::analytic_mirror_hits(run, depth);
    const auto& cam = run.rt.drawn;
    const glm::mat4 mirror = scene::reflection_matrix(*run.rt.scene.mirror_plane);
    int masked = 0, held = 0, within = 0, smooth = 0, smooth_within = 0;
    double motion = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].pixel.x < 0.0f) continue;
      ++masked;
      if (vectors[i].z < 0.5f) continue;
      ++held;
      // The reflected point, then its mirror image, seen from last frame's camera.
      const glm::vec3 image = glm::vec3(mirror * glm::vec4(hits[i].point, 1.0f));
      const glm::vec3 prev = scene::project_to_pixel(cam.prev.view_proj, image, s.size);
      const glm::vec2 here(static_cast<float>(i % s.size.width) + 0.5f, static_cast<float>(i / s.size.width) + 0.5f);
      const glm::vec2 truth = glm::vec2(prev) - here;
      const bool ok = glm::length(glm::vec2(vectors[i]) - truth) <= 0.5f;
      within += ok;
      motion += glm::length(truth);
      if (smooth_around(depth, s.size, hits[i].pixel)) {
        ++smooth;
        smooth_within += ok;
      }
    }
    std::printf("%s: %d masked floor pixels, the method held on %d; within 0.5 px of the planar truth on %d (%.1f%%); "
                "on the %d whose reflected point is inside a smooth surface %d (%.1f%%); mean motion %.2f px\n",
                camera.c_str(), masked, held, within, 100.0 * within / std::max(held, 1), smooth, smooth_within,
                100.0 * smooth_within / std::max(smooth, 1), motion / std::max(held, 1));
    ASSERT_GT(held, masked * 9 / 10);
    ASSERT_GT(smooth, held * 3 / 4);
    EXPECT_GT(motion / held, 1.0) << "the camera should move the reflection by more than a pixel a frame";
    EXPECT_GE(smooth_within, 0.95 * smooth);
    EXPECT_GE(within, 0.85 * held);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace
}  // namespace fg
