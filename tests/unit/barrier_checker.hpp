#pragma once
// A brute-force checker for barrier plans, used by test_barriers.cpp: it replays every physical
// resource's accesses in schedule order through the emitted barriers and reports what is wrong.
//
// The model, per physical resource: a list of hazards (the last write or layout
// transition, and the reads since). A barrier orders a hazard before its dst stages when its src
// stages cover the hazard's stages, or chain through stages an earlier barrier already ordered
// after it (Vulkan's execution dependency chains). A write's results become available when a
// barrier covering its stages names its access bits, and visible to the barrier's dst stages and
// accesses once available. A read needs the last write ordered before and visible to its stages; a
// write or a layout transition needs every hazard ordered before it. Memory handed over from
// another resource starts from that resource's hazards, in UNDEFINED, with aliasing=true.
//
// A plan with conditional passes (cached resources) is checked as frames of either kind chain:
// the plan where every pass runs and the steady plan where the conditional ones are skipped, each
// after a frame of either kind. A cached resource starts from the first frame (in the plans'
// initial layout, its contents not mattering until written) and is replayed through the frames
// before the checked one. A transient's memory nobody used earlier in the checked frame waits
// for the previous frame's last user of it under that frame's plan; the planner, not knowing
// which plan that was, marks it aliased when any other resource is placed there.

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/core/plan.hpp"

namespace fg::test {

inline constexpr AccessMask kWriteBits = kAccessShaderStorageWrite | kAccessColorAttachmentWrite |
                                         kAccessDepthStencilWrite | kAccessTransferWrite | kAccessMemoryWrite;
inline constexpr int kStageCount = 8;

struct Hazard {
  StageMask stages = kStageNone;
  AccessMask writes = kAccessNone;  // write bits that must be made available
  bool write = false;               // a write or transition (reads must be ordered after it and see it)
  StageMask ordered = kStageNone;   // stages of later work already ordered after it
  bool available = false;
};

struct ReadSeen {
  Layout layout;
  StageMask stages;
  AccessMask access;
};

struct ResState {
  Layout layout = Layout::undefined;
  std::vector<Hazard> hazards;
  std::array<AccessMask, kStageCount> visible{};
  bool must_see = false;        // the contents matter: reads must see the last write
  std::vector<ReadSeen> reads;  // since the last write or transition
};

struct Use {
  int pos;
  AccessState need;
  bool write;
};

inline Layout merge_layout(Layout a, Layout b) {
  if (a == b) return a;
  const auto depth = [](Layout l) { return l == Layout::depth_attachment || l == Layout::depth_read_only; };
  if (depth(a) && depth(b)) return Layout::depth_attachment;
  return b;
}

struct Link {
  bool all_ordered = true;
  bool writes_available = true;
};

class BarrierChecker {
 public:
  explicit BarrierChecker(const CompiledGraph& plan) : plan_(plan), n_(plan.lifetimes.phys.size()) {}

  std::vector<std::string> run() {
    if (!plan_.conditional.any()) {
      View full = make_view(plan_.barriers, {});
      if (!errors_.empty()) return errors_;
      find_predecessors(full, full);
      keep_predecessors(full);
      check_frame(full, full);
      return errors_;
    }
    const std::vector<unsigned char> all(plan_.conditional.cached.size(), 1), none(all.size(), 0);
    View full = make_view(plan_.barriers, plan_.conditional.skipped(plan_.order, all));
    View steady = make_view(plan_.steady, plan_.conditional.skipped(plan_.order, none));
    if (!errors_.empty()) return errors_;
    for (View* q : {&full, &steady})
      for (View* p : {&full, &steady}) {
        prefix_ = std::string(q == &full ? "[every pass runs" : "[steady") + ", after a" +
                  (p == &full ? " frame where every pass runs] " : " steady frame] ");
        find_predecessors(*q, *p);
        if (q == &full && p == &full) keep_predecessors(full);
        check_frame(*q, *p, &full);
      }
    prefix_.clear();
    return errors_;
  }

  const std::vector<std::vector<int>>& predecessors() const { return preds_; }

 private:
  // One plan's view of the frame: which positions it skips, its uses and barriers per resource,
  // the lifetimes they give, and the end-of-frame states of its transients and history copies.
  struct View {
    const BarrierPlan* bp = nullptr;
    std::vector<unsigned char> skip;
    std::vector<std::vector<Use>> uses;
    std::vector<std::vector<std::pair<int, Barrier>>> at;
    std::vector<std::pair<int, int>> iv;
    std::vector<std::vector<std::pair<int, bool>>> preds;  // (resource, used it last frame rather than this one)
    std::vector<unsigned char> alias_expected;
    std::vector<ResState> final_state;
  };

