// Validation, culling and scheduling: which passes survive, in what order, which version each
// read sees, and which mistakes are reported (with what names in the message).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace compile_cull_order_test {

using test::compile_ok;

// Compiles a graph that must be rejected; returns every error message joined by newlines.
std::string compile_errors(const GraphDesc& g, const CompileOptions& opts = {}) {
  Diagnostics d;
  compile(g, opts, d);
  EXPECT_TRUE(d.has_errors()) << "the graph was accepted";
  std::string all;
  for (const auto& item : d.items())
    if (item.severity == Severity::error) all += item.message + "\n";
  return all;
}

int count_of(const std::string& text, const std::string& word) {
  int n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

std::vector<std::string> order_names(const CompiledGraph& plan) {
  std::vector<std::string> names;
  for (int p : plan.order) names.push_back(plan.graph.passes[static_cast<std::size_t>(p)].name);
  return names;
}

using Names = std::vector<std::string>;

// ---------------------------------------------------------------------------------------------
// Building

TEST(Builder, TheBuiltDescriptionHoldsNoSpareCapacity) {
  GraphBuilder b({64, 64});
  for (int i = 0; i < 37; ++i) {
    b.texture('t' + std::to_string(i), Format::rgba8);
    auto p = b.pass('p' + std::to_string(i));
    if (i > 0) p.read('t' + std::to_string(i - 1));
    p.write('t' + std::to_string(i));
  }
  b.output("t36");
  const GraphDesc g = std::move(b).build();
  EXPECT_EQ(g.passes.size(), 37u);
  EXPECT_EQ(g.passes.capacity(), g.passes.size());
  EXPECT_EQ(g.resources.capacity(), g.resources.size());
  EXPECT_EQ(g.passes[5].reads.front().resource, "t4");
  compile_ok(g);
}

// ---------------------------------------------------------------------------------------------
// The validated graph's lists

// A pass's reads, writes, deps and producers, and a resource's writers, are slices of arrays the
// validated graph holds. A copy (or a copy-assigned graph) points into arrays of its own, equal
// to the original's and whole after the original is gone; a move keeps them.
TEST(Validated, ACopyHoldsListsOfItsOwnAndAMoveKeepsThem) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f).history();
  b.texture("y", Format::rgba8);
  b.pass("w0").write("x");
  b.pass("mix").read("x").read_prev("x").write("y");
  b.pass("w1").read("y").write("x", Access::color);
  b.output("x");
  auto original = std::make_unique<ValidatedGraph>(compile_ok(b.build()).graph);
  struct Lists {
    std::vector<int> reads, writes, deps, producers;
  };
  const auto lists_of = [](const ValidatedGraph& g) {
    std::vector<Lists> out;
    for (const auto& p : g.passes) {
      Lists l;
      for (const auto& a : p.reads) l.reads.push_back(a.resource * 100 + a.version + (a.prev ? 50 : 0));
      for (const auto& a : p.writes) l.writes.push_back(a.resource * 100 + a.version);
      l.deps.assign(p.deps.begin(), p.deps.end());
      l.producers.assign(p.producers.begin(), p.producers.end());
      out.push_back(l);
    }
    return out;
  };
  const auto within = [](const auto* p, const auto& pool) {
    return p >= pool.data() && p <= pool.data() + pool.size();
  };
  const auto expect_own = [&](const ValidatedGraph& g, const std::vector<Lists>& want, const char* what) {
    SCOPED_TRACE(what);
    ASSERT_EQ(g.passes.size(), want.size());
    const auto got = lists_of(g);
    for (std::size_t i = 0; i < want.size(); ++i) {
      const auto& p = g.passes[i];
      EXPECT_EQ(got[i].reads, want[i].reads) << p.name;
      EXPECT_EQ(got[i].writes, want[i].writes) << p.name;
      EXPECT_EQ(got[i].deps, want[i].deps) << p.name;
      EXPECT_EQ(got[i].producers, want[i].producers) << p.name;
      EXPECT_TRUE(within(p.reads.data(), g.access_pool) && within(p.writes.data(), g.access_pool)) << p.name;
      EXPECT_TRUE(within(p.deps.data(), g.edge_pool) && within(p.producers.data(), g.edge_pool)) << p.name;
    }
    EXPECT_EQ(g.writers[0], std::vector<int>({0, 2}));
    EXPECT_TRUE(within(g.writers[0].data(), g.writer_pool));
  };
  const auto want = lists_of(*original);
  // w0 writes x (version 0); mix reads it and last frame's copy; w1 rewrites x after mix read it.
  EXPECT_EQ(want[1].reads, std::vector<int>({0, 50 - 1}));
  EXPECT_EQ(want[2].deps, std::vector<int>({0, 1}));
  EXPECT_EQ(want[2].producers, std::vector<int>({0, 1}));
  ValidatedGraph copy = *original;
  ValidatedGraph assigned;
  assigned = *original;
  original.reset();
  expect_own(copy, want, "copy");
  expect_own(assigned, want, "copy-assigned");
  const ValidatedGraph moved = std::move(copy);
  expect_own(moved, want, "moved");
}

