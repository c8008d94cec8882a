#include "framegraph/registry/pass_type.hpp"

#include <cmath>

namespace fg {

std::string_view to_string(ParamType t) {
  switch (t) {
    case ParamType::boolean:
      return "bool";
    case ParamType::integer:
      return "int";
    case ParamType::number:
      return "float";
    case ParamType::enumeration:
      return "enum";
    case ParamType::vec2:
      return "vec2";
    case ParamType::vec3:
      return "vec3";
    case ParamType::vec4:
      return "vec4";
  }
  return "float";
}

const SlotSchema* PassType::input(const std::string& slot) const {
  for (const auto& s : inputs)
    if (s.name == slot) return &s;
  return nullptr;
}

const SlotSchema* PassType::output(const std::string& slot) const {
  for (const auto& s : outputs)
    if (s.name == slot) return &s;
  return nullptr;
}

const ParamSchema* PassType::param(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

std::vector<std::string> role_names(const PassRoles& r) {
  std::vector<std::string> out;
  auto add = [&](const std::string& slot, const char* what) {
    if (!slot.empty()) out.push_back(std::string(what) + " (" + slot + ")");
  };
  add(r.scene_color, "scene colour");
  add(r.scene_depth, "scene depth");
  add(r.scene_normal, "scene normals");
  add(r.display, "display");
  if (!r.estimate_from.empty()) out.push_back("estimator (" + r.estimate_from + " -> " + r.estimate_to + ")");
  if (r.temporal) out.push_back("temporal");
  if (r.lens) out.push_back("lens");
  if (!r.reflection.empty())
    out.push_back("reflection composite (" + r.reflection + ", fade by " + r.reflection_normal + " over " +
                  r.reflection_fade + ")");
  return out;
}

std::string unknown_param_hint(const PassType& type, const std::string& name) {
  for (const auto& [old_name, new_name] : type.renamed_params)
    if (old_name == name) return "'" + name + "' was renamed '" + new_name + "': write " + new_name + " instead";
  std::vector<std::string> valid;
  for (const auto& p : type.params) valid.push_back(p.name);
  return valid.empty() ? "this type takes no params" : suggest(name, valid, "params");
}

const SlotBinding* PassDecl::input(const std::string& slot) const {
  for (const auto& b : inputs)
    if (b.slot == slot) return &b;
  return nullptr;
}

std::string PassDecl::enum_param(const std::string& n) const {
  auto it = params.find(n);
  if (it == params.end()) return {};
  if (const auto* s = std::get_if<std::string>(&it->second.value)) return *s;
  return {};
}

ParamSchema param_bool(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::boolean, {def, {}}, std::nullopt, std::nullopt, {}, std::move(doc), {}};
}

ParamSchema param_int(std::string name, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc) {
  return {std::move(name), ParamType::integer, {def, {}}, static_cast<double>(min), static_cast<double>(max), {},
          std::move(doc), {}};
}

ParamSchema param_float(std::string name, double def, double min, double max, std::string doc) {
  return {std::move(name), ParamType::number, {def, {}}, min, max, {}, std::move(doc), {}};
}

ParamSchema param_enum(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return {std::move(name), ParamType::enumeration, {std::move(def), {}}, std::nullopt,
          std::nullopt,    std::move(choices),     std::move(doc), {}};
}

ParamSchema quality_knob(ParamSchema p, std::vector<double> values) {
  p.sweep.clear();
  switch (p.type) {
    case ParamType::boolean:
      if (values.empty()) values = {0, 1};
      for (double v : values) p.sweep.push_back({v != 0, {}});
      break;
    case ParamType::enumeration:
      for (const auto& c : p.choices) p.sweep.push_back({c, {}});
      break;
    case ParamType::integer:
      for (double v : values) p.sweep.push_back({static_cast<std::int64_t>(std::llround(v)), {}});
      break;
    default:
      for (double v : values) p.sweep.push_back({v, {}});
      break;
  }
  return p;
}

ParamSchema param_vec(std::string name, std::vector<double> def, double min, double max, std::string doc) {
  const ParamType t = def.size() == 2 ? ParamType::vec2 : def.size() == 3 ? ParamType::vec3 : ParamType::vec4;
  return {std::move(name), t, {std::move(def), {}}, min, max, {}, std::move(doc), {}};
}

ParamSchema param_bool(Param<bool> key, bool def, std::string doc) {
  return param_bool(std::string(key.name), def, std::move(doc));
}
ParamSchema param_int(Param<int> key, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc) {
  return param_int(std::string(key.name), def, min, max, std::move(doc));
}
ParamSchema param_float(Param<float> key, double def, double min, double max, std::string doc) {
  return param_float(std::string(key.name), def, min, max, std::move(doc));
}
ParamSchema param_float(Param<double> key, double def, double min, double max, std::string doc) {
  return param_float(std::string(key.name), def, min, max, std::move(doc));
}
ParamSchema param_enum(Param<Choice> key, std::string def, std::vector<std::string> choices, std::string doc) {
  return param_enum(std::string(key.name), std::move(def), std::move(choices), std::move(doc));
}

SlotSchema in_texture(std::string name, std::vector<Format> formats, std::string doc, bool optional) {
  SlotSchema s;
  s.name = std::move(name);
  s.access = Access::sampled;
  s.formats = std::move(formats);
  s.optional = optional;
  s.doc = std::move(doc);
  return s;
}

SlotSchema in_history(std::string name, std::vector<Format> formats, std::string doc, bool optional) {
  SlotSchema s = in_texture(std::move(name), std::move(formats), std::move(doc), optional);
  s.expects_prev = true;
  return s;
}

SlotSchema out_texture(std::string name, Access access, Format def, std::vector<Format> formats, std::string doc) {
  SlotSchema s;
  s.name = std::move(name);
  s.access = access;
  s.default_format = def;
  s.formats = std::move(formats);
  s.doc = std::move(doc);
  return s;
}

SlotSchema scratch_texture(std::string name, Format format, float scale, std::uint32_t layers, std::string doc,
                           std::string extent_from) {
  SlotSchema s = out_texture(std::move(name), Access::storage_write, format, {format}, std::move(doc));
  s.scratch = true;
  s.optional = true;
  s.default_scale = scale;
  s.default_layers = layers;
  s.extent_from = std::move(extent_from);
  return s;
}

}  // namespace fg
