// Phase 5: the memory plan. Greedy placement: each resource in turn goes where it overlaps in
// memory no placed resource whose lifetime overlaps its own, in one of a few orders (largest,
// longest or largest-area first) with first or best fit, then a bounded improving search that
// places first the resources that set a heap's top; the smallest layout is kept, and the search
// stops at the peak-live lower bound. A small graph still short of it gets a bounded exact search
// (detail/pack_search.hpp) over the layout the greedy left. History copies sit alone at the start
// of slot heaps (one per copy) whose physical memory rotates at each frame boundary; transients
// fill the slots' dead windows (after the last read of the oldest copy, before the first write of
// the new copy), and best fit may grow a resource's slots together past the copy where that costs
// less.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <iterator>
#include <utility>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/detail/pack_search.hpp"
#include "framegraph/core/detail/recycle.hpp"
#include "framegraph/core/detail/small_sort.hpp"

namespace fg {
namespace {

std::uint64_t align_up(std::uint64_t x, std::uint64_t a) {
  if (a <= 1) return x;
  if ((a & (a - 1)) == 0) return (x + a - 1) & ~(a - 1);  // the usual power of two: no division
  return (x + a - 1) / a * a;
}

std::uint64_t add_saturating(std::uint64_t a, std::uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

// The free gaps of one heap for one resource, walked in offset order: the aligned start of each
// gap between the busy ranges walked so far, and the first gap that fits (first fit) or the
// smallest one (best fit). `off` ends as the aligned end of every range walked: the start of the
// free space above them.
struct GapSearch {
  std::uint64_t size = 0;
  std::uint64_t alignment = 1;
  bool best = false;
  std::uint64_t off = 0;
  bool found = false;
  std::uint64_t at = 0;   // the chosen gap's aligned start
  std::uint64_t gap = 0;  // and its length from there

  // One busy range, in order of starts; false once the search is over (a gap chosen for good).
  bool range(std::uint64_t begin, std::uint64_t end) {
    if (off + size <= begin) {
      const std::uint64_t g = begin - off;
      if (!found || g < gap) found = true, at = off, gap = g;
      if (!best || g == size) return false;
    }
    off = std::max(off, align_up(end, alignment));
    return true;
  }
};

// Walks the busy ranges through `s` in order of their starts (ranges that start together are
// passed or stopped at together, so only the starts need sorting).
void walk_busy(std::vector<std::pair<std::uint64_t, std::uint64_t>>& busy, GapSearch& s) {
  const auto starts_before = [](const std::pair<std::uint64_t, std::uint64_t>& a,
                                const std::pair<std::uint64_t, std::uint64_t>& b) { return a.first < b.first; };
  if (busy.size() <= 16) {  // the usual few: insertion sort, no std::sort set-up
    detail::insertion_sort(busy.begin(), busy.end(), starts_before);
  } else {
    std::sort(busy.begin(), busy.end(), starts_before);
  }
  for (const auto& [begin, end] : busy)
    if (!s.range(begin, end)) return;
}

}  // namespace

namespace {
// texel_size_model, declared inline so that plan_memory's loop over the resources makes no call.
inline MemoryRequirements texel_size(const ResolvedResource& r, std::uint64_t alignment) {
  std::uint64_t bytes = 0;
  if (r.kind == ResourceKind::buffer) {
    bytes = r.buffer_bytes;
  } else {
    const std::uint64_t texel = texel_bytes(r.format);
    const auto level = [&](std::uint32_t m) {
      const std::uint64_t w = std::max<std::uint64_t>(1, r.extent.width >> m);
      const std::uint64_t h = std::max<std::uint64_t>(1, r.extent.height >> m);
      return w * h * texel;
    };
    if (r.mips <= 1) {
      bytes = level(0);  // the usual single level, without the loop
    } else {
      for (std::uint32_t m = 0; m < r.mips; ++m) bytes += level(m);
    }
    bytes *= std::max(r.layers, 1u);
  }
  return {align_up(bytes, alignment), alignment};
}
}  // namespace

MemoryRequirements texel_size_model(const ResolvedResource& r, std::uint64_t alignment) {
  return texel_size(r, alignment);
}

namespace {

// What placement needs of a physical resource: its role and lifetime, without its name.
struct Span {
  int logical = -1;
  Role role = Role::transient;
  int first_use = -1;
  int last_use = -1;
};

// One entry of a ListPool: a value and the entry after it in its list (-1: none).
struct ListEntry {
  int value;
  int next;
};

// Lists of ints in one pool: prepend, walk. One allocation for many short lists, in arrays
// taken over from the caller and given back (so that the placer's tries share them).
class ListPool {
 public:
  // `entries`: how many pushes the lists will take in all, counted beforehand; a push only
  // stores, with no growth to check for.
  ListPool(std::size_t lists, std::size_t entries, std::vector<int>&& head, std::vector<ListEntry>&& pool)
      : head_(std::move(head)), entries_(std::move(pool)) {
    head_.assign(lists, -1);
    if (entries_.size() < entries) entries_.resize(entries);
  }
  void give_back(std::vector<int>& head, std::vector<ListEntry>& pool) {
    head = std::move(head_);
    pool = std::move(entries_);
  }
  void push(std::size_t list, int value) {
    entries_[used_] = {value, head_[list]};
    head_[list] = static_cast<int>(used_++);
  }
  // One list, walked in place (the walk is inlined where it is written, which a callback is
  // not always): for (int e = first(list); e >= 0; e = next(e)) use(value(e)).
  int first(std::size_t list) const { return head_[list]; }
  int next(int e) const { return entries_[static_cast<std::size_t>(e)].next; }
  int value(int e) const { return entries_[static_cast<std::size_t>(e)].value; }