// ---------------------------------------------------------------------------------------------
// Culling

TEST(Cull, DeadChainIsCulledAndTheOutputChainSurvives) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("b", Format::rgba8);
  b.texture("c", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("dead0").write("a");
  b.pass("dead1").read("a").write("b");
  b.pass("dead2").read("b").write("c");
  b.pass("live").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("dead0"));
  EXPECT_TRUE(plan.is_culled("dead1"));
  EXPECT_TRUE(plan.is_culled("dead2"));
  EXPECT_FALSE(plan.is_culled("live"));
  EXPECT_EQ(order_names(plan), Names({"live"}));
  // Culled resources have no physical copy and no placement.
  EXPECT_EQ(plan.physical("a"), nullptr);
  EXPECT_EQ(plan.physical("c"), nullptr);
  ASSERT_NE(plan.physical("out"), nullptr);
  EXPECT_EQ(plan.lifetimes.phys.size(), 1u);
  EXPECT_EQ(plan.position_of("dead1"), -1);
  EXPECT_TRUE(plan.barriers_before("dead1").empty());
}

TEST(Cull, ProducersOfAnOutputAreKeptTransitively) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("b", Format::rgba8);
  b.texture("side", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("pa").write("a");
  b.pass("pb").read("a").write("b").write("side", Access::color);
  b.pass("pout").read("b").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_EQ(order_names(plan), Names({"pa", "pb", "pout"}));
  // `side` is written by a live pass, so it exists even though nobody reads it.
  ASSERT_NE(plan.physical("side"), nullptr);
}

TEST(Cull, BranchNotReachingAnOutputIsCulled) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("dbg", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("pa").write("a");
  b.pass("debug_view").read("a").write("dbg");
  b.pass("pout").read("a").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("debug_view"));
  EXPECT_EQ(order_names(plan), Names({"pa", "pout"}));
  EXPECT_EQ(plan.physical("dbg"), nullptr);
}

TEST(Cull, SideEffectPassIsKeptWithItsProducers) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("unused", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("pa").write("a");
  b.pass("readback").read("a", Access::transfer_src).side_effect();
  b.pass("dead").read("a").write("unused");
  b.pass("pout").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_FALSE(plan.is_culled("pa"));
  EXPECT_FALSE(plan.is_culled("readback"));
  EXPECT_TRUE(plan.is_culled("dead"));
  EXPECT_TRUE(plan.graph.passes[static_cast<std::size_t>(plan.pass_index("readback"))].side_effect);
}

TEST(Cull, WritingAnImportedOrExportedResourceIsASideEffect) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("swap", Format::bgra8).imported();
  b.texture("engine_copy", Format::rgba16f).exported();
  b.texture("out", Format::rgba8);
  b.pass("pa").write("a");
  b.pass("blit").read("a").write("swap", Access::color);
  b.pass("export").read("a").write("engine_copy");
  b.pass("only_reads_import").read("swap", Access::transfer_src).write("out", Access::transfer_dst);
  b.pass("pout").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_FALSE(plan.is_culled("blit"));
  EXPECT_FALSE(plan.is_culled("export"));
  EXPECT_FALSE(plan.is_culled("pa"));
  const auto& g = plan.graph;
  EXPECT_TRUE(g.passes[static_cast<std::size_t>(plan.pass_index("blit"))].side_effect);
  EXPECT_TRUE(g.passes[static_cast<std::size_t>(plan.pass_index("export"))].side_effect);
  EXPECT_FALSE(g.passes[static_cast<std::size_t>(plan.pass_index("pout"))].side_effect);
  // Reading an imported resource alone is no side effect, but writing the output keeps it here.
  EXPECT_FALSE(g.passes[static_cast<std::size_t>(plan.pass_index("only_reads_import"))].side_effect);
}

