#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/primitives.hpp"

namespace fg::scene {
namespace {
namespace scene_builtin_test {

Scene must_build(const std::string& name) {
  Diagnostics d;
  auto s = make_builtin_scene(name, d);
  EXPECT_TRUE(s.has_value()) << d.format();
  EXPECT_FALSE(d.has_errors()) << d.format();
  return s ? *s : Scene{};
}

glm::vec3 world(const Object& o, glm::vec3 p, double t = 0.0) { return glm::vec3(o.model_at(t) * glm::vec4(p, 1.0f)); }

// Every structural invariant the G-buffer pass relies on.
void expect_well_formed(const Scene& s) {
  ASSERT_FALSE(s.meshes.empty());
  ASSERT_FALSE(s.objects.empty());
  EXPECT_NEAR(glm::length(s.sun_direction), 1.0f, 1e-5f);
  EXPECT_FALSE(s.bounds.empty());
  for (const auto& t : s.textures) {
    EXPECT_GT(t.width, 0u);
    EXPECT_EQ(t.rgba8.size(), std::size_t{t.width} * t.height * 4) << t.name;
  }
  const auto tex_ok = [&](int i) { return i == -1 || (i >= 0 && static_cast<std::size_t>(i) < s.textures.size()); };
  for (const auto& m : s.materials) {
    EXPECT_TRUE(tex_ok(m.base_color_texture) && tex_ok(m.metal_rough_texture)) << m.name;
    EXPECT_GE(m.roughness, 0.0f);
    EXPECT_LE(m.roughness, 1.0f);
  }
  for (const auto& m : s.meshes) {
    ASSERT_GE(m.material, 0) << m.name;
    ASSERT_LT(static_cast<std::size_t>(m.material), s.materials.size()) << m.name;
    ASSERT_EQ(m.indices.size() % 3, 0u) << m.name;
    for (auto i : m.indices) ASSERT_LT(i, m.vertices.size()) << m.name;
    for (const auto& v : m.vertices) {
      ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-5f) << m.name;
      ASSERT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) && std::isfinite(v.position.z));
    }
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const Vertex& a = m.vertices[m.indices[t]];
      const Vertex& b = m.vertices[m.indices[t + 1]];
      const Vertex& c = m.vertices[m.indices[t + 2]];
      const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
      ASSERT_GT(glm::length(face), 0.0f) << m.name << " has a degenerate triangle " << t / 3;
      // Counter-clockwise from the front: the geometric normal agrees with the shading normals.
      ASSERT_GT(glm::dot(face, a.normal + b.normal + c.normal), 0.0f) << m.name << " triangle " << t / 3;
    }
  }
  for (const auto& o : s.objects) {
    ASSERT_GE(o.mesh, 0);
    ASSERT_LT(static_cast<std::size_t>(o.mesh), s.meshes.size());
  }
}

TEST(SceneBuiltin, NamesAreListedAndEachBuildsWellFormed) {
  const auto names = builtin_scene_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "room"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "plane"), names.end());
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    const Scene s = must_build(n);
    EXPECT_EQ(s.name, n);
    expect_well_formed(s);
  }
}

TEST(SceneBuiltin, UnknownNameIsOneErrorListingTheValidNames) {
  Diagnostics d;
  EXPECT_FALSE(make_builtin_scene("rooom", d).has_value());
  ASSERT_EQ(d.error_count(), 1);
  const std::string msg = d.items()[0].message;
  EXPECT_NE(msg.find("'rooom'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'room'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'plane'"), std::string::npos) << msg;
  EXPECT_NE(d.items()[0].hint.find("did you mean 'room'"), std::string::npos) << d.items()[0].hint;
}

TEST(SceneBuiltin, RoomHasExactlyOneMovingObject) {
  const Scene s = must_build("room");
  int moving = 0;
  for (const auto& o : s.objects) {
    const bool changes = o.model_at(0.0) != o.model_at(0.5);
    EXPECT_EQ(o.motion.moves(), changes) << o.name;
    if (changes) {
      ++moving;
      EXPECT_EQ(o.name, "sphere_moving");
    }
  }
  EXPECT_EQ(moving, 1);
}

