// fg::ListArena: the access lists a GraphBuilder makes, in chunks instead of one allocation each.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "framegraph/core/arena.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"

namespace fg {
namespace {
namespace arena_test {

GraphDesc small_graph() {
  GraphBuilder b({64, 64});
  b.texture("a", Format::rgba8);
  b.texture("b", Format::rgba8);
  b.texture("c", Format::rgba8);
  b.pass("p0").write("a");
  b.pass("p1").read("a").write("b");
  b.pass("p2").read("a").read("b").read("a", Access::sampled, "again").write("c");
  b.output("c");
  return std::move(b).build();
}

TEST(ListArena, ABuildersListsShareOneArenaAndACopysListsUseTheHeap) {
  const GraphDesc g = small_graph();
  const ListArena* arena = g.passes[0].writes.get_allocator().arena().get();
  ASSERT_NE(arena, nullptr);
  for (const auto& p : g.passes)
    for (const auto* list : {&p.reads, &p.writes}) {
      if (list->capacity() > 0) {
        EXPECT_EQ(list->get_allocator().arena().get(), arena) << p.name;
      }
    }
  const GraphDesc copy = g;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the test
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    EXPECT_FALSE(copy.passes[i].reads.get_allocator().arena());
    EXPECT_FALSE(copy.passes[i].writes.get_allocator().arena());
    ASSERT_EQ(copy.passes[i].reads.size(), g.passes[i].reads.size());
    for (std::size_t k = 0; k < g.passes[i].reads.size(); ++k) {
      EXPECT_EQ(copy.passes[i].reads[k].resource, g.passes[i].reads[k].resource);
      EXPECT_EQ(copy.passes[i].reads[k].slot, g.passes[i].reads[k].slot);
    }
  }
  // The third pass's three reads outgrew the room its first read made: the list still holds them.
  ASSERT_EQ(g.passes[2].reads.size(), 3u);
  EXPECT_EQ(g.passes[2].reads[2].slot, "again");
}

TEST(ListArena, AListOutlivesItsBuilderAndItsGraph) {
  // The lists hold the arena: moved out of a graph that is then destroyed, they keep their
  // memory (under AddressSanitizer, a read of freed memory here fails the run).
  AccessList reads;
  PassDesc pass;
  {
    GraphDesc g = small_graph();
    reads = std::move(g.passes[2].reads);
    pass = std::move(g.passes[1]);
  }
  ASSERT_EQ(reads.size(), 3u);
  EXPECT_EQ(reads[0].resource, "a");
  EXPECT_EQ(reads[1].resource, "b");
  EXPECT_EQ(reads[2].slot, "again");
  ASSERT_EQ(pass.writes.size(), 1u);
  EXPECT_EQ(pass.writes[0].resource, "b");
  // And grow where they are, into the arena they hold.
  for (int i = 0; i < 100; ++i) reads.push_back(reads[static_cast<std::size_t>(i % 3)]);
  EXPECT_EQ(reads.size(), 103u);
  EXPECT_EQ(reads[101].slot, "again");  // a copy of reads[98 % 3]
  EXPECT_EQ(reads[102].resource, "a");
}

TEST(ListArena, AGraphOfLongListsCompilesAsItsCopyOnTheHeapDoes) {
  // Lists past the arena's direct size (a pass reading 300 resources) take their own blocks.
  GraphBuilder b({64, 64});
  for (int i = 0; i < 300; ++i) {
    b.texture('s' + std::to_string(i), Format::r32f);
    b.pass("make" + std::to_string(i)).write('s' + std::to_string(i));
  }
  b.texture("out", Format::rgba8);
  auto gather = b.pass("gather");
  for (int i = 0; i < 300; ++i) gather.read('s' + std::to_string(i));
  gather.write("out");
  b.output("out");
  const GraphDesc g = std::move(b).build();
  ASSERT_GT(g.passes.back().reads.size() * sizeof(PassAccess), ListArena::kDirectBytes);
  const GraphDesc copy = g;
  Diagnostics d1, d2;
  const CompiledGraph a = compile(g, {}, d1);
  const CompiledGraph c = compile(copy, {}, d2);
  ASSERT_FALSE(d1.has_errors()) << d1.format();
  EXPECT_EQ(to_json(a), to_json(c));
  EXPECT_EQ(a.order.size(), 301u);
}

TEST(ListArena, OnlyTheLatestBlockIsGivenBack) {
  ArenaAllocator<std::uint64_t> alloc(ListArena::Ref::make());
  std::uint64_t* p = alloc.allocate(4);
  alloc.deallocate(p, 4);
  EXPECT_EQ(alloc.allocate(4), p);  // the latest: taken again
  std::uint64_t* q = alloc.allocate(4);
  EXPECT_EQ(q, p + 4);
  alloc.deallocate(p, 4);  // not the latest: kept until the arena goes
  std::uint64_t* r = alloc.allocate(4);
  EXPECT_NE(r, p);
  EXPECT_EQ(r, q + 4);
}

TEST(ListArena, BlocksAreAlignedAndChunksStayNearWhatIsUsed) {
  ArenaAllocator<char> bytes(ListArena::Ref::make());
  ArenaAllocator<std::uint64_t> words(bytes);
  std::size_t used = 0;
  for (int i = 0; i < 2000; ++i) {
    (void)bytes.allocate(1 + static_cast<std::size_t>(i % 7));
    std::uint64_t* w = words.allocate(1 + static_cast<std::size_t>(i % 11));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w) % alignof(std::uint64_t), 0u);
    used += 1 + static_cast<std::size_t>(i % 7) + 8 * (1 + static_cast<std::size_t>(i % 11));
  }
  const std::size_t chunks = bytes.arena().get()->chunk_bytes();
  EXPECT_GE(chunks, used);
  // Each chunk is at most 16 KiB here, so what is taken and not used is about one chunk, plus
  // the padding before each aligned block.
  EXPECT_LE(chunks, used + 16384 + 2000 * 7);
  // A block larger than the direct size is not in a chunk.
  std::uint64_t* big = words.allocate(ListArena::kDirectBytes);
  words.deallocate(big, ListArena::kDirectBytes);
  EXPECT_EQ(bytes.arena().get()->chunk_bytes(), chunks);
}

TEST(ListArena, ARecycledBuildersNewListsGoToItsOwnArena) {
  // Passes beyond what the recycled graph held get lists in the new builder's arena; the
  // recycled ones keep theirs.
  GraphDesc last = small_graph();
  const ListArena* old_arena = last.passes[1].reads.get_allocator().arena().get();
  GraphBuilder b(std::move(last), {64, 64});
  b.texture("a", Format::rgba8);
  b.texture("b", Format::rgba8);
  b.pass("p0").write("a");
  b.pass("p1").read("a").write("b");
  b.pass("p2").read("a").write("b");
  b.pass("p3").read("b").write("a");
  b.output("a");
  const GraphDesc g = std::move(b).build();
  EXPECT_EQ(g.passes[1].reads.get_allocator().arena().get(), old_arena);
  const ListArena* fresh = g.passes[3].reads.get_allocator().arena().get();
  ASSERT_NE(fresh, nullptr);
  EXPECT_NE(fresh, old_arena);
  EXPECT_EQ(g.passes[3].reads[0].resource, "b");
}

}  // namespace arena_test
}  // namespace
}  // namespace fg
