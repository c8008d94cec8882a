#include "framegraph/scene/gltf_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <span>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "framegraph/core/text.hpp"
#include "framegraph/scene/detail/checked_math.hpp"
#include "framegraph/scene/detail/gltf_files.hpp"
#include "framegraph/scene/detail/gltf_mesh.hpp"
#include "framegraph/scene/detail/gltf_schema.hpp"
#include "framegraph/scene/detail/image_decode.hpp"
#include "framegraph/scene/mip_chain.hpp"

namespace fg::scene {

namespace {

using detail::checked_add;
using detail::GltfFiles;

// tinygltf reports several problems as newline-separated text, and quotes whole data URIs (which
// can be megabytes) in some; one line with the URIs shortened reads better.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos;) s.replace(i, 1, "; ");
  constexpr std::size_t kKeep = 40;
  for (std::size_t i = 0; (i = s.find("data:", i)) != std::string::npos; i += kKeep + 3) {
    const std::size_t end = std::min(s.find(' ', i), s.size());
    if (end - i > kKeep + 3) s.replace(i + kKeep, end - i - kKeep, "...");
  }
  return s;
}

// tinygltf's default image callback would decode images whose bufferView it never bounds-checked.
// This one only keeps the encoded bytes of uri images; bufferView images are decoded by the loader
// after it has validated the view (for those, `bytes` is not trusted and not read).
bool capture_image(tinygltf::Image* image, const int, std::string* err, std::string*, int, int,
                   const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  if (bytes == nullptr || size <= 0) {
    if (err) *err += "image data is empty\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string label(const char* kind, std::size_t index, const std::string& name) {
  std::string s = std::string(kind) + " " + std::to_string(index);
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// The node's local transform: its matrix, or T * R * S; `error` is set when it is malformed.
glm::mat4 local_transform(const tinygltf::Node& n, std::string& error) {
  if (!all_finite(n.matrix) || !all_finite(n.translation) || !all_finite(n.rotation) || !all_finite(n.scale)) {
    error = "has a non-finite transform";
    return glm::mat4(1.0f);
  }
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) {
      error = "has a matrix with " + std::to_string(n.matrix.size()) + " elements (16 expected)";
      return glm::mat4(1.0f);
    }
    glm::mat4 m(1.0f);
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = static_cast<float>(n.matrix[static_cast<std::size_t>(i)]);
    return m;  // glTF matrices are column-major, as glm's
  }
  if ((!n.translation.empty() && n.translation.size() != 3) || (!n.rotation.empty() && n.rotation.size() != 4) ||
      (!n.scale.empty() && n.scale.size() != 3)) {
    error = "has a translation, rotation or scale of the wrong length (3, 4 and 3 expected)";
    return glm::mat4(1.0f);
  }
  glm::mat4 m(1.0f);
  if (!n.translation.empty()) {
    m = glm::translate(m, glm::vec3(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                                    static_cast<float>(n.translation[2])));
  }
  if (!n.rotation.empty()) {
    // glTF stores x, y, z, w; glm's constructor takes w first.
    glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]), static_cast<float>(n.rotation[1]),
                static_cast<float>(n.rotation[2]));
    const float len = glm::length(q);
    if (!(len > 1e-6f)) {
      error = "has a zero rotation quaternion";
      return glm::mat4(1.0f);
    }
    m = m * glm::mat4_cast(q / len);
  }
  if (!n.scale.empty()) {
    m = glm::scale(
        m, glm::vec3(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]), static_cast<float>(n.scale[2])));
  }
  return m;
}

// Converts one parsed model; every problem is reported against the file at `path`.
class Converter {
 public:
  Converter(const std::string& path, const tinygltf::Model& model, const GltfFiles& files, const GltfOptions& options,
            Diagnostics& diags)
      : path_(path), model_(model), files_(files), options_(options), diags_(diags) {
    images_.assign(model.images.size(), kNotDecoded);
    meshes_.resize(model.meshes.size());
  }

