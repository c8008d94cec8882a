// The exact layout search (framegraph/core/detail/pack_search.hpp): against brute force over every
// placement order on tiny instances, on a hand-made instance that greedy orders miss, with walls
// and fixed resources; and plan_memory with it against the greedy alone on the random DAGs.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "framegraph/core/detail/pack_search.hpp"
#include "framegraph/core/plan.hpp"
#include "random_graph.hpp"

namespace fg {
namespace {
namespace pack_search_test {

using detail::PackItem;

bool overlap(const PackItem& a, const PackItem& b) {
  return a.first >= 0 && b.first >= 0 && a.first <= a.last && b.first <= b.last && a.first <= b.last &&
         b.first <= a.last;
}

// No two resources alive together share a byte; each is aligned, fixed ones where they were,
// none straddles a wall; the height is the highest top.
void expect_valid(const std::vector<PackItem>& items, const std::vector<std::uint64_t>& walls,
                  const detail::PackResult& r, const std::string& what) {
  ASSERT_EQ(r.offsets.size(), items.size()) << what;
  std::uint64_t top = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::uint64_t at = r.offsets[i], end = at + items[i].size;
    top = std::max(top, end);
    EXPECT_EQ(at % items[i].alignment, 0u) << what << ": item " << i;
    if (items[i].fixed) {
      EXPECT_EQ(at, items[i].offset) << what << ": item " << i;
    }
    for (const std::uint64_t w : walls) EXPECT_FALSE(at < w && w < end) << what << ": item " << i << " wall " << w;
    for (std::size_t j = 0; j < i; ++j) {
      if (overlap(items[i], items[j])) {
        EXPECT_TRUE(end <= r.offsets[j] || r.offsets[j] + items[j].size <= at) << what << ": " << i << ", " << j;
      }
    }
  }
  EXPECT_EQ(top, r.height) << what;
}

// The lowest layout over every order with first fit, fixed resources placed first and walls kept
// (the plain scan, independent of the search's).
std::uint64_t brute_force(const std::vector<PackItem>& items, const std::vector<std::uint64_t>& walls) {
  std::vector<int> order;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!items[i].fixed) order.push_back(static_cast<int>(i));
  std::uint64_t best = UINT64_MAX;
  do {
    std::vector<std::uint64_t> at(items.size(), 0);
    std::vector<bool> placed(items.size(), false);
    std::uint64_t top = 0;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].fixed) at[i] = items[i].offset, placed[i] = true, top = std::max(top, at[i] + items[i].size);
    for (int k : order) {
      const auto i = static_cast<std::size_t>(k);
      const auto& p = items[i];
      for (std::uint64_t x = 0;; x += p.alignment) {
        bool ok = true;
        for (const std::uint64_t w : walls) ok = ok && !(x < w && w < x + p.size);
        for (std::size_t j = 0; j < items.size() && ok; ++j)
          ok = !(placed[j] && overlap(p, items[j]) && at[j] < x + p.size && x < at[j] + items[j].size);
        if (!ok) continue;
        at[i] = x, placed[i] = true, top = std::max(top, x + p.size);
        break;
      }
    }
    best = std::min(best, top);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(PackSearch, AgreesWithBruteForceOnTinyInstances) {
  std::mt19937 rng(7);
  int lower_than_the_peak_bound = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<PackItem> items;
    std::vector<std::uint64_t> walls;
    for (int i = 0; i < n; ++i) {
      PackItem p;
      p.alignment = std::uint64_t{1} << (rng() % 3);
      p.size = p.alignment * (1 + rng() % 4);
      p.first = static_cast<int>(rng() % 6);
      p.last = p.first + static_cast<int>(rng() % 4);
      if (rng() % 9 == 0) p.first = -1;  // no lifetime
      items.push_back(p);
    }
    if (trial % 3 == 0) {  // two heaps end to end, the first holding a fixed resource (with a lifetime or not)
      PackItem copy;
      copy.size = 4, copy.first = trial % 2 ? 1 : -1, copy.last = 3, copy.fixed = true, copy.offset = 0;
      items.push_back(copy);
      walls.push_back(8);
    }
    const std::string what = "trial " + std::to_string(trial);
    const auto r = detail::pack_search(items, walls, UINT64_MAX, 1000000);
    ASSERT_TRUE(r.complete) << what;
    ASSERT_TRUE(r.found) << what;
    expect_valid(items, walls, r, what);
    EXPECT_EQ(r.height, brute_force(items, walls)) << what;
    EXPECT_GE(r.height, detail::pack_peak(items)) << what;
    if (r.height > detail::pack_peak(items)) ++lower_than_the_peak_bound;
    // Below the optimum there is nothing, and the search says so.
    const auto none = detail::pack_search(items, walls, r.height, 1000000);
    EXPECT_FALSE(none.found) << what;
    EXPECT_TRUE(none.complete) << what;
  }
  EXPECT_GT(lower_than_the_peak_bound, 0);  // instances where the peak-live bound is out of reach
}