TEST(Cull, PassThatOnlyReadsAnImportIsCulled) {
  GraphBuilder b;
  b.texture("env", Format::rgba16f).imported();
  b.texture("scratch", Format::rgba16f);
  b.texture("out", Format::rgba8);
  b.pass("looks_at_env").read("env").write("scratch");
  b.pass("pout").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("looks_at_env"));
  EXPECT_EQ(plan.physical("env"), nullptr);
}

TEST(Cull, EveryWriterOfAnOutputIsKept) {
  GraphBuilder b;
  b.texture("out", Format::rgba8);
  b.pass("clear").write("out", Access::transfer_dst);
  b.pass("draw").write("out", Access::color);
  b.pass("overlay").read("out", Access::storage_read).write("out", Access::storage_write);
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_EQ(order_names(plan), Names({"clear", "draw", "overlay"}));
}

TEST(Cull, AllCulledWarns) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("o", Format::rgba8).imported();
  b.pass("pa").write("a");
  b.output("o");
  Diagnostics d;
  const auto plan = compile(b.build(), {}, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  EXPECT_TRUE(plan.order.empty());
  bool warned = false;
  for (const auto& item : d.items())
    warned = warned || (item.severity == Severity::warning && item.message.find("culled") != std::string::npos);
  EXPECT_TRUE(warned) << d.format();
}

// A pass that reads an intermediate version of x is kept by a later live writer of x even when
// nothing reads what it writes: the later writer depends on it (write after read), and culling
// keeps everything a live pass depends on (README, "Culling").
TEST(Cull, ReaderOfAnEarlierVersionIsCulledWhenNothingUsesItsOutput) {
  GraphBuilder b;
  b.texture("x", Format::rgba8);
  b.texture("unused", Format::rgba8);
  b.pass("w0").write("x");
  b.pass("peek").read("x").write("unused");
  b.pass("w1").read("x", Access::storage_read).write("x", Access::storage_write);
  b.output("x");
  const auto plan = compile_ok(b.build());
  // The later writer must run after it (write after read), but that ordering keeps nothing alive.
  EXPECT_TRUE(plan.is_culled("peek"));
  EXPECT_EQ(order_names(plan), Names({"w0", "w1"}));
  // Once something needs its output it runs, before the writer that replaces what it read.
  GraphBuilder k;
  k.texture("x", Format::rgba8);
  k.texture("used", Format::rgba8);
  k.pass("w0").write("x");
  k.pass("w1").read("x", Access::storage_read).write("x", Access::storage_write);
  k.pass("peek").read("x").write("used");
  k.output("x").output("used");
  // Declared after w1, peek reads w1's version; declared before, it would read w0's.
  EXPECT_EQ(order_names(compile_ok(k.build())), Names({"w0", "w1", "peek"}));
  GraphBuilder e;
  e.texture("x", Format::rgba8);
  e.texture("used", Format::rgba8);
  e.pass("w0").write("x");
  e.pass("peek").read("x").write("used");
  e.pass("w1").read("x", Access::storage_read).write("x", Access::storage_write);
  e.output("x").output("used");
  EXPECT_EQ(order_names(compile_ok(e.build())), Names({"w0", "peek", "w1"}));
  // Without the later writer the same reader is dead.
  GraphBuilder c;
  c.texture("x", Format::rgba8);
  c.texture("unused", Format::rgba8);
  c.pass("w0").write("x");
  c.pass("peek").read("x").write("unused");
  c.output("x");
  EXPECT_TRUE(compile_ok(c.build()).is_culled("peek"));
}

// ---------------------------------------------------------------------------------------------
// Scheduling

TEST(Schedule, IndependentPassesKeepDeclarationOrder) {
  GraphBuilder b;
  std::vector<std::string> expect;
  for (int i = 0; i < 8; ++i) {
    const std::string r = 'r' + std::to_string(i);
    b.texture(r, Format::rgba8);
    b.pass('p' + std::to_string(i)).write(r);
    b.output(r);
    expect.push_back('p' + std::to_string(i));
  }
  const auto plan = compile_ok(b.build());
  EXPECT_EQ(order_names(plan), expect);
}