  std::optional<Scene> run();

 private:
  static constexpr int kNotDecoded = -1;
  static constexpr int kFailed = -2;
  struct MeshEntry {
    bool done = false;
    std::vector<int> meshes;  // Scene::meshes indices, one per primitive; empty when it failed
  };

  void error(std::string message, std::string hint = {}) {
    diags_.error({path_, 0, 0}, std::move(message), std::move(hint));
  }
  void warning(std::string message) { diags_.warning({path_, 0, 0}, std::move(message)); }
  bool check_extensions();
  int texture(const tinygltf::TextureInfo& info, const std::string& what);
  std::span<const std::uint8_t> image_bytes(std::size_t index, const std::string& what);
  std::optional<Texture> decode(std::size_t index);
  void convert_materials();
  int default_material();
  const std::vector<int>& meshes_of(int mesh_index);
  void add_nodes(const tinygltf::Scene& gs);

  const std::string& path_;
  const tinygltf::Model& model_;
  const GltfFiles& files_;
  const GltfOptions& options_;
  Diagnostics& diags_;
  std::uint64_t texture_bytes_ = 0;  // RGBA8 bytes of the images decoded so far
  Scene scene_;
  std::vector<int> images_;  // glTF image -> Scene::textures index, or kNotDecoded / kFailed
  std::vector<MeshEntry> meshes_;
  int default_material_ = -1;
};

bool Converter::check_extensions() {
  bool ok = true;
  for (const auto& ext : model_.extensionsRequired) {
    error("requires extension '" + ext + "', which this loader does not support",
          "re-export the file without that extension");
    ok = false;
  }
  return ok;
}

// The Scene::textures index for a material's texture slot, decoding its image on first use.
int Converter::texture(const tinygltf::TextureInfo& info, const std::string& what) {
  if (info.index < 0) return -1;
  if (static_cast<std::size_t>(info.index) >= model_.textures.size()) {
    error(what + " refers to texture " + std::to_string(info.index) + ", which does not exist");
    return -1;
  }
  if (info.texCoord != 0) warning(what + " uses TEXCOORD_" + std::to_string(info.texCoord) + "; TEXCOORD_0 is used");
  const int source = model_.textures[static_cast<std::size_t>(info.index)].source;
  if (source < 0 || static_cast<std::size_t>(source) >= model_.images.size()) {
    error(what + ": texture " + std::to_string(info.index) + " has no usable image (source " + std::to_string(source) +
          ")");
    return -1;
  }
  int& slot = images_[static_cast<std::size_t>(source)];
  if (slot != kNotDecoded) return slot == kFailed ? -1 : slot;
  slot = kFailed;
  auto tex = decode(static_cast<std::size_t>(source));
  if (!tex) return -1;
  scene_.textures.push_back(std::move(*tex));
  slot = static_cast<int>(scene_.textures.size()) - 1;
  return slot;
}

// The encoded bytes of image `index`, or an empty span (with the error reported).
std::span<const std::uint8_t> Converter::image_bytes(std::size_t index, const std::string& what) {
  const tinygltf::Image& img = model_.images[index];
  if (img.bufferView < 0) {
    if (!img.image.empty()) return {img.image.data(), img.image.size()};
    const std::string why = files_.failure_for(img.uri);
    if (!why.empty()) {
      error(what + " could not be read: " + why);
    } else {
      error(what + " could not be read: " + quote(img.uri) + " was not found in " + quote(files_.root.string()),
            "check that the image file exists next to the glTF file");
    }
    return {};
  }
  const auto bv_index = static_cast<std::size_t>(img.bufferView);
  if (bv_index >= model_.bufferViews.size()) {
    error(what + " refers to bufferView " + std::to_string(img.bufferView) + ", which does not exist");
    return {};
  }
  const tinygltf::BufferView& bv = model_.bufferViews[bv_index];
  const auto end = checked_add(bv.byteOffset, bv.byteLength);
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model_.buffers.size() || !end ||
      *end > model_.buffers[static_cast<std::size_t>(bv.buffer)].data.size()) {
    error(what + ": bufferView " + std::to_string(img.bufferView) + " lies outside its buffer");
    return {};
  }
  return {model_.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset, bv.byteLength};
}

