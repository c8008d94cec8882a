// Phase 6: the barrier plan. Each physical resource is simulated alone through its uses in
// schedule order; a barrier is emitted only for a layout change or a real hazard (read after
// write not yet visible to that stage, write after read, write after write). A resource that
// takes over aliased memory starts from UNDEFINED and waits for the previous occupants.
#include <algorithm>
#include <array>
#include <bit>
#include <map>
#include <optional>
#include <span>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/detail/recycle.hpp"
#include "framegraph/core/detail/sync.hpp"

namespace fg {
namespace {

constexpr AccessMask kWriteBits = kAccessShaderStorageWrite | kAccessColorAttachmentWrite | kAccessDepthStencilWrite |
                                  kAccessTransferWrite | kAccessMemoryWrite;
constexpr int kStageBits = 8;
constexpr std::uint32_t kStageBitMask = (1u << kStageBits) - 1;

// One pass's accesses to one resource, merged, packed into 8 bytes (there is one per access,
// alive while the plan is made): the stage bits fit in 8 bits, the access bits in 16, and the
// layout and whether the pass writes in one byte.
static_assert(kStageAllCommands < (1u << 8) && kAccessMemoryWrite < (1u << 16));
static_assert(static_cast<unsigned>(Layout::present_src) < 0x80, "a layout fits in 7 bits");
struct Use {
  std::uint32_t pos = 0;
  std::uint16_t access = 0;
  std::uint8_t stages = 0;
  std::uint8_t layout_write = 0;  // the layout in the low 7 bits; the top bit: the pass writes

  Use() = default;
  Use(std::uint32_t p, std::uint16_t a, std::uint8_t s, Layout l, bool w) : pos(p), access(a), stages(s) {
    set(l, w);
  }
  Layout layout() const { return static_cast<Layout>(layout_write & 0x7f); }
  bool write() const { return (layout_write & 0x80) != 0; }
  void set(Layout l, bool w) { layout_write = static_cast<std::uint8_t>(static_cast<unsigned>(l) | (w ? 0x80u : 0u)); }
  AccessState state() const { return {layout(), stages, access}; }
};
static_assert(sizeof(Use) == 8);

struct SimState {
  Layout layout = Layout::undefined;
  StageMask dep_stages = kStageNone;             // what the next hazard must wait for (last write or transition)
  AccessMask dep_access = kAccessNone;           // writes still to be made available
  StageMask read_stages = kStageNone;            // reads since then (write-after-read hazards)
  std::array<AccessMask, kStageBits> visible{};  // per stage: accesses that already see the last write
  bool aliased = false;                          // the first barrier takes memory over from other resources