  View make_view(const BarrierPlan& bp, std::vector<unsigned char> skip) {
    View v;
    v.bp = &bp;
    v.skip = std::move(skip);
    view_ = &v;
    if (!collect_uses() || !collect_barriers()) return v;
    v.iv = intervals();
    // End-of-frame states, frame_end barriers included: what later occupants of the same memory
    // wait for, and what a history copy carries into the next frame. After a frame_end barrier
    // the engine's use sits in its dst stages, so next frame chains through them.
    v.final_state.assign(n_, {});
    for (std::size_t i = 0; i < n_; ++i) {
      const auto role = phys(i).role;
      if (role == Role::imported || role == Role::history_prev || role == Role::cached) continue;
      v.final_state[i] = with_frame_end(i, simulate(i, fresh(i), false));
    }
    // Older copies by age: each starts as the copy a frame younger ended.
    for (int age = 1; age <= static_cast<int>(kMaxHistoryDepth); ++age)
      for (std::size_t i = 0; i < n_; ++i)
        if (phys(i).role == Role::history_prev && phys(i).age == age)
          v.final_state[i] = simulate(i, prev_start(i, v.final_state), false);
    view_ = nullptr;
    return v;
  }

  // A cached resource as the first frame leaves it to the full plan: in its initial layout, with
  // contents that do not matter until written.
  ResState cached_first(std::size_t i) const {
    ResState s = fresh(i);
    if (image(i)) s.layout = plan_.barriers.initial_layout[i];
    return s;
  }

  // Checks frame `q` after a frame of plan `p` (`full` the plan where every pass runs, which the
  // first frame is).
  void check_frame(View& q, View& p, View* full = nullptr) {
    if (q.bp->initial_layout.size() != n_) {
      error("initial_layout is not parallel to the physical resources");
      return;
    }
    for (std::size_t i = 0; i < n_; ++i) {
      ResState st;
      switch (phys(i).role) {
        case Role::imported:
          st = imported_start(i);
          break;
        case Role::history_prev:
          st = prev_start(i, p.final_state);
          break;
        case Role::cached:
          st = cached_first(i);
          view_ = full;
          st = with_frame_end(i, simulate(i, st, false));
          if (&p != full) {
            view_ = &p;
            st = with_frame_end(i, simulate(i, st, false));
          }
          break;
        default:
          st = fresh(i);
          for (const auto& [k, last_frame] : q.preds[i])
            for (const auto& h : (last_frame ? p : q).final_state[static_cast<std::size_t>(k)].hazards)
              st.hazards.push_back(h);
          break;
      }
      view_ = &q;
      if (q.bp->initial_layout[i] != st.layout)
        error(name(i) + ": initial layout " + std::string(to_string(q.bp->initial_layout[i])) + ", expected " +
              std::string(to_string(st.layout)));
      check_aliasing_flags(i);
      const ResState end = simulate(i, st, true);
      check_frame_end(i, end);
    }
    for (const auto& b : q.bp->frame_end)
      if (b.resource < 0 || b.resource >= static_cast<int>(n_)) error("frame_end barrier for unknown resource");
    view_ = nullptr;
  }
  const PhysicalResource& phys(std::size_t i) const { return plan_.lifetimes.phys[i]; }
  const ResolvedResource& logical(std::size_t i) const {
    return plan_.graph.resources[static_cast<std::size_t>(phys(i).logical)];
  }
  bool image(std::size_t i) const { return logical(i).kind == ResourceKind::texture; }
  std::string name(std::size_t i) const { return phys(i).name; }
  std::string at(int pos) const {
    return "before '" + plan_.graph.passes[static_cast<std::size_t>(plan_.order[static_cast<std::size_t>(pos)])].name +
           "' (position " + std::to_string(pos) + ")";
  }
  void error(std::string s) {
    if (!quiet_ && errors_.size() < 30) errors_.push_back(prefix_ + std::move(s));
  }

  void keep_predecessors(const View& v) {
    preds_.assign(n_, {});
    for (std::size_t i = 0; i < n_; ++i)
      for (const auto& [k, last_frame] : v.preds[i])
        if (std::find(preds_[i].begin(), preds_[i].end(), k) == preds_[i].end()) preds_[i].push_back(k);
  }

