#include "framegraph/scene/detail/gltf_schema.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

#include "framegraph/core/text.hpp"

namespace fg::scene::detail {

namespace {

using Json = nlohmann::json;

enum class Kind {
  object,     // an object, checked against `sub` when given
  objects,    // an array of objects, each checked against `sub`
  string,     //
  strings,    // an array of strings
  number,     //
  numbers,    // an array of numbers
  boolean,    //
  index,      // an integer naming an element of the root's `target` array
  indices,    // an array of those
  integer,    // an integer of at least `min`
  index_map,  // an object whose every value is an index (a primitive's attributes)
  maps,       // an array of index maps (morph targets)
};

struct Field {
  std::string_view name;
  Kind kind;
  std::string_view target = {};  // for indices: the root array they name
  const std::vector<Field>* sub = nullptr;
  std::int64_t min = 0;  // for integers
  bool required = false;
};

constexpr bool kRequired = true;

// The glTF 2.0 schema (https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html), the
// properties the loader or tinygltf reads. Others (extensions, extras, vendor keys) are not checked.
const std::vector<Field> kTextureInfo{{"index", Kind::index, "textures", nullptr, 0, kRequired},
                                      {"texCoord", Kind::integer},
                                      {"scale", Kind::number},
                                      {"strength", Kind::number}};
const std::vector<Field> kPbr{{"baseColorFactor", Kind::numbers},
                              {"baseColorTexture", Kind::object, {}, &kTextureInfo},
                              {"metallicFactor", Kind::number},
                              {"roughnessFactor", Kind::number},
                              {"metallicRoughnessTexture", Kind::object, {}, &kTextureInfo}};
const std::vector<Field> kMaterial{{"name", Kind::string},
                                   {"pbrMetallicRoughness", Kind::object, {}, &kPbr},
                                   {"normalTexture", Kind::object, {}, &kTextureInfo},
                                   {"occlusionTexture", Kind::object, {}, &kTextureInfo},
                                   {"emissiveTexture", Kind::object, {}, &kTextureInfo},
                                   {"emissiveFactor", Kind::numbers},
                                   {"alphaMode", Kind::string},
                                   {"alphaCutoff", Kind::number},
                                   {"doubleSided", Kind::boolean}};
const std::vector<Field> kPrimitive{{"attributes", Kind::index_map, "accessors", nullptr, 0, kRequired},
                                    {"indices", Kind::index, "accessors"},
                                    {"material", Kind::index, "materials"},
                                    {"mode", Kind::integer},
                                    {"targets", Kind::maps, "accessors"}};
const std::vector<Field> kMesh{
    {"primitives", Kind::objects, {}, &kPrimitive, 0, kRequired}, {"weights", Kind::numbers}, {"name", Kind::string}};
const std::vector<Field> kNode{{"camera", Kind::index, "cameras"}, {"children", Kind::indices, "nodes"},
                               {"skin", Kind::index, "skins"},     {"matrix", Kind::numbers},
                               {"mesh", Kind::index, "meshes"},    {"rotation", Kind::numbers},
                               {"scale", Kind::numbers},           {"translation", Kind::numbers},
                               {"weights", Kind::numbers},         {"name", Kind::string}};
const std::vector<Field> kScene{{"nodes", Kind::indices, "nodes"}, {"name", Kind::string}};
const std::vector<Field> kSparseIndices{{"bufferView", Kind::index, "bufferViews", nullptr, 0, kRequired},
                                        {"byteOffset", Kind::integer},
                                        {"componentType", Kind::integer, {}, nullptr, 0, kRequired}};
const std::vector<Field> kSparseValues{{"bufferView", Kind::index, "bufferViews", nullptr, 0, kRequired},
                                       {"byteOffset", Kind::integer}};
const std::vector<Field> kSparse{{"count", Kind::integer, {}, nullptr, 1, kRequired},
                                 {"indices", Kind::object, {}, &kSparseIndices, 0, kRequired},
                                 {"values", Kind::object, {}, &kSparseValues, 0, kRequired}};
const std::vector<Field> kAccessor{{"bufferView", Kind::index, "bufferViews"},
                                   {"byteOffset", Kind::integer},
                                   {"componentType", Kind::integer, {}, nullptr, 0, kRequired},
                                   {"normalized", Kind::boolean},
                                   {"count", Kind::integer, {}, nullptr, 1, kRequired},
                                   {"type", Kind::string, {}, nullptr, 0, kRequired},
                                   {"max", Kind::numbers},
                                   {"min", Kind::numbers},
                                   {"sparse", Kind::object, {}, &kSparse},
                                   {"name", Kind::string}};
const std::vector<Field> kBufferView{{"buffer", Kind::index, "buffers", nullptr, 0, kRequired},
                                     {"byteOffset", Kind::integer},
                                     {"byteLength", Kind::integer, {}, nullptr, 1, kRequired},
                                     {"byteStride", Kind::integer, {}, nullptr, 4},
                                     {"target", Kind::integer},
                                     {"name", Kind::string}};
const std::vector<Field> kBuffer{
    {"uri", Kind::string}, {"byteLength", Kind::integer, {}, nullptr, 1, kRequired}, {"name", Kind::string}};
const std::vector<Field> kImage{{"uri", Kind::string},
                                {"mimeType", Kind::string},
                                {"bufferView", Kind::index, "bufferViews"},
                                {"name", Kind::string}};
const std::vector<Field> kTexture{
    {"sampler", Kind::index, "samplers"}, {"source", Kind::index, "images"}, {"name", Kind::string}};
const std::vector<Field> kSampler{{"magFilter", Kind::integer},
                                  {"minFilter", Kind::integer},
                                  {"wrapS", Kind::integer},
                                  {"wrapT", Kind::integer},
                                  {"name", Kind::string}};
const std::vector<Field> kSkin{{"inverseBindMatrices", Kind::index, "accessors"},
                               {"skeleton", Kind::index, "nodes"},
                               {"joints", Kind::indices, "nodes", nullptr, 0, kRequired},
                               {"name", Kind::string}};
const std::vector<Field> kCamera{{"type", Kind::string, {}, nullptr, 0, kRequired},
                                 {"perspective", Kind::object},
                                 {"orthographic", Kind::object},
                                 {"name", Kind::string}};
const std::vector<Field> kAnimationTarget{{"node", Kind::index, "nodes"},
                                          {"path", Kind::string, {}, nullptr, 0, kRequired}};
const std::vector<Field> kChannel{{"sampler", Kind::integer, {}, nullptr, 0, kRequired},
                                  {"target", Kind::object, {}, &kAnimationTarget, 0, kRequired}};
const std::vector<Field> kAnimationSampler{{"input", Kind::index, "accessors", nullptr, 0, kRequired},
                                           {"output", Kind::index, "accessors", nullptr, 0, kRequired},
                                           {"interpolation", Kind::string}};
const std::vector<Field> kAnimation{{"channels", Kind::objects, {}, &kChannel, 0, kRequired},
                                    {"samplers", Kind::objects, {}, &kAnimationSampler, 0, kRequired},
                                    {"name", Kind::string}};
const std::vector<Field> kAsset{{"version", Kind::string, {}, nullptr, 0, kRequired},
                                {"minVersion", Kind::string},
                                {"generator", Kind::string},
                                {"copyright", Kind::string}};
const std::vector<Field> kRoot{{"asset", Kind::object, {}, &kAsset, 0, kRequired},
                               {"scene", Kind::index, "scenes"},
                               {"scenes", Kind::objects, {}, &kScene},
                               {"nodes", Kind::objects, {}, &kNode},
                               {"meshes", Kind::objects, {}, &kMesh},
                               {"accessors", Kind::objects, {}, &kAccessor},
                               {"bufferViews", Kind::objects, {}, &kBufferView},
                               {"buffers", Kind::objects, {}, &kBuffer},
                               {"images", Kind::objects, {}, &kImage},
                               {"textures", Kind::objects, {}, &kTexture},
                               {"samplers", Kind::objects, {}, &kSampler},
                               {"materials", Kind::objects, {}, &kMaterial},
                               {"skins", Kind::objects, {}, &kSkin},
                               {"cameras", Kind::objects, {}, &kCamera},
                               {"animations", Kind::objects, {}, &kAnimation},
                               {"extensionsUsed", Kind::strings},
                               {"extensionsRequired", Kind::strings}};

// A JSON pointer's reference token (RFC 6901): '~' and '/' escaped.
std::string token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// What a value is, for "got ..." in a message; never the whole of a long string.
std::string describe(const Json& v) {
  if (v.is_number()) return v.dump();
  if (v.is_string()) return "the string " + quote(v.get_ref<const std::string&>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  return "an object";
}

// Whether `v` is an integer (not 1.0: the schema's integers are JSON integers) of at least `min`.
bool at_least(const Json& v, std::int64_t min) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned()) return v.get<std::uint64_t>() >= static_cast<std::uint64_t>(min);
  return v.get<std::int64_t>() >= min;
}

class Checker {
 public:
  Checker(const Json& root, const std::string& path, Diagnostics& diags) : root_(root), path_(path), diags_(diags) {}

