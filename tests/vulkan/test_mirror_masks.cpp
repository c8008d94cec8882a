// The mirror reference's two masks on the room: the present mask (the floor pixels whose
// reflected point is on screen and visible, what SSR can find) lies inside the whole floor, and
// the whole floor is every floor pixel in view, as an exact CPU ray cast through each pixel
// finds it; the part of the floor outside the present mask holds the reflections of what is off
// screen, which the mirrored render has and SSR cannot.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ssr_harness.hpp"

namespace fg {
namespace {
namespace mirror_masks_test {

using test::ssr::Pipeline;
using test::ssr::Settings;

// The floor pixels a ray cast from the camera through each pixel's centre hits first.
std::vector<std::uint8_t> floor_by_ray_cast(const Pipeline& run) {
  const Extent2D size = run.settings().size;
  const scene::FrameCamera& cam = run.rt().drawn.cur;
  const glm::mat4 inv = glm::inverse(cam.view_proj_jittered);
  const scene::SceneGeometry geometry(run.rt().scene, cam.seconds);
  std::vector<std::uint8_t> out(std::size_t{size.width} * size.height, 0);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const glm::ivec2 px(static_cast<int>(x), static_cast<int>(y));
      // Two points on the pixel's ray (reverse-Z: 1 is the near plane).
      const glm::vec3 a = scene::unproject(inv, px, 1.0f, size), b = scene::unproject(inv, px, 0.5f, size);
      const auto hit = geometry.raycast(a, glm::normalize(b - a), 0.0f, 100.0f);
      out[std::size_t{y} * size.width + x] = hit && std::abs(hit->point.y) < 1e-3f && hit->normal.y > 0.99f;
    }
  return out;
}

struct Counts {
  int present = 0, floor = 0, present_outside_floor = 0, floor_disagrees = 0, off_screen = 0, ray_cast_floor = 0;
};

Counts count_masks(const Settings& s) {
  Pipeline run(s);
  if (!run.ok()) return {};
  run.frame();
  run.frame();
  Diagnostics d;
  truth::MirrorReferenceRenderer mirror(test::vk_context(), passes::builtin_pass_library(), run.graph(), "hdr",
                                        run.rt(), s.size, d);
  const scene::FrameCamera main = run.rt().drawn.cur;
  const auto m = mirror.render(run.last(), d);
  EXPECT_TRUE(m) << d.format();
  if (!m) return {};
  const auto depth = run.depth();
  const glm::vec4 plane = *run.rt().scene.mirror_plane;
  const auto present = scene::mirror_mask(depth, main, m->depth, m->camera, plane, s.size);
  const auto floor = scene::mirror_floor_mask(depth, main, plane, s.size);
  const auto cast = floor_by_ray_cast(run);
  const glm::mat4 inv_mirror = glm::inverse(m->camera.view_proj_jittered);
  Counts c;
  for (std::size_t i = 0; i < floor.size(); ++i) {
    c.present += present[i];
    c.floor += floor[i];
    c.ray_cast_floor += cast[i];
    c.present_outside_floor += present[i] && !floor[i];
    c.floor_disagrees += floor[i] != cast[i];
    if (!floor[i] || present[i] || !(m->depth[i] > 0.0f)) continue;
    // A floor pixel the present mask leaves out though the mirror shows a point there: is that
    // point off screen?
    const glm::ivec2 px(static_cast<int>(i % s.size.width), static_cast<int>(i / s.size.width));
    const glm::vec3 q =
        scene::project_to_pixel(main.view_proj_jittered, scene::unproject(inv_mirror, px, m->depth[i], s.size), s.size);
    c.off_screen +=
        !(q.x >= 0 && q.y >= 0 && q.x < static_cast<float>(s.size.width) && q.y < static_cast<float>(s.size.height));
  }
  return c;
}

// The camera home looks down at the floor across the room: the walls' reflections reach above
// the top of the view, so part of the floor reflects what is off screen.
TEST(MirrorMasks, ThePresentMaskIsInsideTheWholeFloorWhichIsTheFloorInView) {
  Settings s;
  s.size = {160, 90};
  const Counts c = count_masks(s);
  ASSERT_GT(c.ray_cast_floor, 1000) << "the floor fills much of the view";
  EXPECT_EQ(c.present_outside_floor, 0);
  // The rasteriser and the ray cast agree but on pixels whose centre lies on a triangle's edge.
  EXPECT_LE(c.floor_disagrees, c.ray_cast_floor / 200)
      << c.floor << " floor pixels, " << c.ray_cast_floor << " by ray cast";
  EXPECT_GT(c.floor, c.present) << "the whole floor holds reflections the present mask leaves out";
  EXPECT_GT(c.off_screen, c.floor / 50) << "some of them reflect what is off screen";
}

// A camera that moves (rotating about the room) still keeps the present mask inside the floor.
TEST(MirrorMasks, ThePresentMaskStaysInsideTheFloorOnAMovingCamera) {
  Settings s;
  s.size = {96, 54};
  s.camera = "rotating";
  const Counts c = count_masks(s);
  ASSERT_GT(c.floor, 0);
  EXPECT_EQ(c.present_outside_floor, 0);
  EXPECT_LE(c.floor_disagrees, c.ray_cast_floor / 100 + 2);
  EXPECT_GE(c.floor, c.present);
}

// A glTF model on a mirror floor (`--scene-option mirror_floor=true`) runs the default graph's
// reflection chain (the floor is smooth, so SSR is not skipped) with no validation error, and
// has a mirror reference whose whole floor holds its present mask.
TEST(MirrorMasks, AGltfModelOnAMirrorFloorHasAMirrorReference) {
  const std::string out = ::testing::TempDir() + "mirror_floor_gltf";
  std::filesystem::remove_all(out);
  const std::string log = out + ".log";
  const std::string cmd = std::string(FG_BINARY_DIR) + "/fg run " + FG_SOURCE_DIR + "/graphs/default.yaml --scene " +
                          FG_SOURCE_DIR +
                          "/tests/data/gltf/two_boxes.gltf --scene-option mirror_floor=true --size 96x54 --frames 3 "
                          "--validate --reference mirror --out " +
                          out + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream log_in(log);
  const std::string text((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  std::ifstream in(out + "/report.json");
  const auto report = nlohmann::json::parse(in);
  EXPECT_EQ(report["validation"]["errors"], 0);
  EXPECT_TRUE(report["skipped"].empty()) << report["skipped"];
  const auto& ref = report["reference"];
  EXPECT_GT(ref["masked_pixels"].get<int>(), 0) << "some of the floor reflects the boxes on screen";
  EXPECT_GT(ref["floor_pixels"].get<int>(), ref["masked_pixels"].get<int>()) << "the rest reflects the sky";
  EXPECT_TRUE(std::filesystem::exists(out + "/reference_floor_mask.png"));
}

}  // namespace mirror_masks_test
}  // namespace
}  // namespace fg
