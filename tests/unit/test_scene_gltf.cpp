#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/gltf_loader.hpp"

namespace fg::scene {
namespace {

// Assets written by tests/data/gltf/make_assets.py, which documents the scene these tests expect.
std::string asset(const std::string& name) { return std::string(FG_SOURCE_DIR) + "/tests/data/gltf/" + name; }

const Object* find_object(const Scene& s, const std::string& name) {
  for (const auto& o : s.objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

glm::vec3 world_position(const Object& o, const Vertex& v) {
  return glm::vec3(o.transform * glm::vec4(v.position, 1.0f));
}

void expect_near(glm::vec3 got, glm::vec3 want, float eps = 1e-5f) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

void expect_two_boxes(const std::string& file) {
  SCOPED_TRACE(file);
  Diagnostics d;
  const auto s = load_gltf(asset(file), d);
  ASSERT_TRUE(s.has_value()) << d.format();
  EXPECT_FALSE(d.has_errors()) << d.format();
  EXPECT_EQ(s->name, "two_boxes");
  ASSERT_EQ(s->meshes.size(), 2u);
  ASSERT_EQ(s->objects.size(), 2u);
  ASSERT_EQ(s->materials.size(), 2u);
  ASSERT_EQ(s->textures.size(), 2u);

  const Object* a = find_object(*s, "box_a");
  const Object* b = find_object(*s, "box_b");
  ASSERT_TRUE(a && b);
  const Mesh& ma = s->meshes[a->mesh];
  const Mesh& mb = s->meshes[b->mesh];
  EXPECT_EQ(ma.vertices.size(), 24u);
  EXPECT_EQ(ma.indices.size(), 36u);
  EXPECT_EQ(mb.vertices.size(), 36u);  // no normals in the file: flat normals, one vertex per corner
  EXPECT_EQ(mb.indices.size(), 36u);

  // box_a vertex 0 is (0.5, -0.5, 0.5) with normal +X and uv (0, 1). Its world position by hand:
  // T(0, 0.5, 0) -> (0.5, 0, 0.5); S(2) -> (1, 0, 2 * 0.5); R_y(90): (x, y, z) -> (z, y, -x) gives
  // (1, 0, -1); T(1, 0, 0) -> (2, 0, -1).
  expect_near(ma.vertices[0].position, {0.5f, -0.5f, 0.5f});
  expect_near(world_position(*a, ma.vertices[0]), {2.0f, 0.0f, -1.0f});
  expect_near(ma.vertices[0].normal, {1, 0, 0});
  EXPECT_EQ(ma.vertices[0].uv, glm::vec2(0.0f, 1.0f));
  // box_b vertex 0: S(1, 2, 1) -> (0.5, -1, 0.5); holder T(0, 0, -2) -> (0.5, -1, -1.5);
  // S(2) -> (1, -2, -3); R_y(90) -> (-3, -2, -1); T(1, 0, 0) -> (-2, -2, -1).
  expect_near(world_position(*b, mb.vertices[0]), {-2.0f, -2.0f, -1.0f});
  for (std::size_t i = 0; i < 6; ++i) expect_near(mb.vertices[i].normal, {1, 0, 0});  // the +X face
  for (const auto& v : mb.vertices) EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-6f);

  const Material& red = s->materials[ma.material];
  EXPECT_EQ(red.name, "red_plastic");
  expect_near(glm::vec3(red.base_color), {0.8f, 0.1f, 0.1f});
  EXPECT_FLOAT_EQ(red.base_color.a, 1.0f);
  EXPECT_FLOAT_EQ(red.roughness, 0.25f);
  EXPECT_FLOAT_EQ(red.metalness, 0.0f);
  EXPECT_EQ(red.base_color_texture, -1);
  EXPECT_EQ(red.metal_rough_texture, -1);

  const Material& metal = s->materials[mb.material];
  EXPECT_EQ(metal.name, "textured_metal");
  EXPECT_FLOAT_EQ(metal.roughness, 0.5f);
  EXPECT_FLOAT_EQ(metal.metalness, 1.0f);
  ASSERT_GE(metal.base_color_texture, 0);
  ASSERT_GE(metal.metal_rough_texture, 0);
  const Texture& base = s->textures[metal.base_color_texture];
  EXPECT_EQ(base.width, 2u);
  EXPECT_EQ(base.height, 2u);
  // An RGB PNG comes back as RGBA8 with opaque alpha: red, green / blue, white.
  EXPECT_EQ(base.rgba8,
            (std::vector<std::uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}));
  const Texture& mr = s->textures[metal.metal_rough_texture];
  ASSERT_EQ(mr.rgba8.size(), 16u);
  for (std::size_t i = 0; i < 16; i += 4) {
    EXPECT_EQ(mr.rgba8[i + 1], 128);  // G = roughness
    EXPECT_EQ(mr.rgba8[i + 2], 255);  // B = metalness
  }
  EXPECT_FALSE(s->bounds.empty());
  // box_a ends up in [0, 2] x [0, 2] x [-1, 1], box_b in [-4, -2] x [-2, 2] x [-1, 1].
  expect_near(s->bounds.min, {-4.0f, -2.0f, -1.0f}, 1e-4f);
  expect_near(s->bounds.max, {2.0f, 2.0f, 1.0f}, 1e-4f);
}

TEST(SceneGltf, LoadsTheValidTextFile) { expect_two_boxes("two_boxes.gltf"); }

TEST(SceneGltf, LoadsTheValidBinaryFile) { expect_two_boxes("two_boxes.glb"); }

struct Broken {
  const char* file;
  const char* message;  // a substring the one error must contain
};

class SceneGltfBroken : public testing::TestWithParam<Broken> {};

TEST_P(SceneGltfBroken, GivesExactlyOneClearError) {
  const Broken& b = GetParam();
  Diagnostics d;
  const auto s = load_gltf(asset(b.file), d);
  EXPECT_FALSE(s.has_value());
  ASSERT_EQ(d.error_count(), 1) << d.format();
  for (const auto& item : d.items()) {
    if (item.severity != Severity::error) continue;
    EXPECT_EQ(item.loc.file, asset(b.file));
    EXPECT_NE(item.message.find(b.message), std::string::npos) << "got: " << item.message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    SceneGltf, SceneGltfBroken,
    testing::Values(
        Broken{"broken_missing_buffer.gltf", "cannot load glTF: File not found : missing_buffer.bin"},
        Broken{"broken_index_out_of_range.gltf",
               "mesh 0 'box_a' primitive 0 index 5 has value 99, out of range of the vertex count 24"},
        Broken{"broken_non_finite_position.gltf", "mesh 1 'box_b' primitive 0 POSITION of vertex 3 is not finite"},
        Broken{"broken_position_type.gltf", "POSITION must be VEC3 of FLOAT, but accessor is VEC2 of FLOAT"},
        Broken{"broken_accessor_out_of_range.gltf",
               "POSITION: accessor 4 (offset 0, 1000 x VEC3 of FLOAT, stride 12) extends beyond the end of "
               "bufferView 2 (288 bytes)"},
        Broken{"broken_buffer_view_out_of_range.gltf", "bufferView 2 (offset"},
        Broken{"broken_points_mode.gltf", "primitive 0 has unsupported mode 0 (POINTS)"},
        Broken{"broken_empty_scene.gltf", "scene 0 'two_boxes' contains no triangle meshes"},
        Broken{"broken_node_cycle.gltf", "node 2 'holder' is reached more than once"},
        Broken{"broken_not_json.gltf", "cannot load glTF: [json.exception.parse_error.101]"}),
    [](const testing::TestParamInfo<Broken>& param) {
      std::string n = param.param.file;
      return n.substr(7, n.find('.') - 7);  // "broken_index_out_of_range.gltf" -> "index_out_of_range"
    });

TEST(SceneGltf, MissingFileIsOneError) {
  Diagnostics d;
  const std::string path = asset("no_such_file.gltf");
  EXPECT_FALSE(load_gltf(path, d).has_value());
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_EQ(d.items()[0].loc.file, path);
  EXPECT_NE(d.items()[0].message.find("cannot open glTF file"), std::string::npos) << d.items()[0].message;
}

TEST(SceneGltf, DirectoryAndEmptyFileAreErrors) {
  Diagnostics d;
  EXPECT_FALSE(load_gltf(asset(""), d).has_value());
  EXPECT_EQ(d.error_count(), 1);
  const auto empty = std::filesystem::path(testing::TempDir()) / "fg_scene_empty.gltf";
  std::ofstream(empty).close();
  Diagnostics d2;
  EXPECT_FALSE(load_gltf(empty.string(), d2).has_value());
  EXPECT_EQ(d2.error_count(), 1);
  std::filesystem::remove(empty);
}

std::filesystem::path temp_path(const std::string& name) { return std::filesystem::path(testing::TempDir()) / name; }

template <typename T>
void append(std::vector<char>& out, std::initializer_list<T> values) {
  for (T v : values) {
    const char* p = reinterpret_cast<const char*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
}

TEST(SceneGltf, ExternalBufferNonIndexedPrimitiveU32IndicesAndNormalizedUvs) {
  // One triangle in the z = 0 plane, counter-clockwise seen from +Z; uv as normalised u16.
  std::vector<char> bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});         // 36 bytes of positions
  append<std::uint16_t>(bin, {0, 0, 65535, 0, 0, 65535});  // 12 bytes of uv
  append<std::uint32_t>(bin, {0, 1, 2});                   // 12 bytes of indices
  std::ofstream(temp_path("fg_scene_tri.bin"), std::ios::binary)
      .write(bin.data(), static_cast<std::streamsize>(bin.size()));
  const nlohmann::json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}},
           {{"attributes", {{"POSITION", 0}}}, {"indices", 2}}}}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5123}, {"normalized", true}, {"count", 3}, {"type", "VEC2"}},
        {{"bufferView", 2}, {"componentType", 5125}, {"count", 3}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 12}}}},
      {"buffers", {{{"uri", "fg_scene_tri.bin"}, {"byteLength", bin.size()}}}},
  };
  const auto path = temp_path("fg_scene_tri.gltf");
  std::ofstream(path) << doc.dump();
  Diagnostics d;
  const auto s = load_gltf(path.string(), d);
  ASSERT_TRUE(s.has_value()) << d.format();
  ASSERT_EQ(s->meshes.size(), 2u);
  ASSERT_EQ(s->materials.size(), 1u);  // glTF's default material: metallic 1, roughness 1
  EXPECT_EQ(s->materials[0].metalness, 1.0f);
  EXPECT_EQ(s->materials[0].roughness, 1.0f);
  for (const Mesh& m : s->meshes) {
    ASSERT_EQ(m.vertices.size(), 3u);
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    for (const auto& v : m.vertices) expect_near(v.normal, {0, 0, 1});  // computed flat normal
  }
  EXPECT_EQ(s->meshes[0].vertices[1].uv, glm::vec2(1, 0));
  EXPECT_EQ(s->meshes[0].vertices[2].uv, glm::vec2(0, 1));
  std::filesystem::remove(path);
  std::filesystem::remove(temp_path("fg_scene_tri.bin"));
}