TEST(Schedule, ConsumerDeclaredFirstRunsAfterItsProducerOthersKeepOrder) {
  GraphBuilder b;
  b.texture("y", Format::rgba8);
  b.texture("z", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("consumer").read("y").read("z").write("out");  // no writer of y/z before: sees final versions
  b.pass("free").write("z");
  b.pass("producer").write("y");
  b.output("out");
  const auto plan = compile_ok(b.build());
  // Kahn's algorithm with the lowest declaration index first: free (1), producer (2), consumer (0).
  EXPECT_EQ(order_names(plan), Names({"free", "producer", "consumer"}));
  const auto& c = plan.graph.passes[static_cast<std::size_t>(plan.pass_index("consumer"))];
  EXPECT_EQ(c.deps, std::vector<int>({1, 2}));
}

TEST(Schedule, TiesAreBrokenByLowestDeclarationIndexNotDepth) {
  // Two chains: a0 -> a1 -> a2 and b0 -> b1. Declaration a0 b0 a1 b1 a2.
  GraphBuilder b;
  for (const char* r : {"a0", "a1", "a2", "b0", "b1"}) b.texture(r, Format::r8);
  b.pass("A0").write("a0");
  b.pass("B0").write("b0");
  b.pass("A1").read("a0").write("a1");
  b.pass("B1").read("b0").write("b1");
  b.pass("A2").read("a1").write("a2");
  b.output("a2").output("b1");
  const auto plan = compile_ok(b.build());
  EXPECT_EQ(order_names(plan), Names({"A0", "B0", "A1", "B1", "A2"}));

  // Declared backwards, the same DAG runs each chain's producer first but keeps low indices early.
  GraphBuilder r;
  for (const char* n : {"a0", "a1", "a2", "b0", "b1"}) r.texture(n, Format::r8);
  r.pass("A2").read("a1").write("a2");  // 0
  r.pass("B1").read("b0").write("b1");  // 1
  r.pass("A1").read("a0").write("a1");  // 2
  r.pass("B0").write("b0");             // 3
  r.pass("A0").write("a0");             // 4
  r.output("a2").output("b1");
  const auto rplan = compile_ok(r.build());
  // Ready at start: B0 (3), A0 (4). B0 -> B1 (1) ready; lowest is B1, then A0, A1, A2.
  EXPECT_EQ(order_names(rplan), Names({"B0", "B1", "A0", "A1", "A2"}));
}

TEST(Schedule, CompilingTwiceGivesTheSameOrder) {
  GraphBuilder b;
  for (int i = 0; i < 20; ++i) b.texture('r' + std::to_string(i), Format::rgba8);
  for (int i = 19; i >= 0; --i) {
    auto p = b.pass('p' + std::to_string(i));
    if (i > 0) p.read('r' + std::to_string(i - 1));
    if (i > 3) p.read('r' + std::to_string(i - 4));
    p.write('r' + std::to_string(i));
  }
  b.output("r19");
  const GraphDesc g = b.build();
  const auto p1 = compile_ok(g);
  const auto p2 = compile_ok(g);
  EXPECT_EQ(p1.order, p2.order);
  EXPECT_EQ(p1.order.size(), 20u);
  // Each pass after its producers.
  for (int i = 1; i < 20; ++i)
    EXPECT_LT(p1.position_of('p' + std::to_string(i - 1)), p1.position_of('p' + std::to_string(i)));
}

// ---------------------------------------------------------------------------------------------
// Versions

TEST(Versions, ReadersBetweenWritesSeeTheVersionDeclaredBeforeThem) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f);
  b.texture("r1", Format::rgba8);
  b.texture("r2", Format::rgba8);
  b.pass("w0").write("x");                 // 0: version 0
  b.pass("read0").read("x").write("r1");   // 1: sees version 0
  b.pass("w1").write("x", Access::color);  // 2: version 1
  b.pass("read1").read("x").write("r2");   // 3: sees version 1
  b.output("r1").output("r2");
  const auto plan = compile_ok(b.build());
  const auto& g = plan.graph;
  const int x = 0;
  ASSERT_EQ(g.writers[x], std::vector<int>({0, 2}));
  EXPECT_EQ(g.passes[0].writes[0].version, 0);
  EXPECT_EQ(g.passes[1].reads[0].version, 0);
  EXPECT_EQ(g.passes[2].writes[0].version, 1);
  EXPECT_EQ(g.passes[3].reads[0].version, 1);
  // w1 waits for w0 (write after write) and read0 (write after read); read1 only for w1.
  EXPECT_EQ(g.passes[2].deps, std::vector<int>({0, 1}));
  EXPECT_EQ(g.passes[3].deps, std::vector<int>({2}));
  EXPECT_EQ(g.passes[1].deps, std::vector<int>({0}));
  EXPECT_EQ(order_names(plan), Names({"w0", "read0", "w1", "read1"}));
}