// Four resources over positions 2..5: first fit in each greedy order (largest, longest and
// largest-area first) stacks them 9 or 10 high; the bound is 8 (3 + 2 + 3 at position 3) and a layout
// reaches it.
TEST(PackSearch, ReachesTheBoundWhereTheGreedyOrdersDoNot) {
  const std::vector<PackItem> items = {{4, 1, 2, 2}, {2, 1, 3, 3}, {3, 1, 3, 5}, {3, 1, 2, 3}};
  std::vector<std::uint64_t> offsets;
  EXPECT_EQ(detail::first_fit(items, {0, 3, 2, 1}, offsets), 9u);   // largest first
  EXPECT_EQ(detail::first_fit(items, {2, 3, 0, 1}, offsets), 10u);  // longest first, and largest area first
  EXPECT_EQ(detail::pack_peak(items), 8u);
  const auto r = detail::pack_search(items, {}, 9, 1000);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.height, 8u);
  expect_valid(items, {}, r, "hand-made");
}

TEST(PackSearch, StopsAtItsBudget) {
  std::mt19937 rng(3);
  std::vector<PackItem> items;
  for (int i = 0; i < 40; ++i) {
    const int first = static_cast<int>(rng() % 30);
    items.push_back({1 + rng() % 7, 1, first, first + static_cast<int>(rng() % 10)});
  }
  const auto r = detail::pack_search(items, {}, UINT64_MAX, 100);
  EXPECT_LE(r.nodes, 100u);
  EXPECT_FALSE(r.complete);
}

double ratio(const MemoryPlan& m) {
  return static_cast<double>(m.aliased_bytes) / static_cast<double>(std::max<std::uint64_t>(m.peak_live_bytes, 1));
}

// plan_memory with the search is never above the greedy alone, and takes some random DAGs the
// greedy leaves above 1.01 to the bound.
TEST(PackSearch, PlanIsNeverAboveTheGreedysAndReachesTheBoundOnSome) {
  int improved = 0, to_the_bound = 0;
  for (const bool slots : {true, false}) {
    test::RandomGraphOptions gopt;
    gopt.history = gopt.cached = slots;
    for (std::uint32_t seed = 1; seed <= 300; ++seed) {
      const GraphDesc g = test::random_graph(seed, test::random_pass_count(seed), gopt);
      CompileOptions greedy;
      greedy.placement_search_nodes = 0;
      Diagnostics d1, d2;
      const auto before = compile(g, greedy, d1).memory;
      const auto after = compile(g, {}, d2).memory;
      ASSERT_FALSE(d2.has_errors()) << d2.format();
      EXPECT_LE(after.aliased_bytes, before.aliased_bytes) << "seed " << seed;
      EXPECT_EQ(after.peak_live_bytes, before.peak_live_bytes) << "seed " << seed;
      if (after.aliased_bytes < before.aliased_bytes) ++improved;
      if (ratio(before) > 1.01 && after.aliased_bytes == after.peak_live_bytes) ++to_the_bound;
    }
  }
  EXPECT_GT(improved, 0);
  EXPECT_GT(to_the_bound, 0);
}

}  // namespace pack_search_test
}  // namespace
}  // namespace fg
