// Probes and mirror floors for glTF scenes: a loaded model gets one probe at the centre of its
// bounds; `mirror_floor=true` stands it on a mirror quad that is the scene's mirror plane, with a
// probe boxed by the model and the floor and placed outside the model; `scale=S` resizes a model
// drawn in other units, everything that is a length with it. tests/data/gltf/two_boxes.gltf's
// bounds are [-4, 2] x [-2, 2] x [-1, 1] (test_scene_gltf.cpp works them out by hand).
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <string>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/raycast.hpp"

namespace fg::scene {
namespace {
namespace scene_mirror_floor_test {

Scene two_boxes() {
  Diagnostics d;
  auto s = load_gltf(std::string(FG_SOURCE_DIR) + "/tests/data/gltf/two_boxes.gltf", d);
  EXPECT_TRUE(s.has_value()) << d.format();
  return s ? *s : Scene{};
}

// Parses and applies `options` to `s`; the errors, formatted, when any.
std::string apply(Scene& s, const std::vector<std::string>& options) {
  Diagnostics d;
  SceneOptions o;
  for (const auto& x : options) parse_scene_option(x, o, d);
  if (!d.has_errors()) apply_scene_options(s, o, d);
  return d.has_errors() ? d.format() : std::string();
}

void expect_close(glm::vec3 a, glm::vec3 b, float tol = 1e-4f) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

bool inside(glm::vec3 p, const Aabb& b) {
  return p.x > b.min.x && p.y > b.min.y && p.z > b.min.z && p.x < b.max.x && p.y < b.max.y && p.z < b.max.z;
}

TEST(SceneMirrorFloor, AGltfSceneGetsOneProbeAtTheCentreOfItsBoundsBoxedByThem) {
  const Scene s = two_boxes();
  ASSERT_EQ(s.probes.size(), 1u);
  expect_close(s.probes[0].position, {-1.0f, 0.0f, 0.0f});
  expect_close(s.probes[0].box.min, s.bounds.min);
  expect_close(s.probes[0].box.max, s.bounds.max);
  EXPECT_FALSE(s.mirror_plane.has_value()) << "a glTF file says nothing of mirrors";
}

TEST(SceneMirrorFloor, TheOptionStandsTheModelOnAMirrorWithAProbeBoxedByBoth) {
  Scene s = two_boxes();
  const Aabb model = s.bounds;
  const CameraHome home = s.camera_home;
  ASSERT_EQ(apply(s, {"mirror_floor=true"}), "");
  // The plane of the model's bottom, y = -2, normal up.
  ASSERT_TRUE(s.mirror_plane.has_value());
  EXPECT_EQ(*s.mirror_plane, glm::vec4(0.0f, 1.0f, 0.0f, 2.0f));
  const Object& floor = s.objects.back();
  EXPECT_EQ(floor.name, "floor");
  const Mesh& quad = s.meshes[static_cast<std::size_t>(floor.mesh)];
  // Six times the larger of the horizontal half-size (3) and the height (4) each way: 24 m
  // from the model's centre (-1, 0).
  for (const auto& v : quad.vertices) {
    EXPECT_FLOAT_EQ(v.position.y, -2.0f);
    expect_close(v.normal, {0.0f, 1.0f, 0.0f});
    EXPECT_FLOAT_EQ(std::abs(v.position.x + 1.0f), 24.0f);
    EXPECT_FLOAT_EQ(std::abs(v.position.z), 24.0f);
  }
  EXPECT_EQ(s.materials[static_cast<std::size_t>(quad.material)].name, "floor_mirror");
  EXPECT_FLOAT_EQ(static_cast<float>(*smoothest_roughness(s)), 0.02f);
  // The bounds hold the floor; the model's height is the top. The camera still frames the model.
  expect_close(s.bounds.min, {-25.0f, -2.0f, -24.0f});
  expect_close(s.bounds.max, {23.0f, 2.0f, 24.0f});
  EXPECT_EQ(s.camera_home.eye, home.eye);
  EXPECT_EQ(s.camera_home.target, home.target);
  // One probe, boxed by the floor and open above as high as the floor reaches (24 m over it),
  // hanging above the model half its height over its top, where it sees the sky straight up and,
  // straight down between the two boxes, the floor.
  ASSERT_EQ(s.probes.size(), 1u);
  const Probe& p = s.probes[0];
  expect_close(p.box.min, s.bounds.min);
  expect_close(p.box.max, {23.0f, 22.0f, 24.0f});
  expect_close(p.position, {-1.0f, 4.0f, 0.0f});
  EXPECT_TRUE(inside(p.position, p.box));
  EXPECT_FALSE(inside(p.position, model));
  const SceneGeometry geometry(s, 0.0);
  EXPECT_FALSE(geometry.raycast(p.position, {0.0f, 1.0f, 0.0f}, 0.0f, 100.0f).has_value()) << "the sky above";
  const auto down = geometry.raycast(p.position, {0.0f, -1.0f, 0.0f}, 0.0f, 100.0f);
  ASSERT_TRUE(down.has_value()) << "the floor under the probe";
  EXPECT_NEAR(down->point.y, -2.0f, 1e-4f);
}

TEST(SceneMirrorFloor, FloorRoughnessAppliesToTheNewFloor) {
  Scene s = two_boxes();
  ASSERT_EQ(apply(s, {"floor_roughness=0.3", "mirror_floor=true"}), "");
  EXPECT_FLOAT_EQ(static_cast<float>(*smoothest_roughness(s)), 0.25f) << "the red box is smoother now";
  EXPECT_FLOAT_EQ(s.materials.back().roughness, 0.3f);
}

TEST(SceneMirrorFloor, AScaleResizesEveryLengthAndTheFloorGoesUnderTheScaledModel) {
  Scene s = two_boxes();
  const Scene before = s;
  ASSERT_EQ(apply(s, {"scale=0.5", "mirror_floor=true"}), "");
  EXPECT_EQ(*s.mirror_plane, glm::vec4(0.0f, 1.0f, 0.0f, 1.0f));
  expect_close(s.camera_home.eye, before.camera_home.eye * 0.5f);
  expect_close(s.camera_home.target, before.camera_home.target * 0.5f);
  for (std::size_t i = 0; i < before.objects.size(); ++i) {
    const Mesh& m = s.meshes[static_cast<std::size_t>(s.objects[i].mesh)];
    for (const auto& v : m.vertices)
      expect_close(glm::vec3(s.objects[i].model_at(0.0) * glm::vec4(v.position, 1.0f)),
                  0.5f * glm::vec3(before.objects[i].model_at(0.0) * glm::vec4(v.position, 1.0f)));
  }
  // The room scaled keeps its probe inside its box and its mirror plane on its floor.
  Scene room;
  {
    Diagnostics d;
    room = *make_builtin_scene("room", d);
  }
  ASSERT_EQ(apply(room, {"scale=2"}), "");
  EXPECT_EQ(*room.mirror_plane, glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
  expect_close(room.probes[0].position, {0.0f, 2.4f, 0.0f});
  expect_close(room.probes[0].box.max, {10.0f, 6.0f, 10.0f});
  expect_close(room.bounds.max, room.probes[0].box.max);
}

TEST(SceneMirrorFloor, BadOptionsAreErrorsSayingWhy) {
  Scene room;
  {
    Diagnostics d;
    room = *make_builtin_scene("room", d);
  }
  EXPECT_NE(apply(room, {"mirror_floor=true"}).find("has a mirror floor already"), std::string::npos);
  Scene s = two_boxes();
  EXPECT_NE(apply(s, {"mirror_floor=yes"}).find("mirror_floor takes true or false, got 'yes'"), std::string::npos);
  for (const char* bad : {"scale=0", "scale=-1", "scale=abc", "scale=inf", "scale=nan"})
    EXPECT_NE(apply(s, {bad}).find("scale takes a positive number"), std::string::npos) << bad;
  EXPECT_NE(apply(s, {"mirror_flor=true"}).find("mirror_floor"), std::string::npos) << "a close name is suggested";
}

}  // namespace scene_mirror_floor_test
}  // namespace
}  // namespace fg::scene
