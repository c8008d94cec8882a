#include "framegraph/registry/registry.hpp"

#include "framegraph/core/text.hpp"
#include "framegraph/registry/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cctype>
#include <set>
#include <sstream>

namespace fg {

bool Registry::add(PassType type) {
  if (find(type.name)) return false;
  types_.push_back(std::move(type));
  return true;
}

const PassType* Registry::find(const std::string& name) const {
  for (const auto& t : types_)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> n;
  for (const auto& t : types_) n.push_back(t.name);
  return n;
}

std::vector<std::string> schema_problems(const PassType& t) {
  std::vector<std::string> out;
  const std::string who = "type '" + t.name + "'";
  if (t.name.empty()) out.push_back("a type has no name");
  for (char c : t.name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      out.push_back(who + ": its name may hold letters, digits, '.', '_' and '-' only");
      break;
    }
  if (t.family.empty()) out.push_back(who + " has no family");
  if (t.doc.empty()) out.push_back(who + " has no doc");
  std::set<std::string> ins, outs, params;
  for (const auto& sl : t.inputs) {
    if (sl.name.empty()) out.push_back(who + " has an input with no name");
    if (!ins.insert(sl.name).second) out.push_back(who + " declares input '" + sl.name + "' twice");
    for (Format f : sl.formats)
      if (f == Format::undefined) out.push_back(who + ", input '" + sl.name + "': an undefined format");
  }
  for (const auto& sl : t.outputs) {
    if (sl.name.empty()) out.push_back(who + " has an output with no name");
    if (!outs.insert(sl.name).second) out.push_back(who + " declares output '" + sl.name + "' twice");
    if (sl.kind == ResourceKind::texture && sl.default_format == Format::undefined)
      out.push_back(who + ", output '" + sl.name + "' has no default format");
    else if (!sl.formats.empty() &&
             std::find(sl.formats.begin(), sl.formats.end(), sl.default_format) == sl.formats.end())
      out.push_back(who + ", output '" + sl.name + "': its default format " +
                    std::string(to_string(sl.default_format)) + " is not one it accepts");
    if (sl.expects_prev) out.push_back(who + ", output '" + sl.name + "' cannot be a history input");
  }
  auto valid_value = [&](const ParamSchema& p, const ParamValue& v) -> std::string {
    switch (p.type) {
      case ParamType::boolean:
        return std::holds_alternative<bool>(v.value) ? "" : "is not a bool";
      case ParamType::integer:
      case ParamType::number: {
        double x = 0;
        if (const auto* i = std::get_if<std::int64_t>(&v.value))
          x = static_cast<double>(*i);
        else if (const auto* d = std::get_if<double>(&v.value); d && p.type == ParamType::number)
          x = *d;
        else
          return p.type == ParamType::integer ? "is not an integer" : "is not a number";
        if (!std::isfinite(x)) return "is not finite";
        if ((p.min && x < *p.min) || (p.max && x > *p.max)) return param_to_string(v) + " is outside the range";
        return "";
      }
      case ParamType::enumeration: {
        const auto* c = std::get_if<std::string>(&v.value);
        if (!c) return "is not one of the choices";
        return std::find(p.choices.begin(), p.choices.end(), *c) == p.choices.end() ? "'" + *c + "' is not a choice" : "";
      }
      case ParamType::vec2:
      case ParamType::vec3:
      case ParamType::vec4: {
        const auto* xs = std::get_if<std::vector<double>>(&v.value);
        const std::size_t n = p.type == ParamType::vec2 ? 2 : p.type == ParamType::vec3 ? 3 : 4;
        if (!xs || xs->size() != n) return "is not a vector of " + std::to_string(n);
        for (double x : *xs)
          if (!std::isfinite(x) || (p.min && x < *p.min) || (p.max && x > *p.max)) return "has a component outside the range";
        return "";
      }
    }
    return "";
  };
  for (const auto& p : t.params) {
    const std::string what = who + ", param '" + p.name + "'";
    if (p.name.empty()) out.push_back(who + " has a param with no name");
    if (!params.insert(p.name).second) out.push_back(who + " declares param '" + p.name + "' twice");
    if (p.doc.empty()) out.push_back(what + " has no doc");
    if (p.min && p.max && !(*p.min <= *p.max)) out.push_back(what + ": min is above max");
    if (p.type == ParamType::enumeration) {
      const std::set<std::string> unique(p.choices.begin(), p.choices.end());
      if (p.choices.empty()) out.push_back(what + " has no choices");
      if (unique.size() != p.choices.size()) out.push_back(what + " repeats a choice");
      if (unique.count("")) out.push_back(what + " has an empty choice");
    }
    if (const auto why = valid_value(p, p.default_value); !why.empty()) out.push_back(what + ": the default " + why);
    for (const auto& v : p.sweep)
      if (const auto why = valid_value(p, v); !why.empty()) out.push_back(what + ": a sweep value " + why);
  }
  // Roles name the type's own slots and params.
  const PassRoles& r = t.roles;
  auto role_slot = [&](const std::string& slot, const std::set<std::string>& side, const char* role, const char* dir) {
    if (!slot.empty() && !side.count(slot))
      out.push_back(who + ": role " + role + " names " + dir + " '" + slot + "', which the type does not declare");
  };
  role_slot(r.scene_color, outs, "scene_color", "output");
  role_slot(r.scene_depth, outs, "scene_depth", "output");
  role_slot(r.scene_normal, outs, "scene_normal", "output");
  role_slot(r.display, outs, "display", "output");
  role_slot(r.estimate_from, ins, "estimate_from", "input");
  role_slot(r.estimate_to, outs, "estimate_to", "output");
  role_slot(r.reflection, ins, "reflection", "input");
  role_slot(r.reflection_out, outs, "reflection_out", "output");
  role_slot(r.reflection_normal, ins, "reflection_normal", "input");
  if (r.estimate_from.empty() != r.estimate_to.empty())
    out.push_back(who + ": an estimator names both the input it forwards and the output it replaces");
  if (!r.reflection_fade.empty()) {
    const ParamSchema* fade = t.param(r.reflection_fade);
    if (!fade || fade->type != ParamType::vec2)
      out.push_back(who + ": role reflection_fade names '" + r.reflection_fade + "', which is not a vec2 param of it");
  }
  return out;
}

std::string param_to_string(const ParamValue& v) {
  std::ostringstream o;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          o << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          o << '[';
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << x[i];
          o << ']';
        } else
          o << x;
      },
      v.value);
  return o.str();
}