  void object(const Json& obj, const std::vector<Field>& spec, const std::string& at) {
    for (const Field& f : spec) {
      const auto it = obj.find(std::string(f.name));
      const std::string where = at + "/" + token(f.name);
      if (it == obj.end()) {
        if (f.required) fail(f, where, "is required and missing");
        continue;
      }
      value(f, *it, where);
    }
  }

  bool ok() const { return errors_ == 0; }
  void finish() {
    if (errors_ > kMaxSchemaErrors)
      diags_.error({path_, 0, 0}, std::to_string(errors_ - kMaxSchemaErrors) + " more glTF schema errors not listed");
  }

 private:
  void fail(const Field& f, const std::string& where, const std::string& what) {
    if (++errors_ > kMaxSchemaErrors) return;
    diags_.error({path_, 0, 0}, "glTF property '" + printable(f.name) + "' at " + printable(where) + " " + what,
                 "the file breaks the glTF 2.0 schema; re-export it, or check it with the Khronos glTF Validator");
  }

  void value(const Field& f, const Json& v, const std::string& where) {
    switch (f.kind) {
      case Kind::object:
        if (!v.is_object()) return fail(f, where, "must be an object, got " + describe(v));
        if (f.sub) object(v, *f.sub, where);
        return;
      case Kind::objects:
      case Kind::strings:
      case Kind::numbers:
      case Kind::indices:
      case Kind::maps:
        return array(f, v, where);
      case Kind::string:
        if (!v.is_string()) fail(f, where, "must be a string, got " + describe(v));
        return;
      case Kind::number:
        if (!v.is_number()) fail(f, where, "must be a number, got " + describe(v));
        return;
      case Kind::boolean:
        if (!v.is_boolean()) fail(f, where, "must be true or false, got " + describe(v));
        return;
      case Kind::index:
        return index(f, v, where);
      case Kind::integer:
        if (!at_least(v, f.min))
          fail(f, where, "must be an integer of at least " + std::to_string(f.min) + ", got " + describe(v));
        return;
      case Kind::index_map:
        if (!v.is_object()) return fail(f, where, "must be an object, got " + describe(v));
        for (auto it = v.begin(); it != v.end(); ++it) index(f, it.value(), where + "/" + token(it.key()));
        return;
    }
  }