 private:
  std::vector<int> head_;
  std::vector<ListEntry> entries_;
  std::size_t used_ = 0;
};

// Whether a resource sits in a heap of its own (Placer::place_history puts it there): a previous
// copy, the current copy of a resource that has one, or a cached resource.
bool in_slot(const std::vector<Span>& phys, const Lifetimes& life, int i) {
  const auto& p = phys[static_cast<std::size_t>(i)];
  return p.role == Role::history_prev || p.role == Role::cached ||
         (p.role == Role::history_current && life.prev_of[static_cast<std::size_t>(p.logical)] >= 0);
}

// The general heaps of the unaliased layout: every resource not in a slot in its own range, the
// most aligned first so that padding is rare, packed into heaps no larger than the limit.
// `at(i, heap, offset)` gets each one's place, `heap` counting these heaps from 0.
template <typename At>
void pack_flat(const std::vector<Span>& phys, const Lifetimes& life, const std::vector<Placement>& sized,
               const CompileOptions& opts, const std::vector<int>& placeable, At&& at) {
  const auto more_aligned = [&](int a, int b) {
    return sized[static_cast<std::size_t>(a)].alignment > sized[static_cast<std::size_t>(b)].alignment;
  };
  // Usually one alignment throughout: already in order, and a stable sort would leave it so.
  std::vector<int> sorted;
  if (!std::is_sorted(placeable.begin(), placeable.end(), more_aligned)) {
    sorted = placeable;
    std::stable_sort(sorted.begin(), sorted.end(), more_aligned);
  }
  int heap = -1;
  std::uint64_t cursor = 0;
  for (int i : sorted.empty() ? placeable : sorted) {
    if (in_slot(phys, life, i)) continue;
    const auto& pl = sized[static_cast<std::size_t>(i)];
    std::uint64_t offset = align_up(cursor, pl.alignment);
    if (heap < 0 || (offset > 0 && offset + pl.size > opts.max_heap_bytes)) {
      ++heap;
      offset = 0;
    }
    at(i, heap, offset);
    cursor = offset + pl.size;
  }
}

// What the unaliased layout's heaps add up to, without making it.
std::uint64_t unaliased_total(const std::vector<Span>& phys, const Lifetimes& life, const std::vector<Placement>& sized,
                              const CompileOptions& opts, const std::vector<int>& placeable) {
  std::uint64_t total = 0;
  for (int i : placeable) {
    const auto& p = phys[static_cast<std::size_t>(i)];
    if (p.role == Role::cached) total = add_saturating(total, sized[static_cast<std::size_t>(i)].size);
    if (!in_slot(phys, life, i) || p.role == Role::cached) continue;  // a slot heap each for the copies
    total = add_saturating(total, sized[static_cast<std::size_t>(i)].size);
  }
  int heap = -1;
  std::uint64_t heap_bytes = 0;
  pack_flat(phys, life, sized, opts, placeable, [&](int i, int h, std::uint64_t offset) {
    if (h != heap) total = add_saturating(total, heap_bytes), heap = h, heap_bytes = 0;
    heap_bytes = std::max(heap_bytes, offset + sized[static_cast<std::size_t>(i)].size);
  });
  return add_saturating(total, heap_bytes);
}

// A resource no pass uses has no lifetime: it overlaps nothing.
bool lives(const Span& p) { return p.first_use >= 0 && p.first_use <= p.last_use; }

// The first room of a heap's lists: the usual few residents and overlaps, without doubling up to them.
constexpr std::size_t kFirstRoom = 16;

// One heap of the aliased layout: its residents in (offset, end) order; the union of their ranges
// as disjoint intervals (ranges that touch are one); and the latest first and earliest last
// position of its residents, which say in O(1) when every one of them overlaps a lifetime.
struct HeapResidents {
  std::vector<int> by_offset;  // sorted up to `sorted`; later ones appended as placed
  std::size_t sorted = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> merged;
  // by_offset[unioned ..) are not in `merged` yet: the union is brought up to date only where
  // it is read, so a heap whose residents never all overlap one lifetime (most heaps of
  // most graphs) never makes it.
  std::size_t unioned = 0;
  int max_first = -1, min_last = INT32_MAX;
  bool all_live = true;  // every resident has a lifetime

