#pragma once
// An independent checker for the cross-queue part of a plan (QueuePlan), used by test_queues.cpp.
// It does not use the compiler's own dependency derivation: it works from the passes' accesses,
// the memory plan and the barriers the plans record (every frame's plan a graph with cached
// resources can record), and finds for itself which pairs of passes on different queues depend on
// each other. It reports:
//  - a batch list that is not the schedule in order, a pass on the wrong queue, a wait for a batch
//    on the same queue or a later one, a waited batch that does not signal;
//  - a pair of passes on different queues touching the same resource with a write, a layout
//    transition (a barrier of any plan that changes its layout before either) or two layouts, or
//    overlapping memory of two resources, where no wait on the later pass's queue, at or before
//    its batch, is for a batch at or after the earlier pass's, at stages covering the later
//    pass's stages (no read before its cross-queue writer signals);
//  - a barrier, as recorded on its queue (fg::for_queue), after such a dependency whose source
//    stages miss the stages of the wait that orders it (a layout transition not chained after
//    the semaphore), or that names stages or accesses a compute-only queue lacks;
//  - a resource touched on both queues that is not shared concurrently (with exclusive sharing
//    it would need a release/acquire pair, which the plan does not carry);
//  - a frame whose last batch is not a main batch waiting for the last compute batch at all
//    stages, or whose first compute batch waits for no main batch (frames overlapping across queues).

#include <algorithm>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"

namespace fg::test {

class QueueChecker {
 public:
  explicit QueueChecker(const CompiledGraph& plan) : plan_(plan), q_(plan.queues) {}

  std::vector<std::string> run() {
    if (!q_.any()) {
      for (int p : plan_.order)
        if (plan_.graph.passes[static_cast<std::size_t>(p)].async_compute)
          error("pass " + pass_name(p) + " is on the compute queue but the plan has one queue");
      return errors_;
    }
    if (!check_structure()) return errors_;
    collect_uses();
    const auto variants = barrier_variants();
    mark_transitions(variants);
    check_dependencies(variants);
    check_sharing();
    check_frame_edges();
    return errors_;
  }

 private:
  struct Use {
    int pos;
    Layout layout;
    StageMask stages;
    bool write;
  };

  std::string pass_name(int decl) const { return "'" + plan_.graph.passes[static_cast<std::size_t>(decl)].name.str() + "'"; }
  std::string at(int pos) const { return pass_name(plan_.order[static_cast<std::size_t>(pos)]); }
  std::string phys_name(int r) const { return "'" + plan_.lifetimes.phys[static_cast<std::size_t>(r)].name.str() + "'"; }
  void error(std::string s) { errors_.push_back(std::move(s)); }
  SubmitQueue queue_at(int pos) const {
    return plan_.graph.passes[static_cast<std::size_t>(plan_.order[static_cast<std::size_t>(pos)])].async_compute
               ? SubmitQueue::compute
               : SubmitQueue::main;
  }

  bool check_structure() {
    const int n = static_cast<int>(plan_.order.size());
    const auto& bs = q_.batches;
    if (q_.queue_of.size() != plan_.order.size()) {
      error("queue_of has " + std::to_string(q_.queue_of.size()) + " entries for " + std::to_string(n) + " passes");
      return false;
    }
    if (bs.size() < 2 || bs.front().queue != SubmitQueue::main || bs.back().queue != SubmitQueue::main) {
      error("the batches must start and end on the main queue");
      return false;
    }
    batch_of_.assign(plan_.order.size(), -1);
    int next = 0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
      if (bs[b].first != next || bs[b].end < bs[b].first) {
        error("batch " + std::to_string(b) + " does not start where the previous one ended");
        return false;
      }
      next = bs[b].end;
      for (int pos = bs[b].first; pos < bs[b].end; ++pos) {
        batch_of_[static_cast<std::size_t>(pos)] = static_cast<int>(b);
        if (queue_at(pos) != bs[b].queue || q_.queue_of[static_cast<std::size_t>(pos)] != bs[b].queue)
          error("pass " + at(pos) + " is in a batch of the wrong queue");
      }
      for (const auto& w : bs[b].waits) {
        if (w.batch < 0 || w.batch >= static_cast<int>(b) || bs[static_cast<std::size_t>(w.batch)].queue == bs[b].queue) {
          error("batch " + std::to_string(b) + " waits for batch " + std::to_string(w.batch) +
                ", which is not an earlier batch of the other queue");
          return false;
        }
        if (!bs[static_cast<std::size_t>(w.batch)].signals)
          error("batch " + std::to_string(w.batch) + " is waited for but does not signal");
        const StageMask allowed = bs[b].queue == SubmitQueue::compute ? kComputeQueueStages : ~StageMask{0};
        if (w.stages == kStageNone || (w.stages & ~allowed))
          error("batch " + std::to_string(b) + " waits at stages its queue lacks: " + stage_names(w.stages));
      }
    }
    if (next != n) {
      error("the batches end at " + std::to_string(next) + " of " + std::to_string(n) + " positions");
      return false;
    }
    return true;
  }