TEST(SceneBuiltin, RoomFloorIsTheLowestFlattestAndMostReflectiveSurface) {
  const Scene s = must_build("room");
  const auto floor =
      std::find_if(s.objects.begin(), s.objects.end(), [](const Object& o) { return o.name == "floor"; });
  ASSERT_NE(floor, s.objects.end());
  const Mesh& fm = s.meshes[floor->mesh];
  Aabb fbox;
  for (const auto& v : fm.vertices) {
    fbox.extend(world(*floor, v.position));
    EXPECT_EQ(v.normal, glm::vec3(0, 1, 0));
  }
  EXPECT_EQ(fbox.min.y, 0.0f);
  EXPECT_EQ(fbox.max.y, 0.0f);  // perfectly flat
  // Nothing dips below the floor, at rest or over a full period of the moving sphere.
  for (const auto& o : s.objects) {
    for (double t : {0.0, 0.8, 1.6, 3.1, 4.7}) {
      for (const auto& v : s.meshes[o.mesh].vertices) ASSERT_GE(world(o, v.position, t).y, -1e-6f) << o.name;
    }
  }
  // It spans the whole room, wider than any other horizontal extent.
  EXPECT_NEAR(fbox.size().x, s.bounds.size().x, 1e-5f);
  EXPECT_NEAR(fbox.size().z, s.bounds.size().z, 1e-5f);
  const Material& fmat = s.materials[fm.material];
  EXPECT_LE(fmat.roughness, 0.05f);
  EXPECT_EQ(fmat.metalness, 1.0f);
  for (const auto& o : s.objects) {
    if (o.name == "floor") continue;
    EXPECT_GT(s.materials[s.meshes[o.mesh].material].roughness, fmat.roughness) << o.name;
  }
}

TEST(SceneBuiltin, RoomHasBoxesAndSpheresAcrossTheRoughnessRange) {
  const Scene s = must_build("room");
  std::set<int> roughness_pct;
  int boxes = 0, spheres = 0;
  for (const auto& o : s.objects) {
    if (o.name.rfind("box", 0) == 0) ++boxes;
    if (o.name.rfind("sphere", 0) == 0) ++spheres;
    roughness_pct.insert(static_cast<int>(std::lround(s.materials[s.meshes[o.mesh].material].roughness * 100)));
  }
  EXPECT_GE(boxes, 3);
  EXPECT_GE(spheres, 3);
  for (int r : {5, 30, 60, 90}) EXPECT_TRUE(roughness_pct.count(r)) << "no surface with roughness " << r / 100.0;
  // The camera home is inside the room, so the walls enclose the view.
  EXPECT_TRUE(glm::all(glm::lessThan(s.bounds.min, s.camera_home.eye)));
  EXPECT_TRUE(glm::all(glm::lessThan(s.camera_home.eye, s.bounds.max)));
}

TEST(SceneBuiltin, PlaneIsOneLargeHorizontalQuadAtYZero) {
  const Scene s = must_build("plane");
  ASSERT_EQ(s.objects.size(), 1u);
  const Mesh& m = s.meshes[s.objects[0].mesh];
  EXPECT_EQ(m.indices.size(), 6u);
  for (const auto& v : m.vertices) {
    EXPECT_EQ(world(s.objects[0], v.position).y, 0.0f);
    EXPECT_EQ(v.normal, glm::vec3(0, 1, 0));
  }
  EXPECT_GE(s.bounds.size().x, 100.0f);
  EXPECT_GE(s.bounds.size().z, 100.0f);
  EXPECT_FALSE(s.objects[0].motion.moves());
}

TEST(SceneBuiltin, SphereVerticesLieOnTheSphereWithRadialNormals) {
  const Mesh m = make_uv_sphere(2.0f, 16, 8, 0);
  EXPECT_EQ(m.vertices.size(), 17u * 9u);
  EXPECT_EQ(m.indices.size(), 3u * (2u * 16u * 8u - 2u * 16u));  // the pole rows have one triangle per slice
  for (const auto& v : m.vertices) {
    EXPECT_NEAR(glm::length(v.position), 2.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(v.normal, v.position / 2.0f), 1.0f, 1e-5f);
  }
}

TEST(SceneBuiltin, RoomProbeSitsInsideItsBoxWhichIsTheRoomsInside) {
  const Scene s = must_build("room");
  ASSERT_EQ(s.probes.size(), 1u);
  const Probe& p = default_probe(s);
  EXPECT_EQ(p.name, "room");
  ASSERT_FALSE(p.box.empty());
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(p.position[i], p.box.min[i]);
    EXPECT_LT(p.position[i], p.box.max[i]);
  }
  // The box is the floor and the four walls: every wall's plane is one of its faces.
  EXPECT_FLOAT_EQ(p.box.min.y, s.bounds.min.y);
  EXPECT_FLOAT_EQ(p.box.max.y, s.bounds.max.y);
  EXPECT_FLOAT_EQ(p.box.min.x, s.bounds.min.x);
  EXPECT_FLOAT_EQ(p.box.max.z, s.bounds.max.z);
}

TEST(SceneBuiltin, SceneWithoutProbesGetsOneAtTheCentreOfItsBounds) {
  const Scene s = must_build("plane");
  EXPECT_TRUE(s.probes.empty());
  const Probe p = default_probe(s);
  EXPECT_EQ(p.position, s.bounds.centre());
  EXPECT_EQ(p.box.min, s.bounds.min);
  EXPECT_EQ(p.box.max, s.bounds.max);
}

}  // namespace scene_builtin_test
}  // namespace
}  // namespace fg::scene
