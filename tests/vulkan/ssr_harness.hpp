#pragma once
// Shared by the SSR tests: the room's reflection pipeline of passes/reproject/study.hpp on the
// test context, and a CPU ground truth: the exact hits of a perfect mirror floor's rays.

#include <glm/glm.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/reproject/study.hpp"
#include "framegraph/truth/reference.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg::test::ssr {

using Settings = passes::study::Settings;

// Holds the diagnostics a Pipeline is built with; a base, so it exists before the pipeline.
struct BuildDiagnostics {
  Diagnostics diags;
};

/// The study's pipeline on the test context with the built-in passes; a failure to build fails
/// the test.
class Pipeline : private BuildDiagnostics, public passes::study::Pipeline {
 public:
  explicit Pipeline(const Settings& s) : passes::study::Pipeline(vk_context(), s, diags, library()) {
    EXPECT_TRUE(ok()) << diags.format();
  }

 private:
  static const vk::PassLibrary& library() {
    static const vk::PassLibrary lib = passes::builtin_pass_library();
    return lib;
  }
};

/// Where a perfect mirror floor's reflection ray from a pixel hits, by an exact CPU ray cast.
struct MirrorHit {
  glm::vec2 pixel{-1.0f};  ///< in this frame (continuous); x < 0: not on the floor, or hidden, or off screen
  glm::vec3 point{0.0f};   ///< world space
};

/// The exact mirror hits of this frame's floor pixels, cast against the scene's triangles: for
/// the pixels on the floor whose hit is on screen and visible to the camera.
inline std::vector<MirrorHit> analytic_mirror_hits(const Pipeline& run, const std::vector<float>& depth) {
  const Extent2D size = run.settings().size;
  const scene::FrameCamera& cam = run.rt().drawn.cur;
  const glm::mat4 inv = glm::inverse(cam.view_proj_jittered);
  const scene::SceneGeometry geometry(run.rt().scene, cam.seconds);
  const glm::vec4 plane = *run.rt().scene.mirror_plane;
  const glm::vec3 n(plane);
  std::vector<MirrorHit> out(depth.size());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t{y} * size.width + x;
      if (!(depth[i] > 0.0f)) continue;
      const glm::vec3 p = scene::unproject(inv, {static_cast<int>(x), static_cast<int>(y)}, depth[i], size);
      if (std::abs(glm::dot(n, p) + plane.w) > 0.01f) continue;
      const glm::vec3 dir = glm::reflect(glm::normalize(p - cam.position), n);
      const auto hit = geometry.raycast(p, dir, 1e-3f, 50.0f);
      if (!hit) continue;
      const glm::vec3 q = scene::project_to_pixel(cam.view_proj_jittered, hit->point, size);
      if (!(q.x >= 0 && q.y >= 0 && q.x < static_cast<float>(size.width) && q.y < static_cast<float>(size.height)))
        continue;
      const std::size_t j = std::size_t(q.y) * size.width + std::size_t(q.x);
      const float seen = scene::linearize_depth(depth[j], cam.near, cam.far);
      const float want = scene::linearize_depth(q.z, cam.near, cam.far);
      if (std::abs(seen - want) > 0.02f * want + 0.02f) continue;  // hidden from the camera: SSR cannot see it
      out[i] = {glm::vec2(q), hit->point};
    }
  return out;
}

}  // namespace fg::test::ssr