  void reset_visible() { visible.fill(kAccessNone); }
  // Both visit the set stage bits only (a use has one or two).
  void make_visible(StageMask stages, AccessMask access) {
    for (auto m = static_cast<std::uint32_t>(stages) & kStageBitMask; m != 0; m &= m - 1)
      visible[static_cast<std::size_t>(std::countr_zero(m))] |= access;
  }
  bool sees(StageMask stages, AccessMask access) const {
    for (auto m = static_cast<std::uint32_t>(stages) & kStageBitMask; m != 0; m &= m - 1)
      if (access & ~visible[static_cast<std::size_t>(std::countr_zero(m))]) return false;
    return true;
  }
};

// Runs one resource through its uses; emits barriers through `emit`. Returns the final state.
template <typename Emit>
SimState simulate(SimState st, std::span<const Use> uses, bool image, Emit&& emit) {
  for (const auto& u : uses) {
    const AccessState need = u.state();
    Barrier b;
    b.old_layout = st.layout;
    b.new_layout = need.layout;
    b.dst_stages = need.stages;
    b.dst_access = need.access;
    b.aliasing = st.aliased;
    bool needed = false;
    if (image && need.layout != st.layout) {
      needed = true;
      b.src_stages = st.dep_stages | st.read_stages;
      b.src_access = st.dep_access;
    } else if (u.write()) {
      needed = (st.dep_stages | st.read_stages) != 0;
      b.src_stages = st.dep_stages | st.read_stages;
      b.src_access = st.dep_access;  // write after read needs only the execution dependency
    } else if (st.dep_stages != 0 && !st.sees(need.stages, need.access)) {
      needed = true;
      b.src_stages = st.dep_stages;
      b.src_access = st.dep_access;
    }
    if (needed) emit(static_cast<int>(u.pos), b);
    const bool transition = needed && b.old_layout != b.new_layout;
    st.layout = need.layout;
    st.aliased = false;
    if (u.write()) {
      st.dep_stages = need.stages;
      st.dep_access = need.access & kWriteBits;
      st.read_stages = kStageNone;
      st.reset_visible();
    } else {
      if (transition) {
        // The transition is itself a write, ordered before this use's stages and made visible to
        // them; later hazards chain through those stages.
        st.dep_stages = need.stages;
        st.dep_access = kAccessNone;
        st.reset_visible();
      }
      if (needed) st.make_visible(need.stages, need.access);
      st.read_stages |= need.stages;
    }
  }
  return st;
}

// Memory ranges of one heap, painted with the resource that used them last, as disjoint spans
// sorted by offset. Most heaps hold few distinct ranges (resources of a few sizes take turns in
// the same places): those spans live in a short vector, with no allocation per span. A heap
// that grows past kFlatSpans (many resources alive at once, each in its own range) moves them
// into a map, where a paint in the middle costs O(log n) instead of moving the spans after it.
class Painter {
 public:
  // Resources that last used any part of [begin, end); returns whether all of it was covered.
  template <typename Out>
  bool query(std::uint64_t begin, std::uint64_t end, Out& out) const {
    std::uint64_t covered = 0;
    const auto visit = [&](std::uint64_t b, std::uint64_t e, int id) {
      covered += std::min(e, end) - std::max(b, begin);
      if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
    };
    if (tree_.empty()) {
      // The usual layout, its visit written out: called from both loops, it was not inlined.
      for (auto it = first_reaching(begin); it != flat_.end() && it->begin < end; ++it) {
        covered += std::min(it->end, end) - std::max(it->begin, begin);
        if (std::find(out.begin(), out.end(), it->id) == out.end()) out.push_back(it->id);
      }
    } else {
      auto it = tree_.upper_bound(begin);
      if (it != tree_.begin()) --it;
      for (; it != tree_.end() && it->first < end; ++it)
        if (it->second.first > begin) visit(it->first, it->second.first, it->second.second);
    }
    return covered >= end - begin;
  }
  // query(begin, end, out), then paint(begin, end, id): in the flat layout, in one search and
  // one walk over the spans the range overlaps.
  template <typename Out>
  bool take_over(std::uint64_t begin, std::uint64_t end, int id, Out& out) {
    if (!tree_.empty() || flat_.size() >= kFlatSpans) {
      const bool covered = query(begin, end, out);
      paint(begin, end, id);
      return covered;
    }
    std::uint64_t covered = 0;
    paint_flat(begin, end, id, [&](const Span& sp) {
      covered += std::min(sp.end, end) - std::max(sp.begin, begin);
      if (std::find(out.begin(), out.end(), sp.id) == out.end()) out.push_back(sp.id);
    });
    return covered >= end - begin;
  }
  void paint(std::uint64_t begin, std::uint64_t end, int id) {
    if (tree_.empty()) {
      if (flat_.size() < kFlatSpans) {
        paint_flat(begin, end, id, [](const Span&) {});
        return;
      }
      // Past kFlatSpans: into the map, for good (a paint never leaves it empty).
      for (const auto& sp : flat_) tree_.emplace_hint(tree_.end(), sp.begin, std::pair{sp.end, sp.id});
      flat_ = {};
    }
    // The same range as the last user's: only the name changes.
    if (const auto it = tree_.find(begin); it != tree_.end() && it->second.first == end) {
      it->second.second = id;
      return;
    }
    // Split spans straddling the edges, then replace everything inside.
    split(begin);
    split(end);
    tree_.erase(tree_.lower_bound(begin), tree_.lower_bound(end));
    tree_[begin] = {end, id};
  }

