// CacheTracker: stale cached resources per frame, the passes a frame skips, and why.
#include "framegraph/vk/detail/cache_tracker.hpp"

#include <algorithm>

#include "framegraph/vk/gpu_graph.hpp"

namespace fg::vk::detail {

void CacheTracker::init(const CompiledGraph& plan) {
  entries_.clear();
  for (int r : plan.conditional.cached) {
    const auto& res = plan.graph.resources[static_cast<std::size_t>(r)];
    Entry e;
    e.name = res.name.str();
    e.update = res.update;
    e.every = res.every;
    entries_.push_back(std::move(e));
  }
}

bool CacheTracker::invalidate(const std::string& name, const std::string& reason) {
  for (auto& e : entries_)
    if (e.name == name) {
      e.stale = true;
      e.why = reason.empty() ? "invalidated" : "invalidated: " + reason;
      return true;
    }
  return false;
}

void CacheTracker::invalidate_all(const std::string& reason) {
  for (auto& e : entries_) invalidate(e.name, reason);
}

std::string CacheTracker::policy_text(const Entry& e) const {
  switch (e.update) {
    case CacheUpdate::once:
      return "once";
    case CacheUpdate::every:
      return "every " + std::to_string(e.every) + " frames";
    case CacheUpdate::on_change:
      break;
  }
  return "on_change";
}

const BarrierPlan& CacheTracker::begin_frame(const CompiledGraph& plan, std::uint64_t frame,
                                             std::vector<PassRun>& runs) {
  runs.assign(plan.order.size(), PassRun{});
  skip_.clear();
  if (entries_.empty()) return plan.barriers;
  stale_.assign(entries_.size(), 0);
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    auto& e = entries_[k];
    if (!e.stale && e.update == CacheUpdate::every && e.written && frame >= e.written_on + e.every) {
      e.stale = true;
      e.why = "every " + std::to_string(e.every) + " frames, written on frame " + std::to_string(e.written_on);
    }
    stale_[k] = e.stale ? 1 : 0;
  }
  skip_ = plan.conditional.skipped(plan.order, stale_);
  for (std::size_t pos = 0; pos < plan.order.size(); ++pos) {
    const auto p = static_cast<std::size_t>(plan.order[pos]);
    if (!plan.conditional.conditional(static_cast<int>(p))) continue;
    // The reason names the first of its cached resources that is stale, or all of them fresh.
    std::string why;
    for (int k : plan.conditional.on[p]) {
      const auto& e = entries_[static_cast<std::size_t>(k)];
      if (skip_[pos]) {
        why += (why.empty() ? "cached: " : "; ") + ("'" + e.name + "' up to date (" + policy_text(e) +
                                                     ", written on frame " + std::to_string(e.written_on) + ")");
      } else if (e.stale) {
        why = "cached: '" + e.name + "' stale (" + e.why + ")";
        break;
      }
    }
    runs[pos] = {skip_[pos] == 0, why};
  }
  if (std::all_of(stale_.begin(), stale_.end(), [](unsigned char s) { return s != 0; })) return plan.barriers;
  if (std::none_of(stale_.begin(), stale_.end(), [](unsigned char s) { return s != 0; })) return plan.steady;
  if (mixed_stale_ != stale_) {
    mixed_ = barriers_for(plan, stale_, std::move(mixed_));
    mixed_stale_ = stale_;
  }
  return mixed_;
}

void CacheTracker::end_frame(std::uint64_t frame) {
  for (std::size_t k = 0; k < entries_.size() && k < stale_.size(); ++k) {
    if (!stale_[k]) continue;
    auto& e = entries_[k];
    e.stale = false;
    e.written = true;
    e.written_on = frame;
  }
}

}  // namespace fg::vk::detail