  // Empty again, keeping the arrays' room (the next try of the placer reuses it).
  void reset() {
    by_offset.clear();
    sorted = 0;
    merged.clear();
    unioned = 0;
    max_first = -1, min_last = INT32_MAX;
    all_live = true;
  }
  void add(int i, const Span& p) {
    if (by_offset.empty()) by_offset.reserve(kFirstRoom);
    by_offset.push_back(i);  // sorted when a walk needs it, in the union when that is read
    all_live = all_live && lives(p);
    max_first = std::max(max_first, p.first_use);
    min_last = std::min(min_last, p.last_use);
  }
  // Whether every resident's lifetime overlaps `p`'s.
  bool all_overlap(const Span& p) const {
    return lives(p) && all_live && max_first <= p.last_use && min_last >= p.first_use;
  }
  // Into the union: each resident not in it yet, merged with every interval it touches.
  void bring_union_up_to_date(const std::vector<Placement>& placements) {
    auto& m = merged;
    for (; unioned < by_offset.size(); ++unioned) {
      const auto& pl = placements[static_cast<std::size_t>(by_offset[unioned])];
      std::uint64_t begin = pl.offset, end = pl.offset + pl.size;
      auto at = std::lower_bound(
          m.begin(), m.end(), begin,
          [](const std::pair<std::uint64_t, std::uint64_t>& x, std::uint64_t b) { return x.second < b; });
      auto last = at;
      while (last != m.end() && last->first <= end) {
        begin = std::min(begin, last->first);
        end = std::max(end, last->second);
        ++last;
      }
      at = m.erase(at, last);
      m.insert(at, {begin, end});
    }
  }
  // The ranges in offset order: the ones placed since the last walk sorted and merged in.
  const std::vector<int>& in_offset_order(const std::vector<Placement>& placements) {
    if (sorted < by_offset.size()) {
      bring_union_up_to_date(placements);  // before the sort moves the residents not in the union yet
      const auto less = [&placements](int a, int b) {
        const auto& x = placements[static_cast<std::size_t>(a)];
        const auto& y = placements[static_cast<std::size_t>(b)];
        return x.offset != y.offset ? x.offset < y.offset : x.size < y.size;
      };
      const auto mid = by_offset.begin() + static_cast<std::ptrdiff_t>(sorted);
      std::sort(mid, by_offset.end(), less);
      std::inplace_merge(by_offset.begin(), mid, by_offset.end(), less);
      sorted = by_offset.size();
    }
    return by_offset;
  }
};

// The placed resources indexed by lifetime (Placer::aliased says how it is searched).
class LifetimeIndex {
 public:
  // The pool at the size it ends at, counted first: add() pushes each placeable resource with a
  // lifetime once, into its start list and its covering nodes.
  // `head` and `pool`: the arrays the lists live in, taken over until give_back.
  LifetimeIndex(const std::vector<Span>& phys, const std::vector<int>& placeable, int last_pos, std::vector<int>& head,
                std::vector<ListEntry>& pool)
      : positions_(static_cast<std::size_t>(last_pos) + 1),
        leaves_(leaves_for(positions_)),
        start_lists_(2 * leaves_),
        lists_(start_lists_ + positions_, entries_for(phys, placeable, leaves_), std::move(head), std::move(pool)) {}
  void give_back(std::vector<int>& head, std::vector<ListEntry>& pool) { lists_.give_back(head, pool); }

  void add(int i, const Span& p) {
    if (!lives(p)) return;
    lists_.push(start_lists_ + static_cast<std::size_t>(p.first_use), i);
    for_cover(leaves_, p, [&](std::size_t node) { lists_.push(node, i); });
  }

  // `busy[h]`: the ranges in heap h of the placed resources whose lifetimes overlap `p`'s, each
  // of them stamped with `i`.
  void find_overlapping(int i, const Span& p, const std::vector<Placement>& placements, std::vector<int>& stamp,
                        std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>>& busy) const {
    // The tree's nodes from the leaf of the first position up to the root, then the starts
    // at each later position of the lifetime. The body is written out in both loops: a
    // lambda called from the two was not inlined, which cost 1.4 % of a 100-pass compile.
    for (std::size_t node = static_cast<std::size_t>(p.first_use) + leaves_; node >= 1; node /= 2) {
      for (int e = lists_.first(node); e >= 0; e = lists_.next(e)) {
        const int j = lists_.value(e);
        stamp[static_cast<std::size_t>(j)] = i;
        const auto& q = placements[static_cast<std::size_t>(j)];
        busy[static_cast<std::size_t>(q.heap)].emplace_back(q.offset, q.offset + q.size);
      }
    }
    for (int t = p.first_use + 1; t <= p.last_use; ++t) {
      for (int e = lists_.first(start_lists_ + static_cast<std::size_t>(t)); e >= 0; e = lists_.next(e)) {
        const int j = lists_.value(e);
        stamp[static_cast<std::size_t>(j)] = i;
        const auto& q = placements[static_cast<std::size_t>(j)];
        busy[static_cast<std::size_t>(q.heap)].emplace_back(q.offset, q.offset + q.size);
      }
    }
  }

 private:
  static std::size_t leaves_for(std::size_t positions) {
    std::size_t leaves = 1;
    while (leaves < positions) leaves *= 2;
    return leaves;
  }
  // The segment tree's nodes that cover a lifetime exactly.
  template <typename Node>
  static void for_cover(std::size_t leaves, const Span& p, Node&& node) {
    for (std::size_t lo = static_cast<std::size_t>(p.first_use) + leaves,
                     hi = static_cast<std::size_t>(p.last_use) + leaves + 1;
         lo < hi; lo /= 2, hi /= 2) {
      if (lo & 1) node(lo++);
      if (hi & 1) node(--hi);
    }
  }
  static std::size_t entries_for(const std::vector<Span>& phys, const std::vector<int>& placeable, std::size_t leaves) {
    std::size_t entries = 0;
    for (int i : placeable) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      if (!lives(p)) continue;
      ++entries;
      for_cover(leaves, p, [&entries](std::size_t) { ++entries; });
    }
    return entries;
  }