namespace {

std::string range_text(const ParamSchema& s) {
  std::ostringstream o;
  o << "[" << (s.min ? *s.min : -INFINITY) << ", " << (s.max ? *s.max : INFINITY) << "]";
  return o.str();
}

std::string kind_of(const ParamValue& v) {
  switch (v.value.index()) {
    case 0:
      return "a bool";
    case 1:
      return "an integer";
    case 2:
      return "a number";
    case 3:
      return "a string";
    default:
      return "a list";
  }
}

bool in_range(const ParamSchema& s, double x) {
  return std::isfinite(x) && (!s.min || x >= *s.min) && (!s.max || x <= *s.max);
}

std::string names_of(const std::vector<SlotSchema>& slots) {
  std::string s;
  for (const auto& x : slots) s += (s.empty() ? "" : ", ") + x.name;
  return s.empty() ? "none" : s;
}

std::string formats_of(const std::vector<Format>& fs) {
  std::string s;
  for (auto f : fs) s += (s.empty() ? "" : ", ") + std::string(to_string(f));
  return s;
}

}  // namespace

std::optional<ParamValue> coerce_param(const ParamSchema& s, const ParamValue& v, const std::string& pass,
                                       Diagnostics& diags) {
  const std::string what = "param '" + s.name + "' of pass '" + pass + "'";
  auto fail = [&](const std::string& msg, const std::string& hint) {
    diags.error(v.loc, what + " " + msg, hint);
    return std::nullopt;
  };
  ParamValue out{{}, v.loc};
  switch (s.type) {
    case ParamType::boolean:
      if (!std::holds_alternative<bool>(v.value)) return fail("expects a bool, got " + kind_of(v), "use true or false");
      out.value = v.value;
      return out;
    case ParamType::integer: {
      std::int64_t x = 0;
      if (const auto* i = std::get_if<std::int64_t>(&v.value))
        x = *i;
      else
        return fail("expects an integer, got " + kind_of(v), "use a whole number in " + range_text(s));
      if (!in_range(s, static_cast<double>(x)))
        return fail("is " + std::to_string(x) + ", outside " + range_text(s), "use a value in " + range_text(s));
      out.value = x;
      return out;
    }
    case ParamType::number: {
      double x = 0;
      if (const auto* i = std::get_if<std::int64_t>(&v.value))
        x = static_cast<double>(*i);
      else if (const auto* d = std::get_if<double>(&v.value))
        x = *d;
      else
        return fail("expects a number, got " + kind_of(v), "use a number in " + range_text(s));
      if (!in_range(s, x))
        return fail("is " + param_to_string(v) + ", outside " + range_text(s), "use a value in " + range_text(s));
      out.value = x;
      return out;
    }
    case ParamType::enumeration: {
      const auto* str = std::get_if<std::string>(&v.value);
      std::string choices;
      for (const auto& c : s.choices) choices += (choices.empty() ? "" : ", ") + c;
      if (!str) return fail("expects one of " + choices + ", got " + kind_of(v), "valid values: " + choices);
      for (const auto& c : s.choices)
        if (c == *str) {
          out.value = *str;
          return out;
        }
      return fail("has no value " + quote(*str), suggest(*str, s.choices, "values"));
    }
    case ParamType::vec2:
    case ParamType::vec3:
    case ParamType::vec4: {
      const std::size_t n = s.type == ParamType::vec2 ? 2 : s.type == ParamType::vec3 ? 3 : 4;
      const auto* vec = std::get_if<std::vector<double>>(&v.value);
      if (!vec || vec->size() != n)
        return fail("expects " + std::string(to_string(s.type)) + " (a list of " + std::to_string(n) +
                        " numbers), got " + (vec ? "a list of " + std::to_string(vec->size()) : kind_of(v)),
                    "write it as [" +
                        std::string(n == 2   ? "x, y"
                                    : n == 3 ? "x, y, z"
                                             : "x, y, z, w") +
                        "]");
      for (double x : *vec)
        if (!in_range(s, x))
          return fail("has component " + std::to_string(x) + " outside " + range_text(s),
                      "use components in " + range_text(s));
      out.value = *vec;
      return out;
    }
  }
  return std::nullopt;
}