 private:
  static constexpr std::size_t kFlatSpans = 64;
  static constexpr std::size_t kFirstSpans = 16;  // the flat spans' first room, at the first paint
  struct Span {
    std::uint64_t begin = 0, end = 0;  // [begin, end)
    int id = -1;
  };
  // The first span that ends after `at` (spans are disjoint, so their ends are sorted too).
  std::vector<Span>::const_iterator first_reaching(std::uint64_t at) const {
    return std::upper_bound(flat_.begin(), flat_.end(), at, [](std::uint64_t x, const Span& sp) { return x < sp.end; });
  }
  // Paints [begin, end) with `id`, showing `seen` each span it paints over (any part of) first.
  template <typename Seen>
  void paint_flat(std::uint64_t begin, std::uint64_t end, int id, Seen&& seen) {
    if (flat_.capacity() == 0) flat_.reserve(kFirstSpans);
    const auto at = static_cast<std::size_t>(first_reaching(begin) - flat_.begin());
    auto it = flat_.begin() + static_cast<std::ptrdiff_t>(at);
    if (it != flat_.end() && it->begin == begin && it->end == end) {
      seen(*it);  // the only span the range meets: the spans are disjoint
      it->id = id;
      return;
    }
    // The spans [it, last) overlap [begin, end); the parts of the first and last outside it stay.
    auto last = it;
    while (last != flat_.end() && last->begin < end) seen(*last++);
    std::optional<Span> head, tail;
    if (it != last && it->begin < begin) head = Span{it->begin, begin, it->id};
    if (it != last && (last - 1)->end > end) tail = Span{end, (last - 1)->end, (last - 1)->id};
    const std::size_t want = 1 + (head ? 1 : 0) + (tail ? 1 : 0);
    const auto have = static_cast<std::size_t>(last - it);
    if (have < want)
      flat_.insert(it, want - have, Span{});
    else if (have > want)
      flat_.erase(it + static_cast<std::ptrdiff_t>(want), last);
    auto out = flat_.begin() + static_cast<std::ptrdiff_t>(at);
    if (head) *out++ = *head;
    *out++ = Span{begin, end, id};
    if (tail) *out = *tail;
  }
  void split(std::uint64_t at) {
    auto it = tree_.upper_bound(at);
    if (it == tree_.begin()) return;
    --it;
    const auto s = it->first;
    const auto [e, id] = it->second;
    if (s < at && at < e) {
      it->second.first = at;
      tree_[at] = {e, id};
    }
  }
  std::vector<Span> flat_;                                       // while the heap has few spans
  std::map<std::uint64_t, std::pair<std::uint64_t, int>> tree_;  // begin -> (end, resource), past kFlatSpans
};

// Uses per physical resource, accesses of one pass merged into one state, in schedule order:
// resource i's are list[begin[i] .. begin[i + 1]).
struct UseLists {
  std::vector<std::uint32_t> begin;
  std::vector<Use> list;

  std::span<const Use> of(std::size_t i) const {
    return std::span<const Use>(list.data() + begin[i], begin[i + 1] - begin[i]);
  }
};

// Positions where `skip` is 1 contribute none (a frame that skips conditional passes).
UseLists collect_uses(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                      const std::vector<unsigned char>& skip = {}) {
  const std::size_t n = life.phys.size();
  const auto skipped = [&](std::size_t pos) { return !skip.empty() && skip[pos] != 0; };
  // While they are made, resource i's are use_list[use_begin[i] .. use_begin[i] + use_count[i]).
  // use_count lives past the end of use_begin's first n + 1 entries, one allocation for both,
  // and is cut off when the lists are closed up.
  std::vector<std::uint32_t> use_begin(2 * n + 1, 0);
  std::uint32_t* const use_count = use_begin.data() + n + 1;
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    if (skipped(pos)) continue;
    const auto& rp = g.passes[static_cast<std::size_t>(order[pos])];
    for (int w = 0; w < 2; ++w)
      for (const auto& a : w ? rp.writes : rp.reads) {
        const int pi = life.physical_of(a);
        if (pi >= 0) ++use_begin[static_cast<std::size_t>(pi) + 1];
      }
  }
  for (std::size_t i = 0; i < n; ++i) use_begin[i + 1] += use_begin[i];
  std::vector<Use> use_list(use_begin[n]);
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    if (skipped(pos)) continue;
    const auto& rp = g.passes[static_cast<std::size_t>(order[pos])];
    // The reads, then the writes; the body written once, inline (a lambda called for each
    // access was a call each).
    for (int w = 0; w < 2; ++w)
      for (const auto& a : w ? rp.writes : rp.reads) {
        const bool write = w != 0;
        const int pi = life.physical_of(a);
        if (pi < 0) continue;
        const bool image = g.resources[static_cast<std::size_t>(a.resource)].kind == ResourceKind::texture;
        const AccessState s = access_state(a.access, rp.queue, image);
        const auto i = static_cast<std::size_t>(pi);
        Use* list = use_list.data() + use_begin[i];
        if (use_count[i] > 0 && list[use_count[i] - 1].pos == pos) {
          auto& m = list[use_count[i] - 1];
          m.set(detail::merge_layouts(m.layout(), s.layout).value_or(s.layout), m.write() || write);
          m.stages = static_cast<std::uint8_t>(m.stages | s.stages);
          m.access = static_cast<std::uint16_t>(m.access | s.access);
        } else {
          list[use_count[i]++] = {static_cast<std::uint32_t>(pos), static_cast<std::uint16_t>(s.access),
                                  static_cast<std::uint8_t>(s.stages), s.layout, write};
        }
      }
  }
  // Accesses merged into one use leave a list short of its room: the lists closed up.
  std::uint32_t at = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t from = use_begin[i];
    if (from != at) std::copy_n(use_list.begin() + from, use_count[i], use_list.begin() + at);
    use_begin[i] = at;
    at += use_count[i];
  }
  use_begin[n] = at;
  use_begin.resize(n + 1);
  return {std::move(use_begin), std::move(use_list)};
}