// Image `index` decoded to RGBA8, once its header shows it fits the texture budget.
std::optional<Texture> Converter::decode(std::size_t index) {
  const tinygltf::Image& img = model_.images[index];
  const std::string what = label("image", index, img.name.empty() ? img.uri : img.name);
  const auto bytes = image_bytes(index, what);
  if (bytes.empty()) return std::nullopt;
  std::string why;
  const auto extent = detail::image_extent(bytes.data(), bytes.size(), why);
  if (!extent) {
    error(what + ": " + why);
    return std::nullopt;
  }
  const std::uint64_t need = std::uint64_t{extent->first} * extent->second * 4;
  if (need > options_.max_texture_bytes || texture_bytes_ > options_.max_texture_bytes - need) {
    constexpr std::uint64_t kMiB = 1 << 20;
    error(what + " is " + std::to_string(extent->first) + " x " + std::to_string(extent->second) + " (" +
              std::to_string(need / kMiB) + " MiB as RGBA8), which takes the scene's textures past their limit of " +
              std::to_string(options_.max_texture_bytes / kMiB) + " MiB (" + std::to_string(texture_bytes_ / kMiB) +
              " MiB taken by the images before it)",
          "use fewer or smaller textures; every texture is kept decoded as RGBA8 on the CPU and the GPU");
    return std::nullopt;
  }
  texture_bytes_ += need;
  auto tex = detail::decode_image_rgba8(bytes.data(), bytes.size(), why);
  if (!tex) {
    error(what + ": " + why);
    return std::nullopt;
  }
  tex->name = img.name.empty() ? img.uri : img.name;
  return tex;
}

void Converter::convert_materials() {
  for (std::size_t i = 0; i < model_.materials.size(); ++i) {
    const tinygltf::Material& gm = model_.materials[i];
    const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
    const std::string what = label("material", i, gm.name);
    Material m;
    m.name = gm.name;
    const auto& f = pbr.baseColorFactor;
    if (f.size() != 4 || !all_finite(f) || !std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor)) {
      error(what + " has a malformed baseColorFactor, metallicFactor or roughnessFactor");
    } else {
      m.base_color = glm::clamp(glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]), static_cast<float>(f[2]),
                                          static_cast<float>(f[3])),
                                0.0f, 1.0f);
      m.metalness = std::clamp(static_cast<float>(pbr.metallicFactor), 0.0f, 1.0f);
      m.roughness = std::clamp(static_cast<float>(pbr.roughnessFactor), 0.0f, 1.0f);
    }
    m.base_color_texture = texture(pbr.baseColorTexture, what + " baseColorTexture");
    m.metal_rough_texture = texture(pbr.metallicRoughnessTexture, what + " metallicRoughnessTexture");
    scene_.materials.push_back(std::move(m));
  }
}

// glTF's default material (white, metallic 1, roughness 1) for primitives that name none.
int Converter::default_material() {
  if (default_material_ < 0) {
    Material m;
    m.name = "default";
    m.metalness = 1.0f;
    m.roughness = 1.0f;
    scene_.materials.push_back(m);
    default_material_ = static_cast<int>(scene_.materials.size()) - 1;
  }
  return default_material_;
}

