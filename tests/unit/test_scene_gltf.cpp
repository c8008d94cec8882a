#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/gltf_loader.hpp"

namespace fg::scene {
namespace {
namespace scene_gltf_test {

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
  EXPECT_NE(d.items()[0].message.find("cannot read: file not found"), std::string::npos) << d.items()[0].message;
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

// --- Issue 32: bounded reads, the folder of a bare name, schema violations, texture budget ---

namespace fs = std::filesystem;

// A folder of its own under the test temp dir, emptied first.
// A folder of this process's own: ctest runs the instances of a parameterised test side by side.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = temp_path(name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_triangle_bin(const fs::path& path) {
  std::vector<char> bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  std::ofstream(path, std::ios::binary).write(bin.data(), static_cast<std::streamsize>(bin.size()));
}

// The triangle with one material whose base colour texture is image 0 at `uri`.
nlohmann::json textured_triangle_doc(const std::string& bin_uri, const std::string& image_uri) {
  auto doc = triangle_doc(bin_uri);
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc["textures"] = {{{"source", 0}}};
  doc["images"] = {{{"uri", image_uri}}};
  return doc;
}

// A PNG of `width` x `height` whose chunks are whole but whose pixel data is not (CRCs are not
// checked by the decoder, so they are left zero); `tail` follows the IHDR chunk.
std::string png_header(std::uint32_t width, std::uint32_t height, const std::string& tail) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  std::string png = "\x89PNG\r\n\x1a\n";
  png += be32(13) + "IHDR" + be32(width) + be32(height) + std::string{8, 2, 0, 0, 0} + be32(0);
  return png + tail;
}

std::string png_chunk(const std::string& type, const std::string& data) {
  const auto n = static_cast<std::uint32_t>(data.size());
  std::string s{static_cast<char>(n >> 24), static_cast<char>(n >> 16), static_cast<char>(n >> 8),
                static_cast<char>(n)};
  return s + type + data + std::string(4, '\0');
}

TEST(SceneGltf, AFifoOrADeviceIsRefusedWithoutBlockingAsSceneBufferOrImage) {
  // Before: a FIFO as --scene blocked forever, and a link to /dev/zero read until bad_alloc.
  const fs::path dir = fresh_dir("fg_scene_special");
  ASSERT_EQ(::mkfifo((dir / "fifo.gltf").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir / "zero.gltf");
  for (const char* name : {"fifo.gltf", "zero.gltf"}) {
    Diagnostics d;
    EXPECT_FALSE(load_gltf((dir / name).string(), d).has_value());
    ASSERT_EQ(d.error_count(), 1) << d.format();
    EXPECT_EQ(d.items().front().loc.file, (dir / name).string());
    EXPECT_TRUE(has_error(d, "not a regular file")) << d.format();
  }
  // The same as a buffer (a FIFO) and as an image (a link to /dev/zero).
  ASSERT_EQ(::mkfifo((dir / "fifo.bin").c_str(), 0600), 0);
  std::ofstream(dir / "buffer.gltf") << triangle_doc("fifo.bin").dump();
  Diagnostics b;
  EXPECT_FALSE(load_gltf((dir / "buffer.gltf").string(), b).has_value());
  EXPECT_TRUE(has_error(b, "URI 'fifo.bin': it is a FIFO (named pipe), not a regular file")) << b.format();
  write_triangle_bin(dir / "tri.bin");
  fs::create_symlink("/dev/zero", dir / "zero.png");
  std::ofstream(dir / "image.gltf") << textured_triangle_doc("tri.bin", "zero.png").dump();
  // The link leaves the model's folder, which is refused on its own; with the whole file system as
  // the root, what it points at is refused for being a device.
  Diagnostics l;
  EXPECT_FALSE(load_gltf((dir / "image.gltf").string(), l).has_value());
  EXPECT_TRUE(has_error(l, "URI 'zero.png' leaves the folder")) << l.format();
  GltfOptions everywhere;
  everywhere.root = "/";
  Diagnostics i;
  EXPECT_FALSE(load_gltf((dir / "image.gltf").string(), i, everywhere).has_value());
  EXPECT_TRUE(
      has_error(i, "image 0 'zero.png' could not be read: URI 'zero.png': cannot read: it is a character device"))
      << i.format();
  fs::remove_all(dir);
}

TEST(SceneGltf, ABufferIsReadOnlyAsFarAsItsByteLength) {
  // Before: a 36-byte buffer whose file is 6 GiB (sparse) was read whole (8 GB, 40 s), then refused.
  const fs::path dir = fresh_dir("fg_scene_sparse");
  write_triangle_bin(dir / "big.bin");
  fs::resize_file(dir / "big.bin", std::uintmax_t{6} << 30);
  std::ofstream(dir / "big.gltf") << triangle_doc("big.bin").dump();
  Diagnostics d;
  const auto s = load_gltf((dir / "big.gltf").string(), d);
  ASSERT_TRUE(s.has_value()) << d.format();
  ASSERT_EQ(s->meshes.size(), 1u);
  expect_near(s->meshes[0].vertices[1].position, {1, 0, 0});
  // A file shorter than byteLength is an error saying so.
  std::ofstream(dir / "short.gltf") << triangle_doc("tri.bin", 44).dump();
  write_triangle_bin(dir / "tri.bin");
  Diagnostics e;
  EXPECT_FALSE(load_gltf((dir / "short.gltf").string(), e).has_value());
  EXPECT_TRUE(has_error(e, "URI 'tri.bin': the file is 36 bytes, shorter than the buffer's byteLength of 44"))
      << e.format();
  fs::remove_all(dir);
}

// Runs `body` with the working directory set to `dir`, restoring it after.
template <typename F>
void in_folder(const fs::path& dir, F body) {
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  body();
  fs::current_path(before);
}

TEST(SceneGltf, ABareSceneNameLooksForItsFilesInTheWorkingFolder) {
  // Before: given as "scene.gltf" (no folder), a missing image and an unsupported data URI were
  // both said to leave the folder the model may read.
  const fs::path dir = fresh_dir("fg_scene_bare");
  write_triangle_bin(dir / "tri.bin");
  std::ofstream(dir / "missing.gltf") << textured_triangle_doc("tri.bin", "nowhere.png").dump();
  std::ofstream(dir / "webp.gltf") << textured_triangle_doc("tri.bin", "data:image/webp;base64,AAAA").dump();
  in_folder(dir, [&] {
    Diagnostics m;
    EXPECT_FALSE(load_gltf("missing.gltf", m).has_value());
    EXPECT_TRUE(has_error(m, "image 0 'nowhere.png' could not be read: 'nowhere.png' was not found in")) << m.format();
    EXPECT_EQ(m.format().find("leaves the folder"), std::string::npos) << m.format();
    Diagnostics w;
    EXPECT_FALSE(load_gltf("webp.gltf", w).has_value());
    EXPECT_TRUE(has_error(w, "is a data URI this loader cannot decode")) << w.format();
    EXPECT_EQ(w.format().find("leaves the folder"), std::string::npos) << w.format();
    // The buffer next to it is found from the bare name.
    std::ofstream("plain.gltf") << triangle_doc("tri.bin").dump();
    Diagnostics p;
    EXPECT_TRUE(load_gltf("plain.gltf", p).has_value()) << p.format();
  });
  fs::remove_all(dir);
}

TEST(SceneGltf, AnUndecodableImageSaysWhy) {
  // Before: a 16384^2 header followed by zero bytes gave "cannot decode image: " and nothing more
  // (stb names an unknown chunk by its raw type bytes, here NULs).
  const fs::path dir = fresh_dir("fg_scene_garbage");
  write_triangle_bin(dir / "tri.bin");
  const std::vector<std::pair<std::string, std::string>> cases{
      {png_header(16384, 16384, std::string(100, '\0')), "the chunk at byte 33 has an invalid type"},
      {png_header(16384, 16384, png_chunk("IDAT", std::string(64, '\x55'))), "the data ends before its IEND chunk"},
      {png_header(16384, 16384, png_chunk("IDAT", std::string(64, '\x55')) + png_chunk("IEND", "")), "bad zlib header"},
  };
  for (const auto& [bytes, reason] : cases) {
    std::ofstream(dir / "bad.png", std::ios::binary) << bytes;
    std::ofstream(dir / "bad.gltf") << textured_triangle_doc("tri.bin", "bad.png").dump();
    Diagnostics d;
    EXPECT_FALSE(load_gltf((dir / "bad.gltf").string(), d).has_value());
    ASSERT_EQ(d.error_count(), 1) << d.format();
    EXPECT_TRUE(has_error(d, "image 0 'bad.png': cannot decode image: ")) << d.format();
    EXPECT_TRUE(has_error(d, reason)) << d.format();
  }
  fs::remove_all(dir);
}

TEST(SceneGltf, TexturesPastTheBudgetAreRefusedFromTheirHeadersNamingTheImage) {
  // Before: six 16384^2 PNGs were decoded (6 GiB) and the GPU upload failed with
  // VK_ERROR_OUT_OF_DEVICE_MEMORY, naming no file. Headers alone decide now: the third 1 GiB
  // image passes the 2 GiB budget and is refused before it is decoded.
  const fs::path dir = fresh_dir("fg_scene_budget");
  write_triangle_bin(dir / "tri.bin");
  auto doc = triangle_doc("tri.bin");
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = nlohmann::json::array();
  doc["textures"] = nlohmann::json::array();
  doc["images"] = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    const std::string name = "big" + std::to_string(i) + ".png";
    std::ofstream(dir / name, std::ios::binary)
        << png_header(16384, 16384, png_chunk("IDAT", std::string(64, '\x55')) + png_chunk("IEND", ""));
    doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", i}}}}}});
    doc["textures"].push_back({{"source", i}});
    doc["images"].push_back({{"uri", name}});
  }
  std::ofstream(dir / "six.gltf") << doc.dump();
  Diagnostics d;
  EXPECT_FALSE(load_gltf((dir / "six.gltf").string(), d).has_value());
  EXPECT_TRUE(has_error(d,
                        "image 2 'big2.png' is 16384 x 16384 (1024 MiB as RGBA8), which takes the scene's "
                        "textures past their limit of 2048 MiB (2048 MiB taken by the images before it)"))
      << d.format();
  // A budget given in the options applies the same way to real images: two_boxes has two 2x2 ones.
  Diagnostics small;
  GltfOptions options;
  options.max_texture_bytes = 20;
  EXPECT_FALSE(load_gltf(asset("two_boxes.gltf"), small, options).has_value());
  EXPECT_TRUE(has_error(small, "is 2 x 2 (0 MiB as RGBA8), which takes the scene's textures past their limit"))
      << small.format();
  fs::remove_all(dir);
}

struct SchemaCase {
  const char* name;
  std::function<void(nlohmann::json&)> edit;
  const char* message;  // the one error must contain it
};

class SceneGltfSchema : public testing::TestWithParam<SchemaCase> {};

TEST_P(SceneGltfSchema, AViolationIsOneErrorNamingTheFieldAndItsJsonLocation) {
  // Before, each of these loaded (and rendered): tinygltf reads a mistyped property as absent and
  // a negative index as "none". The first two are the kinds of assimp's badObject.gltf and
  // badUint.gltf (a material's pbrMetallicRoughness an array; a texture index of -1).
  // two_boxes.gltf keeps its buffer and images in data URIs, so the copy reads no other file.
  const fs::path dir = fresh_dir("fg_scene_schema");
  std::ifstream in(asset("two_boxes.gltf"));
  nlohmann::json doc = nlohmann::json::parse(in);
  GetParam().edit(doc);
  std::ofstream(dir / "bad.gltf") << doc.dump();
  Diagnostics d;
  EXPECT_FALSE(load_gltf((dir / "bad.gltf").string(), d).has_value());
  ASSERT_EQ(d.error_count(), 1) << d.format();
  EXPECT_TRUE(has_error(d, GetParam().message)) << d.format();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    SceneGltf, SceneGltfSchema,
    testing::Values(
        SchemaCase{"PbrNotAnObject",
                   [](nlohmann::json& j) { j["materials"][1]["pbrMetallicRoughness"] = {"not an object"}; },
                   "glTF property 'pbrMetallicRoughness' at /materials/1/pbrMetallicRoughness must be an object, "
                   "got an array"},
        SchemaCase{
            "TextureIndexNegative",
            [](nlohmann::json& j) { j["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -1; },
            "glTF property 'index' at /materials/1/pbrMetallicRoughness/baseColorTexture/index must be an "
            "index into textures (an integer of at least 0), got -1"},
        SchemaCase{"BufferViewMinusTwo", [](nlohmann::json& j) { j["accessors"][0]["bufferView"] = -2; },
                   "glTF property 'bufferView' at /accessors/0/bufferView must be an index into bufferViews (an "
                   "integer of at least 0), got -2"},
        SchemaCase{"BufferViewPastTheEnd", [](nlohmann::json& j) { j["accessors"][0]["bufferView"] = 99; },
                   "glTF property 'bufferView' at /accessors/0/bufferView is 99, but the file has"},
        SchemaCase{"AssetANumber", [](nlohmann::json& j) { j["asset"] = 1; },
                   "glTF property 'asset' at /asset must be an object, got 1"},
        SchemaCase{"AccessorAString", [](nlohmann::json& j) { j["accessors"][0] = "accessor"; },
                   "glTF property 'accessors' at /accessors/0 must be an object, got the string 'accessor'"},
        SchemaCase{"CountAFloat", [](nlohmann::json& j) { j["accessors"][0]["count"] = 1.5; },
                   "glTF property 'count' at /accessors/0/count must be an integer of at least 1, got 1.5"},
        SchemaCase{"ByteOffsetNegative", [](nlohmann::json& j) { j["bufferViews"][0]["byteOffset"] = -4; },
                   "glTF property 'byteOffset' at /bufferViews/0/byteOffset must be an integer of at least 0, got -4"},
        SchemaCase{"AttributeNegative",
                   [](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = -1; },
                   "glTF property 'attributes' at /meshes/0/primitives/0/attributes/POSITION must be an index into "
                   "accessors"},
        SchemaCase{"NameANumber", [](nlohmann::json& j) { j["nodes"][0]["name"] = 42; },
                   "glTF property 'name' at /nodes/0/name must be a string, got 42"},
        SchemaCase{"Gltf1Version", [](nlohmann::json& j) { j["asset"]["version"] = "1.0"; },
                   "the file is glTF '1.0' (asset.version), not glTF 2.0"},
        SchemaCase{"Gltf1Objects",
                   [](nlohmann::json& j) {
                     j.erase("asset");
                     j["scenes"] = {{"defaultScene", {{"nodes", nlohmann::json::array()}}}};
                   },
                   "the file looks like glTF 1.0 (its top-level collections are objects keyed by id)"}),
    [](const testing::TestParamInfo<SchemaCase>& param) { return std::string(param.param.name); });

}  // namespace scene_gltf_test
}  // namespace
}  // namespace fg::scene
