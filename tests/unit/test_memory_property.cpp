// The memory plan, checked by brute force: on hand-made graphs and on several hundred seeded
// random DAGs (10 to 500 passes), no two resources alive at the same time share bytes of a heap,
// the totals are ordered, heaps respect their limit, alignments hold and the plan is deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "random_graph.hpp"
#include "tools/bench/synthetic.hpp"

namespace fg {
namespace {
namespace memory_property_test {

std::uint64_t align_up(std::uint64_t x, std::uint64_t a) { return a <= 1 ? x : (x + a - 1) / a * a; }

CompiledGraph compile_checked(const GraphDesc& g, const CompileOptions& opts, const std::string& what) {
  Diagnostics d;
  CompiledGraph plan = compile(g, opts, d);
  EXPECT_FALSE(d.has_errors()) << what << "\n" << d.format();
  return plan;
}

struct Interval {
  int first = 0;
  int last = 0;
};

// The schedule positions a physical resource holds its memory: its lifetime, or the whole frame
// for transient outputs and exported resources (read after the frame).
std::vector<Interval> placement_intervals(const CompiledGraph& plan) {
  const auto& phys = plan.lifetimes.phys;
  int end = 0;
  for (const auto& p : phys) end = std::max(end, p.last_use);
  std::vector<Interval> out;
  for (const auto& p : phys) {
    const auto& r = plan.graph.resources[static_cast<std::size_t>(p.logical)];
    if (p.role == Role::transient && (r.output || r.exported))
      out.push_back({0, end});
    else
      out.push_back({p.first_use, p.last_use});
  }
  return out;
}

// Every property of a memory plan; returns the violations found (empty when all hold).
// `totals_order`: also require peak_live_bytes <= aliased_bytes <= unaliased_bytes.
std::vector<std::string> memory_violations(const CompiledGraph& plan, const CompileOptions& opts,
                                           bool totals_order = true) {
  std::vector<std::string> bad;
  auto fail = [&](std::string s) {
    if (bad.size() < 20) bad.push_back(std::move(s));
  };
  const auto& phys = plan.lifetimes.phys;
  const auto& mem = plan.memory;
  if (mem.placements.size() != phys.size()) {
    fail("placements not parallel to physical resources");
    return bad;
  }
  const auto iv = placement_intervals(plan);
  std::uint64_t unaliased = 0;
  std::vector<std::uint64_t> heap_end(mem.heaps.size(), 0);
  std::vector<int> residents(mem.heaps.size(), 0);
  for (std::size_t i = 0; i < phys.size(); ++i) {
    const auto& p = phys[i];
    const auto& pl = mem.placements[i];
    const auto& r = plan.graph.resources[static_cast<std::size_t>(p.logical)];
    if (!plan.order.empty() && p.first_use > p.last_use)
      fail(p.name + ": lifetime " + std::to_string(p.first_use) + ".." + std::to_string(p.last_use));
    if (p.role == Role::imported) {
      if (pl.heap != -1) fail(p.name + ": imported but placed in heap " + std::to_string(pl.heap));
      continue;
    }
    if (pl.heap < 0 || pl.heap >= static_cast<int>(mem.heaps.size())) {
      fail(p.name + ": not placed");
      continue;
    }
    const MemoryRequirements req = opts.requirements ? opts.requirements(r) : texel_size_model(r);
    const std::uint64_t alignment = std::max<std::uint64_t>(req.alignment, 1);
    const std::uint64_t size = align_up(std::max<std::uint64_t>(req.size, 1), alignment);
    if (pl.alignment != alignment)
      fail(p.name + ": alignment " + std::to_string(pl.alignment) + " != " + std::to_string(alignment));
    if (pl.size != size) fail(p.name + ": size " + std::to_string(pl.size) + " != " + std::to_string(size));
    if (pl.offset % alignment != 0)
      fail(p.name + ": offset " + std::to_string(pl.offset) + " not aligned to " + std::to_string(alignment));
    unaliased += pl.size;
    const auto h = static_cast<std::size_t>(pl.heap);
    heap_end[h] = std::max(heap_end[h], pl.offset + pl.size);
    ++residents[h];
  }
  // The invariant, pair by pair.
  for (std::size_t i = 0; i < phys.size(); ++i) {
    const auto& a = mem.placements[i];
    if (a.heap < 0) continue;
    for (std::size_t j = i + 1; j < phys.size(); ++j) {
      const auto& b = mem.placements[j];
      if (b.heap != a.heap) continue;
      const bool bytes = a.offset < b.offset + b.size && b.offset < a.offset + a.size;
      const bool time = iv[i].first <= iv[j].last && iv[j].first <= iv[i].last;
      if (bytes && (time || !opts.alias))
        fail(phys[i].name + " [" + std::to_string(iv[i].first) + "," + std::to_string(iv[i].last) + "] and " +
             phys[j].name + " [" + std::to_string(iv[j].first) + "," + std::to_string(iv[j].last) + "] share heap " +
             std::to_string(a.heap) + " bytes");
    }
  }
  std::uint64_t heaps_total = 0;
  for (std::size_t h = 0; h < mem.heaps.size(); ++h) {
    const auto& heap = mem.heaps[h];
    heaps_total += heap.bytes;
    if (heap.index != static_cast<int>(h))
      fail("heap " + std::to_string(h) + " has index " + std::to_string(heap.index));
    if (residents[h] == 0) fail("heap " + std::to_string(h) + " is empty");
    if (heap.bytes < heap_end[h]) fail("heap " + std::to_string(h) + " smaller than its contents");
    if (heap.bytes > opts.max_heap_bytes) {
      // Allowed only when one resource alone is larger than the limit.
      bool single = false;
      for (std::size_t i = 0; i < phys.size(); ++i) {
        const auto& pl = mem.placements[i];
        if (pl.heap == static_cast<int>(h) && pl.offset == 0 && pl.size == heap.bytes) single = true;
      }
      if (!single)
        fail("heap " + std::to_string(h) + " has " + std::to_string(heap.bytes) + " bytes, over the limit of " +
             std::to_string(opts.max_heap_bytes));
    }
  }
  // Unaliased is the no-aliasing packing, so alignment padding may add to the plain sum.
  if (mem.unaliased_bytes < unaliased)
    fail("unaliased_bytes " + std::to_string(mem.unaliased_bytes) + " < sum of sizes " + std::to_string(unaliased));
  if (mem.aliased_bytes != heaps_total)
    fail("aliased_bytes " + std::to_string(mem.aliased_bytes) + " != sum of heaps " + std::to_string(heaps_total));
  // Peak live bytes by brute force over positions.
  int end = 0;
  for (const auto& v : iv) end = std::max(end, v.last);
  std::uint64_t peak = 0;
  for (int t = 0; t <= end; ++t) {
    std::uint64_t live = 0;
    for (std::size_t i = 0; i < phys.size(); ++i)
      if (mem.placements[i].heap >= 0 && iv[i].first <= t && t <= iv[i].last) live += mem.placements[i].size;
    peak = std::max(peak, live);
  }
  if (mem.peak_live_bytes != peak)
    fail("peak_live_bytes " + std::to_string(mem.peak_live_bytes) + " != " + std::to_string(peak));
  if (totals_order && !(mem.peak_live_bytes <= mem.aliased_bytes))
    fail("peak_live_bytes > aliased_bytes: " + std::to_string(mem.peak_live_bytes) + " > " +
         std::to_string(mem.aliased_bytes));
  if (totals_order && !(mem.aliased_bytes <= mem.unaliased_bytes))
    fail("aliased_bytes > unaliased_bytes: " + std::to_string(mem.aliased_bytes) + " > " +
         std::to_string(mem.unaliased_bytes));

  // History copies: each alone at offset 0 of a slot heap of its own, of its age, the heaps of one
  // resource the same size; each heap's partner is the slot one frame younger (the current slot's
  // the oldest), so the memory goes round all N slots in N frames.
  if (opts.alias) {
    for (std::size_t r = 0; r < plan.graph.resources.size(); ++r) {
      if (plan.lifetimes.prev_of[r] < 0) continue;
      const std::string n = plan.graph.resources[r].name;
      std::vector<int> slot_of_age;  // heap per age
      for (std::size_t i = 0; i < phys.size(); ++i) {
        if (phys[i].logical != static_cast<int>(r)) continue;
        const auto& pl = mem.placements[i];
        if (pl.heap < 0) continue;
        if (pl.offset != 0) fail(n + ": history copy not at offset 0");
        if (slot_of_age.size() <= phys[i].age) slot_of_age.resize(phys[i].age + 1u, -1);
        slot_of_age[phys[i].age] = pl.heap;
      }
      const int copies = static_cast<int>(slot_of_age.size());
      for (int age = 0; age < copies; ++age) {
        const int h = slot_of_age[static_cast<std::size_t>(age)];
        if (h < 0) {
          fail(n + ": no copy of age " + std::to_string(age));
          continue;
        }
        const auto& heap = mem.heaps[static_cast<std::size_t>(h)];
        const HeapRole want = age == 0 ? HeapRole::history_current_slot : HeapRole::history_prev_slot;
        if (heap.role != want || heap.age != age || heap.copies != copies)
          fail(n + ": wrong slot heap role, age or copies");
        if (heap.partner != slot_of_age[static_cast<std::size_t>((age + copies - 1) % copies)])
          fail(n + ": slot heap " + std::to_string(age) + "'s partner is not the slot a frame younger");
        if (heap.history_resource != static_cast<int>(r)) fail(n + ": slot heap names another resource");
        if (heap.bytes != mem.heaps[static_cast<std::size_t>(slot_of_age[0])].bytes)
          fail(n + ": slot heaps differ in size");
      }
    }
  }
  return bad;
}

void expect_same_placement(const CompiledGraph& a, const CompiledGraph& b, const std::string& what) {
  ASSERT_EQ(a.order, b.order) << what;
  ASSERT_EQ(a.lifetimes.phys.size(), b.lifetimes.phys.size()) << what;
  for (std::size_t i = 0; i < a.lifetimes.phys.size(); ++i) {
    EXPECT_EQ(a.lifetimes.phys[i].name, b.lifetimes.phys[i].name) << what;
    EXPECT_EQ(a.lifetimes.phys[i].first_use, b.lifetimes.phys[i].first_use) << what;
    EXPECT_EQ(a.lifetimes.phys[i].last_use, b.lifetimes.phys[i].last_use) << what;
    const auto& x = a.memory.placements[i];
    const auto& y = b.memory.placements[i];
    EXPECT_TRUE(x.heap == y.heap && x.offset == y.offset && x.size == y.size && x.alignment == y.alignment)
        << what << ": " << a.lifetimes.phys[i].name;
  }
  ASSERT_EQ(a.memory.heaps.size(), b.memory.heaps.size()) << what;
  for (std::size_t h = 0; h < a.memory.heaps.size(); ++h) {
    EXPECT_EQ(a.memory.heaps[h].bytes, b.memory.heaps[h].bytes) << what;
    EXPECT_EQ(a.memory.heaps[h].role, b.memory.heaps[h].role) << what;
  }
  EXPECT_EQ(a.memory.aliased_bytes, b.memory.aliased_bytes) << what;
  EXPECT_EQ(a.memory.peak_live_bytes, b.memory.peak_live_bytes) << what;
}

std::string describe(std::uint32_t seed, int passes) {
  return "seed " + std::to_string(seed) + ", " + std::to_string(passes) + " passes";
}

void run_property(std::uint32_t first_seed, int count, const CompileOptions& opts, test::RandomGraphOptions gopt = {},
                  bool totals_order = true) {
  int failures = 0;
  for (std::uint32_t seed = first_seed; seed < first_seed + static_cast<std::uint32_t>(count) && failures < 5; ++seed) {
    const int n = test::random_pass_count(seed);
    const GraphDesc g = test::random_graph(seed, n, gopt);
    const std::string what = describe(seed, n);
    Diagnostics d;
    const auto plan = compile(g, opts, d);
    ASSERT_FALSE(d.has_errors()) << what << "\n" << d.format();
    const auto bad = memory_violations(plan, opts, totals_order);
    if (!bad.empty()) {
      ++failures;
      std::string msg;
      for (const auto& s : bad) msg += "  " + s + "\n";
      ADD_FAILURE() << what << ":\n" << msg;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Hand-made graphs

TEST(Memory, DisjointTransientsShareMemoryAndOverlappingOnesDoNot) {
  GraphBuilder b({512, 512});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");            // a: [0, 1]
  b.pass("pb").read("a").write("b");  // b: [1, 2]
  b.pass("pc").read("b").write("c");  // c: [2, 3]  may take a's memory
  b.pass("pd").read("c").write("out");
  b.output("out");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "chain");
  EXPECT_TRUE(memory_violations(plan, o).empty());
  const auto* a = plan.placement("a");
  const auto* c = plan.placement("c");
  const auto* bb = plan.placement("b");
  ASSERT_TRUE(a && bb && c);
  EXPECT_EQ(a->heap, c->heap);
  EXPECT_EQ(a->offset, c->offset);
  EXPECT_FALSE(a->heap == bb->heap && a->offset == bb->offset);
  const std::uint64_t one = 512ull * 512 * 8;
  EXPECT_EQ(plan.memory.unaliased_bytes, 4 * one);
  EXPECT_EQ(plan.memory.aliased_bytes, 3 * one);  // out for the whole frame, a/c, b
  EXPECT_EQ(plan.memory.peak_live_bytes, 3 * one);
}

TEST(Memory, OutputsAreNeverReusedBeforeOrAfterTheirWrite) {
  GraphBuilder b({256, 256});
  for (const char* r : {"early", "out", "late"}) b.texture(r, Format::rgba8);
  b.texture("final", Format::rgba8);
  b.pass("p0").write("early");
  b.pass("p1").read("early").write("out");
  b.pass("p2").read("out").write("late");
  b.pass("p3").read("late").write("final");
  b.output("out").output("final");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "outputs");
  EXPECT_TRUE(memory_violations(plan, o).empty());
  const auto* out = plan.placement("out");
  for (const char* other : {"early", "late", "final"}) {
    const auto* p = plan.placement(other);
    ASSERT_NE(p, nullptr);
    EXPECT_FALSE(p->heap == out->heap && p->offset < out->offset + out->size && out->offset < p->offset + p->size)
        << other << " shares the output's memory";
  }
}

TEST(Memory, ExportedResourcesKeepTheirMemoryAllFrame) {
  GraphBuilder b({256, 256});
  for (const char* r : {"early", "late", "out"}) b.texture(r, Format::rgba8);
  b.texture("exp", Format::rgba8).exported();
  b.pass("p0").write("early");
  b.pass("p1").read("early").write("exp");
  b.pass("p2").read("exp").write("late");
  b.pass("p3").read("late").write("out");
  b.output("out");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "exported");
  EXPECT_TRUE(memory_violations(plan, o).empty());
  const auto* exp = plan.physical("exp");
  ASSERT_NE(exp, nullptr);
  EXPECT_EQ(exp->first_use, 1);
  EXPECT_EQ(exp->last_use, 3);  // to the last position
  const auto* pe = plan.placement("exp");
  for (const char* other : {"early", "late"}) {
    const auto* p = plan.placement(other);
    ASSERT_NE(p, nullptr);
    EXPECT_FALSE(p->heap == pe->heap && p->offset < pe->offset + pe->size && pe->offset < p->offset + p->size)
        << other << " shares the exported resource's memory";
  }
}

TEST(Memory, ImportedResourcesAreNotPlacedAndLiveToTheLastPosition) {
  GraphBuilder b;
  b.texture("env", Format::rgba16f).imported();
  b.texture("a", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("p0").write("a");
  b.pass("p1").read("a").read("env").write("out");
  b.pass("p2").read("out", Access::storage_read).write("out", Access::storage_write);
  b.output("out");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "imported");
  const auto* env = plan.physical("env");
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->role, Role::imported);
  EXPECT_EQ(env->first_use, 1);
  EXPECT_EQ(env->last_use, 2);
  EXPECT_EQ(plan.placement("env")->heap, -1);
  EXPECT_EQ(plan.physical("a")->last_use, 1);
  EXPECT_EQ(plan.memory.unaliased_bytes, plan.placement("a")->size + plan.placement("out")->size);
  EXPECT_TRUE(memory_violations(plan, o).empty());
}

TEST(Memory, NoAliasingGivesEveryResourceItsOwnBytes) {
  GraphBuilder b({512, 512});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");
  b.pass("pb").read("a").write("b");
  b.pass("pc").read("b").write("c");
  b.pass("pd").read("c").write("out");
  b.output("out");
  CompileOptions o;
  o.alias = false;
  const auto plan = compile_checked(b.build(), o, "no alias");
  EXPECT_TRUE(memory_violations(plan, o).empty());
  EXPECT_EQ(plan.memory.aliased_bytes, plan.memory.unaliased_bytes);
}

TEST(Memory, HeapsAreSplitAtTheLimitAndOversizeResourcesGetTheirOwn) {
  GraphBuilder b({1024, 1024});
  b.texture("big", Format::rgba32f);  // 16 MiB
  b.texture("s1", Format::r8).extent(256, 256);
  b.texture("s2", Format::r8).extent(256, 256);
  b.texture("s3", Format::r8).extent(256, 256);
  b.pass("p").write("big").write("s1").write("s2").write("s3");
  b.output("big").output("s1").output("s2").output("s3");
  for (bool alias : {true, false}) {
    CompileOptions o;
    o.alias = alias;
    o.max_heap_bytes = 2 * 65536;  // two small resources per heap
    const auto plan = compile_checked(b.peek(), o, "limits");
    const auto bad = memory_violations(plan, o);
    EXPECT_TRUE(bad.empty()) << (bad.empty() ? "" : bad.front());
    const auto* big = plan.placement("big");
    ASSERT_NE(big, nullptr);
    EXPECT_EQ(big->size, 16u << 20);
    EXPECT_EQ(plan.memory.heaps[static_cast<std::size_t>(big->heap)].bytes, 16u << 20);
    EXPECT_GE(plan.memory.heaps.size(), 3u) << "alias " << alias;
  }
}

TEST(Memory, CustomRequirementsSetSizesAndAlignments) {
  GraphBuilder b({100, 100});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba8);
  b.buffer("buf", 1000);
  b.pass("pa").write("a").write("buf");
  b.pass("pb").read("a").read("buf", Access::storage_read).write("b");
  b.pass("pc").read("b").write("c");
  b.pass("pd").read("c").write("out");
  b.output("out");
  CompileOptions o;
  o.requirements = [](const ResolvedResource& r) {
    if (r.kind == ResourceKind::buffer) return MemoryRequirements{1000, 256};
    return MemoryRequirements{r.extent.width * r.extent.height * 4ull + 3, 4096};
  };
  const auto plan = compile_checked(b.build(), o, "custom");
  EXPECT_TRUE(memory_violations(plan, o).empty());
  EXPECT_EQ(plan.placement("buf")->size, 1024u);
  EXPECT_EQ(plan.placement("buf")->alignment, 256u);
  EXPECT_EQ(plan.placement("a")->size, 40960u);  // 40003 rounded up to 4096
}

// The checker itself must reject broken plans.
TEST(MemoryChecker, RejectsOverlapsMisalignmentAndWrongTotals) {
  GraphBuilder b({512, 512});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");
  b.pass("pb").read("a").write("b");
  b.pass("pc").read("b").write("c");
  b.pass("pd").read("c").write("out");
  b.output("out");
  CompileOptions o;
  const auto good = compile_checked(b.build(), o, "chain");
  ASSERT_TRUE(memory_violations(good, o).empty());
  const auto ia = static_cast<std::size_t>(good.physical_index("a"));
  const auto ib = static_cast<std::size_t>(good.physical_index("b"));
  {
    auto bad = good;  // b is alive with a: put it on top of a
    bad.memory.placements[ib] = bad.memory.placements[ia];
    EXPECT_FALSE(memory_violations(bad, o).empty());
  }
  {
    auto bad = good;
    bad.memory.placements[ib].offset += 256;
    EXPECT_FALSE(memory_violations(bad, o).empty());
  }
  {
    auto bad = good;
    bad.memory.aliased_bytes = bad.memory.unaliased_bytes + 1;
    EXPECT_FALSE(memory_violations(bad, o).empty());
  }
  {
    auto bad = good;
    bad.memory.peak_live_bytes -= 1;
    EXPECT_FALSE(memory_violations(bad, o).empty());
  }
  {
    CompileOptions small = o;
    small.max_heap_bytes = 1u << 20;  // each 2 MiB resource alone may exceed it, the 6 MiB heap may not
    EXPECT_FALSE(memory_violations(good, small).empty());
  }
}

// Two resources alive together: 5 bytes aligned to 1, then 4 bytes aligned to 4. Packed in that
// order they would need 5 + 3 (padding) + 4 = 12 bytes; the packer puts the most aligned first and
// needs 9, and the aliased total must not exceed the unaliased one.
TEST(Memory, AliasedNeverExceedsUnaliasedWithMixedAlignments) {
  GraphBuilder b;
  b.buffer("a", 5);
  b.buffer("b", 4);
  b.pass("p").write("a").write("b");
  b.output("a").output("b");
  for (bool alias : {true, false}) {
    CompileOptions o;
    o.alias = alias;
    o.requirements = [](const ResolvedResource& r) {
      return r.name == "a" ? MemoryRequirements{5, 1} : MemoryRequirements{4, 4};
    };
    const auto plan = compile_checked(b.peek(), o, "mixed alignments");
    EXPECT_TRUE(memory_violations(plan, o, false).empty());
    EXPECT_EQ(plan.memory.unaliased_bytes, 9u);
    EXPECT_LE(plan.memory.aliased_bytes, plan.memory.unaliased_bytes) << "alias " << alias;
  }
}

// ---------------------------------------------------------------------------------------------
// Random DAGs

TEST(MemoryProperty, RandomDagsNeverOverlapAndTotalsAreOrdered) { run_property(1, 300, {}); }

TEST(MemoryProperty, RandomDagsWithDeeperHistoryNeverOverlap) {
  test::RandomGraphOptions gopt;
  gopt.history_depth = static_cast<int>(kMaxHistoryDepth);
  run_property(1, 150, {}, gopt);
}

TEST(MemoryProperty, RandomDagsWithoutHistoryOrExternals) { run_property(5000, 60, {}, {false, false}); }

TEST(MemoryProperty, RandomDagsWithoutAliasingNeverShareAByte) {
  CompileOptions o;
  o.alias = false;
  run_property(1000, 120, o);
  for (std::uint32_t seed = 1000; seed < 1040; ++seed) {
    const GraphDesc g = test::random_graph(seed, test::random_pass_count(seed));
    const auto plan = compile_checked(g, o, describe(seed, 0));
    EXPECT_EQ(plan.memory.aliased_bytes, plan.memory.unaliased_bytes) << "seed " << seed;
  }
}

TEST(MemoryProperty, RandomDagsRespectMaxHeapBytes) {
  for (std::uint64_t limit : {std::uint64_t{1} << 20, std::uint64_t{8} << 20, std::uint64_t{64} << 20}) {
    for (bool alias : {true, false}) {
      CompileOptions o;
      o.alias = alias;
      o.max_heap_bytes = limit;
      run_property(2000 + static_cast<std::uint32_t>(limit >> 20), 40, o);
    }
  }
}

// Alignments from 1 to 64 KiB and sizes that are not multiples of them.
MemoryRequirements odd_requirements(const ResolvedResource& r) {
  std::uint64_t h = 1469598103934665603ull;
  for (char ch : r.name) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  const std::uint64_t alignment = std::uint64_t{1} << (h % 17);
  const MemoryRequirements base = texel_size_model(r, 1);
  return {base.size + (h >> 20) % 777, alignment};
}

TEST(MemoryProperty, RandomDagsWithCustomAlignmentsStayAligned) {
  // Everything but the order of the totals, which the next tests cover on their own.
  CompileOptions o;
  o.requirements = odd_requirements;
  run_property(3000, 150, o, {}, false);
  o.alias = false;
  run_property(3500, 50, o, {}, false);
}

TEST(MemoryProperty, RandomDagsWithCustomAlignmentsKeepTheTotalsOrdered) {
  CompileOptions o;
  o.requirements = odd_requirements;
  run_property(3000, 150, o);
  o.alias = false;
  run_property(3500, 50, o);
}

// The aliased plan adds up the unaliased layout without making it; the plan compiled without
// aliasing makes it and adds up its heaps. Both totals must agree: with history slots, odd
// alignments (padding) and heaps split at small limits.
TEST(MemoryProperty, UnaliasedTotalMatchesTheUnaliasedPlan) {
  int compared = 0;
  for (std::uint64_t limit : {std::uint64_t{1} << 20, std::uint64_t{2} << 30}) {
    for (bool odd : {false, true}) {
      CompileOptions aliased;
      aliased.max_heap_bytes = limit;
      if (odd) aliased.requirements = odd_requirements;
      CompileOptions flat = aliased;
      flat.alias = false;
      for (std::uint32_t seed = 4100; seed < 4160; ++seed) {
        const int n = test::random_pass_count(seed);
        const GraphDesc g = test::random_graph(seed, n);
        const std::string what = describe(seed, n) + ", limit " + std::to_string(limit) + (odd ? ", odd" : "");
        const auto a = compile_checked(g, aliased, what);
        const auto f = compile_checked(g, flat, what);
        std::uint64_t heaps = 0;
        for (const auto& h : f.memory.heaps) heaps += h.bytes;
        ASSERT_EQ(f.memory.unaliased_bytes, heaps) << what;
        EXPECT_EQ(a.memory.unaliased_bytes, f.memory.unaliased_bytes) << what;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 240);
}

TEST(MemoryProperty, CompilingTwiceGivesIdenticalPlacements) {
  for (std::uint32_t seed = 4000; seed < 4060; ++seed) {
    const int n = test::random_pass_count(seed);
    const GraphDesc g = test::random_graph(seed, n);
    const GraphDesc g2 = test::random_graph(seed, n);  // rebuilt from the seed, not copied
    for (bool alias : {true, false}) {
      CompileOptions o;
      o.alias = alias;
      o.max_heap_bytes = 32u << 20;
      const auto a = compile_checked(g, o, describe(seed, n));
      const auto b = compile_checked(g, o, describe(seed, n));
      const auto c = compile_checked(g2, o, describe(seed, n));
      expect_same_placement(a, b, describe(seed, n));
      expect_same_placement(a, c, describe(seed, n));
      if (HasFailure()) return;
    }
  }
}

// The ratios held below and fg_bench_placement's figures are measured on these graphs; a seed
// must draw the same graph whatever compiler built the generator. Two draws as arguments of one
// call once gave g++ (right to left) and clang++ (left to right) different extents and scales,
// and the two builds different placement figures for a placement that did not differ. The
// digests are of the graphs g++ and clang++ both draw now, with and without history and cached.
TEST(MemoryProperty, GeneratorDrawsTheSameGraphsOnEveryCompiler) {
  for (const bool slots : {true, false}) {
    test::RandomGraphOptions opt;
    opt.history = opt.cached = slots;
    std::uint64_t digest = 0;
    for (std::uint32_t seed = 1; seed <= 300; ++seed)
      digest = digest * 31 + test::graph_digest(test::random_graph(seed, test::random_pass_count(seed), opt));
    EXPECT_EQ(digest, slots ? 0xa20961b590dddfdfull : 0x60c819b4498b6e59ull)
        << (slots ? "with" : "without") << " history and cached";
  }
}

TEST(MemoryProperty, GeneratorCoversWhatThePropertiesAreAbout) {
  // Guard against a generator that quietly stops producing the interesting cases.
  int history = 0, imported = 0, big = 0, aliased = 0, culled = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const int n = test::random_pass_count(seed);
    big += n >= 300;
    const auto plan = compile_checked(test::random_graph(seed, n), {}, describe(seed, n));
    for (const auto& p : plan.lifetimes.phys) {
      history += p.role == Role::history_prev;
      imported += p.role == Role::imported;
    }
    aliased += plan.memory.aliased_bytes < plan.memory.unaliased_bytes;
    culled += plan.order.size() < plan.graph.passes.size();
  }
  const std::string counts = "history " + std::to_string(history) + ", imported " + std::to_string(imported) +
                             ", big " + std::to_string(big) + ", aliased " + std::to_string(aliased) + ", culled " +
                             std::to_string(culled);
  EXPECT_GT(history, 50) << counts;
  EXPECT_GT(imported, 50) << counts;
  EXPECT_GT(big, 10) << counts;
  EXPECT_GT(aliased, 200) << counts;
  EXPECT_GT(culled, 200) << counts;
}

}  // namespace memory_property_test
}  // namespace
}  // namespace fg

