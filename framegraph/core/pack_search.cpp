// The exact one-heap layout search of detail/pack_search.hpp: a depth-first branch and bound over
// placement orders with first fit, offsets nondecreasing along the order.
//
// Pruning. At a node the last resource placed sits at offset `floor`, and every resource still
// to place goes at or above it. At any position t the space above `floor` then holds, disjoint,
// the parts above `floor` of the placed resources alive at t and every unplaced resource alive at
// t, so the layout is at least floor + those sizes at every t: a bound that is never below the
// peak-live bound and tightens as the floor rises. A branch whose bound reaches the best layout
// found is cut. Resources alike in size, alignment and lifetime are interchangeable: of those
// unplaced, only the lowest index is tried.
#include "framegraph/core/detail/pack_search.hpp"

#include <algorithm>
#include <climits>
#include <utility>

namespace fg::detail {
namespace {

std::uint64_t align_up(std::uint64_t x, std::uint64_t a) {
  if (a <= 1) return x;
  return (x + a - 1) / a * a;
}

bool lives(const PackItem& p) { return p.first >= 0 && p.first <= p.last; }
bool overlap(const PackItem& a, const PackItem& b) {
  return lives(a) && lives(b) && a.first <= b.last && b.first <= a.last;
}

class Search {
 public:
  Search(const std::vector<PackItem>& items, const std::vector<std::uint64_t>& walls, std::uint64_t below,
         std::uint64_t budget)
      : items_(items), walls_(walls), best_(below), budget_(budget) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].fixed) {
        base_ = std::max(base_, items[i].offset + items[i].size);
        if (lives(items[i])) fixed_.push_back(static_cast<int>(i));
      } else if (lives(items[i])) {
        live_.push_back(static_cast<int>(i));
      } else {
        // Beside nothing: as low as the walls let it be.
        std::uint64_t at = 0;
        for (const std::uint64_t w : walls)
          if (at < w && w < at + items[i].size) at = align_up(w, items[i].alignment);
        idle_.emplace_back(static_cast<int>(i), at);
        base_ = std::max(base_, at + items[i].size);
      }
    }
    n_ = live_.size();
    // The fixed resources after the placed ones: searched over as placed from the start.
    const std::size_t searched = n_;
    live_.insert(live_.end(), fixed_.begin(), fixed_.end());
    n_ = live_.size();
    // Positions where some lifetime starts: the sums of sizes alive peak at one of them.
    std::vector<int> starts;
    for (int i : live_) starts.push_back(items[static_cast<std::size_t>(i)].first);
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
    span_first_.resize(n_), span_last_.resize(n_);
    for (std::size_t k = 0; k < n_; ++k) {
      const auto& p = items[static_cast<std::size_t>(live_[k])];
      span_first_[k] = static_cast<int>(std::lower_bound(starts.begin(), starts.end(), p.first) - starts.begin());
      span_last_[k] = static_cast<int>(std::upper_bound(starts.begin(), starts.end(), p.last) - starts.begin()) - 1;
    }
    positions_ = starts.size();
    overlaps_.resize(n_);
    twin_.assign(n_, -1);
    for (std::size_t a = 0; a < n_; ++a) {
      const auto& p = item(a);
      for (std::size_t b = 0; b < n_; ++b) {
        if (a == b) continue;
        const auto& q = item(b);
        if (overlap(p, q)) overlaps_[a].push_back(static_cast<int>(b));
        if (b < a && twin_[a] < 0 && p.size == q.size && p.alignment == q.alignment && p.first == q.first &&
            p.last == q.last)
          twin_[a] = static_cast<int>(b);
      }
    }
    // The order candidates are tried in at one offset: larger first, then longer, then index.
    rank_.resize(n_);
    std::vector<int> by(n_);
    for (std::size_t k = 0; k < n_; ++k) by[k] = static_cast<int>(k);
    std::sort(by.begin(), by.end(), [&](int a, int b) {
      const auto& p = item(static_cast<std::size_t>(a));
      const auto& q = item(static_cast<std::size_t>(b));
      if (p.size != q.size) return p.size > q.size;
      if (p.last - p.first != q.last - q.first) return p.last - p.first > q.last - q.first;
      return a < b;
    });
    for (std::size_t r = 0; r < n_; ++r) rank_[static_cast<std::size_t>(by[r])] = static_cast<int>(r);
    placed_.assign(n_, 0);
    offset_.assign(n_, 0);
    for (std::size_t k = searched; k < n_; ++k) placed_[k] = 1, offset_[k] = item(k).offset;
    to_place_ = searched;
    fits_.assign(n_ * (to_place_ + 1), 0);
    tried_.assign(n_ * (to_place_ + 1), 0);
    for (std::size_t k = 0; k < searched; ++k) fits_[k] = fit(k, 0);
    bound_.assign(positions_ + 1, 0);
  }

  PackResult run() {
    PackResult r;
    if (base_ >= best_) {
      r.complete = true;  // nothing is lower than the fixed resources and those without a lifetime
      return r;
    }
    complete_ = true;
    dfs(0, 0, -1, base_);
    r.found = found_;
    r.complete = complete_;
    r.nodes = nodes_;
    if (found_) {
      r.height = best_;
      r.offsets.assign(items_.size(), 0);
      for (std::size_t k = 0; k < n_; ++k) r.offsets[static_cast<std::size_t>(live_[k])] = best_offsets_[k];
      for (const auto& [i, at] : idle_) r.offsets[static_cast<std::size_t>(i)] = at;
      for (std::size_t i = 0; i < items_.size(); ++i)
        if (items_[i].fixed) r.offsets[i] = items_[i].offset;  // those without a lifetime too
    }
    return r;
  }

 private:
  const PackItem& item(std::size_t k) const { return items_[static_cast<std::size_t>(live_[k])]; }

  // floor + the sizes above the floor alive at a position, at the worst position.
  std::uint64_t bound(std::uint64_t floor) {
    std::fill(bound_.begin(), bound_.end(), 0);
    for (std::size_t k = 0; k < n_; ++k) {
      std::uint64_t above = item(k).size;
      if (placed_[k]) {
        const std::uint64_t end = offset_[k] + item(k).size;
        if (end <= floor) continue;
        above = end - std::max(offset_[k], floor);  // a fixed one may lie above the floor
      }
      bound_[static_cast<std::size_t>(span_first_[k])] += above;
      bound_[static_cast<std::size_t>(span_last_[k]) + 1] -= above;
    }
    std::uint64_t live = 0, peak = 0;
    for (std::size_t t = 0; t < positions_; ++t) live += bound_[t], peak = std::max(peak, live);
    return floor + peak;
  }

  // Resource k's first fit among the placed resources, from `from` up (first fit only rises as
  // resources are placed, so the parent's is where to start): one sweep over the placed ranges
  // that overlap it in time and end above `from`, in order of their starts.
  std::uint64_t fit(std::size_t k, std::uint64_t from) {
    const auto& p = item(k);
    ranges_.clear();
    for (int j : overlaps_[k]) {
      const auto uj = static_cast<std::size_t>(j);
      if (!placed_[uj]) continue;
      const std::uint64_t end = offset_[uj] + item(uj).size;
      if (end > from) ranges_.emplace_back(offset_[uj], end);
    }
    std::sort(ranges_.begin(), ranges_.end());
    std::uint64_t at = from;
    const auto past_walls = [&] {  // into the next heap where it would straddle a wall
      for (auto wall = std::upper_bound(walls_.begin(), walls_.end(), at); wall != walls_.end() && *wall < at + p.size;
           wall = std::upper_bound(walls_.begin(), walls_.end(), at))
        at = align_up(*wall, p.alignment);
    };
    past_walls();
    for (const auto& [begin, end] : ranges_) {
      if (begin >= at + p.size) break;
      if (end > at) at = align_up(end, p.alignment), past_walls();
    }
    return at;
  }

  void dfs(std::size_t depth, std::uint64_t floor, int last, std::uint64_t height) {
    if (nodes_ >= budget_) {
      complete_ = false;
      return;
    }
    ++nodes_;
    if (depth == to_place_) {
      if (height < best_) best_ = height, best_offsets_ = offset_, found_ = true;
      return;
    }
    if (std::max(height, bound(floor)) >= best_) return;
    std::uint64_t* const fits = &fits_[depth * n_];
    std::uint64_t* const next = &fits_[(depth + 1) * n_];
    // The resources that may come next: first fit at or above the floor (above the last one's
    // rank at the floor itself), the lowest index of interchangeable ones; the lowest first, the
    // higher rank on a tie. Picked one at a time (most nodes try one or two before the budget or
    // the bound ends them): no sort.
    unsigned char* const tried = &tried_[depth * n_];  // this level's: which it has tried
    std::fill(tried, tried + n_, 0);
    const auto eligible = [&](std::size_t k) {
      if (placed_[k] || tried[k]) return false;
      if (twin_[k] >= 0 && !placed_[static_cast<std::size_t>(twin_[k])]) return false;
      return fits[k] > floor || (fits[k] == floor && rank_[k] > last);
    };
    for (;;) {
      std::size_t pick = n_;
      for (std::size_t k = 0; k < to_place_; ++k) {
        if (!eligible(k)) continue;
        if (pick == n_ || fits[k] < fits[pick] || (fits[k] == fits[pick] && rank_[k] < rank_[pick])) pick = k;
      }
      if (pick == n_) break;
      const std::size_t k = pick;
      tried[k] = 1;
      const std::uint64_t at = fits[k];
      const std::uint64_t top = std::max(height, at + item(k).size);
      if (top >= best_) continue;
      placed_[k] = 1;
      offset_[k] = at;
      std::copy(fits, fits + n_, next);
      for (int j : overlaps_[k]) {
        const auto uj = static_cast<std::size_t>(j);
        if (placed_[uj]) continue;
        if (next[uj] < at + item(k).size && at < next[uj] + item(uj).size) next[uj] = fit(uj, next[uj]);
      }
      dfs(depth + 1, at, rank_[k], top);
      placed_[k] = 0;
      if (nodes_ >= budget_) {
        complete_ = false;
        break;
      }
    }
  }

  const std::vector<PackItem>& items_;
  const std::vector<std::uint64_t>& walls_;
  std::vector<int> fixed_;
  std::size_t to_place_ = 0;  // live_[0, to_place_): the items searched; the fixed ones after them
  std::vector<int> live_;     // the items with a lifetime, searched
  std::size_t n_ = 0;
  std::uint64_t base_ = 0;  // the top of the fixed items and those without a lifetime: the least height
  std::vector<std::pair<int, std::uint64_t>> idle_;  // the items without a lifetime, and where they go
  std::vector<int> span_first_, span_last_;          // lifetimes over the start positions
  std::size_t positions_ = 0;
  std::vector<std::vector<int>> overlaps_;
  std::vector<int> twin_;  // an interchangeable item of lower index, or -1
  std::vector<int> rank_;
  std::vector<unsigned char> placed_;
  std::vector<unsigned char> tried_;  // per depth: the items tried there
  std::vector<std::uint64_t> offset_;
  std::vector<std::uint64_t> fits_;  // per depth: each item's first fit
  std::vector<std::uint64_t> bound_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges_;  // fit's
  std::uint64_t best_;
  std::vector<std::uint64_t> best_offsets_;
  bool found_ = false;
  bool complete_ = true;
  std::uint64_t budget_;
  std::uint64_t nodes_ = 0;
};

}  // namespace