TEST(Versions, ReadModifyWriteChainBuildsOneVersionPerPass) {
  GraphBuilder b;
  b.buffer("counts", 4096);
  b.pass("clear").write("counts", Access::transfer_dst);
  b.pass("acc1").read("counts", Access::storage_read).write("counts", Access::storage_write);
  b.pass("acc2").read("counts", Access::storage_read).write("counts", Access::storage_write);
  b.pass("acc3").read("counts", Access::storage_read).write("counts", Access::storage_write);
  b.output("counts");
  const auto plan = compile_ok(b.build());
  const auto& g = plan.graph;
  ASSERT_EQ(g.writers[0], std::vector<int>({0, 1, 2, 3}));
  for (int k = 1; k <= 3; ++k) {
    const auto& p = g.passes[static_cast<std::size_t>(k)];
    EXPECT_EQ(p.reads[0].version, k - 1) << p.name;
    EXPECT_EQ(p.writes[0].version, k) << p.name;
    EXPECT_EQ(p.deps, std::vector<int>({k - 1})) << p.name;
  }
  EXPECT_EQ(order_names(plan), Names({"clear", "acc1", "acc2", "acc3"}));
}

TEST(Versions, ReaderDeclaredBeforeAnyWriterSeesTheFinalVersion) {
  GraphBuilder b;
  b.texture("x", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("late_reader").read("x").write("out");                                    // 0
  b.pass("w0").write("x");                                                         // 1
  b.pass("w1").read("x", Access::storage_read).write("x", Access::storage_write);  // 2
  b.output("out");
  const auto plan = compile_ok(b.build());
  const auto& g = plan.graph;
  EXPECT_EQ(g.passes[0].reads[0].version, 1);
  EXPECT_EQ(g.passes[0].deps, std::vector<int>({2}));
  EXPECT_EQ(order_names(plan), Names({"w0", "w1", "late_reader"}));
}

TEST(Versions, ImportedContentsAreVersionMinusOneAndTheFirstWriterWaitsForTheirReaders) {
  GraphBuilder b;
  b.texture("img", Format::rgba8).imported();
  b.texture("copy", Format::rgba8);
  b.pass("snapshot").read("img", Access::transfer_src).write("copy", Access::transfer_dst);  // 0
  b.pass("overwrite").write("img", Access::storage_write);                                   // 1
  b.output("copy");
  const auto plan = compile_ok(b.build());
  const auto& g = plan.graph;
  EXPECT_EQ(g.passes[0].reads[0].version, -1);
  EXPECT_EQ(g.passes[1].deps, std::vector<int>({0}));
  EXPECT_EQ(order_names(plan), Names({"snapshot", "overwrite"}));
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(Errors, TwoPassCycleNamesBothPassesInOrder) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("c", Format::rgba8);
  b.pass("first").read("c").write("a");  // c: no writer before -> final version (second's)
  b.pass("second").read("a").write("c");
  b.output("c");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("'first' -> 'second' -> 'first'"), std::string::npos) << e;
}

TEST(Errors, ThreePassCycleIsReportedOnceWithEveryPass) {
  GraphBuilder b;
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba8);
  b.pass("ok").write("out");
  b.pass("p0").read("c").write("a");
  b.pass("p1").read("a").write("b");
  b.pass("p2").read("b").write("c");
  b.output("out");
  const std::string e = compile_errors(b.build());
  EXPECT_EQ(count_of(e, "cycle"), 1) << e;
  EXPECT_NE(e.find("'p0' -> 'p1' -> 'p2' -> 'p0'"), std::string::npos) << e;
  EXPECT_EQ(e.find("'ok'"), std::string::npos) << e;
}