// What a resource leaves for the next user of its memory: the stages and writes to wait for.
struct Pending {
  StageMask stages = kStageNone;
  AccessMask access = kAccessNone;
};

// How each physical resource enters and leaves the frame, as the engine and the history swap
// decide it.
// A cached resource's state at every frame boundary, whichever passes ran: in the layout of its
// last every-frame reader, that reader's contents visible to every every-frame reader, and
// anything any plan's uses may have left pending. `back` is the barrier that restores it at
// frame end when a frame left it otherwise.
struct CachedBoundary {
  SimState start;
  Layout layout = Layout::undefined;
  StageMask dst_stages = kStageNone;
  AccessMask dst_access = kAccessNone;
  std::vector<Use> every_frame_reads;
};

CachedBoundary cached_boundary(std::span<const Use> full, const std::vector<unsigned char>& conditional, bool image) {
  CachedBoundary cb;
  const Use* last_every = nullptr;
  StageMask all = kStageNone, reads = kStageNone;
  AccessMask writes = kAccessNone, read_access = kAccessNone;
  for (const auto& u : full) {
    all |= u.stages;
    if (u.write()) {
      writes |= u.access & kWriteBits;
    } else {
      reads |= u.stages;
      read_access |= u.access;
    }
    if (!conditional[u.pos]) {
      last_every = &u;
      if (!u.write()) cb.every_frame_reads.push_back(u);
    }
  }
  cb.layout = !image ? Layout::none : last_every ? last_every->layout() : full.empty() ? Layout::undefined : full.back().layout();
  cb.dst_stages = reads != kStageNone ? reads : all;
  cb.dst_access = read_access;
  cb.start.layout = cb.layout;
  cb.start.dep_stages = all | cb.dst_stages;
  cb.start.dep_access = writes;
  cb.start.read_stages = reads;
  for (const auto& u : cb.every_frame_reads) cb.start.make_visible(u.stages, u.access);
  return cb;
}

struct Boundaries {
  const ValidatedGraph& g;
  const Lifetimes& life;
  // The end-of-frame state of each history copy that has an older one, kept in index order: what
  // the copy one frame older starts the next frame from.
  std::vector<std::pair<std::size_t, SimState>> carried;
  // Per physical resource; filled for cached ones only (graphs with conditional passes).
  std::vector<CachedBoundary> cached;

  bool is_image(std::size_t pi) const {
    return g.resources[static_cast<std::size_t>(life.phys[pi].logical)].kind == ResourceKind::texture;
  }
  SimState fresh(std::size_t pi) const {
    SimState s;
    s.layout = is_image(pi) ? Layout::undefined : Layout::none;
    return s;
  }
  // A history copy starts as the copy one frame younger ended, the one just before it (Lifetimes).
  SimState carried_into_prev(std::size_t prev) const {
    const auto cur = prev - 1;
    const auto it =
        std::lower_bound(carried.begin(), carried.end(), cur,
                         [](const std::pair<std::size_t, SimState>& c, std::size_t i) { return c.first < i; });
    SimState st = it != carried.end() && it->first == cur ? it->second : fresh(prev);
    st.aliased = false;
    return st;
  }
  // The barrier that brings a cached resource back to its boundary state, when the frame left it
  // in another layout or with an every-frame reader that does not see its contents.
  std::optional<Barrier> cached_exit(std::size_t i, const SimState& end) const {
    const auto& cb = cached[i];
    bool back = end.layout != cb.layout;
    for (const auto& u : cb.every_frame_reads)
      back = back || (end.dep_stages != 0 && !end.sees(u.stages, u.access));
    if (!back) return std::nullopt;
    Barrier b;
    b.resource = static_cast<int>(i);
    b.old_layout = end.layout;
    b.new_layout = cb.layout;
    b.src_stages = end.dep_stages | end.read_stages;
    b.src_access = end.dep_access;
    b.dst_stages = cb.dst_stages;
    b.dst_access = cb.dst_access;
    return b;
  }
  // The barrier that hands an imported or exported resource back to the engine at frame end.
  std::optional<Barrier> exit_barrier(std::size_t i, const SimState& end) const {
    const auto& phys = life.phys;
    if (phys[i].role == Role::cached) return cached_exit(i, end);
    const auto& res = g.resources[static_cast<std::size_t>(phys[i].logical)];
    const bool leaves = phys[i].role == Role::imported || (res.exported && phys[i].role != Role::history_prev);
    const bool wants_exit = res.exit.layout != Layout::undefined || res.exit.stages != kStageNone;
    if (!leaves || !wants_exit) return std::nullopt;
    Barrier b;
    b.resource = static_cast<int>(i);
    b.old_layout = end.layout;
    b.new_layout = is_image(i) && res.exit.layout != Layout::undefined ? res.exit.layout : end.layout;
    b.src_stages = end.dep_stages | end.read_stages;
    b.src_access = end.dep_access;
    b.dst_stages = res.exit.stages;
    b.dst_access = res.exit.access;
    if (b.old_layout == b.new_layout && b.src_stages == 0) return std::nullopt;
    return b;
  }
  // After the exit barrier the engine owns the resource until next frame's first use waits for it.
  static SimState after_exit(SimState s, const Barrier& b) {
    s.layout = b.new_layout;
    s.dep_stages = b.dst_stages;
    s.dep_access = b.dst_access & kWriteBits;
    s.read_stages = kStageNone;
    s.reset_visible();
    return s;
  }
  // An imported resource starts in the state the engine hands it over in. Contents that do not
  // matter on entry are discarded by starting from UNDEFINED.
  SimState imported_start(std::size_t i) const {
    const auto& res = g.resources[static_cast<std::size_t>(life.phys[i].logical)];
    SimState st = fresh(i);
    const bool keep = res.keep_contents && res.entry.layout != Layout::none;
    if (is_image(i)) st.layout = keep ? res.entry.layout : Layout::undefined;
    st.dep_stages = res.entry.stages;
    st.dep_access = res.entry.access & kWriteBits;
    return st;
  }
};