PackResult pack_search(const std::vector<PackItem>& items, const std::vector<std::uint64_t>& walls, std::uint64_t below,
                       std::uint64_t node_budget) {
  return Search(items, walls, below, node_budget).run();
}

std::uint64_t pack_peak(const std::vector<PackItem>& items) {
  std::uint64_t peak = 0;
  for (const auto& p : items) {
    if (!lives(p)) {
      peak = std::max(peak, p.size);
      continue;
    }
    std::uint64_t live = 0;  // at p's first position: the sums peak where some lifetime starts
    for (const auto& q : items)
      if (lives(q) && q.first <= p.first && p.first <= q.last) live += q.size;
    peak = std::max(peak, live);
  }
  return peak;
}

std::uint64_t first_fit(const std::vector<PackItem>& items, const std::vector<int>& order,
                        std::vector<std::uint64_t>& offsets) {
  offsets.assign(items.size(), 0);
  std::vector<unsigned char> placed(items.size(), 0);
  std::uint64_t height = 0;
  for (int i : order) {
    const auto& p = items[static_cast<std::size_t>(i)];
    std::uint64_t at = 0;
    for (bool moved = true; moved;) {
      moved = false;
      for (std::size_t j = 0; j < items.size(); ++j) {
        if (!placed[j] || !overlap(p, items[j])) continue;
        const std::uint64_t end = offsets[j] + items[j].size;
        if (offsets[j] < at + p.size && at < end) at = align_up(end, p.alignment), moved = true;
      }
    }
    offsets[static_cast<std::size_t>(i)] = at;
    placed[static_cast<std::size_t>(i)] = 1;
    height = std::max(height, at + p.size);
  }
  return height;
}

}  // namespace fg::detail