// ---------------------------------------------------------------------------------------------
// Sizes at the limits.

namespace fg {
namespace {
namespace memory_property_test {

TEST(Memory, TransientsLargerThanTheHeapLimitAliasAmongThemselves) {
  // 33 buffers of 4 GiB, twice the default heap limit, at most 3 alive at a time: they share 3
  // heaps sized to their largest member, as the peak-live bound says (before, each had its own
  // heap: 132 GiB aliased for 12 GiB live).
  constexpr std::uint64_t kFour = 4ull << 30;
  GraphBuilder b({64, 64});
  for (int i = 0; i < 33; ++i) b.buffer('b' + std::to_string(i), kFour);
  b.texture("out", Format::rgba8);
  for (int i = 0; i < 33; ++i) {
    auto p = b.pass('p' + std::to_string(i));
    if (i >= 1) p.read('b' + std::to_string(i - 1), Access::storage_read);
    if (i >= 2) p.read('b' + std::to_string(i - 2), Access::storage_read);
    p.write('b' + std::to_string(i), Access::storage_write);
  }
  b.pass("last").read("b32", Access::storage_read).read("b31", Access::storage_read).write("out");
  b.output("out");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "oversized");
  const auto bad = memory_violations(plan, o);
  EXPECT_TRUE(bad.empty()) << (bad.empty() ? "" : bad.front());
  EXPECT_EQ(plan.memory.unaliased_bytes, 33 * kFour + 65536);
  EXPECT_EQ(plan.memory.peak_live_bytes, 3 * kFour + 65536);
  EXPECT_EQ(plan.memory.aliased_bytes, plan.memory.peak_live_bytes);
}

TEST(Memory, AHistorySlotGrowsWhereThatCostsLessThanTheGeneralHeap) {
  // x (8 MiB) is read as x@prev at position 0 and written at 3: its prev slot is dead from 1 on,
  // its current slot until 2. `big` (10 MiB) lives at 1 and 2, in neither slot as they are;
  // growing both slots by 2 MiB (4 MiB in all) costs less than 10 MiB more of the general heap.
  GraphBuilder b({1024, 1024});
  b.texture("x", Format::rgba16f).history();
  b.texture("big", Format::rgba16f).extent(1024, 1280);
  for (const char* n : {"a", "c", "out"}) b.texture(n, Format::r8);
  b.pass("p0").read_prev("x").write("a");
  b.pass("p1").read("a").write("big");
  b.pass("p2").read("big").write("c");
  b.pass("p3").read("c").write("x");
  b.pass("p4").read("x").write("out");
  b.output("out");
  CompileOptions o;
  const auto plan = compile_checked(b.build(), o, "slot growth");
  const auto bad = memory_violations(plan, o);  // the slots of x the same size, x alone at offset 0
  EXPECT_TRUE(bad.empty()) << (bad.empty() ? "" : bad.front());
  const auto* big = plan.placement("big");
  const auto* x = plan.placement("x");
  ASSERT_NE(big, nullptr);
  ASSERT_NE(x, nullptr);
  const auto& heap = plan.memory.heaps[static_cast<std::size_t>(big->heap)];
  EXPECT_GT(heap.copies, 0);
  EXPECT_EQ(heap.history_resource, plan.physical("x")->logical);
  EXPECT_EQ(heap.bytes, big->size);
  EXPECT_EQ(plan.memory.heaps[static_cast<std::size_t>(x->heap)].bytes, big->size);
  // Both slots at 8 MiB and `big` in the general heap would take 26 MiB before the rest.
  EXPECT_LT(plan.memory.aliased_bytes, 2 * x->size + big->size);
}

TEST(Memory, ByteTotalsSaturateInsteadOfWrapping) {
  // A requirements callback may report anything; four resources of 2^62 bytes alive together
  // total 2^64. Before, the sweep overflowed signed arithmetic and release builds reported 0.
  GraphBuilder b({64, 64});
  for (const char* r : {"a", "b", "c", "d"}) b.buffer(r, 1024);
  b.pass("p")
      .write("a", Access::storage_write)
      .write("b", Access::storage_write)
      .write("c", Access::storage_write)
      .write("d", Access::storage_write);
  for (const char* r : {"a", "b", "c", "d"}) b.output(r);
  CompileOptions o;
  o.requirements = [](const ResolvedResource&) { return MemoryRequirements{1ull << 62, 256}; };
  const auto plan = compile_checked(b.build(), o, "huge");
  EXPECT_EQ(plan.memory.peak_live_bytes, UINT64_MAX);
  EXPECT_EQ(plan.memory.aliased_bytes, UINT64_MAX);
  EXPECT_EQ(plan.memory.unaliased_bytes, UINT64_MAX);
}

TEST(Memory, ResourcesBeyondTheDocumentedLimitAreErrors) {
  GraphBuilder b({16384, 16384});
  b.buffer("huge", 1ull << 62);
  b.buffer("ok", kMaxResourceBytes);
  b.texture("array", Format::rgba32f).layers(2048);  // 8 TiB
  b.texture("many", Format::r8).extent(4, 4).layers(kMaxLayers + 1);
  b.pass("p").write("huge", Access::storage_write).write("ok", Access::storage_write).write("array").write("many");
  b.output("huge").output("ok").output("array").output("many");
  Diagnostics d;
  compile(b.build(), CompileOptions{}, d);
  const std::string all = d.format();
  EXPECT_NE(all.find("buffer 'huge' has 4611686018427387904 bytes, beyond the limit of 1099511627776"),
            std::string::npos)
      << all;
  EXPECT_EQ(all.find("'ok'"), std::string::npos) << all;
  EXPECT_NE(all.find("'array' needs 8796093022208 bytes, beyond the limit"), std::string::npos) << all;
  EXPECT_NE(all.find("'many' has 2049 layers, beyond the limit of 2048"), std::string::npos) << all;
}

}  // namespace memory_property_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace memory_property_test {

// The placement as first written, kept here as the reference: greedy in one order (by decreasing
// size, ties by first use of its placement interval, or another key first), each resource at the lowest aligned offset,
// in the first heap (history slots first) that fits, that misses every placed resource whose placement interval
// overlaps its own; found by scanning every placed resource. Returns the (heap, offset) of each physical resource (heap
// -1 for imported ones) and the heap sizes, from the plan's sizes, alignments and intervals.
struct ReferencePlacement {
  std::vector<std::pair<int, std::uint64_t>> at;
  std::vector<std::uint64_t> heap_bytes;
  std::uint64_t total = 0;
};
// The orders the placer tries (memory.cpp's PlaceOrder): size or lifetime length sorted first,
// largest first; then size, first use and index.
enum class Order { largest, longest };

ReferencePlacement greedy_scan(const CompiledGraph& plan, const CompileOptions& opts, Order how) {
  const auto& phys = plan.lifetimes.phys;
  const auto iv = placement_intervals(plan);
  const auto& sized = plan.memory.placements;
  ReferencePlacement r;
  r.at.assign(phys.size(), {-1, 0});
  std::vector<std::uint64_t> capacity;  // slot heaps
  auto place = [&](std::size_t i, int heap, std::uint64_t offset) {
    r.at[i] = {heap, offset};
    r.heap_bytes[static_cast<std::size_t>(heap)] =
        std::max(r.heap_bytes[static_cast<std::size_t>(heap)], offset + sized[i].size);
  };
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    if (phys[i].role == Role::imported) continue;
    if (phys[i].role == Role::history_prev) {
      const auto cur = static_cast<std::size_t>(plan.lifetimes.current_of[static_cast<std::size_t>(phys[i].logical)]);
      r.heap_bytes.push_back(0);
      r.heap_bytes.push_back(0);
      place(i, static_cast<int>(r.heap_bytes.size()) - 2, 0);
      place(cur, static_cast<int>(r.heap_bytes.size()) - 1, 0);
      capacity.push_back(sized[i].size);
      capacity.push_back(sized[cur].size);
    }
  }
  // Each cached resource alone in a heap nothing else may use.
  std::vector<bool> cached_heap(r.heap_bytes.size(), false);
  for (std::size_t i = 0; i < phys.size(); ++i) {
    if (phys[i].role != Role::cached) continue;
    r.heap_bytes.push_back(0);
    cached_heap.push_back(true);
    place(i, static_cast<int>(r.heap_bytes.size()) - 1, 0);
    capacity.push_back(sized[i].size);
  }
  for (std::size_t i = 0; i < phys.size(); ++i)
    if (phys[i].role != Role::imported && r.at[i].first < 0) order.push_back(i);
  const auto key = [&](std::size_t i) -> std::uint64_t {
    const auto length = static_cast<std::uint64_t>(std::max(0, iv[i].last - iv[i].first + 1));
    return how == Order::largest ? sized[i].size : length;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (key(a) != key(b)) return key(a) > key(b);
    if (sized[a].size != sized[b].size) return sized[a].size > sized[b].size;
    return iv[a].first < iv[b].first;  // outputs and exported resources start at 0
  });
  for (std::size_t i : order) {
    int chosen = -1;
    std::uint64_t offset = 0;
    for (std::size_t h = 0; h < r.heap_bytes.size() && chosen < 0; ++h) {
      if (h < cached_heap.size() && cached_heap[h]) continue;
      std::vector<std::pair<std::uint64_t, std::uint64_t>> busy;
      for (std::size_t j = 0; j < phys.size(); ++j) {
        if (r.at[j].first != static_cast<int>(h)) continue;
        const bool lives_i = iv[i].first >= 0 && iv[i].first <= iv[i].last;
        const bool lives_j = iv[j].first >= 0 && iv[j].first <= iv[j].last;
        if (lives_i && lives_j && iv[i].first <= iv[j].last && iv[j].first <= iv[i].last)
          busy.emplace_back(r.at[j].second, r.at[j].second + sized[j].size);
      }
      std::sort(busy.begin(), busy.end());
      std::uint64_t off = 0;
      for (const auto& [begin, end] : busy) {
        if (off + sized[i].size <= begin) break;
        off = std::max(off, align_up(end, sized[i].alignment));
      }
      const std::uint64_t cap = h < capacity.size() ? capacity[h] : std::max(opts.max_heap_bytes, r.heap_bytes[h]);
      if (off + sized[i].size <= cap) {
        chosen = static_cast<int>(h);
        offset = off;
      }
    }
    if (chosen < 0) {
      r.heap_bytes.push_back(0);
      chosen = static_cast<int>(r.heap_bytes.size()) - 1;
      offset = 0;
    }
    place(i, chosen, offset);
  }
  for (auto b : r.heap_bytes) r.total += b;
  return r;
}