// The Scene meshes made from glTF mesh `mesh_index`, converted once however many nodes use it,
// so a broken mesh is reported once.
const std::vector<int>& Converter::meshes_of(int mesh_index) {
  MeshEntry& entry = meshes_[static_cast<std::size_t>(mesh_index)];
  if (entry.done) return entry.meshes;
  entry.done = true;
  const tinygltf::Mesh& gm = model_.meshes[static_cast<std::size_t>(mesh_index)];
  std::vector<int> made;
  for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
    const tinygltf::Primitive& prim = gm.primitives[p];
    const std::string what =
        label("mesh", static_cast<std::size_t>(mesh_index), gm.name) + " primitive " + std::to_string(p);
    int material = prim.material;
    if (material < 0) {
      material = default_material();
    } else if (static_cast<std::size_t>(material) >= model_.materials.size()) {
      error(what + " refers to material " + std::to_string(material) + ", which does not exist");
      return entry.meshes;
    }
    auto result = detail::convert_primitive(model_, prim, material);
    if (!result.mesh) {
      error(what + " " + result.error);
      return entry.meshes;
    }
    if (!result.warning.empty()) warning(what + ": " + result.warning);
    result.mesh->name = gm.name.empty() ? "mesh " + std::to_string(mesh_index) : gm.name;
    if (gm.primitives.size() > 1) result.mesh->name += "/" + std::to_string(p);
    scene_.meshes.push_back(std::move(*result.mesh));
    made.push_back(static_cast<int>(scene_.meshes.size()) - 1);
  }
  entry.meshes = std::move(made);
  return entry.meshes;
}

void Converter::add_nodes(const tinygltf::Scene& gs) {
  std::vector<bool> seen(model_.nodes.size(), false);
  std::vector<std::pair<int, glm::mat4>> stack;
  for (auto it = gs.nodes.rbegin(); it != gs.nodes.rend(); ++it) stack.emplace_back(*it, glm::mat4(1.0f));
  while (!stack.empty()) {
    const auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size()) {
      error("node " + std::to_string(index) + " does not exist (the file has " + std::to_string(model_.nodes.size()) +
            " nodes)");
      continue;
    }
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(index)];
    const std::string what = label("node", static_cast<std::size_t>(index), node.name);
    // glTF nodes form disjoint trees; a second visit means a cycle or a shared child, and
    // following it could loop forever.
    if (seen[static_cast<std::size_t>(index)]) {
      error(what + " is reached more than once; glTF node hierarchies must be trees");
      continue;
    }
    seen[static_cast<std::size_t>(index)] = true;
    std::string why;
    const glm::mat4 world = parent * local_transform(node, why);
    if (!why.empty()) {
      error(what + " " + why);
      continue;
    }
    if (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) >= model_.meshes.size()) {
      error(what + " refers to mesh " + std::to_string(node.mesh) + ", which does not exist");
    } else if (node.mesh >= 0) {
      for (int m : meshes_of(node.mesh)) {
        Object o;
        o.name = node.name.empty() ? "node " + std::to_string(index) : node.name;
        o.mesh = m;
        o.transform = world;
        scene_.objects.push_back(std::move(o));
      }
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
  }
}

std::optional<Scene> Converter::run() {
  if (!check_extensions()) return std::nullopt;
  if (model_.scenes.empty()) {
    error("the file defines no scene", "add a 'scenes' entry listing the root nodes");
    return std::nullopt;
  }
  std::size_t scene_index = 0;
  if (model_.defaultScene >= 0) {
    if (static_cast<std::size_t>(model_.defaultScene) >= model_.scenes.size()) {
      error("the default scene " + std::to_string(model_.defaultScene) + " does not exist");
      return std::nullopt;
    }
    scene_index = static_cast<std::size_t>(model_.defaultScene);
  }
  const tinygltf::Scene& gs = model_.scenes[scene_index];
  scene_.name = gs.name.empty() ? std::filesystem::path(path_).stem().string() : gs.name;
  convert_materials();
  add_nodes(gs);
  if (diags_.has_errors()) return std::nullopt;
  if (scene_.objects.empty()) {
    error(label("scene", scene_index, gs.name) + " contains no triangle meshes",
          "the scene's nodes (and their children) must reference at least one mesh");
    return std::nullopt;
  }
  scene_.sun_direction = glm::normalize(scene_.sun_direction);
  scene_.bounds = compute_bounds(scene_);
  scene_.camera_home = camera_home_for(scene_.bounds);
  scene_.probes = {default_probe(scene_)};  // glTF has no probes: one at the centre of the bounds
  scene_.source = path_;
  return std::move(scene_);
}