TEST(Errors, TwoSeparateCyclesAreBothReported) {
  GraphBuilder b;
  for (const char* r : {"a", "b", "c", "d"}) b.texture(r, Format::rgba8);
  b.pass("x1").read("b").write("a");
  b.pass("x2").read("a").write("b");
  b.pass("y1").read("d").write("c");
  b.pass("y2").read("c").write("d");
  b.output("b").output("d");
  const std::string e = compile_errors(b.build());
  EXPECT_EQ(count_of(e, "cycle"), 2) << e;
  EXPECT_NE(e.find("'x1' -> 'x2' -> 'x1'"), std::string::npos) << e;
  EXPECT_NE(e.find("'y1' -> 'y2' -> 'y1'"), std::string::npos) << e;
}

TEST(Errors, PrevReadBreaksWhatWouldBeACycle) {
  GraphBuilder b;
  b.texture("a", Format::rgba8);
  b.texture("c", Format::rgba8).history();
  b.pass("first").read_prev("c").write("a");
  b.pass("second").read("a").write("c");
  b.output("c");
  const auto plan = compile_ok(b.build());
  EXPECT_EQ(order_names(plan), Names({"first", "second"}));
}

TEST(Errors, DuplicatePassName) {
  GraphBuilder b;
  b.texture("out", Format::rgba8);
  b.texture("o2", Format::rgba8);
  b.pass("draw").write("out");
  b.pass("draw").write("o2");
  b.output("out").output("o2");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("pass 'draw' is declared twice"), std::string::npos) << e;
}

TEST(Errors, DuplicateResourceName) {
  GraphBuilder b;
  b.texture("hdr", Format::rgba16f);
  b.texture("hdr", Format::rgba8);
  b.pass("draw").write("hdr");
  b.output("hdr");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("resource 'hdr' is declared twice"), std::string::npos) << e;
}

TEST(Errors, PrevOfANonHistoryResource) {
  GraphBuilder b;
  b.texture("color", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("make").write("color");
  b.pass("taa").read("color").read_prev("color").write("out");
  b.output("out");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("'color@prev'"), std::string::npos) << e;
  EXPECT_NE(e.find("not a history resource"), std::string::npos) << e;
}

TEST(Errors, PrevOfAHistoryResourceNothingWrites) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("out", Format::rgba16f);
  b.pass("taa").read_prev("h").write("out");
  b.output("out");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("'h@prev'"), std::string::npos) << e;
  EXPECT_NE(e.find("no pass writes 'h'"), std::string::npos) << e;
}

TEST(Errors, UndefinedResourceReadAndWrittenWithSuggestion) {
  GraphBuilder b;
  b.texture("depth", Format::d32f);
  b.texture("out", Format::rgba8);
  b.pass("z").write("depth", Access::depth_write);
  b.pass("shade").read("detph").write("out");
  b.pass("post").write("ghost");
  b.output("out");
  Diagnostics d;
  compile(b.build(), {}, d);
  ASSERT_TRUE(d.has_errors());
  bool read_err = false, write_err = false;
  for (const auto& item : d.items()) {
    if (item.message.find("pass 'shade' reads undefined resource 'detph'") != std::string::npos) {
      read_err = true;
      EXPECT_NE(item.hint.find("'depth'"), std::string::npos) << item.hint;
    }
    if (item.message.find("pass 'post' writes undefined resource 'ghost'") != std::string::npos) write_err = true;
  }
  EXPECT_TRUE(read_err) << d.format();
  EXPECT_TRUE(write_err) << d.format();
}