// The reference of the old placer: a graph of up to 64 placed resources is scanned largest first
// and longest first and the smaller layout kept (largest first on a tie); a larger one largest
// first only.
ReferencePlacement best_scan(const CompiledGraph& plan, const CompileOptions& opts) {
  std::size_t placed = 0;
  for (const auto& p : plan.lifetimes.phys) placed += p.role != Role::imported;
  ReferencePlacement best = greedy_scan(plan, opts, Order::largest);
  if (placed > 64) return best;
  ReferencePlacement longest = greedy_scan(plan, opts, Order::longest);
  return longest.total < best.total ? longest : best;
}

// The placer tries more ways than the plain scans and keeps the smallest: it is never larger than
// their best (or than the unaliased layout, which it keeps when aliasing saves nothing).
void expect_no_worse_than_greedy_scan(const CompiledGraph& plan, const CompileOptions& opts, const std::string& what) {
  const auto ref = best_scan(plan, opts);
  EXPECT_LE(plan.memory.aliased_bytes, std::min(ref.total, plan.memory.unaliased_bytes)) << what;
}

// On random DAGs with and without heap limits and odd alignments, and on the gather,
// long-lifetime and chain shapes of the compile benchmark.
TEST(MemoryProperty, PlacementsAreNeverLargerThanTheGreedyScansOnRandomDagsAndBenchmarkShapes) {
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    const int n = test::random_pass_count(seed);
    expect_no_worse_than_greedy_scan(compile_checked(test::random_graph(seed, n), {}, describe(seed, n)), {},
                                     describe(seed, n));
    if (HasFailure()) return;
  }
  CompileOptions small_heaps;
  small_heaps.max_heap_bytes = 8u << 20;
  for (std::uint32_t seed = 2000; seed < 2040; ++seed) {
    const int n = test::random_pass_count(seed);
    expect_no_worse_than_greedy_scan(compile_checked(test::random_graph(seed, n), small_heaps, describe(seed, n)),
                                     small_heaps, "8 MiB heaps, " + describe(seed, n));
    if (HasFailure()) return;
  }
  CompileOptions aligned;
  aligned.requirements = odd_requirements;
  for (std::uint32_t seed = 3000; seed < 3100; ++seed) {
    const int n = test::random_pass_count(seed);
    expect_no_worse_than_greedy_scan(compile_checked(test::random_graph(seed, n), aligned, describe(seed, n)), aligned,
                                     "odd alignments, " + describe(seed, n));
    if (HasFailure()) return;
  }
  expect_no_worse_than_greedy_scan(compile_checked(bench::synthetic_gather(300), {}, "gather"), {}, "gather");
  expect_no_worse_than_greedy_scan(compile_checked(bench::synthetic_long_lifetimes(400), {}, "long lifetimes"), {},
                                   "long lifetimes");
  expect_no_worse_than_greedy_scan(compile_checked(bench::synthetic_chain(600), {}, "chain"), {}, "chain");
  expect_no_worse_than_greedy_scan(compile_checked(bench::synthetic_gather(200), small_heaps, "gather"), small_heaps,
                                   "gather, 8 MiB heaps");
}