  std::size_t positions_;
  std::size_t leaves_;
  // Both indexes in one pool: lists [1, 2 * leaves) are the nodes of a segment tree over
  // positions, each listing the lifetimes it is part of the canonical cover of; list
  // start_lists + t lists the lifetimes that start at position t.
  std::size_t start_lists_;
  ListPool lists_;
};

// How the aliased layout places resources: an order to take them in, and which gap each one
// takes. Greedy placement in one way misses packings another finds (on the default graph largest
// first with first fit leaves 5.5 % above the peak-live bound, longest first reaches it), so the
// placer tries a few ways in turn and keeps the smallest layout, stopping as soon as one reaches
// the bound (nothing can be smaller).
enum class PlaceOrder : std::uint8_t {
  largest_first,  ///< size, then earliest first use: the arena planners' classic order
  longest_first,  ///< lifetime length, then size: long-lived resources settle at the bottom
  area_first,     ///< size times lifetime length: what a resource takes of the time-memory plane
};
enum class Fit : std::uint8_t {
  first,  ///< the lowest gap that fits, in the first heap (slots first) where one does
  best,   ///< the smallest gap that fits in any heap (TensorFlow Lite's arena planner), else the least growth
};
struct Strategy {
  PlaceOrder order;
  Fit fit;
};
/// The ways a graph of up to kSearchedPlaceable placed resources tries, in turn, until one
/// reaches the bound. The first is the one placement of old; the second reaches the bound on the
/// default graph.
constexpr Strategy kSmallStrategies[] = {
    {PlaceOrder::largest_first, Fit::first}, {PlaceOrder::longest_first, Fit::first},
    {PlaceOrder::largest_first, Fit::best},  {PlaceOrder::longest_first, Fit::best},
    {PlaceOrder::area_first, Fit::best},     {PlaceOrder::area_first, Fit::first},
};
constexpr std::size_t kSearchedPlaceable = 64;
/// A larger graph tries these, the second only when the first is more than kLargeSlack above the
/// bound: each try is a whole placement again, and the first is within it on the gather and
/// long-lifetime benchmarks. (All six ways on large graphs too left one random DAG of 300 fewer
/// above 1.01 than these two: 118 against 119.)
constexpr Strategy kLargeStrategies[] = {{PlaceOrder::largest_first, Fit::first},
                                         {PlaceOrder::largest_first, Fit::best}};
constexpr double kLargeSlack = 0.01;
/// Rounds of the improving search (plan_memory), each one greedy placement, only where the ways
/// above leave a graph short of the bound. On the 300 random DAGs of fg_bench_placement (small /
/// large rounds: graphs above 1.01, their compile time in all against the six ways alone): 8 / 2:
/// 103, 1.36x; 16 / 4: 100, 1.7x; 32 / 8: 98, 2.4x. The first keeps the slowest graph within
/// 1.5x of before.
constexpr int kSmallRounds = 8;
constexpr int kLargeRounds = 2;
/// The largest graph (placed resources) the exact search runs on after the greedy: its nodes
/// cost O(n) each, CompileOptions::placement_search_nodes per placed resource. On the 300 random
/// DAGs of fg_bench_placement (up to / nodes a resource: their compile time against the greedy's,
/// graphs above 1.01 without history or cached resources, of the greedy's 57): 128 / 4: 1.26x,
/// 49; 128 / 8: 1.5x, 47; 200 / 2: 1.6x, 47; every graph / 4: 4.6x, 39.
constexpr std::size_t kExactPlaceable = 128;

// The order the aliased layout places what `placeable` has not placed yet, ties broken by
// earliest first use, then index (`placeable` is in index order). The keys are copied beside
// each index, so the sort compares them without looking them up.
std::vector<int> placement_order(const std::vector<Span>& phys, const std::vector<Placement>& placements,
                                 const std::vector<int>& placeable, PlaceOrder how) {
  struct Key {
    std::uint64_t primary;
    std::uint64_t size;
    int first_use;
    int index;
  };
  if (how == PlaceOrder::largest_first) {
    // The primary key is the size: the order is (size, first use, index), the size descending,
    // packed into two words that compare as one (the first use's sign bit flipped so that it
    // compares as signed). The keys are distinct (the index is), so any sort gives this order.
    std::vector<std::pair<std::uint64_t, std::uint64_t>> packed;
    packed.reserve(placeable.size());
    for (int i : placeable) {
      const auto& pl = placements[static_cast<std::size_t>(i)];
      if (pl.heap >= 0) continue;
      const auto first = static_cast<std::uint32_t>(phys[static_cast<std::size_t>(i)].first_use) ^ 0x80000000u;
      packed.emplace_back(~pl.size, static_cast<std::uint64_t>(first) << 32 | static_cast<std::uint32_t>(i));
    }
    std::sort(packed.begin(), packed.end());
    std::vector<int> order(packed.size());
    for (std::size_t k = 0; k < packed.size(); ++k) order[k] = static_cast<int>(packed[k].second & 0xffffffffu);
    return order;
  }
  std::vector<Key> keys;
  keys.reserve(placeable.size());
  for (int i : placeable) {
    const auto& pl = placements[static_cast<std::size_t>(i)];
    if (pl.heap >= 0) continue;
    const auto& p = phys[static_cast<std::size_t>(i)];
    const auto length = static_cast<std::uint64_t>(std::max(0, p.last_use - p.first_use + 1));
    std::uint64_t primary = pl.size;
    if (how == PlaceOrder::longest_first) primary = length;
    if (how == PlaceOrder::area_first)
      primary = length > 0 && pl.size > UINT64_MAX / length ? UINT64_MAX : pl.size * length;
    keys.push_back({primary, pl.size, p.first_use, i});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.primary != b.primary) return a.primary > b.primary;
    if (a.size != b.size) return a.size > b.size;
    if (a.first_use != b.first_use) return a.first_use < b.first_use;
    return a.index < b.index;
  });
  std::vector<int> order(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) order[k] = keys[k].index;
  return order;
}

// The placed resources whose lifetimes overlap the one being placed, by heap: found only for a
// heap that needs them, once.
struct Overlaps {
  std::vector<int> stamp;  // per resource: the last resource it was found to overlap
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> busy;  // per heap: the ranges
  bool found = false;

  void find(const LifetimeIndex& index, int i, const Span& p, const MemoryPlan& plan) {
    found = true;
    if (busy.size() < plan.heaps.size()) {
      const std::size_t from = busy.size();
      busy.resize(plan.heaps.size());
      for (std::size_t h = from; h < busy.size(); ++h) busy[h].reserve(kFirstRoom);
    }
    for (auto& b : busy) b.clear();
    if (!lives(p)) return;
    index.find_overlapping(i, p, plan.placements, stamp, busy);
  }
};