// The first simulation: every resource's end-of-frame state, all that is kept of most, as what
// later resources in the same memory wait for; history current copies' whole states go into
// `bounds.carried`. Without a guess it also counts each position's barriers into `filled`: a
// fresh plan's lengths of its runs. It simulates every resource from the state its emission
// starts in, but for what the memory's earlier users leave (found later, by painting). That can
// add one barrier, at the resource's first use, which is always a write: an image's is there
// anyway (a layout change from UNDEFINED), a buffer's only when something used its memory
// before. So a buffer's first use counts one whether or not it needs it here, and the runs are
// never too short. One too long leaves a gap, closed when the lists are made.
std::vector<Pending> simulate_frame_ends(Boundaries& bounds, const UseLists& uses, bool guess,
                                         std::vector<std::uint32_t>& filled) {
  const auto& phys = bounds.life.phys;
  const std::size_t n = phys.size();
  std::vector<Pending> final_pending(n);
  // A previous copy starts as its current copy ended (carried, so those go first); an imported
  // resource's end state waits for nothing (nothing else uses its memory), so it may as well come
  // from its real start, which makes its count exact. The start is made here rather than passed
  // in: a state built in memory and copied at once into a call's argument stalls on the copy.
  auto simulate_frame = [&](std::size_t i) {
    const auto role = phys[i].role;
    const SimState start = role == Role::history_prev ? bounds.carried_into_prev(i)
                           : role == Role::imported   ? bounds.imported_start(i)
                           : role == Role::cached     ? bounds.cached[i].start
                                                      : bounds.fresh(i);
    const auto u = uses.of(i);
    SimState end;
    if (guess) {
      end = simulate(start, u, bounds.is_image(i), [](int, const Barrier&) {});
    } else {
      bool first_counted = false;
      end = simulate(start, u, bounds.is_image(i), [&](int pos, const Barrier&) {
        ++filled[static_cast<std::size_t>(pos)];
        first_counted = first_counted || static_cast<std::uint32_t>(pos) == u.front().pos;
      });
      const bool may_wait = role == Role::transient || role == Role::history_current;
      if (!u.empty() && !first_counted && may_wait && !bounds.is_image(i)) ++filled[u.front().pos];
    }
    if (auto b = bounds.exit_barrier(i, end)) end = Boundaries::after_exit(end, *b);
    return end;
  };
  const auto store_end = [&](std::size_t i, const SimState& end) {
    final_pending[i] = {end.dep_stages | end.read_stages, end.dep_access};
  };
  // Current copies first, then older copies by age: a copy starts each frame as the one a frame
  // younger ended the last.
  const auto has_older = [&](std::size_t i) { return i + 1 < n && phys[i + 1].role == Role::history_prev; };
  int deepest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (phys[i].role == Role::history_prev) {
      deepest = std::max(deepest, static_cast<int>(phys[i].age));
      continue;
    }
    const SimState end = simulate_frame(i);
    store_end(i, end);
    if (has_older(i)) bounds.carried.emplace_back(i, end);
  }
  // Each age's end states join `carried` after the age is done: the lookups meanwhile search it.
  std::vector<std::pair<std::size_t, SimState>> aged;
  for (int age = 1; age <= deepest; ++age) {
    aged.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (phys[i].role != Role::history_prev || phys[i].age != age) continue;
      const SimState end = simulate_frame(i);
      store_end(i, end);
      if (has_older(i)) aged.emplace_back(i, end);
    }
    if (aged.empty()) continue;
    const auto sorted = static_cast<std::ptrdiff_t>(bounds.carried.size());
    bounds.carried.insert(bounds.carried.end(), aged.begin(), aged.end());
    const auto by_index = [](const auto& a, const auto& b) { return a.first < b.first; };
    std::inplace_merge(bounds.carried.begin(), bounds.carried.begin() + sorted, bounds.carried.end(), by_index);
  }
  return final_pending;
}

