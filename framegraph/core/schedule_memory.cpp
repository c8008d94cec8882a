// Phase 3, `schedule: memory`: an order of the live passes that lowers the peak of live bytes.
//
// A list scheduler over the dependency graph. The bytes alive after a pass runs are those alive
// before, plus what it touches first, minus what it touches last; among the ready passes the one
// that leaves the fewest runs next. A pass's score changes only when a resource it touches is
// first touched (it no longer allocates it) or is down to one user (that user frees it), so each
// resource rescores its users at most twice: near-linear, plus a scan of the ready set per step.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/detail/recycle.hpp"

namespace fg {

namespace {

std::uint64_t align_up(std::uint64_t x, std::uint64_t a) { return a <= 1 ? x : (x + a - 1) / a * a; }

std::uint64_t add_saturating(std::uint64_t a, std::uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

// Per physical resource, the bytes plan_memory gives it; 0 for imported resources (not placed).
std::vector<std::uint64_t> sizes_of(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts) {
  std::vector<std::uint64_t> size(life.phys.size(), 0);
  for (std::size_t i = 0; i < size.size(); ++i) {
    if (life.phys[i].role == Role::imported) continue;
    const auto& res = g.resources[static_cast<std::size_t>(life.phys[i].logical)];
    MemoryRequirements req = opts.requirements ? opts.requirements(res) : texel_size_model(res);
    req.alignment = std::max<std::uint64_t>(req.alignment, 1);
    size[i] = align_up(std::max<std::uint64_t>(req.size, 1), req.alignment);
  }
  return size;
}

// Held for the whole frame whatever the order: cached resources, outputs and exported transients
// (plan_memory places them from the first position to the last), and history copies that have an
// older one (next frame's older copy).
bool whole_frame(const ValidatedGraph& g, const Lifetimes& life, const PhysicalResource& p) {
  const auto& res = g.resources[static_cast<std::size_t>(p.logical)];
  if (p.role == Role::history_prev) return life.older_of(static_cast<std::size_t>(p.logical), p.age + 1) >= 0;
  return p.role == Role::cached || (p.role == Role::transient && (res.output || res.exported));
}

// The same sweep as plan_memory's peak_live_bytes.
std::uint64_t peak_of(const ValidatedGraph& g, const Lifetimes& life, const std::vector<std::uint64_t>& size) {
  int last = 0;
  for (const auto& p : life.phys) last = std::max(last, p.last_use);
  std::vector<std::uint64_t> starts(static_cast<std::size_t>(last) + 1, 0), ends(starts.size(), 0);
  for (std::size_t i = 0; i < life.phys.size(); ++i) {
    const auto& p = life.phys[i];
    if (p.role == Role::imported) continue;
    const auto first = static_cast<std::size_t>(whole_frame(g, life, p) ? 0 : p.first_use);
    const auto end = static_cast<std::size_t>(whole_frame(g, life, p) ? last : p.last_use);
    starts[first] = add_saturating(starts[first], size[i]);
    ends[end] = add_saturating(ends[end], size[i]);
  }
  std::uint64_t live = 0, peak = 0;
  for (std::size_t t = 0; t < starts.size(); ++t) {
    live = add_saturating(live, starts[t]);
    peak = std::max(peak, live);
    live = live >= ends[t] ? live - ends[t] : 0;
  }
  return peak;
}

// Compressed lists: row r is items[first[r] .. first[r + 1]).
struct Rows {
  std::vector<std::size_t> first;
  std::vector<int> items;
  Slice<const int> operator[](std::size_t r) const { return {items.data() + first[r], first[r + 1] - first[r]}; }
};

class MemoryScheduler {
 public:
  MemoryScheduler(const ValidatedGraph& g, const CullResult& c, const Lifetimes& life,
                  const std::vector<std::uint64_t>& size, const std::vector<int>& declared, bool frees_first)
      : g_(g), c_(c), size_(size), frees_first_(frees_first) {
    classify(life);
    touch_lists(life);
    successors(declared);
  }

  std::vector<int> run(std::vector<int> order) {
    order.reserve(live_passes_);
    std::vector<int> ready;
    for (std::size_t i = 0; i < g_.passes.size(); ++i)
      if (c_.pass_alive[i] && indegree_[i] == 0) make_ready(static_cast<int>(i), ready);
    while (!ready.empty()) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < ready.size(); ++k)
        if (better(ready[k], ready[best])) best = k;
      const int p = ready[best];
      ready[best] = ready.back();
      ready.pop_back();
      state_[static_cast<std::size_t>(p)] = kDone;
      order.push_back(p);
      retire(p);
      const auto u = static_cast<std::size_t>(p);
      for (int s : succ_[u])
        if (--indegree_[static_cast<std::size_t>(s)] == 0) make_ready(s, ready);
    }
    return order;
  }

