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
    if (!collect_uses()) return errors_;
    if (!collect_barriers()) return errors_;
    find_predecessors();
    // Steady-state end-of-frame states, frame_end barriers included: what later occupants of the
    // same memory wait for, and what a history copy carries into the next frame. After a
    // frame_end barrier the engine's use sits in its dst stages, so next frame chains through them.
    std::vector<ResState> final_state(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const auto role = phys(i).role;
      if (role == Role::imported || role == Role::history_prev) continue;
      final_state[i] = with_frame_end(i, simulate(i, fresh(i), false));
    }
    for (std::size_t i = 0; i < n_; ++i)
      if (phys(i).role == Role::history_prev) final_state[i] = simulate(i, prev_start(i, final_state), false);
    // The checked run.
    for (std::size_t i = 0; i < n_; ++i) {
      ResState st;
      switch (phys(i).role) {
        case Role::imported:
          st = imported_start(i);
          break;
        case Role::history_prev:
          st = prev_start(i, final_state);
          break;
        default:
          st = fresh(i);
          for (int q : preds_[i])
            for (const auto& h : final_state[static_cast<std::size_t>(q)].hazards) st.hazards.push_back(h);
          break;
      }
      if (plan_.barriers.initial_layout.size() != n_) {
        error("initial_layout is not parallel to the physical resources");
        return errors_;
      }
      if (plan_.barriers.initial_layout[i] != st.layout)
        error(name(i) + ": initial layout " + std::string(to_string(plan_.barriers.initial_layout[i])) + ", expected " +
              std::string(to_string(st.layout)));
      check_aliasing_flags(i);
      const ResState end = simulate(i, st, true);
      check_frame_end(i, end);
    }
    for (const auto& b : plan_.barriers.frame_end)
      if (b.resource < 0 || b.resource >= static_cast<int>(n_)) error("frame_end barrier for unknown resource");
    return errors_;
  }

  const std::vector<std::vector<int>>& predecessors() const { return preds_; }

 private:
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
    if (!quiet_ && errors_.size() < 30) errors_.push_back(std::move(s));
  }

  bool collect_uses() {
    uses_.assign(n_, {});
    for (std::size_t pos = 0; pos < plan_.order.size(); ++pos) {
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
    const auto& before = plan_.barriers.before_pass;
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

  // Placement intervals: outputs and exported transients hold their memory all frame.
  std::vector<std::pair<int, int>> intervals() const {
    int end = 0;
    for (const auto& p : plan_.lifetimes.phys) end = std::max(end, p.last_use);
    std::vector<std::pair<int, int>> iv;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& r = logical(i);
      if (phys(i).role == Role::transient && (r.output || r.exported))
        iv.emplace_back(0, end);
      else
        iv.emplace_back(phys(i).first_use, phys(i).last_use);
    }
    return iv;
  }

  // For each byte of a resource's memory, the resource that used it last: earlier this frame in
  // the same heap, or else at the end of the previous frame (the partner slot for history slots).
  void find_predecessors() {
    preds_.assign(n_, {});
    const auto& mem = plan_.memory;
    const auto iv = intervals();
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& pi = mem.placements[i];
      if (pi.heap < 0 || phys(i).role == Role::history_prev) continue;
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
          if (j == i || mem.placements[j].heap != heap || !covers(j) || iv[j].second >= iv[i].first) continue;
          if (best < 0 || iv[j].first > iv[static_cast<std::size_t>(best)].first) best = static_cast<int>(j);
        }
        if (best < 0) {
          for (std::size_t j = 0; j < n_; ++j) {
            if (mem.placements[j].heap != last_frame_heap || !covers(j)) continue;
            if (best < 0 || iv[j].first > iv[static_cast<std::size_t>(best)].first) best = static_cast<int>(j);
          }
        }
        if (best >= 0 && std::find(preds_[i].begin(), preds_[i].end(), best) == preds_[i].end())
          preds_[i].push_back(best);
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

  // Last frame's current copy as the frame left it (final states include the frame_end barrier).
  ResState prev_start(std::size_t i, const std::vector<ResState>& final_state) {
    const int cur = plan_.lifetimes.current_of[static_cast<std::size_t>(phys(i).logical)];
    return final_state[static_cast<std::size_t>(cur)];
  }

  ResState with_frame_end(std::size_t i, ResState st) {
    for (const auto& b : plan_.barriers.frame_end)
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
    const auto& bars = at_[i];
    for (const auto& u : uses_[i]) {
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
    const bool expect =
        std::any_of(preds_[i].begin(), preds_[i].end(), [&](int q) { return q != static_cast<int>(i); });
    const auto& bars = at_[i];
    const int first_pos = uses_[i].empty() ? -1 : uses_[i].front().pos;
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
    for (const auto& b : plan_.barriers.frame_end)
      if (b.resource == static_cast<int>(i)) fe.push_back(&b);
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
  std::vector<std::vector<Use>> uses_;
  std::vector<std::vector<std::pair<int, Barrier>>> at_;
  std::vector<std::vector<int>> preds_;
  std::vector<std::string> errors_;
  bool quiet_ = false;
};

}  // namespace fg::test
