// Phase 7: async compute. The schedule is cut into batches per queue, and every dependency
// between passes on different queues becomes a semaphore wait at the start of the later pass's
// batch. Memory, not only resources: two resources placed in overlapping ranges of one heap
// depend on each other too. The barriers stay those of the one-queue plan; for_queue() says how
// each is recorded when the queues really run apart.
#include <algorithm>
#include <array>
#include <bit>

#include "framegraph/core/compile.hpp"

namespace fg {
namespace {

// One pass's accesses to one physical resource, merged.
struct QueueUse {
  int pos = 0;
  Layout layout = Layout::none;
  StageMask stages = kStageNone;
  bool write = false;
  bool transition = false;  // the barrier before it may change the layout (in some frame's plan)
};

constexpr int kStageBits = 8;

StageMask wait_stages(StageMask s) { return s == kStageNone ? kStageAllCommands : s; }

// Per physical resource, its uses in schedule order.
std::vector<std::vector<QueueUse>> uses_of(const ValidatedGraph& g, const std::vector<int>& order,
                                           const Lifetimes& life) {
  std::vector<std::vector<QueueUse>> uses(life.phys.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    const auto& rp = g.passes[static_cast<std::size_t>(order[pos])];
    const auto add = [&](const ResolvedAccess& a, bool write) {
      const int phys = life.physical_of(a);
      if (phys < 0) return;
      const bool image = g.resources[static_cast<std::size_t>(a.resource)].kind == ResourceKind::texture;
      const AccessState s = access_state(a.access, rp.queue, image);
      auto& list = uses[static_cast<std::size_t>(phys)];
      if (!list.empty() && list.back().pos == static_cast<int>(pos)) {
        auto& u = list.back();
        u.stages |= s.stages;
        u.write = u.write || write;
        // A depth test and a depth write share the writable layout (validation refused the rest).
        if (u.layout != s.layout) u.layout = Layout::depth_attachment;
        return;
      }
      list.push_back({static_cast<int>(pos), s.layout, s.stages, write, false});
    };
    for (const auto& a : rp.reads) add(a, false);
    for (const auto& a : rp.writes) add(a, true);
  }
  return uses;
}

// Marks the uses whose barrier may transition the layout: the nearest earlier use that runs on
// every frame a plan can record (not conditional), or the frame's starting layout, differs, or an
// earlier use in between does.
void mark_transitions(std::vector<QueueUse>& uses, Layout initial, const std::vector<unsigned char>& conditional) {
  for (std::size_t i = 0; i < uses.size(); ++i) {
    auto& u = uses[i];
    if (u.layout == Layout::none) continue;
    bool possible = initial != u.layout;
    for (std::size_t j = i; j-- > 0;) {
      if (uses[j].layout != u.layout) {
        possible = true;
        break;
      }
      const auto p = static_cast<std::size_t>(uses[j].pos);
      if (conditional.empty() || p >= conditional.size() || !conditional[p]) {
        possible = false;
        break;
      }
    }
    u.transition = possible;
  }
}


// A position's need: to run after position `after` of the other queue (-1: the frame's first,
// empty, main batch; below: none), at `stages`.
struct Need {
  int after = -2;
  StageMask stages = kStageNone;
};

// Per position, what it must wait for on the other queue: one resource touched with a write or a
// transition on either side, or two layouts; and resources whose ranges overlap in one heap (the
// later one takes the memory over). Fills q.cross with the resources of each.
std::vector<std::vector<Need>> cross_queue_needs(QueuePlan& q, const std::vector<std::vector<QueueUse>>& uses,
                                                 const MemoryPlan& mem) {
  std::vector<std::vector<Need>> needs(q.queue_of.size());
  q.cross.assign(q.queue_of.size(), {});
  const auto other = [&](int a, int b) {
    return q.queue_of[static_cast<std::size_t>(a)] != q.queue_of[static_cast<std::size_t>(b)];
  };
  const auto need = [&](const QueueUse& earlier, const QueueUse& later, int phys) {
    needs[static_cast<std::size_t>(later.pos)].push_back({earlier.pos, wait_stages(later.stages)});
    q.cross[static_cast<std::size_t>(later.pos)].push_back(phys);
  };
  for (std::size_t r = 0; r < uses.size(); ++r) {
    const auto& list = uses[r];
    for (std::size_t j = 0; j < list.size(); ++j)
      for (std::size_t i = 0; i < j; ++i) {
        const auto &a = list[i], &b = list[j];
        if (other(a.pos, b.pos) && (a.write || b.write || a.transition || b.transition || a.layout != b.layout))
          need(a, b, static_cast<int>(r));
      }
  }
  for (std::size_t r1 = 0; r1 < uses.size(); ++r1) {
    const auto& p1 = mem.placements[r1];
    if (p1.heap < 0 || uses[r1].empty()) continue;
    for (std::size_t r2 = 0; r2 < uses.size(); ++r2) {
      const auto& p2 = mem.placements[r2];
      if (r2 == r1 || p2.heap != p1.heap || uses[r2].empty()) continue;
      if (p1.offset >= p2.offset + p2.size || p2.offset >= p1.offset + p1.size) continue;
      for (const auto& a : uses[r1])
        for (const auto& b : uses[r2])
          if (a.pos < b.pos && other(a.pos, b.pos)) need(a, b, static_cast<int>(r2));
    }
  }
  for (auto& c : q.cross) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  return needs;
}

// Per position, one wait: what it needs less what an earlier wait on its queue already covers
// (per stage, the latest position waited for); waiting for a later pass of the other queue
// covers its earlier ones. The first compute pass also waits for the main pass before it (or the
// frame's first, empty, main batch), which follows the previous frame's join.
std::vector<Need> reduce_waits(const QueuePlan& q, std::vector<std::vector<Need>>& needs) {
  std::vector<Need> wait_at(q.queue_of.size());
  std::array<std::array<int, kStageBits>, 2> covered{};
  for (auto& c : covered) c.fill(-2);
  const int all_bit = std::countr_zero(static_cast<std::uint32_t>(kStageAllCommands));
  bool seen_compute = false;
  int last_main = -1;
  for (std::size_t pos = 0; pos < q.queue_of.size(); ++pos) {
    const SubmitQueue sq = q.queue_of[pos];
    auto& list = needs[pos];
    if (sq == SubmitQueue::compute && !seen_compute) list.push_back({last_main, kStageComputeShader | kStageTransfer});
    seen_compute = seen_compute || sq == SubmitQueue::compute;
    if (sq == SubmitQueue::main) last_main = static_cast<int>(pos);
    auto& cov = covered[static_cast<std::size_t>(sq)];
    Need w;
    for (const auto& nd : list)
      for (auto m = static_cast<std::uint32_t>(nd.stages); m != 0; m &= m - 1) {
        const int s = std::countr_zero(m);
        if (std::max(cov[static_cast<std::size_t>(s)], cov[static_cast<std::size_t>(all_bit)]) >= nd.after) continue;
        w.after = std::max(w.after, nd.after);
        w.stages |= StageMask{1u << s};
      }
    if (w.after < -1) continue;
    if (w.stages & kStageAllCommands) w.stages = kStageAllCommands;
    for (auto m = static_cast<std::uint32_t>(w.stages); m != 0; m &= m - 1)
      cov[static_cast<std::size_t>(std::countr_zero(m))] = w.after;
    wait_at[pos] = w;
  }
  return wait_at;
}

// Batches: runs of one queue, cut also after each pass the other queue waits for (so that a wait
// holds for that pass, not for the passes after it), framed by a main batch at each end. Each
// batch waits once: for the latest batch its passes wait for, at the union of their stages; the
// last one (the join) for the last compute batch at every stage.
void cut_batches(QueuePlan& q, const std::vector<Need>& wait_at) {
  const int n = static_cast<int>(q.queue_of.size());
  std::vector<unsigned char> waited(q.queue_of.size(), 0);
  for (const auto& w : wait_at)
    if (w.after >= 0) waited[static_cast<std::size_t>(w.after)] = 1;
  if (q.queue_of.front() == SubmitQueue::compute) q.batches.push_back({SubmitQueue::main, 0, 0, {}, false});
  for (int pos = 0; pos < n; ++pos) {
    const SubmitQueue sq = q.queue_of[static_cast<std::size_t>(pos)];
    if (q.batches.empty() || q.batches.back().queue != sq || (pos > 0 && waited[static_cast<std::size_t>(pos - 1)]))
      q.batches.push_back({sq, pos, pos + 1, {}, false});
    else
      q.batches.back().end = pos + 1;
  }
  q.batches.push_back({SubmitQueue::main, n, n, {}, false});
  int last_compute = -1;
  for (std::size_t bi = 0; bi < q.batches.size(); ++bi) {
    auto& batch = q.batches[bi];
    if (batch.queue == SubmitQueue::compute) last_compute = static_cast<int>(bi);
    QueueWait w{-1, kStageNone};
    for (int pos = batch.first; pos < batch.end; ++pos) {
      const auto& wa = wait_at[static_cast<std::size_t>(pos)];
      if (wa.after < -1) continue;
      w.batch = std::max(w.batch, wa.after < 0 ? 0 : q.batch_of(wa.after));
      w.stages |= wa.stages;
    }
    if (bi + 1 == q.batches.size() && last_compute >= 0) w = {last_compute, kStageAllCommands};
    if (w.batch < 0) continue;
    if (w.stages & kStageAllCommands) w.stages = kStageAllCommands;
    batch.waits.push_back(w);
    q.batches[static_cast<std::size_t>(w.batch)].signals = true;
  }
}

}  // namespace

int QueuePlan::batch_of(int pos) const {
  // The batch whose range holds pos; empty batches hold none.
  const auto it = std::upper_bound(batches.begin(), batches.end(), pos,
                                   [](int p, const SubmitBatch& b) { return p < b.end; });
  return it == batches.end() ? -1 : static_cast<int>(it - batches.begin());
}

int QueuePlan::wait_count() const {
  int n = 0;
  for (const auto& b : batches) n += static_cast<int>(b.waits.size());
  return n;
}

bool QueuePlan::crosses(int pos, int physical) const {
  if (pos < 0 || static_cast<std::size_t>(pos) >= cross.size()) return false;
  const auto& c = cross[static_cast<std::size_t>(pos)];
  return std::binary_search(c.begin(), c.end(), physical);
}

Barrier for_queue(Barrier b, SubmitQueue queue, bool cross) {
  if (queue == SubmitQueue::compute) {
    const StageMask kept = b.src_stages & kComputeQueueStages;
    cross = cross || kept != b.src_stages;
    b.src_stages = kept;
    b.src_access &= kAccessShaderSampledRead | kAccessShaderStorageRead | kAccessShaderStorageWrite |
                    kAccessTransferRead | kAccessTransferWrite | kAccessMemoryRead | kAccessMemoryWrite;
  }
  if (cross) b.src_stages |= b.dst_stages == kStageNone ? kStageAllCommands : b.dst_stages;
  return b;
}

QueuePlan plan_queues(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                      const MemoryPlan& mem, const BarrierPlan& barriers,
                      const std::vector<unsigned char>& conditional) {
  QueuePlan q;
  const bool any = std::any_of(order.begin(), order.end(),
                               [&](int p) { return g.passes[static_cast<std::size_t>(p)].async_compute; });
  if (!any) return q;
  q.queue_of.resize(order.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos)
    q.queue_of[pos] = g.passes[static_cast<std::size_t>(order[pos])].async_compute ? SubmitQueue::compute
                                                                                   : SubmitQueue::main;
  auto uses = uses_of(g, order, life);
  for (std::size_t r = 0; r < uses.size(); ++r) {
    const Layout initial = r < barriers.initial_layout.size() ? barriers.initial_layout[r] : Layout::undefined;
    mark_transitions(uses[r], initial, conditional);
  }
  auto needs = cross_queue_needs(q, uses, mem);
  cut_batches(q, reduce_waits(q, needs));
  // Resources touched on both queues, by logical resource (every copy of a history resource).
  std::vector<unsigned char> on(g.resources.size(), 0);
  for (std::size_t r = 0; r < uses.size(); ++r)
    for (const auto& u : uses[r])
      on[static_cast<std::size_t>(life.phys[r].logical)] |= static_cast<unsigned char>(
          q.queue_of[static_cast<std::size_t>(u.pos)] == SubmitQueue::compute ? 2u : 1u);
  for (std::size_t l = 0; l < on.size(); ++l)
    if (on[l] == 3) q.shared.push_back(static_cast<int>(l));
  return q;
}

}  // namespace fg
