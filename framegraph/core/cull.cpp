// Phase 2 (cull) and phase 3 (schedule).
#include <algorithm>
#include <queue>
#include <utility>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/detail/recycle.hpp"

namespace fg {

CullResult cull(const ValidatedGraph& g, CullResult storage) {
  const std::size_t n = g.passes.size();
  CullResult c;
  detail::reuse(c.pass_alive, std::move(storage.pass_alive));
  detail::reuse(c.resource_alive, std::move(storage.resource_alive));
  detail::reuse(c.history_kept, std::move(storage.history_kept));
  c.pass_alive.assign(n, 0);
  c.resource_alive.assign(g.resources.size(), 0);
  c.history_kept.assign(g.resources.size(), 0);

  std::vector<int> work;
  work.reserve(n);  // a pass goes in once, when it is kept: one allocation, not one per doubling
  auto keep = [&](int p) {
    if (p >= 0 && !c.pass_alive[static_cast<std::size_t>(p)]) {
      c.pass_alive[static_cast<std::size_t>(p)] = 1;
      work.push_back(p);
    }
  };
  // Liveness follows data: a pass is needed when something needed reads what it wrote or writes
  // on top of it. The writer of an output's final version is a root (it keeps the earlier
  // writers); write-after-read edges only order passes, so a reader of an old version whose own
  // output nobody needs is culled.
  auto keep_final = [&](int r) {
    const auto& ws = g.writers[static_cast<std::size_t>(r)];
    if (!ws.empty()) keep(ws.back());
  };
  for (int r : g.outputs) keep_final(r);
  for (std::size_t i = 0; i < n; ++i)
    if (g.passes[i].side_effect) keep(static_cast<int>(i));

  while (!work.empty()) {
    const int p = work.back();
    work.pop_back();
    const auto& rp = g.passes[static_cast<std::size_t>(p)];
    for (int d : rp.producers) keep(d);
    // Reading x@prev needs this frame's final x, which is next frame's previous one; x@prevK, the
    // copies of the K frames before.
    for (const auto& a : rp.reads) {
      if (!a.prev) continue;
      auto& depth = c.history_kept[static_cast<std::size_t>(a.resource)];
      depth = std::max(depth, a.prev);
      keep_final(a.resource);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!c.pass_alive[i]) continue;
    for (const auto& a : g.passes[i].reads) c.resource_alive[static_cast<std::size_t>(a.resource)] = 1;
    for (const auto& a : g.passes[i].writes) c.resource_alive[static_cast<std::size_t>(a.resource)] = 1;
  }
  for (int r : g.outputs) c.resource_alive[static_cast<std::size_t>(r)] = 1;
  return c;
}

std::vector<int> schedule(const ValidatedGraph& g, const CullResult& c, std::vector<int> storage) {
  const std::size_t n = g.passes.size();
  std::vector<int> order;
  detail::reuse(order, std::move(storage));
  // When every live pass depends only on passes declared before it (the usual graph), the order
  // below is the declaration order of the live passes: each is ready once those before it ran,
  // and it is the lowest ready one. Taken directly, without the queue.
  bool backwards = true;
  std::size_t live = 0;
  for (std::size_t i = 0; i < n && backwards; ++i) {
    if (!c.pass_alive[i]) continue;
    ++live;
    for (int d : g.passes[i].deps)
      if (static_cast<std::size_t>(d) >= i && c.pass_alive[static_cast<std::size_t>(d)]) {
        backwards = false;
        break;
      }
  }
  if (backwards) {
    order.reserve(live);
    for (std::size_t i = 0; i < n; ++i)
      if (c.pass_alive[i]) order.push_back(static_cast<int>(i));
    return order;
  }
  std::vector<int> indegree(n, 0);
  // The live consumers of pass d, flattened: consumers[first[d] .. first[d + 1]), in increasing order.
  std::vector<std::size_t> first(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!c.pass_alive[i]) continue;
    for (int d : g.passes[i].deps) {
      if (!c.pass_alive[static_cast<std::size_t>(d)]) continue;
      ++indegree[i];
      ++first[static_cast<std::size_t>(d) + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<int> consumers(first[n]);
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (!c.pass_alive[i]) continue;
      for (int d : g.passes[i].deps)
        if (c.pass_alive[static_cast<std::size_t>(d)]) consumers[fill[static_cast<std::size_t>(d)]++] = static_cast<int>(i);
    }
  }
  // Kahn's algorithm with the lowest declaration index first: deterministic, and the declared
  // order whenever it is already valid.
  std::vector<int> heap;
  heap.reserve(n);
  std::priority_queue<int, std::vector<int>, std::greater<>> ready(std::greater<>{}, std::move(heap));
  for (std::size_t i = 0; i < n; ++i)
    if (c.pass_alive[i] && indegree[i] == 0) ready.push(static_cast<int>(i));
  order.reserve(n);
  while (!ready.empty()) {
    const int p = ready.top();
    ready.pop();
    order.push_back(p);
    const auto u = static_cast<std::size_t>(p);
    for (std::size_t k = first[u]; k < first[u + 1]; ++k)
      if (--indegree[static_cast<std::size_t>(consumers[k])] == 0) ready.push(consumers[k]);
  }
  return order;  // shorter than the live set only when validation already reported a cycle
}

namespace {

// The copies 1 .. depth frames old of history resource r, after its current copy. Each is alive
// from frame start; all but the oldest to frame end too, as next frame's copy one frame older.
void add_older_copies(Lifetimes& life, const ResolvedResource& res, int r, int depth, int last) {
  for (int age = 1; age <= depth; ++age) {
    PhysicalResource& q = life.phys.emplace_back();
    q.name = Name::joined(res.name, history_suffix(static_cast<std::uint32_t>(age)));
    q.logical = r;
    q.role = Role::history_prev;
    q.age = static_cast<std::uint8_t>(age);
    q.first_use = 0;
    if (age < depth) q.last_use = std::max(last, 0);
  }
}

}  // namespace

Lifetimes compute_lifetimes(const ValidatedGraph& g, const CullResult& c, const std::vector<int>& order,
                            Lifetimes storage) {
  Lifetimes life;
  detail::reuse(life.phys, std::move(storage.phys));
  detail::reuse(life.current_of, std::move(storage.current_of));
  detail::reuse(life.prev_of, std::move(storage.prev_of));
  const std::size_t nr = g.resources.size();
  life.current_of.assign(nr, -1);
  life.prev_of.assign(nr, -1);
  const int last = static_cast<int>(order.size()) - 1;
  std::size_t count = 0;
  for (std::size_t r = 0; r < nr; ++r) count += c.resource_alive[r] ? 1u + c.history_kept[r] : 0;
  life.phys.reserve(count);
  for (std::size_t r = 0; r < nr; ++r) {
    if (!c.resource_alive[r]) continue;
    const auto& res = g.resources[r];
    life.current_of[r] = static_cast<int>(life.phys.size());
    PhysicalResource& p = life.phys.emplace_back();  // made in place: no temporary to move and destroy
    p.name = res.name;
    p.logical = static_cast<int>(r);
    p.role = res.imported ? Role::imported
             : res.cached ? Role::cached
                          : (c.history_kept[r] ? Role::history_current : Role::transient);
    if (c.history_kept[r]) life.prev_of[r] = static_cast<int>(life.phys.size());
    add_older_copies(life, res, static_cast<int>(r), c.history_kept[r], last);
  }
  auto touch = [&](int phys, int pos) {
    if (phys < 0) return;
    auto& p = life.phys[static_cast<std::size_t>(phys)];
    if (p.first_use < 0 || pos < p.first_use) p.first_use = pos;
    if (pos > p.last_use) p.last_use = pos;
  };
  for (int pos = 0; pos <= last; ++pos) {
    const auto& rp = g.passes[static_cast<std::size_t>(order[static_cast<std::size_t>(pos)])];
    for (const auto& a : rp.reads) touch(life.physical_of(a), pos);
    for (const auto& a : rp.writes) touch(life.physical_of(a), pos);
  }
  for (auto& p : life.phys) {
    const auto& res = g.resources[static_cast<std::size_t>(p.logical)];
    // What must survive the frame stays alive to its end: the current copy of a kept history
    // resource (next frame's @prev), outputs, exported and imported resources.
    if (p.role == Role::history_current || p.role == Role::cached || res.output || res.exported || res.imported)
      p.last_use = last;
    if (p.role == Role::cached) p.first_use = 0;  // kept from earlier frames: alive from frame start
    if (p.role == Role::imported && p.first_use < 0) p.first_use = 0;
    if (p.first_use < 0) {  // an output nothing writes or reads (reported by validation)
      p.first_use = 0;
      p.last_use = std::max(last, 0);
    }
  }
  return life;
}

}  // namespace fg