std::map<std::string, ParamValue> bind_pass(const PassDecl& decl, const PassType& type, Diagnostics& diags,
                                            bool any_history) {
  // Params: known, well typed, in range; defaults for the rest.
  auto params = bind_params(type, decl.name, decl.params, decl.loc, diags, &decl.param_key_locs);

  // Slots: known, required ones bound, history slots bound to @prev.
  auto check_bindings = [&](const std::vector<SlotBinding>& bound, const std::vector<SlotSchema>& slots,
                            const char* dir) {
    std::vector<std::string> misspelt;
    for (std::size_t i = 0; i < bound.size(); ++i) {
      const auto& sb = bound[i];
      const SlotSchema* s = nullptr;
      for (const auto& x : slots)
        if (x.name == sb.slot) s = &x;
      if (!s) {
        std::vector<std::string> valid;
        for (const auto& x : slots) valid.push_back(x.name);
        diags.error(sb.slot_loc.known() ? sb.slot_loc : sb.loc,
                    "pass '" + decl.name + "' (" + decl.type + ") has no " + dir + " slot " + quote(sb.slot),
                    valid.empty() ? std::string("this type has no ") + dir + " slots"
                                  : suggest(sb.slot, valid, std::string(dir) + " slots") + " (" + dir +
                                        " slots: " + names_of(slots) + ")");
        // A misspelt slot is reported once: not again as a missing required one.
        for (const auto& near : nearest_names(sb.slot, valid, 1)) misspelt.push_back(near);
        continue;
      }
      for (std::size_t j = 0; j < i; ++j)
        if (bound[j].slot == sb.slot)
          diags.error(sb.slot_loc.known() ? sb.slot_loc : sb.loc,
                      "slot '" + sb.slot + "' of pass '" + decl.name + "' is bound twice", "bind each slot once");
      if (s->expects_prev && !sb.prev && !any_history) {
        diags.error(sb.loc,
                    "slot '" + sb.slot + "' of pass '" + decl.name + "' reads last frame's value, but '" + sb.resource +
                        "' is this frame's",
                    "bind it to '" + sb.resource + "@prev' (and mark '" + sb.resource + "' `history: true`)");
      }
    }
    for (const auto& s : slots) {
      if (s.optional) continue;
      bool found = std::find(misspelt.begin(), misspelt.end(), s.name) != misspelt.end();
      for (const auto& sb : bound) found = found || sb.slot == s.name;
      if (!found) {
        diags.error(decl.loc, "pass '" + decl.name + "' (" + decl.type + ") needs " + dir + " slot '" + s.name + "'",
                    "bind it: `" + std::string(dir) + "s: { " + s.name + ": <resource> }`" +
                        (s.doc.empty() ? "" : " (" + s.doc + ")"));
      }
    }
  };
  check_bindings(decl.inputs, type.inputs, "input");
  check_bindings(decl.outputs, type.outputs, "output");
  if (type.check) {
    PassDecl resolved = decl;
    resolved.params = params;
    type.check(resolved, type, diags);
  }
  return params;
}