// The working arrays of a greedy placement (Placer::aliased_in), kept between the tries of one
// plan_memory: each try empties them and keeps their room, so only the first allocates.
struct PlaceScratch {
  std::vector<int> list_heads;       // LifetimeIndex's lists
  std::vector<ListEntry> list_pool;  // and their entries
  std::vector<HeapResidents> heaps;  // per heap: its residents
  Overlaps overlaps;
};

// Placement state shared by the two strategies.
struct Placer {
  const std::vector<Span>& phys;
  const Lifetimes& life;
  const CompileOptions& opts;
  MemoryPlan plan;
  std::vector<std::uint64_t> capacity;  // slot heaps: their fixed size; general heaps are not listed
  PlaceScratch* scratch;                 // the arrays aliased_in works in (null: its own)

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
    if (h.copies > 0 && h.bytes > 0 && offset + pl.size > h.bytes) {
      // A history slot grows with the others of its resource: their memory goes round them all.
      const std::uint64_t bytes = offset + pl.size;
      for (auto& other : plan.heaps)
        if (other.copies > 0 && other.history_resource == h.history_resource) other.bytes = bytes;
      return;
    }
    h.bytes = std::max(h.bytes, offset + pl.size);
  }
  // Each history resource's copies sit alone at the start of a slot heap each, whatever the
  // strategy: the backend rotates their memory at the frame boundary. The heaps go oldest copy
  // first, then the current copy, then the younger ones (with two copies: prev slot, current slot,
  // as ever).
  void place_history(const std::vector<int>& placeable) {
    for (int i : placeable) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      if (p.role != Role::history_prev || life.phys[static_cast<std::size_t>(i)].age != 1) continue;
      const int cur = life.current_of[static_cast<std::size_t>(p.logical)];
      int copies = 2;
      while (life.older_of(static_cast<std::size_t>(p.logical), copies) >= 0) ++copies;
      std::vector<int> by_age(static_cast<std::size_t>(copies), -1);  // the slot heap of each age
      const auto slot = [&](int age, int res) {
        by_age[static_cast<std::size_t>(age)] =
            new_heap(age ? HeapRole::history_prev_slot : HeapRole::history_current_slot, p.logical);
        auto& h = plan.heaps[static_cast<std::size_t>(by_age[static_cast<std::size_t>(age)])];
        h.age = static_cast<std::uint8_t>(age);
        h.copies = static_cast<std::uint8_t>(copies);
        place(res, h.index, 0);
        capacity.push_back(plan.placements[static_cast<std::size_t>(res)].size);
      };
      slot(copies - 1, cur + copies - 1);
      slot(0, cur);
      for (int age = 1; age + 1 < copies; ++age) slot(age, cur + age);
      for (int age = 0; age < copies; ++age)  // last frame, this memory was one frame younger
        plan.heaps[static_cast<std::size_t>(by_age[static_cast<std::size_t>(age)])].partner =
            by_age[static_cast<std::size_t>((age + copies - 1) % copies)];
    }
    // A cached resource alone in a heap that nothing else is ever placed in (aliased() skips it):
    // its contents must outlive every frame.
    for (int i : placeable) {
      if (phys[static_cast<std::size_t>(i)].role != Role::cached) continue;
      place(i, new_heap(HeapRole::cached, phys[static_cast<std::size_t>(i)].logical), 0);
      capacity.push_back(plan.placements[static_cast<std::size_t>(i)].size);
    }
  }
  bool placed(int i) const { return plan.placements[static_cast<std::size_t>(i)].heap >= 0; }

  // Every resource in its own range: history pairs in their slots, the rest packed by pack_flat.
  void unaliased(const std::vector<int>& placeable) {
    place_history(placeable);
    int flat_heap = -1, heap = -1;
    pack_flat(phys, life, plan.placements, opts, placeable, [&](int i, int h, std::uint64_t offset) {
      if (h != flat_heap) flat_heap = h, heap = new_heap(HeapRole::general, -1);
      place(i, heap, offset);
    });
  }

  // Greedy in `how.order`: each resource where `how.fit` puts it among the placed resources alive
  // at the same time (first fit: the lowest offset in the first heap, slots first, that misses
  // them; best fit: the smallest gap between them in any heap, else where the heaps grow least,
  // a history slot's growth counted once for each of its resource's slots, which grow together).
  //
  // Without walking every position of every lifetime: the placed resources whose lifetimes meet
  // [first, last] are those alive at `first` (a stabbing query on a segment tree over schedule
  // positions) and those that start after it, up to `last` (bucketed by first position); the two
  // sets are disjoint. In each heap the gaps then come from those ranges sorted, or, when they are
  // most of the heap, from one walk over the heap's ranges kept in offset order. Both give the
  // gaps the plain scan gives. Cost: O(log n + k) to find the k resources overlapping a lifetime,
  // plus min(k log k, heap size) per heap: O(n log n) when lifetimes are short, O(n^2) when every
  // lifetime spans the frame.
  void aliased(const std::vector<int>& placeable, int last_pos, Strategy how) {
    place_history(placeable);
    aliased_in(placeable, last_pos, placement_order(phys, plan.placements, placeable, how.order), how.fit);
  }
  // The same in a given order of the resources place_history leaves (the improving search's).
  void aliased(const std::vector<int>& placeable, int last_pos, const std::vector<int>& order, Fit fit) {
    place_history(placeable);
    aliased_in(placeable, last_pos, order, fit);
  }
  void aliased_in(const std::vector<int>& placeable, int last_pos, const std::vector<int>& order, Fit fit) {
    PlaceScratch own;
    PlaceScratch& work = scratch ? *scratch : own;
    LifetimeIndex index(phys, placeable, last_pos, work.list_heads, work.list_pool);
    std::vector<HeapResidents>& heaps = work.heaps;
    for (auto& h : heaps) h.reset();
    const auto record = [&](int i) {
      const auto& p = phys[static_cast<std::size_t>(i)];
      index.add(i, p);
      if (heaps.size() < plan.heaps.size()) heaps.resize(plan.heaps.size());
      heaps[static_cast<std::size_t>(plan.placements[static_cast<std::size_t>(i)].heap)].add(i, p);
    };
    for (int i : placeable)
      if (placed(i)) record(i);
    Overlaps& overlaps = work.overlaps;
    overlaps.stamp.assign(phys.size(), -1);
    overlaps.found = false;
    for (int i : order) {
      overlaps.found = false;
      const auto [chosen, offset] = choose(i, fit, heaps, index, overlaps);
      // No room anywhere: a new heap (sized to this resource if beyond the limit).
      place(i, chosen >= 0 ? chosen : new_heap(HeapRole::general, -1), chosen >= 0 ? offset : 0);
      record(i);
    }
    index.give_back(work.list_heads, work.list_pool);
  }

  // Where resource i goes: a heap and offset, or heap -1 where no heap has room.
  //
  // A general heap holds up to the limit, or what its largest member needs when that is more:
  // resources larger than the limit then alias among themselves like any other. Best fit ranks a
  // place by (how much its heap grows, the length of its gap), a gap between residents before
  // the free space above them, and keeps the first of equals.
  static constexpr std::uint64_t kAbove = 1ull << 63;  // ranks the space above the residents after any gap
  std::pair<int, std::uint64_t> choose(int i, Fit fit, std::vector<HeapResidents>& heaps, const LifetimeIndex& index,
                                       Overlaps& overlaps) {
    const auto& pl = plan.placements[static_cast<std::size_t>(i)];
    int chosen = -1;
    std::uint64_t offset = 0, best_growth = 0, best_gap = 0;
    for (std::size_t h = 0; h < plan.heaps.size(); ++h) {
      if (plan.heaps[h].role == HeapRole::cached) continue;
      const std::uint64_t bytes = plan.heaps[h].bytes;
      // Best fit may grow a history slot (the copies' heaps grow together) where that costs less.
      const bool grows = fit == Fit::best && plan.heaps[h].copies > 0;
      const std::uint64_t cap = h < capacity.size() && !grows ? capacity[h] : std::max(opts.max_heap_bytes, bytes);
      GapSearch s{pl.size, pl.alignment, fit == Fit::best};
      search_gaps(h, h < heaps.size() ? &heaps[h] : nullptr, i, index, overlaps, s);
      if (!s.found) {  // the free space above every resident
        if (s.off + pl.size > cap) continue;
        s.at = s.off;
        s.gap = add_saturating(kAbove, std::max(bytes, s.off + pl.size) - s.off);  // after any gap; the tighter first
      }
      if (fit == Fit::first) return {static_cast<int>(h), s.at};
      std::uint64_t growth = s.at + pl.size > bytes ? s.at + pl.size - bytes : 0;
      if (grows && growth > 0)
        growth = growth > UINT64_MAX / plan.heaps[h].copies ? UINT64_MAX : growth * plan.heaps[h].copies;
      if (chosen < 0 || growth < best_growth || (growth == best_growth && s.gap < best_gap)) {
        chosen = static_cast<int>(h), offset = s.at, best_growth = growth, best_gap = s.gap;
        if (growth == 0 && s.gap == pl.size) break;  // an exact fit: nothing beats it
      }
    }
    // Growing history slots by more than the resource's size costs more than a heap of its own.
    if (chosen >= 0 && best_growth > pl.size) return {-1, 0};
    return {chosen, offset};
  }

  // The gaps of heap h (its residents: `hs`) for resource i among the residents alive at the same
  // time, walked through `s`.
  void search_gaps(std::size_t h, HeapResidents* hs, int i, const LifetimeIndex& index, Overlaps& overlaps,
                   GapSearch& s) {
    if (!hs || hs->by_offset.empty()) return;  // nothing placed here yet
    const auto& p = phys[static_cast<std::size_t>(i)];
    if (hs->all_overlap(p)) {
      // Every resident overlaps: the gaps are those of their union.
      hs->bring_union_up_to_date(plan.placements);
      for (const auto& [begin, end] : hs->merged)
        if (!s.range(begin, end)) return;
      return;
    }
    if (!overlaps.found) overlaps.find(index, i, p, plan);
    auto& busy = overlaps.busy[h];
    const std::size_t k = busy.size();
    if (k > 16 && k * 4 > hs->by_offset.size()) {
      // Most of the heap overlaps: walk its ranges in order, skipping those that do not.
      for (int j : hs->in_offset_order(plan.placements)) {
        if (overlaps.stamp[static_cast<std::size_t>(j)] != i) continue;
        const auto& q = plan.placements[static_cast<std::size_t>(j)];
        if (!s.range(q.offset, q.offset + q.size)) return;
      }
      return;
    }
    walk_busy(busy, s);
  }

  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& h : plan.heaps) t = add_saturating(t, h.bytes);
    return t;
  }
};