// What each resource waits for from those before it in its memory: their end-of-frame states,
// folded as they are found, and whether any of them is another resource (then its memory is
// taken over). The flag in a byte of its own rather than in a padded struct. The masks stay
// whole: an imported resource's exit state is the engine's.
struct Incoming {
  std::vector<Pending> pending;
  std::vector<unsigned char> aliased;
};

// Who used each memory range before each resource, painted in first-use order per heap. Takes
// `final_pending` by value: it, and all the painting needs, goes before the lists are made,
// which is when this phase holds the most memory.
//
// In a graph with conditional passes (`skipping` set) a frame may skip passes, and the frame
// before it may have skipped others: the resources this frame's plan does not use are left out
// of the painting, and the memory nobody used earlier this frame waits for whatever any resource
// placed there may have left at the end of the previous frame, whichever plan it ran.
struct Skipping {
  std::vector<int> first;           // per physical resource: its first use this frame, -1: none
  std::vector<Pending> any_plan;    // per physical resource: what any plan's uses may leave pending
};

Incoming find_incoming(const std::vector<PhysicalResource>& phys, const MemoryPlan& mem,
                       std::vector<Pending> final_pending, const Skipping* skipping = nullptr) {
  const std::size_t n = phys.size();
  const auto first_of = [&](int a) {
    return skipping ? skipping->first[static_cast<std::size_t>(a)] : phys[static_cast<std::size_t>(a)].first_use;
  };
  const auto earlier = [&](int a, int b) { return first_of(a) < first_of(b); };
  // Often in order already (resources declared as they are first used), when a stable sort would
  // keep the index order: then the indexes are walked as they are, with no array of them.
  bool in_order = true;
  for (std::size_t i = 1; i < n && in_order; ++i) in_order = !earlier(static_cast<int>(i), static_cast<int>(i - 1));
  std::vector<int> by_first;
  if (!in_order) {
    by_first.resize(n);
    for (std::size_t i = 0; i < n; ++i) by_first[i] = static_cast<int>(i);
    std::stable_sort(by_first.begin(), by_first.end(), earlier);
  }
  std::vector<Painter> painters(mem.heaps.size());
  // The gaps (below) live past the end of `aliased`, one allocation for both, cut off at the end.
  Incoming incoming{std::vector<Pending>(n), std::vector<unsigned char>(2 * n, 0)};
  unsigned char* const gaps = incoming.aliased.data() + n;  // bytes, not bits: set and tested once per resource
  std::vector<int> found;  // one query's resources, reused
  found.reserve(16);       // room for the usual few at once rather than by doubling
  auto fold = [&](std::size_t i) {
    auto& in = incoming.pending[i];
    for (int q : found) {
      const auto& fq = final_pending[static_cast<std::size_t>(q)];
      in.stages |= fq.stages;
      in.access |= fq.access;
      if (q != static_cast<int>(i)) incoming.aliased[i] = 1;
    }
  };
  const auto left_out = [&](std::size_t i) {
    return skipping && (phys[i].role == Role::cached || skipping->first[i] < 0);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const int i = in_order ? static_cast<int>(k) : by_first[k];
    const auto& pl = mem.placements[static_cast<std::size_t>(i)];
    if (pl.heap < 0 || left_out(static_cast<std::size_t>(i))) continue;
    auto& painter = painters[static_cast<std::size_t>(pl.heap)];
    found.clear();
    gaps[static_cast<std::size_t>(i)] = !painter.take_over(pl.offset, pl.offset + pl.size, i, found);
    fold(static_cast<std::size_t>(i));
  }
  // Parts of a range nobody used earlier this frame were last used at the end of the previous
  // frame: by the same heap, or for a history slot by its partner (the memory swapped roles).
  for (std::size_t i = 0; i < n; ++i) {
    const auto& pl = mem.placements[i];
    if (pl.heap < 0 || !gaps[i] || phys[i].role == Role::history_prev || left_out(i)) continue;
    const auto& heap = mem.heaps[static_cast<std::size_t>(pl.heap)];
    const int last_frame_heap = heap.partner >= 0 ? heap.partner : heap.index;
    if (skipping) {
      for (std::size_t j = 0; j < n; ++j) {
        const auto& pj = mem.placements[j];
        if (pj.heap != last_frame_heap || pj.offset >= pl.offset + pl.size || pl.offset >= pj.offset + pj.size) continue;
        if (phys[j].role == Role::cached) continue;
        incoming.pending[i].stages |= skipping->any_plan[j].stages;
        incoming.pending[i].access |= skipping->any_plan[j].access;
        if (j != i) incoming.aliased[i] = 1;
      }
      continue;
    }
    found.clear();
    painters[static_cast<std::size_t>(last_frame_heap)].query(pl.offset, pl.offset + pl.size, found);
    // The resource itself counts: last frame's accesses to it must finish before this frame's.
    fold(i);
  }
  incoming.aliased.resize(n);  // the gaps off
  return incoming;
}