// One triangle whose buffer is the file at `uri`, written by the caller.
nlohmann::json triangle_doc(const std::string& uri, std::size_t buffer_bytes = 36) {
  return {{"asset", {{"version", "2.0"}}},
          {"scenes", {{{"nodes", {0}}}}},
          {"nodes", {{{"mesh", 0}}}},
          {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
          {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
          {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}}},
          {"buffers", {{{"uri", uri}, {"byteLength", buffer_bytes}}}}};
}

bool has_error(const Diagnostics& d, const std::string& needle) {
  for (const auto& item : d.items())
    if (item.severity == Severity::error && item.message.find(needle) != std::string::npos) return true;
  return false;
}

TEST(SceneGltf, UrisThatLeaveTheModelsFolderAreRefusedUnlessTheRootIsWidened) {
  // model/escape.gltf names ../fg_scene_outside.bin. Before, it was read (any file the user can
  // read), and tinygltf also searched the working directory.
  const auto root = temp_path("fg_scene_confine");
  std::filesystem::create_directories(root / "model");
  std::vector<char> bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  bin.insert(bin.end(), {'S', 'E', 'C', 'R', 'E', 'T'});
  std::ofstream(root / "fg_scene_outside.bin", std::ios::binary)
      .write(bin.data(), static_cast<std::streamsize>(bin.size()));
  const auto model = root / "model" / "escape.gltf";
  std::ofstream(model) << triangle_doc("../fg_scene_outside.bin", 42).dump();
  Diagnostics d;
  EXPECT_FALSE(load_gltf(model.string(), d).has_value());
  EXPECT_TRUE(has_error(d, "URI '../fg_scene_outside.bin' leaves the folder the model may read")) << d.format();
  EXPECT_EQ(d.format().find("SECRET"), std::string::npos) << d.format();
  EXPECT_EQ(d.items().front().loc.file, model.string());
  // A symbolic link inside the folder that points out of it is refused the same way.
  std::filesystem::remove(root / "model" / "link.bin");
  std::filesystem::create_symlink(root / "fg_scene_outside.bin", root / "model" / "link.bin");
  std::ofstream(model) << triangle_doc("link.bin", 42).dump();
  Diagnostics l;
  EXPECT_FALSE(load_gltf(model.string(), l).has_value());
  EXPECT_TRUE(has_error(l, "URI 'link.bin' leaves the folder")) << l.format();
  // Widened to the parent, both load.
  Diagnostics w;
  EXPECT_TRUE(load_gltf(model.string(), w, {root.string()}).has_value()) << w.format();
  std::ofstream(model) << triangle_doc("../fg_scene_outside.bin", 42).dump();
  Diagnostics w2;
  EXPECT_TRUE(load_gltf(model.string(), w2, {root.string()}).has_value()) << w2.format();
  std::filesystem::remove_all(root);
}