bool add_typed_pass(GraphBuilder& b, const Registry& reg, const PassDecl& decl, Diagnostics& diags) {
  const int errors_before = diags.error_count();
  const PassType* type = reg.find(decl.type);
  if (!type) {
    diags.error(decl.type_loc.known() ? decl.type_loc : decl.loc,
                "pass '" + decl.name + "' has unknown type " + quote(decl.type),
                suggest(decl.type, reg.names(), "types") + " (`fg passes` lists them)");
    return false;
  }
  const auto params = bind_pass(decl, *type, diags);
  if (diags.error_count() > errors_before) return false;

  // Undeclared outputs take the slot's defaults.
  for (const auto& sb : decl.outputs) {
    const SlotSchema* s = type->output(sb.slot);
    if (b.peek().find_resource(sb.resource)) continue;
    if (s->kind == ResourceKind::buffer) continue;  // buffers need an explicit size
    auto r = b.texture(sb.resource, s->default_format).mips(s->default_mips).layers(s->default_layers).at(sb.loc);
    const SlotBinding* from = s->extent_from.empty() ? nullptr : decl.input(s->extent_from);
    if (from) {
      r.scale_of(from->resource, s->default_scale);
    } else {
      AccessList reads;
      for (const auto& in : decl.inputs) reads.push_back({in.resource, Access::sampled, static_cast<std::uint8_t>(in.prev), -1, in.slot, in.loc});
      if (slot_resolution(b.peek(), *type, reads, *s) == Resolution::render)
        r.render_scale(s->default_scale);
      else
        r.scale(s->default_scale);
    }
  }
  auto p = b.pass(decl.name, decl.type).queue(type->queue).at(decl.loc);
  for (const auto& [k, v] : params) p.param(k, v);
  for (const auto& sb : decl.inputs) {
    const SlotSchema* s = type->input(sb.slot);
    (sb.prev ? p.read_prev(sb.resource, sb.prev, s->access, sb.slot) : p.read(sb.resource, s->access, sb.slot))
        .access_at(sb.loc);
  }
  for (const auto& sb : decl.outputs) p.write(sb.resource, type->output(sb.slot)->access, sb.slot).access_at(sb.loc);
  return true;
}

