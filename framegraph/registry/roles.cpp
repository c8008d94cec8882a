#include "framegraph/registry/roles.hpp"

#include <algorithm>

#include "framegraph/registry/params.hpp"

namespace fg {

const PassAccess* read_slot(const PassDesc& p, const std::string& slot) {
  for (const auto& a : p.reads)
    if (a.slot == slot) return &a;
  return nullptr;
}

const PassAccess* write_slot(const PassDesc& p, const std::string& slot) {
  for (const auto& a : p.writes)
    if (a.slot == slot) return &a;
  return nullptr;
}

GraphRoles graph_roles(const GraphDesc& g, const Registry& reg) {
  GraphRoles out;
  auto take = [](std::string& into, const PassAccess* a) {
    if (into.empty() && a) into = a->resource;
  };
  for (const auto& p : g.passes) {
    const PassType* t = reg.find(p.type);
    if (!t) continue;
    const PassRoles& r = t->roles;
    if (!r.scene_color.empty()) take(out.scene_color, write_slot(p, r.scene_color));
    if (!r.scene_depth.empty()) take(out.scene_depth, write_slot(p, r.scene_depth));
    if (!r.scene_normal.empty()) take(out.scene_normal, write_slot(p, r.scene_normal));
    if (!r.display.empty())  // the last: what a viewer sees comes at the end of the chain
      if (const PassAccess* a = write_slot(p, r.display)) out.display = a->resource;
    if (r.lens && !out.lens_pass) out.lens_pass = &p, out.lens_type = t;
    out.temporal = out.temporal || r.temporal;
    if (!r.reflection.empty() && !out.reflection_pass) {
      out.reflection_pass = &p;
      if (!r.reflection_out.empty()) take(out.reflection, write_slot(p, r.reflection_out));
      take(out.reflection, read_slot(p, r.reflection));
      if (!r.reflection_normal.empty()) take(out.reflection_normal, read_slot(p, r.reflection_normal));
      if (const auto it = p.params.find(r.reflection_fade); it != p.params.end())
        if (const auto* v = std::get_if<ParamValue::Vec>(&it->second.value); v && v->size() == 2)
          out.fade_end = (*v)[1];
    }
  }
  return out;
}

std::optional<scene::ThinLens> graph_lens(const GraphRoles& roles, Diagnostics& diags) {
  if (!roles.lens_pass || !roles.lens_type) return std::nullopt;
  const PassDesc& p = *roles.lens_pass;
  Diagnostics bind;
  auto values = bind_params(*roles.lens_type, p.name, p.params, p.loc, bind);
  if (bind.has_errors()) {
    diags.error(p.loc, "the lens of pass '" + p.name + "' cannot be read: its params do not bind", bind.format());
    return std::nullopt;
  }
  try {
    return roles.lens_type->roles.lens(Params(*roles.lens_type, p.name, std::move(values)));
  } catch (const SchemaError& e) {
    diags.error(p.loc, std::string("the lens of pass '") + p.name + "': " + e.what(), "");
    return std::nullopt;
  }
}

bool take_out_estimators(GraphDesc& g, const Registry& reg, std::string& output, Diagnostics& diags) {
  for (auto it = g.passes.begin(); it != g.passes.end();) {
    const PassType* t = reg.find(it->type);
    if (!t || t->roles.estimate_from.empty()) {
      ++it;
      continue;
    }
    const PassAccess* in = read_slot(*it, t->roles.estimate_from);
    const PassAccess* out = write_slot(*it, t->roles.estimate_to);
    if (!in || !out || in->prev) {
      diags.error(it->loc,
                  "the reference cannot take pass '" + std::string(it->name) + "' out: it has no input '" +
                      t->roles.estimate_from + "' of this frame to forward to its output '" + t->roles.estimate_to +
                      "'",
                  "score a resource before it with --output");
      return false;
    }
    const std::string from = out->resource, to = in->resource;
    it = g.passes.erase(it);
    for (auto& p : g.passes)
      for (auto& a : p.reads)
        if (a.resource == from) a.resource = to, a.prev = false;
    for (auto& o : g.outputs)
      if (o == from) o = to;
    if (output == from) output = to;
    if (auto* r = g.find_resource(from)) r->history = false;
  }
  // A reference is of the display: with the upscaler gone, what rendered at the render size
  // renders at the display size (graphs without two sizes are left as they are).
  for (auto& r : g.resources) r.extent.render = false;
  g.render_scale = 1.0f;
  g.max_render_scale = 0.0f;
  return true;
}

}  // namespace fg