// The exact search (detail/pack_search.hpp) over the greedy's layout: the slot heaps end to end at
// the sizes the greedy left them, each history copy fixed at its start, the general heap above
// them, and every other resource free to move among them. A lower layout found replaces the
// greedy's (the slot heaps keep their sizes, the general heap is what its residents need). Only
// for one general heap, which the search leaves nonempty (else it would need another shape of
// plan). Searching at the copies' sizes instead (no slot growth) left as many random DAGs above
// 1.01 (101), and trying both cost 1.4x the compile time of one.
void search_layout(Placer& packed, const std::vector<Span>& phys, const Lifetimes& life,
                   const std::vector<int>& placeable, int last_pos, std::uint64_t nodes) {
  auto& heaps = packed.plan.heaps;
  auto& placements = packed.plan.placements;
  // Each heap starts at a multiple of every alignment, so that an offset aligned end to end is
  // aligned in its heap; the padding between is held by a resource alive throughout.
  std::uint64_t alignment = 1;
  for (int i : placeable) alignment = std::max(alignment, placements[static_cast<std::size_t>(i)].alignment);
  std::vector<detail::PackItem> items;
  std::vector<int> resource;  // per item: the resource it is, -1 for padding
  int general = -1;
  std::vector<std::uint64_t> start(heaps.size(), 0);
  std::vector<std::uint64_t> walls;
  std::uint64_t base = 0, padding = 0, now = 0;  // now: the heaps' sum, the cached ones left out
  const auto next_heap = [&] {
    const std::uint64_t at = align_up(base, alignment);
    if (at > base) items.push_back({at - base, 1, 0, last_pos, true, base}), resource.push_back(-1);
    padding += at - base;
    if (at > 0) walls.push_back(at);
    base = at;
  };
  for (std::size_t h = 0; h < heaps.size(); ++h) {
    if (heaps[h].role == HeapRole::cached) continue;
    now += heaps[h].bytes;
    if (heaps[h].role == HeapRole::general) {
      if (general >= 0) return;
      general = static_cast<int>(h);
      continue;
    }
    next_heap();
    start[h] = base;
    base += heaps[h].bytes;
  }
  if (general < 0) return;
  next_heap();
  start[static_cast<std::size_t>(general)] = base;
  for (int i : placeable) {
    const auto& pl = placements[static_cast<std::size_t>(i)];
    if (heaps[static_cast<std::size_t>(pl.heap)].role == HeapRole::cached) continue;
    const auto& p = phys[static_cast<std::size_t>(i)];
    const bool fixed = in_slot(phys, life, i);
    if (!fixed && !lives(p)) return;
    items.push_back(
        {pl.size, pl.alignment, p.first_use, p.last_use, fixed, start[static_cast<std::size_t>(pl.heap)] + pl.offset});
    resource.push_back(i);
  }
  // Lower than now, the padding left out.
  const detail::PackResult found = detail::pack_search(items, walls, add_saturating(now, padding), nodes);
  if (!found.found || found.height <= base) return;
  std::uint64_t top = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].fixed) continue;  // the copies and the padding
    auto& pl = placements[static_cast<std::size_t>(resource[k])];
    const std::uint64_t at = found.offsets[k];
    if (at >= base) {
      pl.heap = general, pl.offset = at - base;
      top = std::max(top, pl.offset + pl.size);
      continue;
    }
    for (std::size_t h = 0; h < heaps.size(); ++h) {
      const auto role = heaps[h].role;
      if (role == HeapRole::general || role == HeapRole::cached) continue;
      if (start[h] <= at && at < start[h] + heaps[h].bytes) {
        pl.heap = static_cast<int>(h), pl.offset = at - start[h];
        break;
      }
    }
  }
  heaps[static_cast<std::size_t>(general)].bytes = top;
}