// Every position's barriers go into one pool, position after position, so each position's run
// must be laid out before the resources, simulated one after another, fill them. A recycled
// plan lays them out as the last plan's were: a graph rebuilt at the same shape gets the same
// barriers, and then nothing needs counting. A fresh plan lays them out as the first
// simulation found them, which is exact unless a resource starts otherwise than it was
// simulated there. A position that outgrows its run sends the emission back to count them all
// first. `filled` is how many barriers each run holds so far; `starts` is where each run
// starts in the pool, and at the end where the last one ends.
void emit_runs(BarrierPlan& plan, std::vector<std::uint32_t>& starts, std::vector<std::uint32_t>& filled, bool guess,
               const Boundaries& bounds, const UseLists& uses, const Incoming& incoming) {
  const std::size_t n = bounds.life.phys.size();
  const std::size_t positions = filled.size();
  // Where each resource's emitting simulation starts.
  auto start_state = [&](std::size_t i) {
    const auto role = bounds.life.phys[i].role;
    if (role == Role::imported) return bounds.imported_start(i);
    if (role == Role::history_prev) return bounds.carried_into_prev(i);
    if (role == Role::cached) return bounds.cached[i].start;
    SimState st = bounds.fresh(i);
    st.dep_stages |= incoming.pending[i].stages;
    st.dep_access |= incoming.pending[i].access;
    st.aliased = incoming.aliased[i] != 0;
    return st;
  };
  const auto lay_out = [&] {
    plan.pool.resize(starts[positions]);
    std::fill(filled.begin(), filled.end(), 0);
  };
  // Fills the runs; false when a position had more barriers than its run holds.
  const auto emit_all = [&]() -> bool {
    bool fits = true;
    plan.frame_end.clear();
    for (std::size_t i = 0; i < n && fits; ++i) {
      const SimState st = start_state(i);
      plan.initial_layout[i] = st.layout;
      // Resources are simulated in index order, so each position's barriers come in resource order.
      const SimState end = simulate(st, uses.of(i), bounds.is_image(i), [&](int pos, Barrier b) {
        const auto p = static_cast<std::size_t>(pos);
        const std::uint32_t at = starts[p] + filled[p];
        if (at == starts[p + 1]) {
          fits = false;
          return;
        }
        b.resource = static_cast<int>(i);
        plan.pool[at] = b;
        ++filled[p];
      });
      plan.final_layout[i] = end.layout;
      if (auto b = bounds.exit_barrier(i, end)) {
        plan.frame_end.push_back(*b);
        plan.final_layout[i] = b->new_layout;
      }
    }
    return fits;
  };
  // The runs' starts from each position's count in `filled`.
  const auto starts_from_counts = [&] {
    starts.assign(positions + 1, 0);
    for (std::size_t p = 0; p < positions; ++p) starts[p + 1] = starts[p] + filled[p];
  };
  // Each position's barriers counted, and the runs laid out to hold them exactly.
  const auto count = [&] {
    std::fill(filled.begin(), filled.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      simulate(start_state(i), uses.of(i), bounds.is_image(i),
               [&](int pos, const Barrier&) { ++filled[static_cast<std::size_t>(pos)]; });
    starts_from_counts();
  };
  if (!guess) starts_from_counts();  // the first simulation's counts
  lay_out();
  if (!emit_all()) {
    count();
    lay_out();
    emit_all();
  }
}

// A guess that was too generous leaves gaps between the runs: closed, in place, front to back.
void close_gaps(std::vector<Barrier>& pool, std::vector<std::uint32_t>& starts,
                const std::vector<std::uint32_t>& filled) {
  const std::size_t positions = filled.size();
  std::uint32_t at = 0;
  for (std::size_t p = 0; p < positions; ++p) {
    if (starts[p] != at) std::copy_n(pool.begin() + starts[p], filled[p], pool.begin() + at);
    starts[p] = at;
    at += filled[p];
  }
  starts[positions] = at;
  pool.resize(at);
}

}  // namespace