// The JSON of a .glb: its first chunk, when the header says it is JSON and within the file.
std::optional<std::pair<std::size_t, std::size_t>> glb_json(std::span<const unsigned char> b) {
  auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
           static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
  };
  if (b.size() < 20 || u32(16) != 0x4E4F534Au) return std::nullopt;  // "JSON"
  const std::size_t length = u32(12);
  if (length > b.size() - 20) return std::nullopt;
  return std::pair<std::size_t, std::size_t>{20, length};
}

// The deepest nesting of arrays and objects in JSON text (strings skipped), stopping early once
// past `limit`.
int json_depth(const unsigned char* text, std::size_t size, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < size; ++i) {
    const unsigned char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// The JSON text of the model (a .gltf's whole text, a .glb's JSON chunk), parsed; null when it is
// not JSON at all, which tinygltf then reports with its parser's position.
nlohmann::json parse_json(std::span<const unsigned char> bytes,
                          const std::optional<std::pair<std::size_t, std::size_t>>& json) {
  if (!json) return nullptr;
  const auto* first = bytes.data() + json->first;
  nlohmann::json doc = nlohmann::json::parse(first, first + json->second, nullptr, /*allow_exceptions=*/false);
  return doc.is_discarded() ? nlohmann::json(nullptr) : doc;
}

// Checks what tinygltf would misread (schema violations, glTF 1.0) and tells the file callbacks
// each external buffer's byteLength, so no more than that is read of its file.
bool check_json(const std::string& path, const nlohmann::json& doc, GltfFiles& files, Diagnostics& diags) {
  if (doc.is_null()) return true;
  if (!detail::check_gltf_schema(doc, path, diags)) return false;
  const auto buffers = doc.find("buffers");
  if (buffers == doc.end()) return true;
  for (const auto& b : *buffers) {
    const auto uri = b.find("uri");
    if (uri != b.end()) files.expect_buffer(uri->get<std::string>(), b.at("byteLength").get<std::uint64_t>());
  }
  return true;
}

std::optional<Scene> parse(const std::string& path, std::span<const unsigned char> bytes, GltfFiles& files,
                           const GltfOptions& options, Diagnostics& diags) {
  if (bytes.empty()) {
    diags.error({path, 0, 0}, "glTF file is empty");
    return std::nullopt;
  }
  if (bytes.size() > UINT32_MAX) {
    diags.error({path, 0, 0}, "glTF file is larger than 4 GiB, which glTF cannot address");
    return std::nullopt;
  }
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  // The parser recurses per level: bound the depth before it sees the text.
  const auto json = binary ? glb_json(bytes) : std::optional<std::pair<std::size_t, std::size_t>>{{0, bytes.size()}};
  if (json && json_depth(bytes.data() + json->first, json->second, kMaxGltfJsonDepth) > kMaxGltfJsonDepth) {
    diags.error({path, 0, 0}, "the glTF JSON is nested deeper than " + std::to_string(kMaxGltfJsonDepth) + " levels",
                "glTF needs a few levels; flatten the file's `extras`");
    return std::nullopt;
  }
  if (!check_json(path, parse_json(bytes, json), files, diags)) return std::nullopt;
  // tinygltf joins a relative URI to this base with a '/'; files.base is that prefix.
  const std::string base = files.base.empty() ? std::string() : files.base.substr(0, files.base.size() - 1);
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(&capture_image, nullptr);
  gltf.SetFsCallbacks(detail::file_callbacks(files));
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                     static_cast<unsigned int>(bytes.size()), base)
                         : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                    static_cast<unsigned int>(bytes.size()), base);
  if (!warn.empty()) diags.warning({path, 0, 0}, one_line(warn));
  if (!ok || !err.empty()) {
    const std::string what = err.empty() ? std::string("unknown tinygltf error") : one_line(err);
    const bool missing = what.find("File not found") != std::string::npos;
    const bool refused = what.find("leaves the folder") != std::string::npos;
    diags.error({path, 0, 0}, "cannot load glTF: " + what,
                refused ? "keep buffers and images in the model's folder, or widen the root (`fg run --scene-root DIR`)"
                : missing ? "buffers and images with relative URIs are looked up next to the glTF file"
                          : "");
    return std::nullopt;
  }
  auto scene = Converter(path, model, files, options, diags).run();
  if (scene) generate_mips(*scene);  // once here, so every pass that uploads the textures shares them
  return scene;
}