TEST(SceneGltf, DeeplyNestedJsonIsRefusedBeforeParsing) {
  // Before, 50 000 levels in `extras` overflowed the parser's stack (SIGSEGV).
  std::string deep = R"({"asset":{"version":"2.0","extras":)";
  for (int i = 0; i < 50000; ++i) deep += i % 2 ? "{\"a\":" : "[";
  for (int i = 50000 - 1; i >= 0; --i) deep += i % 2 ? "}" : "]";
  deep += "}}";
  const auto path = temp_path("fg_scene_deep.gltf");
  std::ofstream(path) << deep;
  Diagnostics d;
  EXPECT_FALSE(load_gltf(path.string(), d).has_value());
  ASSERT_EQ(d.error_count(), 1) << d.format();
  EXPECT_TRUE(has_error(d, "nested deeper than 128 levels")) << d.format();
  EXPECT_EQ(d.items().front().loc.file, path.string());
  // The same JSON as a .glb's chunk.
  std::string json = deep;
  while (json.size() % 4) json += ' ';
  std::vector<char> glb;
  glb.insert(glb.end(), {'g', 'l', 'T', 'F'});
  append<std::uint32_t>(
      glb, {2, static_cast<std::uint32_t>(20 + json.size()), static_cast<std::uint32_t>(json.size()), 0x4E4F534Au});
  glb.insert(glb.end(), json.begin(), json.end());
  const auto glb_path = temp_path("fg_scene_deep.glb");
  std::ofstream(glb_path, std::ios::binary).write(glb.data(), static_cast<std::streamsize>(glb.size()));
  Diagnostics g;
  EXPECT_FALSE(load_gltf(glb_path.string(), g).has_value());
  EXPECT_TRUE(has_error(g, "nested deeper than 128 levels")) << g.format();
  // Brackets inside strings do not count.
  auto doc = triangle_doc("fg_scene_shallow.bin");
  doc["asset"]["extras"] = {{"text", std::string(1000, '[')}};
  std::vector<char> bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  std::ofstream(temp_path("fg_scene_shallow.bin"), std::ios::binary)
      .write(bin.data(), static_cast<std::streamsize>(bin.size()));
  const auto shallow = temp_path("fg_scene_shallow.gltf");
  std::ofstream(shallow) << doc.dump();
  Diagnostics s;
  EXPECT_TRUE(load_gltf(shallow.string(), s).has_value()) << s.format();
  for (const auto& p : {path, glb_path, shallow, temp_path("fg_scene_shallow.bin")}) std::filesystem::remove(p);
}

