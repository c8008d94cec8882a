// Phase 5: the memory plan. Greedy placement by decreasing size: each resource goes to the lowest
// offset, in the first heap, where it overlaps in memory no placed resource whose lifetime overlaps
// its own. History copies sit alone at the start of two slot heaps whose physical memory swaps at
// each frame boundary; transients fill the slots' dead windows (after the last @prev read, before
// the first write of the new copy).
#include <algorithm>
#include <cstdint>

#include "framegraph/core/compile.hpp"

namespace fg {
namespace {

std::uint64_t align_up(std::uint64_t x, std::uint64_t a) { return a <= 1 ? x : (x + a - 1) / a * a; }

std::uint64_t add_saturating(std::uint64_t a, std::uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

// Lowest offset >= 0, aligned, where [offset, offset + size) misses every busy range.
std::uint64_t lowest_fit(std::vector<std::pair<std::uint64_t, std::uint64_t>>& busy, std::uint64_t size,
                         std::uint64_t alignment) {
  std::sort(busy.begin(), busy.end());
  std::uint64_t offset = 0;
  for (const auto& [begin, end] : busy) {
    if (offset + size <= begin) break;
    offset = std::max(offset, align_up(end, alignment));
  }
  return offset;
}

}  // namespace

MemoryRequirements texel_size_model(const ResolvedResource& r, std::uint64_t alignment) {
  std::uint64_t bytes = 0;
  if (r.kind == ResourceKind::buffer) {
    bytes = r.buffer_bytes;
  } else {
    for (std::uint32_t m = 0; m < std::max(r.mips, 1u); ++m) {
      const std::uint64_t w = std::max<std::uint64_t>(1, r.extent.width >> m);
      const std::uint64_t h = std::max<std::uint64_t>(1, r.extent.height >> m);
      bytes += w * h * texel_bytes(r.format);
    }
    bytes *= std::max(r.layers, 1u);
  }
  return {align_up(bytes, alignment), alignment};
}

namespace {

// Placement state shared by the two strategies.
struct Placer {
  const std::vector<PhysicalResource>& phys;
  const Lifetimes& life;
  const CompileOptions& opts;
  MemoryPlan plan;
  std::vector<std::uint64_t> capacity;  // slot heaps: their fixed size; general heaps are not listed

  int new_heap(HeapRole role, int history) {
    Heap h;
    h.index = static_cast<int>(plan.heaps.size());
    h.role = role;
    h.history_resource = history;
    plan.heaps.push_back(h);
    return h.index;
  }
  void place(int i, int heap, std::uint64_t offset) {
    auto& pl = plan.placements[static_cast<std::size_t>(i)];
    pl.heap = heap;
    pl.offset = offset;
    auto& h = plan.heaps[static_cast<std::size_t>(heap)];
    h.bytes = std::max(h.bytes, offset + pl.size);
  }
  // Each history pair sits alone at the start of two slot heaps, whatever the strategy: the
  // backend swaps their memory at the frame boundary.
  void place_history(const std::vector<int>& placeable) {
    for (int i : placeable) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      if (p.role != Role::history_prev) continue;
      const int cur = life.current_of[static_cast<std::size_t>(p.logical)];
      const int hp = new_heap(HeapRole::history_prev_slot, p.logical);
      const int hc = new_heap(HeapRole::history_current_slot, p.logical);
      plan.heaps[static_cast<std::size_t>(hp)].partner = hc;
      plan.heaps[static_cast<std::size_t>(hc)].partner = hp;
      place(i, hp, 0);
      place(cur, hc, 0);
      capacity.push_back(plan.placements[static_cast<std::size_t>(i)].size);
      capacity.push_back(plan.placements[static_cast<std::size_t>(cur)].size);
    }
  }
  bool placed(int i) const { return plan.placements[static_cast<std::size_t>(i)].heap >= 0; }

  // Every resource in its own range, packed into general heaps no larger than the limit; the
  // most aligned first, so padding is rare.
  void unaliased(const std::vector<int>& placeable) {
    place_history(placeable);
    std::vector<int> order = placeable;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return plan.placements[static_cast<std::size_t>(a)].alignment >
             plan.placements[static_cast<std::size_t>(b)].alignment;
    });
    int heap = -1;
    std::uint64_t cursor = 0;
    for (int i : order) {
      if (placed(i)) continue;
      const auto& pl = plan.placements[static_cast<std::size_t>(i)];
      std::uint64_t offset = align_up(cursor, pl.alignment);
      if (heap < 0 || (offset > 0 && offset + pl.size > opts.max_heap_bytes)) {
        heap = new_heap(HeapRole::general, -1);
        offset = 0;
      }
      place(i, heap, offset);
      cursor = offset + pl.size;
    }
  }