namespace {

// What a graph with conditional passes adds to the plan of one frame: each cached resource's
// boundary state, and what the painting needs (Skipping), from the uses of every pass.
Skipping prepare_skipping(Boundaries& bounds, const ValidatedGraph& g, const std::vector<int>& order,
                          const std::vector<unsigned char>& conditional, const UseLists& uses) {
  const auto& phys = bounds.life.phys;
  const std::size_t n = phys.size();
  const UseLists full = collect_uses(g, order, bounds.life);
  Skipping sk;
  sk.first.assign(n, -1);
  sk.any_plan.assign(n, {});
  bounds.cached.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    const auto mine = uses.of(i);
    const auto all = full.of(i);
    // Placed but used by no pass at all (an output nothing writes): painted where it always was.
    sk.first[i] = !mine.empty() ? static_cast<int>(mine.front().pos) : all.empty() ? phys[i].first_use : -1;
    auto& ap = sk.any_plan[i];
    for (const auto& u : all) {
      ap.stages |= u.stages;
      ap.access |= u.access & kWriteBits;
    }
    const auto& res = g.resources[static_cast<std::size_t>(phys[i].logical)];
    if (res.exported) {
      ap.stages |= res.exit.stages;
      ap.access |= res.exit.access & kWriteBits;
    }
    if (phys[i].role == Role::cached) bounds.cached[i] = cached_boundary(all, conditional, bounds.is_image(i));
  }
  // A history copy starts as the copy a frame younger (just before it) ended: what that left
  // pending may still be. In index order, so an older copy takes what the younger ones took.
  for (std::size_t i = 0; i < n; ++i) {
    if (phys[i].role != Role::history_prev) continue;
    sk.any_plan[i].stages |= sk.any_plan[i - 1].stages;
    sk.any_plan[i].access |= sk.any_plan[i - 1].access;
  }
  return sk;
}

}  // namespace

BarrierPlan plan_barriers(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                          const MemoryPlan& mem, BarrierPlan storage) {
  return plan_barriers(g, order, life, mem, {}, {}, std::move(storage));
}

BarrierPlan plan_barriers(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                          const MemoryPlan& mem, const std::vector<unsigned char>& conditional,
                          const std::vector<unsigned char>& skip, BarrierPlan storage) {
  const std::size_t n = life.phys.size();
  BarrierPlan plan;
  const std::size_t positions = order.size();
  // Where each position's run of barriers starts in the pool, and at the end where the last one
  // ends. A recycled plan's starts are this plan's first guess at its own (emit_runs): the last
  // plan's lengths.
  const bool guess = storage.before_pass.size() == positions && positions > 0;
  std::vector<std::uint32_t> starts = storage.before_pass.take_starts();
  if (!guess) starts.assign(positions + 1, 0);
  detail::reuse(plan.pool, std::move(storage.pool));
  detail::reuse(plan.frame_end, std::move(storage.frame_end));
  detail::reuse(plan.initial_layout, std::move(storage.initial_layout));
  detail::reuse(plan.final_layout, std::move(storage.final_layout));
  plan.initial_layout.assign(n, Layout::undefined);
  plan.final_layout.assign(n, Layout::undefined);

  // A plan asked for without the conditional positions still gives cached resources their
  // boundary states (every pass then counts as running every frame).
  const bool has_cached =
      std::any_of(life.phys.begin(), life.phys.end(), [](const PhysicalResource& p) { return p.role == Role::cached; });
  const bool skipping = !conditional.empty() || has_cached;
  const UseLists uses = collect_uses(g, order, life, skipping ? skip : std::vector<unsigned char>{});
  Boundaries bounds{g, life, {}, {}};
  Skipping sk;
  if (skipping)
    sk = prepare_skipping(bounds, g, order,
                          conditional.empty() ? std::vector<unsigned char>(positions, 0) : conditional, uses);
  // Each position's barriers as the first simulation finds them, then as the emission fills them.
  std::vector<std::uint32_t> filled(positions, 0);
  const Incoming incoming =
      find_incoming(life.phys, mem, simulate_frame_ends(bounds, uses, guess, filled), skipping ? &sk : nullptr);
  emit_runs(plan, starts, filled, guess, bounds, uses, incoming);
  close_gaps(plan.pool, starts, filled);
  plan.before_pass.assign(plan.pool.data(), std::move(starts));
  return plan;
}

BarrierPlan::BarrierPlan(const BarrierPlan& o)
    : before_pass(o.before_pass),
      frame_end(o.frame_end),
      initial_layout(o.initial_layout),
      final_layout(o.final_layout),
      pool(o.pool) {
  before_pass.rebase(pool.data());
}

BarrierPlan& BarrierPlan::operator=(const BarrierPlan& o) {
  if (this != &o) *this = BarrierPlan(o);
  return *this;
}

}  // namespace fg