// Peak live bytes, the lower bound of any placement: a sweep over schedule positions. Unsigned
// and saturating: validate bounds every resource (kMaxResourceBytes), but a requirements callback
// may report anything.
std::uint64_t peak_live(const std::vector<Span>& phys, const std::vector<Placement>& sized,
                        const std::vector<int>& placeable, int last_pos) {
  // Per position: the bytes that start there, then (from `ends` on) the bytes that end there, in
  // one array.
  const std::size_t positions = static_cast<std::size_t>(last_pos) + 1;
  std::vector<std::uint64_t> bytes(2 * positions, 0);
  std::uint64_t* const starts = bytes.data();
  std::uint64_t* const ends = starts + positions;
  for (int i : placeable) {
    const auto& p = phys[static_cast<std::size_t>(i)];
    const auto size = sized[static_cast<std::size_t>(i)].size;
    starts[static_cast<std::size_t>(p.first_use)] = add_saturating(starts[static_cast<std::size_t>(p.first_use)], size);
    ends[static_cast<std::size_t>(p.last_use)] = add_saturating(ends[static_cast<std::size_t>(p.last_use)], size);
  }
  std::uint64_t live = 0, peak = 0;
  for (std::size_t t = 0; t < positions; ++t) {
    live = add_saturating(live, starts[t]);
    peak = std::max(peak, live);
    live = live >= ends[t] ? live - ends[t] : 0;
  }
  return peak;
}

}  // namespace