TEST(SceneGltf, ACameraThatCannotBePlacedIsAnErrorNamingTheFile) {
  // Positions near the float limit: the bounds are finite, the camera home's distance is not.
  std::vector<char> bin;
  append<float>(bin, {-3e38f, -3e38f, 0, 3e38f, -3e38f, 0, 0, 3e38f, 0});
  std::ofstream(temp_path("fg_scene_huge.bin"), std::ios::binary)
      .write(bin.data(), static_cast<std::streamsize>(bin.size()));
  const auto path = temp_path("fg_scene_huge.gltf");
  std::ofstream(path) << triangle_doc("fg_scene_huge.bin").dump();
  Diagnostics d;
  const auto s = load_gltf(path.string(), d);
  ASSERT_TRUE(s.has_value()) << d.format();
  EXPECT_EQ(s->source, path.string());
  Diagnostics c;
  EXPECT_FALSE(camera_path("static", *s, c).has_value());
  ASSERT_TRUE(c.has_errors());
  EXPECT_EQ(c.items().front().loc.file, path.string()) << c.format();
  std::filesystem::remove(path);
  std::filesystem::remove(temp_path("fg_scene_huge.bin"));
}

TEST(SceneGltf, MissingImageFileIsOneError) {
  std::ifstream in(asset("two_boxes.gltf"));
  nlohmann::json doc = nlohmann::json::parse(in);
  doc["images"][0] = {{"name", "base_color"}, {"uri", "fg_scene_no_such_image.png"}};
  const auto path = temp_path("fg_scene_missing_image.gltf");
  std::ofstream(path) << doc.dump();
  Diagnostics d;
  EXPECT_FALSE(load_gltf(path.string(), d).has_value());
  ASSERT_EQ(d.error_count(), 1) << d.format();
  bool found = false;
  for (const auto& item : d.items()) {
    if (item.severity == Severity::error)
      found = item.message.find("image 0 'base_color' could not be read") != std::string::npos;
  }
  EXPECT_TRUE(found) << d.format();
  std::filesystem::remove(path);
}

// Truncated and corrupted copies of the valid GLB must load or fail with errors, never crash or
// throw; this is what catches a missed bounds check (run it under FG_SANITIZE to be sure).
TEST(SceneGltf, CorruptedBinaryFilesNeverCrash) {
  std::ifstream in(asset("two_boxes.glb"), std::ios::binary);
  const std::vector<char> good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(good.size(), 100u);
  const auto tmp = std::filesystem::path(testing::TempDir()) / "fg_scene_corrupt.glb";
  auto try_load = [&](const std::vector<char>& bytes) {
    std::ofstream(tmp, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    Diagnostics d;
    const auto s = load_gltf(tmp.string(), d);
    EXPECT_EQ(s.has_value(), !d.has_errors()) << d.format();
  };
  for (std::size_t len = 0; len < good.size(); len += 37) try_load(std::vector<char>(good.begin(), good.begin() + len));
  std::mt19937 rng(1234);
  for (int i = 0; i < 200; ++i) {
    std::vector<char> bad = good;
    for (int k = 0; k < 4; ++k) bad[rng() % bad.size()] = static_cast<char>(rng() & 0xff);
    try_load(bad);
  }
  std::filesystem::remove(tmp);
}

}  // namespace
}  // namespace fg::scene