void check_slot_formats(const GraphDesc& g, const Registry& reg, Diagnostics& diags) {
  for (const auto& p : g.passes) {
    const PassType* type = p.type.empty() ? nullptr : reg.find(p.type);
    if (!type) continue;
    auto check = [&](const PassAccess& a, const SlotSchema* s) {
      if (!s) return;
      const ResourceDesc* r = g.find_resource(a.resource);
      if (!r) return;  // validation reports undefined resources
      SourceLoc l = a.loc.known() ? a.loc : p.loc;
      if (l.file.empty()) l.file = g.source;
      if (r->kind != s->kind) {
        diags.error(l,
                    "slot '" + s->name + "' of pass '" + p.name + "' takes a " +
                        (s->kind == ResourceKind::texture ? "texture" : "buffer") + ", but '" + r->name + "' is a " +
                        (r->kind == ResourceKind::texture ? "texture" : "buffer"),
                    "bind a resource of the right kind");
        return;
      }
      if (s->formats.empty() || r->format == Format::undefined) return;
      for (auto f : s->formats)
        if (f == r->format) return;
      diags.error(l,
                  "slot '" + s->name + "' of pass '" + p.name + "' (" + p.type + ") takes " + formats_of(s->formats) +
                      ", but '" + r->name + "' is " + std::string(to_string(r->format)),
                  "change the format of '" + r->name + "' or bind another resource");
    };
    for (const auto& a : p.reads) check(a, type->input(a.slot));
    for (const auto& a : p.writes) check(a, type->output(a.slot));
  }
}

namespace {

const char* size_name(Resolution r) { return r == Resolution::render ? "the render size" : "the display size"; }

}  // namespace

Resolution slot_resolution(const GraphDesc& g, const PassType& type, const AccessList& reads, const SlotSchema& s) {
  if (s.resolution == SlotResolution::render) return Resolution::render;
  if (s.resolution == SlotResolution::display || s.resolution == SlotResolution::any) return Resolution::display;
  for (const auto& a : reads) {
    const SlotSchema* in = type.input(a.slot);
    const ResourceDesc* r = g.find_resource(a.resource);
    if (!in || !r || in->resolution != SlotResolution::same) continue;
    if (const Resolution res = g.resolution_of(*r); res != Resolution::fixed) return res;
  }
  return Resolution::display;
}

void check_slot_resolutions(const GraphDesc& g, const Registry& reg, Diagnostics& diags) {
  for (const auto& p : g.passes) {
    const PassType* type = p.type.empty() ? nullptr : reg.find(p.type);
    if (!type) continue;
    const PassAccess* first_same = nullptr;
    Resolution same = Resolution::fixed;
    auto check = [&](const PassAccess& a, const SlotSchema* s) {
      const ResourceDesc* r = s ? g.find_resource(a.resource) : nullptr;
      if (!r || r->kind != ResourceKind::texture) return;
      const Resolution res = g.resolution_of(*r);
      if (res == Resolution::fixed || s->resolution == SlotResolution::any) return;
      SourceLoc l = a.loc.known() ? a.loc : p.loc;
      if (l.file.empty()) l.file = g.source;
      const std::string who = "pass '" + p.name + "' (" + p.type + ")";
      if (s->resolution != SlotResolution::same) {
        const Resolution want = s->resolution == SlotResolution::render ? Resolution::render : Resolution::display;
        if (res != want)
          diags.error(l,
                      "slot '" + s->name + "' of " + who + " takes a texture at " + size_name(want) + ", but '" +
                          r->name + "' is at " + size_name(res),
                      want == Resolution::render
                          ? "give '" + r->name + "' `resolution: render`, or bind a texture the scene renders at the render size"
                          : "bind a texture at the display size (without `resolution: render`)");
        return;
      }
      if (!first_same) {
        first_same = &a;
        same = res;
        return;
      }
      if (res != same)
        diags.error(l,
                    who + " works at one size, but '" + first_same->resource + "' is at " + size_name(same) + " and '" +
                        r->name + "' at " + size_name(res),
                    "give both the same `resolution:`, or put an upscaler (taa.upscale) between the render size and "
                    "the display size");
    };
    for (const auto& a : p.reads) check(a, type->input(a.slot));
    for (const auto& a : p.writes) check(a, type->output(a.slot));
  }
}

ParamValue param_from_text(std::string_view text, bool quoted) {
  ParamValue v;
  if (!quoted) {
    if (text == "true" || text == "false") {
      v.value = text == "true";
      return v;
    }
    const char* b = text.data();
    const char* e = b + text.size();
    std::int64_t i = 0;
    if (auto [p, ec] = std::from_chars(b, e, i); ec == std::errc() && p == e && b != e) {
      v.value = i;
      return v;
    }
    double x = 0;
    if (auto [p, ec] = std::from_chars(b, e, x); ec == std::errc() && p == e && b != e) {
      v.value = x;
      return v;
    }
  }
  v.value = std::string(text);
  return v;
}