TEST(Errors, AccessesTheirResourcesKindOrFormatCannotTakeAreReportedOnceEach) {
  GraphBuilder b;
  b.buffer("buf", 256);
  b.texture("depth", Format::d32f);
  b.texture("color", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("init").write("buf", Access::storage_write).write("depth", Access::depth_write).write("color");
  b.pass("sample_buffer").read("buf", Access::sampled).write("out");
  b.pass("depth_as_storage").read("depth", Access::storage_read).write("out");
  b.pass("color_as_depth").read("color", Access::depth_read).write("out");
  b.pass("fine").read("buf", Access::storage_read).read("depth").read("color").write("out");
  b.output("out");
  Diagnostics d;
  compile(b.build(), {}, d);
  const std::string e = d.format();
  EXPECT_EQ(d.error_count(), 3) << e;
  EXPECT_NE(e.find("pass 'sample_buffer' uses 'buf' as sampled, but it is a buffer"), std::string::npos) << e;
  EXPECT_NE(e.find("pass 'depth_as_storage' uses 'depth' as storage_read, which a depth format (d32f) cannot take"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("pass 'color_as_depth' uses 'color' as depth_read, which needs a depth format, but it is rgba8"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("'fine'"), std::string::npos) << e;
}

TEST(Errors, ALoaderReportedPassSkipsTheKindAndFormatChecks) {
  GraphBuilder b;
  b.buffer("buf", 256);
  b.texture("out", Format::rgba8);
  b.pass("init").write("buf", Access::storage_write);
  b.pass("p").read("buf", Access::sampled).write("out").reported();
  b.output("out");
  compile_ok(b.build());
}

TEST(Errors, ReadOfAResourceNothingWrites) {
  GraphBuilder b;
  b.texture("never", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("p").read("never").write("out");
  b.output("out");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("reads 'never', but no pass writes it"), std::string::npos) << e;
}

TEST(Errors, OutputNeverWrittenAndUnknownOutput) {
  GraphBuilder b;
  b.texture("out", Format::rgba8);
  b.texture("x", Format::rgba8);
  b.pass("p").write("x");
  b.output("out").output("nope");
  const std::string e = compile_errors(b.build());
  EXPECT_NE(e.find("output 'out' is never written"), std::string::npos) << e;
  EXPECT_NE(e.find("output 'nope' is not a declared resource"), std::string::npos) << e;
}

// ---------------------------------------------------------------------------------------------
// Extents

GraphDesc one_texture(const std::function<void(ResourceBuilder&)>& shape, Extent2D size = {1920, 1080}) {
  GraphBuilder b(size);
  auto r = b.texture("t", Format::rgba8);
  shape(r);
  b.pass("p").write("t");
  b.output("t");
  return b.build();
}

TEST(Extents, ScaleThatRoundsToZeroIsAnError) {
  const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.scale(0.0004f); }));
  EXPECT_NE(e.find("the extent of 't' resolves to 0x0"), std::string::npos) << e;
  // Only one axis collapsing is just as bad.
  const std::string e2 = compile_errors(one_texture([](ResourceBuilder& r) { r.scale(1.0f, 0.0005f); }));
  EXPECT_NE(e2.find("resolves to 1920x0"), std::string::npos) << e2;
}

TEST(Extents, FixedZeroExtentIsAnError) {
  const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.extent(0, 16); }));
  EXPECT_NE(e.find("resolves to 0x16"), std::string::npos) << e;
}

TEST(Extents, NonPositiveScaleIsAnError) {
  const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.scale(-0.5f); }));
  EXPECT_NE(e.find("must be a positive number"), std::string::npos) << e;
}

TEST(Extents, AboveMaxExtentIsAnError) {
  const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.extent(20000, 16); }));
  EXPECT_NE(e.find("beyond the limit of 16384"), std::string::npos) << e;
  const std::string e2 = compile_errors(one_texture([](ResourceBuilder& r) { r.scale(10.0f); }));
  EXPECT_NE(e2.find("resolves to 19200x10800"), std::string::npos) << e2;

  CompileOptions small;
  small.max_extent = 2048;
  const std::string e3 = compile_errors(one_texture([](ResourceBuilder& r) { r.extent(2049, 8); }), small);
  EXPECT_NE(e3.find("beyond the limit of 2048"), std::string::npos) << e3;
  // Exactly at the limit is fine.
  compile_ok(one_texture([](ResourceBuilder& r) { r.extent(2048, 2048); }), small);
}

TEST(Extents, OutputSizeOutsideLimitsIsAnError) {
  const std::string e = compile_errors(one_texture([](ResourceBuilder&) {}, {0, 720}));
  EXPECT_NE(e.find("the output size 0x720"), std::string::npos) << e;
}

TEST(Extents, OutputScaleAndOverride) {
  const auto plan = compile_ok(one_texture([](ResourceBuilder& r) { r.scale(0.5f); }, {1921, 1081}));
  EXPECT_EQ(plan.graph.resources[0].extent, (Extent2D{960, 540}));  // floor
  CompileOptions o;
  o.output_size = Extent2D{800, 600};
  const auto p2 = compile_ok(one_texture([](ResourceBuilder& r) { r.scale(0.5f); }), o);
  EXPECT_EQ(p2.graph.resources[0].extent, (Extent2D{400, 300}));
}