  bool collect_uses() {
    auto& uses_ = view_->uses;
    uses_.assign(n_, {});
    for (std::size_t pos = 0; pos < plan_.order.size(); ++pos) {
      if (!view_->skip.empty() && view_->skip[pos]) continue;
      const auto& rp = plan_.graph.passes[static_cast<std::size_t>(plan_.order[pos])];
      auto add = [&](const ResolvedAccess& a, bool write) {
        const int pi = plan_.lifetimes.physical_of(a);
        if (pi < 0 || pi >= static_cast<int>(n_)) {
          error("pass '" + rp.name + "' uses a resource with no physical copy");
          return;
        }
        const AccessState s = access_state(a.access, rp.queue, image(static_cast<std::size_t>(pi)));
        auto& list = uses_[static_cast<std::size_t>(pi)];
        if (!list.empty() && list.back().pos == static_cast<int>(pos)) {
          auto& m = list.back();
          m.need.layout = merge_layout(m.need.layout, s.layout);
          m.need.stages |= s.stages;
          m.need.access |= s.access;
          m.write = m.write || write;
        } else {
          list.push_back({static_cast<int>(pos), s, write});
        }
      };
      for (const auto& a : rp.reads) add(a, false);
      for (const auto& a : rp.writes) add(a, true);
    }
    return errors_.empty();
  }

  bool collect_barriers() {
    const auto& before = view_->bp->before_pass;
    const auto& uses_ = view_->uses;
    auto& at_ = view_->at;
    if (before.size() != plan_.order.size()) {
      error("before_pass has " + std::to_string(before.size()) + " lists for " + std::to_string(plan_.order.size()) +
            " passes");
      return false;
    }
    at_.assign(n_, {});
    for (std::size_t pos = 0; pos < before.size(); ++pos) {
      for (const auto& b : before[pos]) {
        if (b.resource < 0 || b.resource >= static_cast<int>(n_)) {
          error("barrier " + at(static_cast<int>(pos)) + " names physical resource " + std::to_string(b.resource));
          continue;
        }
        const auto& list = uses_[static_cast<std::size_t>(b.resource)];
        const bool used =
            std::any_of(list.begin(), list.end(), [&](const Use& u) { return u.pos == static_cast<int>(pos); });
        if (!used)
          error("barrier for '" + name(static_cast<std::size_t>(b.resource)) + "' " + at(static_cast<int>(pos)) +
                ", which does not use it");
        at_[static_cast<std::size_t>(b.resource)].emplace_back(static_cast<int>(pos), b);
      }
    }
    return errors_.empty();
  }

  // Placement intervals: outputs and exported transients hold their memory all frame. A plan
  // that skips passes has the intervals of the uses it keeps; {-1, -1}: it uses the resource not
  // at all (and a skip-free plan takes the lifetimes the compiler gave).
  std::vector<std::pair<int, int>> intervals() const {
    int end = 0;
    for (const auto& p : plan_.lifetimes.phys) end = std::max(end, p.last_use);
    const bool skipping = plan_.conditional.any();
    std::vector<std::pair<int, int>> iv;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& r = logical(i);
      const auto& u = view_->uses[i];
      if (phys(i).role == Role::transient && (r.output || r.exported))
        iv.emplace_back(0, end);
      else if (!skipping)
        iv.emplace_back(phys(i).first_use, phys(i).last_use);
      else if (u.empty())
        iv.emplace_back(-1, -1);
      else
        iv.emplace_back(u.front().pos, phys(i).role == Role::history_current ? end : u.back().pos);
    }
    return iv;
  }