 private:
  enum : unsigned char { kWaiting, kReady, kDone };
  enum class Kind : unsigned char {
    fixed,
    freed,
    kept
  };  // whole frame or not placed / freed after its last user / kept to frame end

  void classify(const Lifetimes& life) {
    const std::size_t n = life.phys.size();
    kind_.assign(n, Kind::fixed);
    allocated_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = life.phys[i];
      if (p.role == Role::imported || whole_frame(g_, life, p)) continue;
      const auto& res = g_.resources[static_cast<std::size_t>(p.logical)];
      const bool kept = p.role == Role::history_current || res.output || res.exported;
      kind_[i] = kept ? Kind::kept : Kind::freed;
      allocated_[i] = p.role == Role::history_prev;  // alive from frame start
    }
  }

  // Per live pass the distinct resources it touches that the order can move; per such resource
  // its users and how many have not run.
  void touch_lists(const Lifetimes& life) {
    const std::size_t n = g_.passes.size(), np = life.phys.size();
    touches_.first.assign(n + 1, 0);
    std::vector<std::size_t> users_count(np + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t begin = touches_.items.size();
      if (c_.pass_alive[i]) {
        ++live_passes_;
        const auto add = [&](const ResolvedAccess& a) {
          const int r = life.physical_of(a);
          if (r >= 0 && kind_[static_cast<std::size_t>(r)] != Kind::fixed) touches_.items.push_back(r);
        };
        for (const auto& a : g_.passes[i].reads) add(a);
        for (const auto& a : g_.passes[i].writes) add(a);
        const auto b = touches_.items.begin() + static_cast<std::ptrdiff_t>(begin);
        std::sort(b, touches_.items.end());
        touches_.items.erase(std::unique(b, touches_.items.end()), touches_.items.end());
        for (auto it = b; it != touches_.items.end(); ++it) ++users_count[static_cast<std::size_t>(*it) + 1];
      }
      touches_.first[i + 1] = touches_.items.size();
    }
    remaining_.resize(np);
    for (std::size_t r = 0; r < np; ++r) remaining_[r] = static_cast<int>(users_count[r + 1]);
    for (std::size_t r = 0; r < np; ++r) users_count[r + 1] += users_count[r];
    users_.first = users_count;
    users_.items.resize(users_count.back());
    std::vector<std::size_t> fill(users_count.begin(), users_count.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (int r : touches_[i]) users_.items[fill[static_cast<std::size_t>(r)]++] = static_cast<int>(i);
  }

  // Every live dependency, and each side-effect pass after the one before it in the declaration
  // order's schedule: side effects (readbacks, presents) keep their relative order.
  void successors(const std::vector<int>& declared) {
    const std::size_t n = g_.passes.size();
    indegree_.assign(n, 0);
    std::vector<int> after_side(n, -1);
    int prev_side = -1;
    for (int p : declared) {
      if (!g_.passes[static_cast<std::size_t>(p)].side_effect) continue;
      if (prev_side >= 0) after_side[static_cast<std::size_t>(prev_side)] = p;
      prev_side = p;
    }
    succ_.first.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!c_.pass_alive[i]) continue;
      for (int d : g_.passes[i].deps)
        if (c_.pass_alive[static_cast<std::size_t>(d)]) ++succ_.first[static_cast<std::size_t>(d) + 1];
      if (after_side[i] >= 0) ++succ_.first[i + 1];
    }
    for (std::size_t i = 0; i < n; ++i) succ_.first[i + 1] += succ_.first[i];
    succ_.items.resize(succ_.first[n]);
    std::vector<std::size_t> fill(succ_.first.begin(), succ_.first.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (!c_.pass_alive[i]) continue;
      for (int d : g_.passes[i].deps) {
        if (!c_.pass_alive[static_cast<std::size_t>(d)]) continue;
        succ_.items[fill[static_cast<std::size_t>(d)]++] = static_cast<int>(i);
        ++indegree_[i];
      }
      if (after_side[i] >= 0) {
        succ_.items[fill[i]++] = after_side[i];
        ++indegree_[static_cast<std::size_t>(after_side[i])];
      }
    }
    state_.assign(n, kWaiting);
    alloc_.assign(n, 0);
    freed_.assign(n, 0);
  }

  void score(int p) {
    std::uint64_t alloc = 0, freed = 0;
    for (int r : touches_[static_cast<std::size_t>(p)]) {
      const auto i = static_cast<std::size_t>(r);
      if (!allocated_[i]) alloc = add_saturating(alloc, size_[i]);
      if (kind_[i] == Kind::freed && remaining_[i] == 1) freed = add_saturating(freed, size_[i]);
    }
    alloc_[static_cast<std::size_t>(p)] = alloc;
    freed_[static_cast<std::size_t>(p)] = freed;
  }

  void make_ready(int p, std::vector<int>& ready) {
    state_[static_cast<std::size_t>(p)] = kReady;
    score(p);
    ready.push_back(p);
  }

  // Fewer bytes alive after it (alloc - freed, compared without going negative), then fewer
  // allocated (a lower peak while it runs), then declared first.
  bool better(int a, int b) const {
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    if (frees_first_ && freed_[ia] != freed_[ib]) return freed_[ia] > freed_[ib];
    const std::uint64_t lhs = add_saturating(alloc_[ia], freed_[ib]), rhs = add_saturating(alloc_[ib], freed_[ia]);
    if (lhs != rhs) return lhs < rhs;
    if (alloc_[ia] != alloc_[ib]) return alloc_[ia] < alloc_[ib];
    return a < b;
  }

  // The resources p touched change state; the ready users whose score that changes are rescored.
  void retire(int p) {
    for (int r : touches_[static_cast<std::size_t>(p)]) {
      const auto i = static_cast<std::size_t>(r);
      const bool first_touch = !allocated_[i];
      allocated_[i] = 1;
      const bool one_left = --remaining_[i] == 1 && kind_[i] == Kind::freed;
      if (!first_touch && !one_left) continue;
      for (int q : users_[i])
        if (state_[static_cast<std::size_t>(q)] == kReady) score(q);
    }
  }

  const ValidatedGraph& g_;
  const CullResult& c_;
  const std::vector<std::uint64_t>& size_;
  bool frees_first_ = false;
  std::size_t live_passes_ = 0;
  std::vector<Kind> kind_;
  std::vector<unsigned char> allocated_;
  std::vector<int> remaining_;  ///< per resource: users not run yet
  Rows touches_, users_, succ_;
  std::vector<int> indegree_;
  std::vector<unsigned char> state_;
  std::vector<std::uint64_t> alloc_, freed_;  ///< per ready pass: its score's two parts
};

}  // namespace

std::uint64_t peak_live_bytes(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts) {
  return peak_of(g, life, sizes_of(g, life, opts));
}

std::vector<int> schedule_for_memory(const ValidatedGraph& g, const CullResult& c, const CompileOptions& opts,
                                     std::vector<int> storage) {
  std::vector<int> declared = schedule(g, c, std::move(storage));
  if (declared.size() < 3) return declared;  // nothing to reorder
  // Which physical copy each access touches does not depend on the order.
  const Lifetimes before = compute_lifetimes(g, c, declared);
  const std::vector<std::uint64_t> size = sizes_of(g, before, opts);
  std::uint64_t best_peak = peak_of(g, before, size);
  std::vector<int> best = std::move(declared);
  for (const bool frees_first : {false, true}) {
    std::vector<int> order = MemoryScheduler(g, c, before, size, best, frees_first).run({});
    if (order.size() != best.size() || order == best) continue;  // a cycle (reported by validate)
    const std::uint64_t peak = peak_of(g, compute_lifetimes(g, c, order), size);
    if (peak < best_peak) best_peak = peak, best = std::move(order);
  }
  return best;
}

}  // namespace fg
