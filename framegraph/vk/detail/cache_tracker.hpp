#pragma once
// Which cached resources of a GpuGraph are stale on each frame, and why: the first frame, an
// explicit invalidation, or the update policy. From that, the passes the frame skips and the
// barrier plan it records (the two common plans precomputed by compile(), any other mix made
// once and kept while it repeats).

#include <cstdint>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"

namespace fg::vk {
struct PassRun;
}

namespace fg::vk::detail {

class CacheTracker {
 public:
  /// Every cached resource of `plan` starts stale ("first frame").
  void init(const CompiledGraph& plan);
  bool any() const { return !entries_.empty(); }
  /// False for a name that is not one of the plan's cached resources.
  bool invalidate(const std::string& name, const std::string& reason);
  void invalidate_all(const std::string& reason);

  /// Decides frame `frame`: which resources are stale, which passes run (into `runs`, one per
  /// schedule position) and the barrier plan to record. Valid until the next call.
  const BarrierPlan& begin_frame(const CompiledGraph& plan, std::uint64_t frame, std::vector<PassRun>& runs);
  /// Per schedule position: 1 where this frame skips the pass (empty: it skips none).
  const std::vector<unsigned char>& skip() const { return skip_; }
  /// After the frame is recorded: what it wrote is fresh from now on.
  void end_frame(std::uint64_t frame);

 private:
  struct Entry {
    std::string name;
    CacheUpdate update = CacheUpdate::on_change;
    std::uint32_t every = 0;
    bool stale = true;
    std::string why = "first frame";
    bool written = false;
    std::uint64_t written_on = 0;
  };
  std::string policy_text(const Entry& e) const;
  std::vector<Entry> entries_;
  std::vector<unsigned char> stale_;  // this frame's, parallel to entries_
  std::vector<unsigned char> skip_;
  BarrierPlan mixed_;                       // the last mix of stale and fresh that is neither common plan
  std::vector<unsigned char> mixed_stale_;  // which mix mixed_ is for
};

}  // namespace fg::vk::detail