  // For each byte of a resource's memory in frame `q`, the resource that used it last: earlier
  // this frame in the same heap, or else at the end of the previous frame, of plan `p` (the
  // partner slot for history slots).
  void find_predecessors(View& q, const View& p) {
    auto& preds = q.preds;
    preds.assign(n_, {});
    q.alias_expected.assign(n_, 0);
    const auto& mem = plan_.memory;
    const auto& iv = q.iv;
    const bool skipping = plan_.conditional.any();
    const auto add = [&](std::size_t i, int j, bool last_frame) {
      const std::pair<int, bool> e{j, last_frame};
      if (std::find(preds[i].begin(), preds[i].end(), e) == preds[i].end()) preds[i].push_back(e);
      if (j != static_cast<int>(i)) q.alias_expected[i] = 1;
    };
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& pi = mem.placements[i];
      if (pi.heap < 0 || phys(i).role == Role::history_prev || phys(i).role == Role::cached) continue;
      if (skipping && iv[i].first < 0) continue;
      const int heap = pi.heap;
      const int partner = mem.heaps[static_cast<std::size_t>(heap)].partner;
      const int last_frame_heap = partner >= 0 ? partner : heap;
      std::vector<std::uint64_t> cuts{pi.offset, pi.offset + pi.size};
      for (std::size_t j = 0; j < n_; ++j) {
        const auto& pj = mem.placements[j];
        if (pj.heap != heap && pj.heap != last_frame_heap) continue;
        for (std::uint64_t c : {pj.offset, pj.offset + pj.size})
          if (c > pi.offset && c < pi.offset + pi.size) cuts.push_back(c);
      }
      std::sort(cuts.begin(), cuts.end());
      cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const std::uint64_t a = cuts[k], b = cuts[k + 1];
        auto covers = [&](std::size_t j) {
          const auto& pj = mem.placements[j];
          return pj.offset <= a && b <= pj.offset + pj.size;
        };
        int best = -1;
        for (std::size_t j = 0; j < n_; ++j) {
          if (j == i || mem.placements[j].heap != heap || !covers(j) || iv[j].first < 0 || iv[j].second >= iv[i].first)
            continue;
          if (best < 0 || iv[j].first > iv[static_cast<std::size_t>(best)].first) best = static_cast<int>(j);
        }
        if (best >= 0) {
          add(i, best, false);
          continue;
        }
        for (std::size_t j = 0; j < n_; ++j) {
          if (mem.placements[j].heap != last_frame_heap || !covers(j) || (skipping && p.iv[j].first < 0)) continue;
          if (best < 0 || p.iv[j].first > p.iv[static_cast<std::size_t>(best)].first) best = static_cast<int>(j);
        }
        if (best >= 0) add(i, best, true);
        // Not knowing the previous frame's plan, the planner hands memory over from anything
        // placed there.
        if (skipping)
          for (std::size_t j = 0; j < n_; ++j) {
            const auto& pj = mem.placements[j];
            if (j != i && pj.heap == last_frame_heap && phys(j).role != Role::cached &&
                pj.offset < pi.offset + pi.size && pi.offset < pj.offset + pj.size)
              q.alias_expected[i] = 1;
          }
      }
    }
  }

  ResState fresh(std::size_t i) const {
    ResState s;
    s.layout = image(i) ? Layout::undefined : Layout::none;
    return s;
  }

  ResState imported_start(std::size_t i) const {
    const auto& r = logical(i);
    ResState s = fresh(i);
    const bool keep = r.keep_contents && r.entry.layout != Layout::none;
    if (image(i)) s.layout = keep ? r.entry.layout : Layout::undefined;
    if (r.entry.stages != kStageNone) {
      const AccessMask w = r.entry.access & kWriteBits;
      s.hazards.push_back({r.entry.stages, w, w != 0, kStageNone, false});
      s.must_see = keep && w != 0;
    }
    return s;
  }

  // Last frame's copy one frame younger (the current copy for `@prev`) as the frame left it (final
  // states include the frame_end barrier). Found by name and age, not by the plan's index order.
  ResState prev_start(std::size_t i, const std::vector<ResState>& final_state) {
    const int logical = phys(i).logical;
    for (std::size_t j = 0; j < n_; ++j)
      if (phys(j).logical == logical && phys(j).age + 1 == phys(i).age &&
          (phys(j).role == Role::history_current || phys(j).role == Role::history_prev))
        return final_state[j];
    error("history copy " + std::string(phys(i).name) + " has no copy one frame younger");
    return fresh(i);
  }

  ResState with_frame_end(std::size_t i, ResState st) {
    for (const auto& b : view_->bp->frame_end)
      if (b.resource == static_cast<int>(i)) apply(i, st, b, false, "at frame end");
    return st;
  }

  static std::string hazards_text(const std::vector<Hazard>& hs) {
    std::string s;
    for (const auto& h : hs)
      s += std::string(h.write ? "write" : "read") + " in " + stage_names(h.stages) + " (ordered before " +
           stage_names(h.ordered) + ") ";
    return s;
  }

  static void mark_visible(ResState& st, StageMask stages, AccessMask access) {
    for (int s = 0; s < kStageCount; ++s)
      if (stages & (1u << s)) st.visible[static_cast<std::size_t>(s)] |= access;
  }

  Link apply(std::size_t i, ResState& st, const Barrier& b, bool check, const std::string& where) {
    Link link;
    const std::vector<Hazard> before = st.hazards;
    if (check && b.old_layout != st.layout)
      error(name(i) + " " + where + ": barrier from " + std::string(to_string(b.old_layout)) + " but it is in " +
            std::string(to_string(st.layout)));
    if (check && !image(i) && (b.old_layout != Layout::none || b.new_layout != Layout::none))
      error(name(i) + " " + where + ": a buffer barrier with a layout");
    bool write_ordered = true;
    for (auto& h : st.hazards) {
      const bool covers = (b.src_stages & h.stages) == h.stages;
      const bool linked = covers || (b.src_stages & h.ordered) != 0;
      if (linked) {
        h.ordered |= b.dst_stages;
        if (covers && (b.src_access & h.writes) == h.writes) h.available = true;
      } else {
        link.all_ordered = false;
      }
      if (h.write) {
        write_ordered = write_ordered && linked;
        if (!h.available) link.writes_available = false;
      }
    }
    if (st.must_see && write_ordered && link.writes_available) mark_visible(st, b.dst_stages, b.dst_access);
    if (image(i) && b.old_layout != b.new_layout) {
      if (check && !link.all_ordered)
        error(name(i) + " " + where + ": layout transition " + std::string(to_string(b.old_layout)) + " -> " +
              std::string(to_string(b.new_layout)) + " is not ordered after every earlier access (src " +
              stage_names(b.src_stages) + "; pending " + hazards_text(before) + ")");
      if (check && b.old_layout != Layout::undefined && !link.writes_available)
        error(name(i) + " " + where + ": layout transition before the last write was made available");
      st.hazards.clear();
      if (b.dst_stages != kStageNone) st.hazards.push_back({b.dst_stages, kAccessNone, true, b.dst_stages, true});
      st.visible.fill(kAccessNone);
      mark_visible(st, b.dst_stages, b.dst_access);
      st.must_see = true;
      st.reads.clear();
    }
    st.layout = b.new_layout;
    return link;
  }

  ResState simulate(std::size_t i, ResState st, bool check) {
    quiet_ = !check;
    const auto& bars = view_->at[i];
    for (const auto& u : view_->uses[i]) {
      const std::string where = at(u.pos);
      const Layout need_layout = image(i) ? u.need.layout : Layout::none;
      const StageMask N = u.need.stages;
      const AccessMask NA = u.need.access;
      int count = 0;
      for (const auto& [pos, b] : bars) count += pos == u.pos;
      if (check && !u.write && count > 0 && st.layout == need_layout) {
        for (const auto& r : st.reads) {
          if (r.layout == need_layout && (r.stages & N) == N && (r.access & NA) == NA) {
            error(name(i) + " " + where +
                  ": barrier for a read that an earlier read in the same layout and stage already covers");
            break;
          }
        }
      }
      for (const auto& [pos, b] : bars)
        if (pos == u.pos) apply(i, st, b, check, where);
      if (check && st.layout != need_layout)
        error(name(i) + " " + where + ": needs " + std::string(to_string(need_layout)) + " but is in " +
              std::string(to_string(st.layout)));
      if (u.write) {
        for (const auto& h : st.hazards) {
          if (check && (h.ordered & N) != N)
            error(name(i) + " " + where + ": write not ordered after an earlier " + (h.write ? "write" : "read") +
                  " in " + stage_names(h.stages));
          if (check && h.write && h.writes != kAccessNone && !h.available)
            error(name(i) + " " + where + ": write after write without making the first available");
        }
        st.hazards.assign(1, Hazard{N, NA & kWriteBits, true, kStageNone, false});
        st.visible.fill(kAccessNone);
        st.must_see = true;
        st.reads.clear();
      } else {
        for (const auto& h : st.hazards)
          if (check && h.write && (h.ordered & N) != N)
            error(name(i) + " " + where + ": read in " + stage_names(N) + " not ordered after the write in " +
                  stage_names(h.stages));
        if (st.must_see) {
          for (int s = 0; s < kStageCount; ++s) {
            if (!(N & (1u << s))) continue;
            if (check && (NA & ~st.visible[static_cast<std::size_t>(s)]) != 0) {
              error(name(i) + " " + where + ": " + access_bit_names(NA) + " in " + stage_names(1u << s) +
                    " does not see the last write");
              break;
            }
          }
        }
        if (N != kStageNone) st.hazards.push_back({N, kAccessNone, false, kStageNone, false});
        st.reads.push_back({need_layout, N, NA});
      }
    }
    quiet_ = false;
    return st;
  }

  void check_aliasing_flags(std::size_t i) {
    const bool expect = view_->alias_expected[i] != 0;
    const auto& bars = view_->at[i];
    const auto& uses = view_->uses[i];
    const int first_pos = uses.empty() ? -1 : uses.front().pos;
    bool seen_first = false;
    for (std::size_t k = 0; k < bars.size(); ++k) {
      const auto& [pos, b] = bars[k];
      const bool is_first = k == 0 && pos == first_pos;
      if (is_first && expect) {
        seen_first = true;
        if (!b.aliasing)
          error(name(i) + " " + at(pos) + ": takes over memory of another resource without aliasing=true");
        if (image(i) && b.old_layout != Layout::undefined)
          error(name(i) + " " + at(pos) + ": aliasing handover not from UNDEFINED");
      } else if (b.aliasing) {
        error(name(i) + " " + at(pos) + ": aliasing=true on a barrier that takes over nothing");
      }
    }
    if (expect && !seen_first && first_pos >= 0)
      error(name(i) + ": takes over memory of another resource but has no barrier before its first use");
  }

  void check_frame_end(std::size_t i, ResState st) {
    const auto& r = logical(i);
    const bool leaves = phys(i).role == Role::imported || r.exported;
    const bool wants = r.exit.layout != Layout::undefined || r.exit.stages != kStageNone;
    std::vector<const Barrier*> fe;
    for (const auto& b : view_->bp->frame_end)
      if (b.resource == static_cast<int>(i)) fe.push_back(&b);
    if (phys(i).role == Role::cached) {
      // Brings it back to where every frame starts it; the next frame's initial layout is checked
      // against where this leaves it.
      if (fe.size() > 1) error(name(i) + ": several frame_end barriers");
      if (!fe.empty()) {
        if (fe.front()->aliasing) error(name(i) + ": frame_end barrier with aliasing=true");
        const Link link = apply(i, st, *fe.front(), true, "at frame end");
        if (!link.all_ordered)
          error(name(i) + ": frame_end barrier not ordered after every access (src " +
                stage_names(fe.front()->src_stages) + ")");
      }
      return;
    }
    if (!(leaves && wants)) {
      if (!fe.empty())
        error(name(i) + ": frame_end barrier for a resource that does not leave the graph with an exit state");
      return;
    }
    const Layout want = image(i) && r.exit.layout != Layout::undefined ? r.exit.layout : st.layout;
    if (fe.empty()) {
      if (want != st.layout)
        error(name(i) + ": no frame_end barrier to its exit layout " + std::string(to_string(want)));
      if (r.exit.stages != kStageNone && !st.hazards.empty())
        error(name(i) + ": no frame_end barrier before the engine's use");
      return;
    }
    if (fe.size() > 1) error(name(i) + ": several frame_end barriers");
    const Barrier& b = *fe.front();
    if (b.new_layout != want)
      error(name(i) + ": frame_end barrier to " + std::string(to_string(b.new_layout)) + ", exit layout is " +
            std::string(to_string(want)));
    if ((b.dst_stages & r.exit.stages) != r.exit.stages) error(name(i) + ": frame_end dst stages miss the exit stages");
    if ((b.dst_access & r.exit.access) != r.exit.access)
      error(name(i) + ": frame_end dst access misses the exit access");
    if (b.aliasing) error(name(i) + ": frame_end barrier with aliasing=true");
    const Link link = apply(i, st, b, true, "at frame end");
    if (!link.all_ordered)
      error(name(i) + ": frame_end barrier not ordered after every access (src " + stage_names(b.src_stages) + ")");
    if (!link.writes_available) error(name(i) + ": frame_end barrier leaves the last write unavailable");
  }

  const CompiledGraph& plan_;
  std::size_t n_;
  View* view_ = nullptr;  // the plan being replayed
  std::string prefix_;    // which frame the errors are about
  std::vector<std::vector<int>> preds_;
  std::vector<std::string> errors_;
  bool quiet_ = false;
};

}  // namespace fg::test
