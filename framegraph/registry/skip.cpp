#include "framegraph/registry/skip.hpp"

#include <map>
#include <set>

#include "framegraph/registry/params.hpp"

namespace fg {

namespace {

bool same_extent(const ExtentDesc& a, const ExtentDesc& b) {
  return a.relative == b.relative && a.absolute == b.absolute && a.scale_x == b.scale_x && a.scale_y == b.scale_y &&
         a.relative_to == b.relative_to;
}

// Whether readers of `a` may read `b` instead without noticing.
bool interchangeable(const ResourceDesc& a, const ResourceDesc& b) {
  return a.kind == b.kind && a.format == b.format && same_extent(a.extent, b.extent) && a.mips == b.mips &&
         a.layers == b.layers && a.cube == b.cube;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

SkipResult skip_unneeded_passes(const GraphDesc& g, const Registry& reg, const SceneFacts& facts) {
  SkipResult out{g, {}};
  GraphDesc& w = out.graph;
  const std::size_t n = w.passes.size();
  std::vector<std::string> reason(n);
  std::vector<bool> skipped(n, false), bypass(n, false), settled(n, false);

  // What the types say.
  for (std::size_t i = 0; i < n; ++i) {
    const PassType* type = w.passes[i].type.empty() ? nullptr : reg.find(w.passes[i].type);
    if (!type || !type->needed) continue;
    Diagnostics ignored;  // the graph's own problems are reported when it is compiled
    const Params params(*type, w.passes[i].name, bind_params(*type, w.passes[i].name, w.passes[i].params, {}, ignored));
    if (auto why = type->needed(params, facts)) {
      skipped[i] = true;
      reason[i] = *why;
    }
  }

  auto writers = [&](const std::string& r) {
    int count = 0;
    for (const auto& p : w.passes)
      for (const auto& a : p.writes) count += a.resource == r;
    return count;
  };
  std::map<std::string, std::string> forward;  // resource -> what its readers read instead
  std::map<std::string, std::string> gone;     // resource -> the skipped pass that no longer writes it
  std::set<std::pair<std::size_t, std::size_t>> dropped;  // (pass, read index) of optional slots that lost their input
  for (bool changed = true; changed;) {
    changed = false;
    // Each newly skipped pass: forward or drop its outputs, or, if it cannot, run it as a bypass.
    for (std::size_t i = 0; i < n; ++i) {
      if (!skipped[i] || settled[i]) continue;
      settled[i] = true;
      const auto& p = w.passes[i];
      std::map<std::string, std::string> fwd;
      std::vector<std::string> drop;
      std::string why_not;
      for (const auto& a : p.writes) {
        const ResourceDesc* r = w.find_resource(a.resource);
        if (!r) continue;
        bool prev_read = false;
        for (std::size_t j = 0; j < n; ++j)
          if (!skipped[j])
            for (const auto& x : w.passes[j].reads) prev_read = prev_read || (x.prev && x.resource == a.resource);
        if (contains(w.outputs, a.resource) || r->imported || r->exported || writers(a.resource) > 1 || prev_read) {
          why_not = "it writes '" + a.resource + "', which must still be written";
          break;
        }
        const PassAccess* same = nullptr;
        for (const auto& x : p.reads)
          if (x.slot == a.slot && !x.prev && !a.slot.empty()) same = &x;
        if (!same) {
          drop.push_back(a.resource);
          continue;
        }
        const ResourceDesc* in = w.find_resource(same->resource);
        if (!in || !interchangeable(*r, *in)) {
          why_not = "its input '" + same->resource + "' differs from its output '" + a.resource + "'";
          break;
        }
        fwd[a.resource] = same->resource;
      }
      if (!why_not.empty()) {
        bypass[i] = true;
        skipped[i] = false;
        reason[i] += "; " + why_not + ", so it runs as a bypass";
        continue;
      }
      for (const auto& [from, to] : fwd) forward[from] = to;
      for (const auto& r : drop) gone[r] = p.name;
    }
    // Passes that read what is gone: skipped when the slot is required, else the access goes.
    for (std::size_t j = 0; j < n; ++j) {
      if (skipped[j]) continue;
      const PassType* type = w.passes[j].type.empty() ? nullptr : reg.find(w.passes[j].type);
      for (std::size_t k = 0; k < w.passes[j].reads.size(); ++k) {
        const auto& a = w.passes[j].reads[k];
        const auto it = gone.find(a.resource);
        if (it == gone.end() || dropped.count({j, k})) continue;
        const SlotSchema* s = type ? type->input(a.slot) : nullptr;
        if (s && s->optional) {
          dropped.insert({j, k});
          continue;
        }
        skipped[j] = true;
        bypass[j] = false;
        reason[j] = "its input '" + (a.slot.empty() ? a.resource.str() : a.slot.str()) + "' comes from skipped pass '" +
                    it->second + "'";
        changed = true;
        break;
      }
    }
  }

  // The graph that is left.
  std::set<std::string> used_before;
  for (const auto& p : g.passes)
    for (const auto* list : {&p.reads, &p.writes})
      for (const auto& a : *list) used_before.insert(a.resource);
  std::vector<PassDesc> kept;
  for (std::size_t i = 0; i < n; ++i) {
    PassDesc p = w.passes[i];
    if (skipped[i]) {
      out.skipped.push_back({p.name, reason[i]});
      continue;
    }
    if (bypass[i]) {
      p.bypass = true;
      out.skipped.push_back({p.name, reason[i]});
    }
    AccessList reads;
    for (std::size_t k = 0; k < p.reads.size(); ++k) {
      if (dropped.count({i, k})) continue;
      PassAccess a = p.reads[k];
      for (int hops = 0; !a.prev && forward.count(a.resource) && hops < 64; ++hops) a.resource = forward[a.resource];
      reads.push_back(a);
    }
    p.reads = std::move(reads);
    kept.push_back(std::move(p));
  }
  w.passes = std::move(kept);
  std::set<std::string> used_after(w.outputs.begin(), w.outputs.end());
  for (const auto& p : w.passes)
    for (const auto* list : {&p.reads, &p.writes})
      for (const auto& a : *list) used_after.insert(a.resource);
  std::vector<ResourceDesc> resources;
  for (const auto& r : w.resources)
    if (used_after.count(r.name) || !used_before.count(r.name)) resources.push_back(r);
  w.resources = std::move(resources);
  return out;
}

}  // namespace fg