  // Greedy by decreasing size: the lowest offset, in the first heap (slots first), that misses
  // every placed resource alive at the same time.
  void aliased(const std::vector<int>& placeable, int last_pos) {
    place_history(placeable);
    // Placed resources by schedule position, so overlap queries touch only what is alive then.
    std::vector<std::vector<int>> alive_at(static_cast<std::size_t>(last_pos) + 1);
    auto record = [&](int i) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      for (int t = p.first_use; t <= p.last_use; ++t) alive_at[static_cast<std::size_t>(t)].push_back(i);
    };
    std::vector<int> order;
    for (int i : placeable) {
      if (placed(i))
        record(i);
      else
        order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const auto sa = plan.placements[static_cast<std::size_t>(a)].size;
      const auto sb = plan.placements[static_cast<std::size_t>(b)].size;
      if (sa != sb) return sa > sb;
      return phys[static_cast<std::size_t>(a)].first_use < phys[static_cast<std::size_t>(b)].first_use;
    });
    std::vector<int> stamp(phys.size(), -1);
    std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> busy;
    for (int i : order) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      const auto& pl = plan.placements[static_cast<std::size_t>(i)];
      busy.assign(plan.heaps.size(), {});
      for (int t = p.first_use; t <= p.last_use; ++t) {
        for (int j : alive_at[static_cast<std::size_t>(t)]) {
          if (stamp[static_cast<std::size_t>(j)] == i) continue;
          stamp[static_cast<std::size_t>(j)] = i;
          const auto& q = plan.placements[static_cast<std::size_t>(j)];
          busy[static_cast<std::size_t>(q.heap)].emplace_back(q.offset, q.offset + q.size);
        }
      }
      int chosen = -1;
      std::uint64_t offset = 0;
      for (std::size_t h = 0; h < plan.heaps.size() && chosen < 0; ++h) {
        // A general heap holds up to the limit, or what its largest member needs when that is
        // more: resources larger than the limit then alias among themselves like any other.
        const std::uint64_t cap =
            h < capacity.size() ? capacity[h] : std::max(opts.max_heap_bytes, plan.heaps[h].bytes);
        const std::uint64_t off = lowest_fit(busy[h], pl.size, pl.alignment);
        if (off + pl.size <= cap) {
          chosen = static_cast<int>(h);
          offset = off;
        }
      }
      if (chosen < 0) {  // no room anywhere: a new heap (sized to this resource if beyond the limit)
        chosen = new_heap(HeapRole::general, -1);
        offset = 0;
      }
      place(i, chosen, offset);
      record(i);
    }
  }

  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& h : plan.heaps) t = add_saturating(t, h.bytes);
    return t;
  }
};

}  // namespace

MemoryPlan plan_memory(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts) {
  // Outputs and exported resources are read after the frame, so for placement they occupy their
  // memory for the whole frame: nothing of this frame or the next can overwrite them early.
  std::vector<PhysicalResource> phys = life.phys;
  int last_pos = 0;
  for (const auto& p : phys) last_pos = std::max(last_pos, p.last_use);
  for (auto& p : phys) {
    const auto& res = g.resources[static_cast<std::size_t>(p.logical)];
    if (p.role == Role::transient && (res.output || res.exported)) {
      p.first_use = 0;
      p.last_use = last_pos;
    }
  }
  const std::size_t n = phys.size();
  std::vector<Placement> sized(n);
  std::vector<int> placeable;
  for (std::size_t i = 0; i < n; ++i) {
    if (phys[i].role == Role::imported) continue;
    const auto& res = g.resources[static_cast<std::size_t>(phys[i].logical)];
    MemoryRequirements req = opts.requirements ? opts.requirements(res) : texel_size_model(res);
    req.alignment = std::max<std::uint64_t>(req.alignment, 1);
    sized[i].size = align_up(std::max<std::uint64_t>(req.size, 1), req.alignment);
    sized[i].alignment = req.alignment;
    placeable.push_back(static_cast<int>(i));
  }

  // Without aliasing: the reference the aliased plan is measured against (padding included).
  Placer flat{phys, life, opts, {}, {}};
  flat.plan.placements = sized;
  flat.unaliased(placeable);
  MemoryPlan plan = flat.plan;
  plan.unaliased_bytes = flat.total();
  if (opts.alias) {
    Placer packed{phys, life, opts, {}, {}};
    packed.plan.placements = sized;
    packed.aliased(placeable, last_pos);
    // Aliasing that saves nothing (odd alignments can cost padding) is not worth its barriers.
    if (packed.total() <= plan.unaliased_bytes) {
      plan = packed.plan;
      plan.unaliased_bytes = flat.total();
    }
  }
  for (const auto& h : plan.heaps) plan.aliased_bytes = add_saturating(plan.aliased_bytes, h.bytes);

  // Peak live bytes, the lower bound: a sweep over schedule positions.
  // Unsigned and saturating: validate bounds every resource (kMaxResourceBytes), but a
  // requirements callback may report anything.
  std::vector<std::uint64_t> starts(static_cast<std::size_t>(last_pos) + 1, 0), ends(starts.size(), 0);
  for (int i : placeable) {
    const auto& p = phys[static_cast<std::size_t>(i)];
    const auto size = sized[static_cast<std::size_t>(i)].size;
    starts[static_cast<std::size_t>(p.first_use)] = add_saturating(starts[static_cast<std::size_t>(p.first_use)], size);
    ends[static_cast<std::size_t>(p.last_use)] = add_saturating(ends[static_cast<std::size_t>(p.last_use)], size);
  }
  std::uint64_t live = 0;
  for (std::size_t t = 0; t < starts.size(); ++t) {
    live = add_saturating(live, starts[t]);
    plan.peak_live_bytes = std::max(plan.peak_live_bytes, live);
    live = live >= ends[t] ? live - ends[t] : 0;
  }
  return plan;
}

}  // namespace fg