TEST(Extents, ScaledSidesAreClampedToTheirRangeBeforeTheLimitIsChecked) {
  // A side beyond 2^32 - 1 texels is reported at that value, not wrapped around.
  const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.scale(1e30f); }));
  EXPECT_NE(e.find("resolves to 4294967295x4294967295, beyond the limit of 16384"), std::string::npos) << e;
  // A side between whole numbers rounds down (998.5 to 998); with at_least_one, a side that
  // rounds down to 0 is 1.
  GraphDesc g = one_texture([](ResourceBuilder& r) { r.scale(0.9985f, 0.0001f); }, {1000, 1000});
  g.resources[0].extent.at_least_one = true;
  const auto plan = compile_ok(g);
  EXPECT_EQ(plan.graph.resources[0].extent, (Extent2D{998, 1}));
}

TEST(Extents, ScaleOfChainResolvesInAnyDeclarationOrder) {
  GraphBuilder b({1920, 1080});
  b.texture("quarter", Format::rgba8).scale_of("half", 0.5f);  // declared before what it depends on
  b.texture("half", Format::rgba8).scale_of("base", 0.5f);
  b.texture("base", Format::rgba8).extent(1000, 800);
  b.texture("tiny", Format::rgba8).scale_of("quarter", 0.1f);
  b.pass("p").write("quarter").write("half").write("base").write("tiny");
  b.output("quarter").output("half").output("base").output("tiny");
  const auto plan = compile_ok(b.build());
  const auto& r = plan.graph.resources;
  EXPECT_EQ(r[0].extent, (Extent2D{250, 200}));
  EXPECT_EQ(r[1].extent, (Extent2D{500, 400}));
  EXPECT_EQ(r[2].extent, (Extent2D{1000, 800}));
  EXPECT_EQ(r[3].extent, (Extent2D{25, 20}));
}

TEST(Extents, ScaleOfChainCollapsingToZeroIsReportedOnceAtTheCollapse) {
  GraphBuilder b({1920, 1080});
  b.texture("base", Format::rgba8).extent(100, 100);
  b.texture("gone", Format::rgba8).scale_of("base", 0.001f);
  b.texture("after", Format::rgba8).scale_of("gone", 2.0f);
  b.pass("p").write("base").write("gone").write("after");
  b.output("after");
  const std::string e = compile_errors(b.build());
  EXPECT_EQ(count_of(e, "resolves to"), 1) << e;
  EXPECT_NE(e.find("the extent of 'gone' resolves to 0x0"), std::string::npos) << e;
}

TEST(Extents, ScaleOfUnknownOrCyclicOrBufferIsAnError) {
  {
    const std::string e = compile_errors(one_texture([](ResourceBuilder& r) { r.scale_of("nowhere", 0.5f); }));
    EXPECT_NE(e.find("relative to unknown resource 'nowhere'"), std::string::npos) << e;
  }
  {
    GraphBuilder b;
    b.texture("a", Format::rgba8).scale_of("b", 1.0f);
    b.texture("b", Format::rgba8).scale_of("a", 1.0f);
    b.pass("p").write("a").write("b");
    b.output("a").output("b");
    const std::string e = compile_errors(b.build());
    EXPECT_NE(e.find("relative to itself"), std::string::npos) << e;
  }
  {
    GraphBuilder b;
    b.buffer("buf", 64);
    b.texture("t", Format::rgba8).scale_of("buf", 1.0f);
    b.pass("p").write("t").write("buf");
    b.output("t").output("buf");
    const std::string e = compile_errors(b.build());
    EXPECT_NE(e.find("which is a buffer"), std::string::npos) << e;
  }
}

TEST(Extents, ScaleOfAChainAboveMaxExtent) {
  GraphBuilder b({4096, 4096});
  b.texture("base", Format::rgba8);
  b.texture("big", Format::rgba8).scale_of("base", 2.0f);
  b.texture("bigger", Format::rgba8).scale_of("big", 2.5f);
  b.pass("p").write("base").write("big").write("bigger");
  b.output("bigger");
  const std::string e = compile_errors(b.build());
  EXPECT_EQ(e.find("'big' resolves"), std::string::npos) << e;  // 8192 is within the limit
  EXPECT_NE(e.find("the extent of 'bigger' resolves to 20480x20480, beyond the limit of 16384"), std::string::npos)
      << e;
}

}  // namespace compile_cull_order_test
}  // namespace
}  // namespace fg