// The prefix tinygltf puts before a relative URI: the folder as given, "./" for a bare name.
std::string uri_base(const std::string& folder) {
  if (folder.empty()) return "./";
  return folder.back() == '/' ? folder : folder + "/";
}

std::optional<Scene> load(const std::string& path, Diagnostics& diags, const GltfOptions& options) {
  const auto text = detail::read_model(path, diags);
  if (!text) return std::nullopt;
  std::error_code ec;
  const std::filesystem::path model_dir = std::filesystem::absolute(path, ec).parent_path();
  GltfFiles files;
  files.root =
      std::filesystem::weakly_canonical(options.root.empty() ? model_dir : std::filesystem::path(options.root), ec);
  if (ec || !std::filesystem::is_directory(files.root, ec)) {
    diags.error({path, 0, 0}, "the scene root " + quote(options.root) + " is not a folder");
    return std::nullopt;
  }
  files.base = uri_base(std::filesystem::path(path).parent_path().string());
  const std::span<const unsigned char> bytes(reinterpret_cast<const unsigned char*>(text->data()), text->size());
  return parse(path, bytes, files, options, diags);
}

}  // namespace

std::optional<Scene> load_gltf_memory(std::span<const unsigned char> bytes, const std::string& name, Diagnostics& diags,
                                      const GltfOptions& options) {
  try {
    GltfFiles files;
    std::error_code ec;
    if (options.root.empty()) {
      files.nothing = true;
    } else {
      files.root = std::filesystem::weakly_canonical(options.root, ec);
      if (ec || !std::filesystem::is_directory(files.root, ec)) {
        diags.error({name, 0, 0}, "the scene root " + quote(options.root) + " is not a folder");
        return std::nullopt;
      }
      files.base = uri_base(options.root);
    }
    return parse(name, bytes, files, options, diags);
  } catch (const std::bad_alloc&) {
    diags.error({name, 0, 0}, "out of memory while loading glTF");
  } catch (const std::exception& e) {
    diags.error({name, 0, 0}, std::string("failed to load glTF: ") + e.what());
  }
  return std::nullopt;
}

std::optional<Scene> load_gltf(const std::string& path, Diagnostics& diags, const GltfOptions& options) {
  // Exceptions stay inside this module: tinygltf and the standard library may throw (bad_alloc on a
  // huge declared size, filesystem errors), and callers only ever see diagnostics.
  try {
    return load(path, diags, options);
  } catch (const std::bad_alloc&) {
    diags.error({path, 0, 0}, "out of memory while loading glTF file");
  } catch (const std::exception& e) {
    diags.error({path, 0, 0}, std::string("failed to load glTF file: ") + e.what());
  } catch (...) {
    diags.error({path, 0, 0}, "failed to load glTF file: unknown error");
  }
  return std::nullopt;
}

}  // namespace fg::scene