  // Per physical resource, the passes' merged uses in schedule order.
  void collect_uses() {
    const auto& g = plan_.graph;
    uses_.assign(plan_.lifetimes.phys.size(), {});
    for (std::size_t pos = 0; pos < plan_.order.size(); ++pos) {
      const auto& rp = g.passes[static_cast<std::size_t>(plan_.order[pos])];
      for (int w = 0; w < 2; ++w)
        for (const auto& a : w ? rp.writes : rp.reads) {
          const int r = plan_.lifetimes.physical_of(a);
          if (r < 0) continue;
          const bool image = g.resources[static_cast<std::size_t>(a.resource)].kind == ResourceKind::texture;
          const AccessState s = access_state(a.access, rp.queue, image);
          auto& list = uses_[static_cast<std::size_t>(r)];
          if (!list.empty() && list.back().pos == static_cast<int>(pos)) {
            list.back().stages |= s.stages;
            list.back().write = list.back().write || w == 1;
            if (list.back().layout != s.layout) list.back().layout = Layout::depth_attachment;
          } else {
            list.push_back({static_cast<int>(pos), s.layout, s.stages, w == 1});
          }
        }
    }
  }

  // Every plan a frame may record: every stale set when there are few cached resources, else the
  // two extremes.
  std::vector<BarrierPlan> barrier_variants() const {
    std::vector<BarrierPlan> v;
    if (!plan_.conditional.any()) {
      v.push_back(plan_.barriers);
      return v;
    }
    const std::size_t k = plan_.conditional.cached.size();
    if (k <= 4) {
      for (std::size_t mask = 0; mask < (std::size_t{1} << k); ++mask) {
        std::vector<unsigned char> stale(k);
        for (std::size_t i = 0; i < k; ++i) stale[i] = (mask >> i) & 1;
        v.push_back(barriers_for(plan_, stale));
      }
    } else {
      v.push_back(plan_.barriers);
      v.push_back(plan_.steady);
    }
    return v;
  }

  // (resource, position) pairs where some plan's barrier changes the resource's layout.
  void mark_transitions(const std::vector<BarrierPlan>& variants) {
    transition_.assign(plan_.lifetimes.phys.size(), std::vector<unsigned char>(plan_.order.size(), 0));
    for (const auto& bp : variants)
      for (std::size_t pos = 0; pos < plan_.order.size(); ++pos)
        for (const auto& b : bp.before_pass[pos])
          if (b.old_layout != b.new_layout) transition_[static_cast<std::size_t>(b.resource)][pos] = 1;
  }

  // The wait that orders `later`'s stages after batch `after_batch` of the other queue: on
  // later's queue, at or before its batch, for a batch at or after it. Its stages, or none.
  StageMask ordering_wait(int after_batch, int later_pos, StageMask stages) const {
    const int lb = batch_of_[static_cast<std::size_t>(later_pos)];
    const SubmitQueue lq = q_.batches[static_cast<std::size_t>(lb)].queue;
    StageMask covered = kStageNone, waits = kStageNone;
    for (int b = 0; b <= lb; ++b) {
      const auto& batch = q_.batches[static_cast<std::size_t>(b)];
      if (batch.queue != lq) continue;
      for (const auto& w : batch.waits)
        if (w.batch >= after_batch) {
          covered |= (w.stages & kStageAllCommands) ? ~StageMask{0} : w.stages;
          waits |= w.stages;
        }
    }
    const StageMask need = stages == kStageNone ? kStageAllCommands : stages;
    if ((need & covered) != need && !(covered & kStageAllCommands)) return kStageNone;
    return waits;
  }

  void depends(int r_later, const Use& a, const Use& b, const std::vector<BarrierPlan>& variants, const char* why) {
    const StageMask waits = ordering_wait(batch_of_[static_cast<std::size_t>(a.pos)], b.pos, b.stages);
    if (waits == kStageNone) {
      error("pass " + at(b.pos) + " (" + (q_.queue_of[static_cast<std::size_t>(b.pos)] == SubmitQueue::compute ? "compute" : "main") +
            " queue) uses " + phys_name(r_later) + " after pass " + at(a.pos) + " on the other queue (" + why +
            ") with no semaphore wait covering " + stage_names(b.stages));
      return;
    }
    // The barriers before b on that resource, as recorded on b's queue, must chain after the wait.
    const SubmitQueue lq = q_.queue_of[static_cast<std::size_t>(b.pos)];
    for (const auto& bp : variants)
      for (const auto& bar : bp.before_pass[static_cast<std::size_t>(b.pos)]) {
        if (bar.resource != r_later) continue;
        const Barrier rec = for_queue(bar, lq, q_.crosses(b.pos, r_later));
        const StageMask chain = (waits & kStageAllCommands) ? ~StageMask{0} : waits;
        if (!(rec.src_stages & (chain | kStageAllCommands)))
          error("the barrier on " + phys_name(r_later) + " before " + at(b.pos) + " does not chain after the wait (src " +
                stage_names(rec.src_stages) + ", wait " + stage_names(waits) + ")");
      }
  }

