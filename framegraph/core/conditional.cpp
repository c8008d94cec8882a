// Phase 3b: which passes run only when a cached resource is stale. The writers of a cached
// resource, and the passes only they (and other conditional passes) build on, in reverse
// schedule order so that every pass's consumers are decided before it.
#include <algorithm>
#include <string>

#include "framegraph/core/compile.hpp"

namespace fg {
namespace {

SourceLoc loc_of(const GraphDesc& desc, const SourceLoc& l) {
  SourceLoc out = l;
  if (out.file.empty()) out.file = desc.source;
  return out;
}

// Why a pass must run every frame whatever it feeds, or empty when nothing says so.
std::string must_run(const ValidatedGraph& g, const CullResult& c, const ResolvedPass& rp) {
  if (rp.side_effect) return "it has a side effect (declared, or it writes an imported or exported resource)";
  for (const auto& a : rp.writes) {
    const auto r = static_cast<std::size_t>(a.resource);
    const auto& res = g.resources[r];
    if (res.cached) continue;
    if (res.output) return "it writes the output '" + std::string(res.name) + "'";
    if (c.history_kept[r]) return "it writes '" + std::string(res.name) + "', whose @prev copy next frame reads";
  }
  for (const auto& a : rp.reads) {
    const auto r = static_cast<std::size_t>(a.resource);
    if (!a.prev && c.history_kept[r])
      return "it reads '" + std::string(g.resources[r].name) + "', whose state next frame's @prev read depends on";
    // A copy with an older one is next frame's older copy: its state carries over too.
    if (a.prev && a.prev < c.history_kept[r])
      return "it reads '" + std::string(g.resources[r].name) + history_suffix(a.prev) + "', whose state next frame's " +
             history_suffix(a.prev + 1u) + " read depends on";
  }
  return {};
}

}  // namespace

std::vector<unsigned char> Conditional::skipped(const std::vector<int>& order,
                                                const std::vector<unsigned char>& stale) const {
  std::vector<unsigned char> skip;
  if (!any()) return skip;
  skip.assign(order.size(), 0);
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    const auto p = static_cast<std::size_t>(order[pos]);
    if (p >= on.size() || on[p].empty()) continue;
    const bool runs = std::any_of(on[p].begin(), on[p].end(), [&](int k) {
      return static_cast<std::size_t>(k) < stale.size() && stale[static_cast<std::size_t>(k)] != 0;
    });
    skip[pos] = runs ? 0 : 1;
  }
  return skip;
}

std::vector<unsigned char> Conditional::positions(const std::vector<int>& order) const {
  std::vector<unsigned char> out;
  if (!any()) return out;
  out.assign(order.size(), 0);
  for (std::size_t pos = 0; pos < order.size(); ++pos) out[pos] = conditional(order[pos]) ? 1 : 0;
  return out;
}

Conditional find_conditional(const GraphDesc& desc, const ValidatedGraph& g, const CullResult& c,
                             const std::vector<int>& order, Diagnostics& diags) {
  Conditional cond;
  const std::size_t nr = g.resources.size();
  std::vector<int> cached_index(nr, -1);
  for (std::size_t r = 0; r < nr; ++r)
    if (g.resources[r].cached && c.resource_alive[r]) {
      cached_index[r] = static_cast<int>(cond.cached.size());
      cond.cached.push_back(static_cast<int>(r));
    }
  if (!cond.any()) return cond;
  const std::size_t n = g.passes.size();
  cond.on.assign(n, {});
  // Consumers through resources other than cached ones: the readers of each version a pass
  // writes, and the pass that writes the next version on top of it. A cached resource's readers
  // are served by the copy kept from an earlier frame, so they do not make its writers run.
  std::vector<std::vector<int>> consumers(n);
  for (int q : order) {
    const auto& rq = g.passes[static_cast<std::size_t>(q)];
    for (const auto& a : rq.reads) {
      if (a.prev || a.version < 0 || cached_index[static_cast<std::size_t>(a.resource)] >= 0) continue;
      consumers[static_cast<std::size_t>(g.writers[static_cast<std::size_t>(a.resource)][a.version])].push_back(q);
    }
    for (const auto& a : rq.writes) {
      if (a.version < 1 || cached_index[static_cast<std::size_t>(a.resource)] >= 0) continue;
      consumers[static_cast<std::size_t>(g.writers[static_cast<std::size_t>(a.resource)][a.version - 1])].push_back(q);
    }
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const auto p = static_cast<std::size_t>(*it);
    const auto& rp = g.passes[p];
    std::vector<int> on;
    for (const auto& a : rp.writes)
      if (const int k = cached_index[static_cast<std::size_t>(a.resource)]; k >= 0) on.push_back(k);
    const bool writes_cached = !on.empty();
    std::string why = must_run(g, c, rp);
    for (int q : consumers[p]) {
      const auto& qs = cond.on[static_cast<std::size_t>(q)];
      if (qs.empty()) {
        if (why.empty())
          why = "'" + std::string(g.passes[static_cast<std::size_t>(q)].name) +
                "', which runs every frame, reads what it writes";
        break;
      }
      on.insert(on.end(), qs.begin(), qs.end());
    }
    if (!writes_cached && consumers[p].empty()) why = "nothing conditional needs it";
    if (!why.empty()) {
      if (writes_cached) {
        const int k = cond.cached[static_cast<std::size_t>(on.front())];
        diags.error(loc_of(desc, desc.passes[p].loc),
                    "pass '" + std::string(rp.name) + "' writes the cached resource '" +
                        std::string(g.resources[static_cast<std::size_t>(k)].name) +
                        "' but must run every frame: " + why,
                    "write what must be fresh every frame in another pass, or make the resource not cached");
      }
      continue;
    }
    std::sort(on.begin(), on.end());
    on.erase(std::unique(on.begin(), on.end()), on.end());
    cond.on[p] = std::move(on);
  }
  // A pass that runs every frame sees the cached copy, which is its writers' final version: one
  // reading a version between two writers would see the wrong contents on frames they skip.
  for (int q : order) {
    if (cond.conditional(q)) continue;
    const auto& rq = g.passes[static_cast<std::size_t>(q)];
    for (const auto& a : rq.reads) {
      const auto r = static_cast<std::size_t>(a.resource);
      if (cached_index[r] < 0 || a.prev) continue;
      const auto& ws = g.writers[r];
      if (a.version == static_cast<int>(ws.size()) - 1) continue;
      diags.error(
          loc_of(desc, desc.passes[static_cast<std::size_t>(q)].loc),
          "pass '" + std::string(rq.name) + "' runs every frame but reads the cached resource '" +
              std::string(g.resources[r].name) + "' between its writers '" +
              std::string(g.passes[static_cast<std::size_t>(ws[static_cast<std::size_t>(a.version)])].name) +
              "' and '" +
              std::string(g.passes[static_cast<std::size_t>(ws[static_cast<std::size_t>(a.version) + 1])].name) +
              "': on frames they skip it would see the last writer's contents",
          "declare it after the last writer, or read a separate resource");
    }
  }
  return cond;
}

}  // namespace fg
