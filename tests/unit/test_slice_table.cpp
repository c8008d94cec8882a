// SliceTable: consecutive slices of one array as 4-byte starts. What the validated graph's
// writers and the barrier plan's lists are.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/core/slice.hpp"
#include "tools/bench/synthetic.hpp"

namespace fg {
namespace {
namespace slice_table_test {

TEST(SliceTable, ReadsAsTheSlicesItsStartsMark) {
  std::vector<int> pool{1, 2, 3, 4, 5, 6};
  SliceTable<int> t;
  EXPECT_EQ(t.size(), 0u);
  EXPECT_TRUE(t.empty());
  EXPECT_TRUE(t.begin() == t.end());

  const std::vector<std::size_t> starts{0, 2, 2, 5, 6};  // four slices, the second empty
  t.assign(pool.data(), starts);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0], (std::vector<int>{1, 2}));
  EXPECT_TRUE(t[1].empty());
  EXPECT_EQ(t[2], (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(t[3], (std::vector<int>{6}));
  EXPECT_EQ(t[2].data(), pool.data() + 2);
  std::vector<std::vector<int>> seen;
  for (const Slice<int> s : t) seen.emplace_back(s.begin(), s.end());
  EXPECT_EQ(seen, (std::vector<std::vector<int>>{{1, 2}, {}, {3, 4, 5}, {6}}));
  t[2][0] = 30;  // the elements are the pool's
  EXPECT_EQ(pool[2], 30);

  // A copy of the pool, and the table pointed at it.
  std::vector<int> copy = pool;
  SliceTable<int> u = t;
  u.rebase(copy.data());
  copy[5] = 60;
  EXPECT_EQ(u[3], std::vector<int>{60});
  EXPECT_EQ(t[3], std::vector<int>{6});

  // The starts' buffer goes to whoever takes it, and the table is left empty.
  const std::uint32_t* buffer = u.starts().data();
  std::vector<std::uint32_t> taken = u.take_starts();
  EXPECT_EQ(taken.data(), buffer);
  EXPECT_EQ(taken, (std::vector<std::uint32_t>{0, 2, 2, 5, 6}));
  EXPECT_EQ(u.size(), 0u);
  taken = {0, 6};
  u.assign(copy.data(), std::move(taken));
  EXPECT_EQ(u[0].size(), 6u);
  u.clear();
  EXPECT_TRUE(u.empty());
}

// A plan's barrier lists lie back to back in its pool, and its copy's in the copy's pool.
TEST(SliceTable, APlansBarrierListsAndWritersFollowItsCopies) {
  const GraphDesc g = bench::synthetic_chain(40, {320, 180});
  Diagnostics d;
  const CompiledGraph plan = compile(g, {}, d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  const auto& lists = plan.barriers.before_pass;
  ASSERT_EQ(lists.size(), plan.order.size());
  std::size_t total = 0;
  for (std::size_t p = 0; p < lists.size(); ++p) {
    EXPECT_EQ(lists[p].data(), plan.barriers.pool.data() + total) << p;
    total += lists[p].size();
  }
  EXPECT_EQ(total, plan.barriers.pool.size());

  const CompiledGraph copy = plan;
  for (std::size_t p = 0; p < lists.size(); ++p) {
    const Slice<Barrier> mine = lists[p];
    const Slice<Barrier> theirs = copy.barriers.before_pass[p];
    ASSERT_EQ(theirs.size(), mine.size()) << p;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      EXPECT_EQ(theirs[k].resource, mine[k].resource);
      EXPECT_EQ(theirs[k].new_layout, mine[k].new_layout);
      EXPECT_EQ(&theirs[k], copy.barriers.pool.data() + (&mine[k] - plan.barriers.pool.data()));
    }
  }
  ASSERT_EQ(copy.graph.writers.size(), plan.graph.writers.size());
  for (std::size_t r = 0; r < plan.graph.writers.size(); ++r) {
    EXPECT_TRUE(copy.graph.writers[r] == plan.graph.writers[r]);
    ASSERT_EQ(plan.graph.writers[r].size(), 1u);  // the chain writes each texture once
    EXPECT_EQ(copy.graph.writers[r].data(), copy.graph.writer_pool.data() + r);
  }
}

}  // namespace slice_table_test
}  // namespace
}  // namespace fg