  void array(const Field& f, const Json& v, const std::string& where) {
    if (!v.is_array()) return fail(f, where, "must be an array, got " + describe(v));
    Field element = f;
    element.kind = f.kind == Kind::objects   ? Kind::object
                   : f.kind == Kind::strings ? Kind::string
                   : f.kind == Kind::numbers ? Kind::number
                   : f.kind == Kind::indices ? Kind::index
                                             : Kind::index_map;
    for (std::size_t i = 0; i < v.size() && errors_ <= kMaxSchemaErrors; ++i)
      value(element, v[i], where + "/" + std::to_string(i));
  }

  void index(const Field& f, const Json& v, const std::string& where) {
    const std::string target(f.target);
    if (!at_least(v, 0))
      return fail(f, where, "must be an index into " + target + " (an integer of at least 0), got " + describe(v));
    const auto it = root_.find(target);
    const std::size_t size = it != root_.end() && it->is_array() ? it->size() : 0;
    if (v.get<std::uint64_t>() >= size)
      fail(f, where, "is " + v.dump() + ", but the file has " + std::to_string(size) + " " + target);
  }

  const Json& root_;
  const std::string& path_;
  Diagnostics& diags_;
  int errors_ = 0;
};

// glTF 1.0 keeps its scenes, nodes, meshes ... in objects keyed by id; 2.0 in arrays.
bool looks_like_gltf1(const Json& doc) {
  for (const char* key : {"scenes", "nodes", "meshes", "accessors", "buffers"}) {
    const auto it = doc.find(key);
    if (it != doc.end() && it->is_object()) return true;
  }
  return false;
}

// One error when the file is not glTF 2.0; true when it is (or says nothing either way).
bool check_version(const Json& doc, const std::string& path, Diagnostics& diags) {
  const std::string hint = "only glTF 2.0 is supported; convert the file (Blender imports glTF 1.0 and exports 2.0)";
  const auto asset = doc.find("asset");
  if (asset != doc.end() && asset->is_object()) {
    const auto version = asset->find("version");
    if (version != asset->end() && version->is_string()) {
      const auto& v = version->get_ref<const std::string&>();
      if (v.rfind("2.", 0) == 0) return true;
      diags.error({path, 0, 0}, "the file is glTF " + quote(v) + " (asset.version), not glTF 2.0", hint);
      return false;
    }
  }
  if (looks_like_gltf1(doc)) {
    diags.error({path, 0, 0}, "the file looks like glTF 1.0 (its top-level collections are objects keyed by id)", hint);
    return false;
  }
  return true;
}

}  // namespace

bool check_gltf_schema(const nlohmann::json& doc, const std::string& path, Diagnostics& diags) {
  if (!doc.is_object()) {
    diags.error({path, 0, 0}, "the glTF JSON must be an object, got " + describe(doc));
    return false;
  }
  if (!check_version(doc, path, diags)) return false;
  Checker checker(doc, path, diags);
  checker.object(doc, kRoot, "");
  checker.finish();
  return checker.ok();
}

}  // namespace fg::scene::detail