PassDecl decl_of(const PassDesc& p) {
  PassDecl d;
  d.name = p.name;
  d.type = p.type;
  d.params = p.params;
  d.loc = p.loc;
  for (const auto& a : p.reads) d.inputs.push_back({a.slot, a.resource, a.prev, a.loc, a.loc});
  for (const auto& a : p.writes) d.outputs.push_back({a.slot, a.resource, a.prev, a.loc, a.loc});
  return d;
}

void bind_scratch_slots(GraphDesc& g, const Registry& reg) {
  for (auto& p : g.passes) {
    const PassType* type = p.type.empty() ? nullptr : reg.find(p.type);
    if (!type) continue;
    for (const auto& s : type->outputs) {
      if (!s.scratch) continue;
      if (!s.scratch_when.empty()) {
        const ParamSchema* ps = type->param(s.scratch_when);
        const auto it = p.params.find(s.scratch_when);
        const ParamValue* v = it != p.params.end() ? &it->second : ps ? &ps->default_value : nullptr;
        const bool* on = v ? std::get_if<bool>(&v->value) : nullptr;
        if (on && !*on) continue;
      }
      bool bound = false;
      for (const auto& a : p.writes) bound = bound || a.slot == s.name;
      if (bound) continue;
      ResourceDesc r;
      r.name = p.name + "." + s.name;
      if (g.find_resource(r.name)) {  // the graph declared it (to read it back, say): bind that one
        p.writes.push_back({r.name, s.access, false, -1, s.name, p.loc});
        continue;
      }
      r.format = s.default_format;
      r.mips = s.default_mips;
      r.layers = s.default_layers;
      r.loc = p.loc;
      const PassAccess* from = nullptr;
      for (const auto& a : p.reads)
        if (!s.extent_from.empty() && a.slot == s.extent_from) from = &a;
      r.extent = from ? ExtentDesc::scale_of(from->resource, s.default_scale) : ExtentDesc::output_scale(s.default_scale);
      r.extent.render = !from && slot_resolution(g, *type, p.reads, s) == Resolution::render;
      r.extent.at_least_one = true;
      g.resources.push_back(r);
      p.writes.push_back({r.name, s.access, false, -1, s.name, p.loc});
    }
  }
}

std::uint32_t slot_layers(const PassDesc& p, const SlotSchema& s, const PassType& type) {
  if (s.layers_param.empty()) return 0;
  const ParamSchema* ps = type.param(s.layers_param);
  if (!ps) return 0;
  auto it = p.params.find(s.layers_param);
  const ParamValue& v = it != p.params.end() ? it->second : ps->default_value;
  if (const auto* i = std::get_if<std::int64_t>(&v.value)) return static_cast<std::uint32_t>(std::max<std::int64_t>(*i, 1));
  return 0;
}

void resolve_slot_layers(GraphDesc& g, const Registry& reg, Diagnostics& diags, bool overwrite) {
  for (const auto& p : g.passes) {
    const PassType* type = p.type.empty() ? nullptr : reg.find(p.type);
    if (!type) continue;
    for (const auto& a : p.writes) {
      const SlotSchema* s = type->output(a.slot);
      const std::uint32_t want = s ? slot_layers(p, *s, *type) : 0;
      ResourceDesc* r = want ? g.find_resource(a.resource) : nullptr;
      if (!r || r->layers == want) continue;
      if (r->layers == 1 || overwrite) {
        r->layers = want;
        continue;
      }
      SourceLoc l = a.loc.known() ? a.loc : p.loc;
      if (l.file.empty()) l.file = g.source;
      diags.error(l,
                  "slot '" + s->name + "' of pass '" + p.name + "' writes " + std::to_string(want) + " layers (" +
                      s->layers_param + "), but '" + r->name + "' is declared with " + std::to_string(r->layers),
                  "remove `layers:` from '" + r->name + "' (it follows " + s->layers_param + ") or make it " +
                      std::to_string(want));
    }
  }
}