MemoryPlan plan_memory(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts, MemoryPlan storage) {
  // Outputs and exported resources are read after the frame, so for placement they occupy their
  // memory for the whole frame: nothing of this frame or the next can overwrite them early.
  std::vector<Span> phys(life.phys.size());
  int last_pos = 0;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    const auto& p = life.phys[i];
    phys[i] = {p.logical, p.role, p.first_use, p.last_use};
    last_pos = std::max(last_pos, p.last_use);
  }
  for (auto& p : phys) {
    const auto& res = g.resources[static_cast<std::size_t>(p.logical)];
    if (p.role == Role::transient && (res.output || res.exported)) {
      p.first_use = 0;
      p.last_use = last_pos;
    }
  }
  const std::size_t n = phys.size();
  std::vector<Placement> sized;
  detail::reuse(sized, std::move(storage.placements));
  sized.resize(n);
  std::vector<int> placeable;
  placeable.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (phys[i].role == Role::imported) continue;
    const auto& res = g.resources[static_cast<std::size_t>(phys[i].logical)];
    MemoryRequirements req = opts.requirements ? opts.requirements(res) : texel_size(res, kTexelModelAlignment);
    req.alignment = std::max<std::uint64_t>(req.alignment, 1);
    sized[i].size = align_up(std::max<std::uint64_t>(req.size, 1), req.alignment);
    sized[i].alignment = req.alignment;
    placeable.push_back(static_cast<int>(i));
  }

  // Without aliasing: the reference the aliased plan is measured against (padding included).
  const auto unaliased_plan = [&](std::vector<Placement> placements) {
    Placer flat{phys, life, opts, {}, {}, nullptr};
    flat.plan.placements = std::move(placements);
    flat.unaliased(placeable);
    flat.plan.unaliased_bytes = flat.total();
    return std::move(flat.plan);
  };
  MemoryPlan plan;
  if (!opts.alias) {
    plan = unaliased_plan(std::move(sized));
  } else {
    // Only the unaliased total is needed while the aliased plan is made: its placements are made
    // in the rare case that they win.
    const std::uint64_t unaliased = unaliased_total(phys, life, sized, opts, placeable);
    const std::uint64_t bound = peak_live(phys, sized, placeable, last_pos);
    PlaceScratch scratch;
    Placer packed{phys, life, opts, {}, {}, &scratch};
    packed.plan.placements = std::move(sized);
    detail::reuse(packed.plan.heaps, std::move(storage.heaps));
    const bool small = placeable.size() <= kSearchedPlaceable;
    const Strategy* ways = small ? kSmallStrategies : kLargeStrategies;
    const std::size_t tries = small ? std::size(kSmallStrategies) : std::size(kLargeStrategies);
    // What a larger graph accepts without a second try: the bound plus kLargeSlack.
    const auto enough =
        small ? bound : add_saturating(bound, static_cast<std::uint64_t>(static_cast<double>(bound) * kLargeSlack));
    std::vector<int> general;  // what the greedy orders: every placed resource outside the slots
    general.reserve(placeable.size());
    for (int i : placeable)
      if (!in_slot(phys, life, i)) general.push_back(i);
    std::vector<int> best_order = placement_order(phys, packed.plan.placements, general, ways[0].order);
    Fit best_fit = ways[0].fit;
    packed.aliased(placeable, last_pos, best_order, best_fit);
    const auto keep = [&](const Placer& other) {  // copied into packed's arrays, which are reused
      packed.plan.placements = other.plan.placements;
      packed.plan.heaps = other.plan.heaps;
      packed.capacity = other.capacity;
    };
    const auto fresh = [&] {
      Placer other{phys, life, opts, {}, {}, &scratch};
      other.plan.placements = packed.plan.placements;
      for (auto& pl : other.plan.placements) pl.heap = -1, pl.offset = 0;
      return other;
    };
    // The other ways, in turn, until one is enough; the smallest layout wins (the earlier way on a
    // tie, so the plan stays deterministic).
    for (std::size_t k = 1; k < tries && packed.total() > enough; ++k) {
      Placer other = fresh();
      std::vector<int> order = placement_order(phys, other.plan.placements, general, ways[k].order);
      other.aliased(placeable, last_pos, order, ways[k].fit);
      if (other.total() < packed.total()) keep(other), best_order = std::move(order), best_fit = ways[k].fit;
    }
    // The improving search, when the ways above leave the layout short of the bound: the resource
    // whose end is the top of its heap goes first in the order and the greedy runs again; round
    // after round, the resources that set the top gather at the front. The smallest layout wins
    // (the earlier on a tie); a bounded number of rounds, each one greedy placement.
    if (packed.total() > enough) {
      std::vector<int> order = std::move(best_order);
      std::vector<int> position(phys.size(), -1);
      const Placer* last = &packed;
      Placer trial = fresh();
      const int rounds = small ? kSmallRounds : kLargeRounds;
      for (int round = 0; round < rounds && packed.total() > enough; ++round) {
        for (std::size_t k = 0; k < order.size(); ++k)
          position[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
        // The highest resource at the top of a heap, the latest placed of equals, and not one
        // already first.
        int culprit = -1;
        std::uint64_t top = 0;
        for (int i : general) {
          const auto& pl = last->plan.placements[static_cast<std::size_t>(i)];
          const std::uint64_t end = pl.offset + pl.size;
          const int at = position[static_cast<std::size_t>(i)];
          if (end != last->plan.heaps[static_cast<std::size_t>(pl.heap)].bytes || at == 0) continue;
          if (culprit < 0 || end > top || (end == top && at > position[static_cast<std::size_t>(culprit)]))
            culprit = i, top = end;
        }
        if (culprit < 0) break;
        const auto at = order.begin() + position[static_cast<std::size_t>(culprit)];
        std::rotate(order.begin(), at, at + 1);
        for (auto& pl : trial.plan.placements) pl.heap = -1, pl.offset = 0;
        trial.plan.heaps.clear();
        trial.capacity.clear();
        trial.aliased(placeable, last_pos, order, best_fit);
        if (trial.total() < packed.total()) keep(trial);
        last = &trial;
      }
    }
    // What the greedy leaves short of the bound, the exact search may lower, within its nodes.
    if (opts.placement_search_nodes > 0 && packed.total() > enough && placeable.size() <= kExactPlaceable)
      search_layout(packed, phys, life, placeable, last_pos, opts.placement_search_nodes * placeable.size());
    // Aliasing that saves nothing (odd alignments can cost padding) is not worth its barriers.
    if (packed.total() <= unaliased) {
      plan = std::move(packed.plan);
      plan.unaliased_bytes = unaliased;
    } else {
      for (auto& pl : packed.plan.placements) pl.heap = -1, pl.offset = 0;
      plan = unaliased_plan(std::move(packed.plan.placements));
    }
  }
  for (const auto& h : plan.heaps) plan.aliased_bytes = add_saturating(plan.aliased_bytes, h.bytes);

  plan.peak_live_bytes = peak_live(phys, plan.placements, placeable, last_pos);
  return plan;
}

}  // namespace fg