double bound_ratio(const MemoryPlan& m) {
  return static_cast<double>(m.aliased_bytes) / static_cast<double>(std::max<std::uint64_t>(m.peak_live_bytes, 1));
}

// Placement at the bound: aliased_bytes at most 1.01x peak_live_bytes (both over every placed
// resource, history slots and cached heaps included) on the default graph at three sizes. On the
// 300 seeded random DAGs the plan is not at that bound on every graph: their median, worst and
// count above 1.01 are held where they stand (1.0007, 1.1505, 103; 1.0029, 1.3806 and 119 before
// the improving search and slot growth) so that a placer that packs worse fails. A property of
// the plan, deterministic; fg_bench_placement (tools/bench/placement.cpp) prints the same ratios.
TEST(MemoryProperty, AliasedIsWithinOnePercentOfPeakLiveOnTheDefaultGraphAndHeldOnRandomDags) {
  const Registry reg = passes::builtin_registry();
  Diagnostics d;
  const auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, d);
  ASSERT_TRUE(g) << d.format();
  for (const Extent2D size : {Extent2D{1280, 720}, Extent2D{1920, 1080}, Extent2D{3840, 2160}}) {
    CompileOptions o;
    o.output_size = size;
    const auto plan = compile_checked(*g, o, "default.yaml");
    EXPECT_LE(bound_ratio(plan.memory), 1.01) << "default.yaml at " << size.width << "x" << size.height << ": "
                                              << plan.memory.aliased_bytes << " / " << plan.memory.peak_live_bytes;
    EXPECT_TRUE(memory_violations(plan, o).empty());
  }
  std::vector<double> ratios;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const int n = test::random_pass_count(seed);
    ratios.push_back(bound_ratio(compile_checked(test::random_graph(seed, n), {}, describe(seed, n)).memory));
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_LE(ratios[ratios.size() / 2], 1.0008);
  EXPECT_LE(ratios.back(), 1.1506);
  EXPECT_LE(std::count_if(ratios.begin(), ratios.end(), [](double r) { return r > 1.01; }), 103);
}

}  // namespace memory_property_test
}  // namespace
}  // namespace fg