namespace {

// Formats `from` accepts that `to` does not ("any" is an empty list).
std::vector<Format> formats_lost(const std::vector<Format>& from, const std::vector<Format>& to) {
  if (to.empty()) return {};
  if (from.empty()) return {Format::undefined};  // `from` takes any format, `to` does not
  std::vector<Format> lost;
  for (Format f : from)
    if (std::find(to.begin(), to.end(), f) == to.end()) lost.push_back(f);
  return lost;
}

void compare_slots(const char* what, const std::vector<SlotSchema>& from, const std::vector<SlotSchema>& to,
                   std::vector<std::string>& problems) {
  for (const auto& s : from) {
    if (s.scratch) continue;  // each type's own working space
    auto t = std::find_if(to.begin(), to.end(), [&](const SlotSchema& x) { return x.name == s.name; });
    if (t == to.end()) {
      problems.push_back(std::string("no ") + what + " slot '" + s.name + "'");
      continue;
    }
    if (t->kind != s.kind) problems.push_back(std::string(what) + " '" + s.name + "' is of another kind");
    if (t->expects_prev != s.expects_prev)
      problems.push_back(std::string(what) + " '" + s.name + "' " +
                         (s.expects_prev ? "does not take last frame's value" : "takes last frame's value"));
    const auto lost = formats_lost(s.formats, t->formats);
    if (!lost.empty()) {
      std::string list;
      for (Format f : lost)
        list += (list.empty() ? "" : ", ") + std::string(f == Format::undefined ? "any" : to_string(f));
      problems.push_back(std::string(what) + " '" + s.name + "' does not accept " + list);
    }
    if (!t->optional && s.optional) problems.push_back(std::string(what) + " '" + s.name + "' is required");
  }
  for (const auto& t : to) {
    const bool known = std::any_of(from.begin(), from.end(), [&](const SlotSchema& x) { return x.name == t.name; });
    if (!known && !t.optional && !t.scratch) problems.push_back(std::string("requires ") + what + " slot '" + t.name + "'");
  }
}

}  // namespace

std::vector<std::string> replacement_problems(const PassType& from, const PassType& to) {
  std::vector<std::string> problems;
  compare_slots("input", from.inputs, to.inputs, problems);
  compare_slots("output", from.outputs, to.outputs, problems);
  return problems;
}

bool swap_pass_type(GraphDesc& g, std::string_view pass, const Registry& reg, const std::string& to,
                    Diagnostics& diags) {
  const auto it = std::find_if(g.passes.begin(), g.passes.end(), [&](const PassDesc& p) { return p.name == pass; });
  if (it == g.passes.end()) {
    std::vector<std::string> names;
    for (const auto& p : g.passes) names.emplace_back(p.name.view());
    diags.error({g.source, 0, 0}, "the graph has no pass " + quote(pass) + " to make a " + quote(to),
                suggest(std::string(pass), names, "pass"));
    return false;
  }
  const PassType* type = reg.find(to);
  if (!type) {
    diags.error(it->loc, "pass " + quote(pass) + " cannot become unknown type " + quote(to),
                suggest(to, reg.names(), "type"));
    return false;
  }
  const PassType* from = reg.find(it->type);
  auto declares = [](const std::vector<SlotSchema>& slots, const Symbol& slot) {
    return std::any_of(slots.begin(), slots.end(), [&](const SlotSchema& s) { return slot == s.name; });
  };
  std::erase_if(it->reads, [&](const PassAccess& a) { return !declares(type->inputs, a.slot); });
  std::erase_if(it->writes, [&](const PassAccess& a) { return !declares(type->outputs, a.slot); });
  auto kept = [&](const std::pair<const std::string, ParamValue>& p) {
    if (!type->param(p.first)) return false;
    const ParamSchema* old = from ? from->param(p.first) : nullptr;
    return !old || old->default_value.value != p.second.value;
  };
  for (auto p = it->params.begin(); p != it->params.end();) p = kept(*p) ? std::next(p) : it->params.erase(p);
  it->type = type->name;
  return true;
}

std::vector<std::string> replacements(const Registry& reg, const PassType& type) {
  std::vector<std::string> out;
  for (const auto& t : reg.types())
    if (t.name != type.name && replacement_problems(type, t).empty()) out.push_back(t.name);
  return out;
}

}  // namespace fg