  void check_dependencies(const std::vector<BarrierPlan>& variants) {
    const auto other = [&](int x, int y) {
      return q_.queue_of[static_cast<std::size_t>(x)] != q_.queue_of[static_cast<std::size_t>(y)];
    };
    for (std::size_t r = 0; r < uses_.size(); ++r) {
      const auto& list = uses_[r];
      for (std::size_t j = 0; j < list.size(); ++j)
        for (std::size_t i = 0; i < j; ++i) {
          const auto &a = list[i], &b = list[j];
          if (!other(a.pos, b.pos)) continue;
          const bool tr = transition_[r][static_cast<std::size_t>(a.pos)] || transition_[r][static_cast<std::size_t>(b.pos)];
          if (a.write || b.write)
            depends(static_cast<int>(r), a, b, variants, "a write");
          else if (tr)
            depends(static_cast<int>(r), a, b, variants, "a layout transition");
          else if (a.layout != b.layout)
            depends(static_cast<int>(r), a, b, variants, "two layouts");
        }
    }
    const auto& pl = plan_.memory.placements;
    for (std::size_t r1 = 0; r1 < uses_.size(); ++r1)
      for (std::size_t r2 = 0; r2 < uses_.size(); ++r2) {
        if (r1 == r2 || pl[r1].heap < 0 || pl[r1].heap != pl[r2].heap) continue;
        if (pl[r1].offset + pl[r1].size <= pl[r2].offset || pl[r2].offset + pl[r2].size <= pl[r1].offset) continue;
        for (const auto& a : uses_[r1])
          for (const auto& b : uses_[r2])
            if (a.pos < b.pos && other(a.pos, b.pos)) depends(static_cast<int>(r2), a, b, variants, "shared memory");
      }
    // Every barrier a compute batch records must name only what that queue has.
    for (const auto& bp : variants)
      for (std::size_t pos = 0; pos < plan_.order.size(); ++pos) {
        const SubmitQueue sq = q_.queue_of[pos];
        for (const auto& bar : bp.before_pass[pos]) {
          const Barrier rec = for_queue(bar, sq, q_.crosses(static_cast<int>(pos), bar.resource));
          if (sq == SubmitQueue::compute &&
              ((rec.src_stages | rec.dst_stages) & ~kComputeQueueStages ||
               (rec.src_access | rec.dst_access) & (kAccessColorAttachmentRead | kAccessColorAttachmentWrite |
                                                    kAccessDepthStencilRead | kAccessDepthStencilWrite)))
            error("the barrier on " + phys_name(bar.resource) + " before " + at(static_cast<int>(pos)) +
                  " names stages or accesses the compute queue lacks");
        }
      }
  }

  void check_sharing() {
    std::vector<int> on(plan_.graph.resources.size(), 0);
    for (std::size_t r = 0; r < uses_.size(); ++r)
      for (const auto& u : uses_[r])
        on[static_cast<std::size_t>(plan_.lifetimes.phys[r].logical)] |=
            queue_at(u.pos) == SubmitQueue::compute ? 2 : 1;
    for (std::size_t l = 0; l < on.size(); ++l) {
      const bool listed = std::find(q_.shared.begin(), q_.shared.end(), static_cast<int>(l)) != q_.shared.end();
      if (on[l] == 3 && !listed)
        error("'" + plan_.graph.resources[l].name.str() +
              "' is used on both queues but is not shared concurrently (no release/acquire pair either)");
    }
  }

  void check_frame_edges() {
    const auto& bs = q_.batches;
    int first_compute = -1, last_compute = -1;
    for (std::size_t b = 0; b < bs.size(); ++b)
      if (bs[b].queue == SubmitQueue::compute) {
        if (first_compute < 0) first_compute = static_cast<int>(b);
        last_compute = static_cast<int>(b);
      }
    if (last_compute < 0) return;
    const auto& tail = bs.back();
    const bool joined = std::any_of(tail.waits.begin(), tail.waits.end(), [&](const QueueWait& w) {
      return w.batch >= last_compute && (w.stages & kStageAllCommands);
    });
    if (!joined) error("the frame's last batch does not wait for the compute queue's last batch at all stages");
    const auto& fc = bs[static_cast<std::size_t>(first_compute)];
    StageMask covered = kStageNone;
    for (const auto& w : fc.waits) covered |= w.stages;
    if (!(covered & kStageAllCommands) && (covered & (kStageComputeShader | kStageTransfer)) != (kStageComputeShader | kStageTransfer))
      error("the first compute batch does not wait for the frame's main queue at every compute-queue stage");
  }

  const CompiledGraph& plan_;
  const QueuePlan& q_;
  std::vector<int> batch_of_;
  std::vector<std::vector<Use>> uses_;
  std::vector<std::vector<unsigned char>> transition_;
  std::vector<std::string> errors_;
};

}  // namespace fg::test
