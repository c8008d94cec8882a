// History resources: when the graph keeps last frame's copy (or the copies of several frames,
// `@prevK`), which physical copies exist, how long each lives, where each is placed, how the
// copies rotate across frames, and which layout each older copy starts the frame in.
#include <gtest/gtest.h>

#include <string>

#include "barrier_checker.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace history_test {

using test::compile_ok;

int logical_index(const CompiledGraph& plan, const std::string& name) {
  for (std::size_t i = 0; i < plan.graph.resources.size(); ++i)
    if (plan.graph.resources[i].name == name) return static_cast<int>(i);
  return -1;
}

const Barrier* barrier_for(const CompiledGraph& plan, const std::string& pass, const std::string& phys) {
  const int pi = plan.physical_index(phys);
  for (const auto& b : plan.barriers_before(pass))
    if (b.resource == pi) return &b;
  return nullptr;
}

// The TAA shape: last frame's result read as @prev, this frame's written, then shown.
GraphDesc taa_graph() {
  GraphBuilder b({1280, 720});
  b.texture("color", Format::rgba16f);
  b.texture("accum", Format::rgba16f).history();
  b.texture("out", Format::rgba8);
  b.pass("render").write("color", Access::color).queue(Queue::graphics);
  b.pass("taa").read("color").read_prev("accum").write("accum", Access::storage_write);
  b.pass("tonemap").read("accum").write("out");
  b.output("out");
  return b.build();
}

TEST(History, ReadAsPrevByALivePassKeepsTwoCopies) {
  const auto plan = compile_ok(taa_graph());
  const int accum = logical_index(plan, "accum");
  ASSERT_GE(accum, 0);
  EXPECT_TRUE(plan.culled.history_kept[static_cast<std::size_t>(accum)]);
  const auto* cur = plan.physical("accum");
  const auto* prev = plan.physical("accum@prev");
  ASSERT_NE(cur, nullptr);
  ASSERT_NE(prev, nullptr);
  EXPECT_EQ(cur->role, Role::history_current);
  EXPECT_EQ(prev->role, Role::history_prev);
  EXPECT_EQ(cur->logical, accum);
  EXPECT_EQ(prev->logical, accum);
  EXPECT_EQ(plan.lifetimes.current_of[static_cast<std::size_t>(accum)], plan.physical_index("accum"));
  EXPECT_EQ(plan.lifetimes.prev_of[static_cast<std::size_t>(accum)], plan.physical_index("accum@prev"));
  // The @prev read goes to the previous copy, the plain read to the current one.
  const auto& taa = plan.graph.passes[static_cast<std::size_t>(plan.pass_index("taa"))];
  for (const auto& a : taa.reads) {
    if (a.resource != accum) continue;
    EXPECT_TRUE(a.prev);
    EXPECT_EQ(plan.lifetimes.physical_of(a), plan.physical_index("accum@prev"));
  }
  const auto& tonemap = plan.graph.passes[static_cast<std::size_t>(plan.pass_index("tonemap"))];
  EXPECT_EQ(plan.lifetimes.physical_of(tonemap.reads[0]), plan.physical_index("accum"));
}

TEST(History, NotReadAsPrevGivesOneTransientCopy) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("out", Format::rgba8);
  b.pass("make").write("h");
  b.pass("use").read("h").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  const int h = logical_index(plan, "h");
  EXPECT_FALSE(plan.culled.history_kept[static_cast<std::size_t>(h)]);
  ASSERT_NE(plan.physical("h"), nullptr);
  EXPECT_EQ(plan.physical("h")->role, Role::transient);
  EXPECT_EQ(plan.physical("h@prev"), nullptr);
  EXPECT_EQ(plan.lifetimes.prev_of[static_cast<std::size_t>(h)], -1);
  // A plain transient: it dies at its last read, not at frame end.
  EXPECT_EQ(plan.physical("h")->first_use, 0);
  EXPECT_EQ(plan.physical("h")->last_use, 1);
  for (const auto& heap : plan.memory.heaps) EXPECT_EQ(heap.role, HeapRole::general);
}

TEST(History, ReadAsPrevOnlyByACulledPassKeepsNoHistory) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("dbg", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("make").write("h");
  b.pass("use").read("h").write("out");
  b.pass("debug").read_prev("h").write("dbg");  // nobody wants dbg
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("debug"));
  const int h = logical_index(plan, "h");
  EXPECT_FALSE(plan.culled.history_kept[static_cast<std::size_t>(h)]);
  EXPECT_EQ(plan.physical("h@prev"), nullptr);
  ASSERT_NE(plan.physical("h"), nullptr);
  EXPECT_EQ(plan.physical("h")->role, Role::transient);
}

TEST(History, HistoryNobodyUsesAtAllIsCulledWithItsWriter) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("out", Format::rgba8);
  b.pass("make").write("h");
  b.pass("p").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("make"));
  EXPECT_EQ(plan.physical("h"), nullptr);
  EXPECT_EQ(plan.physical("h@prev"), nullptr);
}

TEST(History, TwoCopiesHaveTheRightLifetimes) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f).history();
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("use_prev").read_prev("x").write("a");             // pos 0
  b.pass("mid").read("a").write("b");                       // pos 1
  b.pass("late_prev").read_prev("x").read("b").write("c");  // pos 2: last @prev read
  b.pass("make_x").read("c").write("x");                    // pos 3: first write
  b.pass("final").read("x").write("out");                   // pos 4
  b.output("out");
  const auto plan = compile_ok(b.build());
  ASSERT_EQ(plan.order.size(), 5u);
  const auto* prev = plan.physical("x@prev");
  const auto* cur = plan.physical("x");
  ASSERT_NE(prev, nullptr);
  ASSERT_NE(cur, nullptr);
  EXPECT_EQ(prev->first_use, 0);
  EXPECT_EQ(prev->last_use, 2);
  EXPECT_EQ(cur->first_use, 3);
  EXPECT_EQ(cur->last_use, 4);
}

TEST(History, CurrentCopyLivesToFrameEndEvenAfterItsLastRead) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f).history();
  for (const char* r : {"a", "out"}) b.texture(r, Format::rgba16f);
  b.pass("make_x").write("x");                                // pos 0
  b.pass("read_x").read("x").write("a");                      // pos 1: last in-frame read
  b.pass("prev_user").read_prev("x").read("a").write("out");  // pos 2
  b.output("out");
  const auto plan = compile_ok(b.build());
  const auto* cur = plan.physical("x");
  const auto* prev = plan.physical("x@prev");
  ASSERT_NE(cur, nullptr);
  ASSERT_NE(prev, nullptr);
  EXPECT_EQ(cur->first_use, 0);
  EXPECT_EQ(cur->last_use, 2);
  EXPECT_EQ(prev->first_use, 0);
  EXPECT_EQ(prev->last_use, 2);
}

TEST(History, WriterIsKeptAliveByAPrevReaderAlone) {
  GraphBuilder b;
  b.texture("feedback", Format::r32f).history();
  b.texture("scratch", Format::r32f);
  b.texture("out", Format::rgba8);
  b.pass("use").read_prev("feedback").write("out");    // pos 0
  b.pass("seed").write("scratch");                     // nothing reads scratch in-frame except update
  b.pass("update").read("scratch").write("feedback");  // nothing reads feedback this frame
  b.pass("refine").read("feedback", Access::storage_read).write("feedback", Access::storage_write);
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_FALSE(plan.is_culled("update"));
  EXPECT_FALSE(plan.is_culled("refine"));  // every writer of feedback is needed for next frame
  EXPECT_FALSE(plan.is_culled("seed"));    // and what they read
  ASSERT_NE(plan.physical("feedback"), nullptr);
  ASSERT_NE(plan.physical("feedback@prev"), nullptr);
  EXPECT_EQ(plan.physical("feedback")->role, Role::history_current);
  EXPECT_EQ(plan.physical("feedback")->first_use, plan.position_of("update"));
  EXPECT_EQ(plan.physical("feedback")->last_use, static_cast<int>(plan.order.size()) - 1);
  EXPECT_EQ(plan.physical("feedback@prev")->last_use, plan.position_of("use"));
}

TEST(History, CopiesSitAtOffsetZeroOfPartneredSlotHeaps) {
  const auto plan = compile_ok(taa_graph());
  const auto* cur = plan.placement("accum");
  const auto* prev = plan.placement("accum@prev");
  ASSERT_NE(cur, nullptr);
  ASSERT_NE(prev, nullptr);
  ASSERT_GE(cur->heap, 0);
  ASSERT_GE(prev->heap, 0);
  EXPECT_NE(cur->heap, prev->heap);
  EXPECT_EQ(cur->offset, 0u);
  EXPECT_EQ(prev->offset, 0u);
  EXPECT_EQ(cur->size, prev->size);
  const auto& hc = plan.memory.heaps[static_cast<std::size_t>(cur->heap)];
  const auto& hp = plan.memory.heaps[static_cast<std::size_t>(prev->heap)];
  const int accum = logical_index(plan, "accum");
  EXPECT_EQ(hc.role, HeapRole::history_current_slot);
  EXPECT_EQ(hp.role, HeapRole::history_prev_slot);
  EXPECT_EQ(hc.history_resource, accum);
  EXPECT_EQ(hp.history_resource, accum);
  EXPECT_EQ(hc.partner, hp.index);
  EXPECT_EQ(hp.partner, hc.index);
  // The slots swap each frame, so they must be the same size.
  EXPECT_EQ(hc.bytes, hp.bytes);
  EXPECT_EQ(hc.bytes, cur->size);
}

TEST(History, TransientFillsTheCurrentSlotBeforeTheFirstWrite) {
  GraphBuilder b({1024, 1024});
  b.texture("x", Format::rgba16f).history();
  b.texture("early", Format::rgba8);  // half the size of x
  b.texture("out", Format::rgba16f);
  b.pass("p0").read_prev("x").write("early");  // pos 0: x@prev alive, x not yet written
  b.pass("p1").read("early").write("x");       // pos 1: early dies here, x born
  b.pass("p2").read("x").write("out");         // pos 2
  b.output("out");
  const auto plan = compile_ok(b.build());
  const auto* early = plan.placement("early");
  const auto* cur = plan.placement("x");
  ASSERT_NE(early, nullptr);
  ASSERT_NE(cur, nullptr);
  // early's life [0, 1] overlaps x's [1, 2] at position 1, so it cannot share x's slot...
  EXPECT_FALSE(early->heap == cur->heap && early->offset < cur->offset + cur->size &&
               cur->offset < early->offset + early->size);

  // ...but with one pass more between them it fits the slot's dead window.
  GraphBuilder c({1024, 1024});
  c.texture("x", Format::rgba16f).history();
  c.texture("early", Format::rgba8);
  c.texture("bridge", Format::rgba16f);
  c.texture("out", Format::rgba16f);
  c.pass("p0").read_prev("x").write("early");
  c.pass("p1").read("early").write("bridge");
  c.pass("p2").read("bridge").write("x");
  c.pass("p3").read("x").write("out");
  c.output("out");
  const auto p2 = compile_ok(c.build());
  const auto* e2 = p2.placement("early");
  const auto* x2 = p2.placement("x");
  ASSERT_NE(e2, nullptr);
  ASSERT_NE(x2, nullptr);
  EXPECT_EQ(p2.memory.heaps[static_cast<std::size_t>(e2->heap)].role, HeapRole::history_current_slot);
  EXPECT_EQ(e2->heap, x2->heap);
  EXPECT_EQ(e2->offset, 0u);
}

TEST(History, PrevCopyStartsInTheLayoutOfTheCurrentCopysLastUse) {
  // Written as storage (general), last used sampled (shader_read_only); read as @prev as storage.
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("a", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("use_prev").read_prev("h", Access::storage_read).write("a");
  b.pass("make").read("a").write("h", Access::storage_write);
  b.pass("show").read("h", Access::sampled).write("out").queue(Queue::graphics);
  b.output("out");
  const auto plan = compile_ok(b.build());
  const int prev = plan.physical_index("h@prev");
  ASSERT_GE(prev, 0);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(prev)], Layout::shader_read_only);
  const Barrier* t = barrier_for(plan, "use_prev", "h@prev");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::shader_read_only);
  EXPECT_EQ(t->new_layout, Layout::general);
  // Last frame's sampled reads were in the graphics shader stages: the transition waits for them.
  EXPECT_EQ(t->src_stages & (kStageVertexShader | kStageFragmentShader), kStageVertexShader | kStageFragmentShader);
  EXPECT_NE(t->dst_stages & kStageComputeShader, 0u);
  EXPECT_FALSE(t->aliasing);
  // The current copy itself starts from UNDEFINED: its old contents are last frame's @prev.
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(plan.physical_index("h"))], Layout::undefined);
}

TEST(History, PrevCopyAfterAColorWriteStartsAsColorAttachment) {
  GraphBuilder b;
  b.texture("h", Format::rgba8).history();
  b.texture("out", Format::rgba8);
  b.pass("blend").read_prev("h").write("out").queue(Queue::graphics);
  b.pass("draw").write("h", Access::color).queue(Queue::graphics);
  b.output("out");
  const auto plan = compile_ok(b.build());
  const int prev = plan.physical_index("h@prev");
  ASSERT_GE(prev, 0);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(prev)], Layout::color_attachment);
  const Barrier* t = barrier_for(plan, "blend", "h@prev");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::color_attachment);
  EXPECT_EQ(t->new_layout, Layout::shader_read_only);
  EXPECT_NE(t->src_stages & kStageColorAttachmentOutput, 0u);
  EXPECT_NE(t->src_access & kAccessColorAttachmentWrite, 0u);
}

TEST(History, PrevReadInTheSameLayoutAndStageAsTheLastReadNeedsNoTransition) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f).history();
  b.texture("a", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("use_prev").read_prev("h").write("a");  // compute, sampled
  b.pass("make").read("a").write("h");           // compute, storage_write
  b.pass("show").read("h").write("out");         // compute, sampled
  b.output("out");
  const auto plan = compile_ok(b.build());
  // Last frame's show pass made h visible to compute sampled reads in shader_read_only.
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(plan.physical_index("h@prev"))],
            Layout::shader_read_only);
  EXPECT_EQ(barrier_for(plan, "use_prev", "h@prev"), nullptr);
}

// An exported history resource is handed to the engine in its exit layout at frame end; the
// frame_end barrier moves the current copy there, so next frame's @prev copy starts in it.
TEST(History, ExportedHistoryPrevCopyStartsInTheExitLayout) {
  GraphBuilder b;
  b.texture("h", Format::rgba16f)
      .history()
      .exported({Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead});
  b.texture("out", Format::rgba16f);
  b.pass("use_prev").read_prev("h", Access::storage_read).write("out");
  b.pass("make").write("h", Access::storage_write);
  b.output("out");
  const auto plan = compile_ok(b.build());
  const int cur = plan.physical_index("h");
  const int prev = plan.physical_index("h@prev");
  ASSERT_GE(cur, 0);
  ASSERT_GE(prev, 0);
  const Barrier* exit = nullptr;
  for (const auto& fb : plan.barriers.frame_end)
    if (fb.resource == cur) exit = &fb;
  ASSERT_NE(exit, nullptr);
  EXPECT_EQ(exit->old_layout, Layout::general);
  EXPECT_EQ(exit->new_layout, Layout::shader_read_only);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(prev)], Layout::shader_read_only);
  const Barrier* t = barrier_for(plan, "use_prev", "h@prev");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::shader_read_only);
  EXPECT_EQ(t->new_layout, Layout::general);
}

TEST(History, BuffersKeepTwoCopiesToo) {
  GraphBuilder b;
  b.buffer("reservoir", 1 << 20).history(FirstFrame::clear);
  b.buffer("out", 256);
  b.pass("resample").read_prev("reservoir", Access::storage_read).write("reservoir", Access::storage_write);
  b.pass("shade").read("reservoir", Access::storage_read).write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  ASSERT_NE(plan.physical("reservoir@prev"), nullptr);
  ASSERT_NE(plan.physical("reservoir"), nullptr);
  EXPECT_EQ(plan.graph.resources[0].first_frame, FirstFrame::clear);
  EXPECT_EQ(plan.physical("reservoir@prev")->last_use, 0);
  EXPECT_EQ(plan.physical("reservoir")->first_use, 0);
  EXPECT_EQ(plan.placement("reservoir")->size, std::uint64_t{1} << 20);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(plan.physical_index("reservoir@prev"))],
            Layout::none);
}

TEST(History, WithoutAliasingBothCopiesStillGetTheirOwnMemory) {
  CompileOptions o;
  o.alias = false;
  const auto plan = compile_ok(taa_graph(), o);
  const auto* cur = plan.placement("accum");
  const auto* prev = plan.placement("accum@prev");
  ASSERT_NE(cur, nullptr);
  ASSERT_NE(prev, nullptr);
  const bool overlap =
      cur->heap == prev->heap && cur->offset < prev->offset + prev->size && prev->offset < cur->offset + cur->size;
  EXPECT_FALSE(overlap);
}

// The two copies swap roles at each frame boundary through their slot heaps; that is what makes
// `x@prev` hold last frame's `x`. Turning aliasing off must not lose it: each copy still needs a
// slot heap of its own (and, without aliasing, nothing else in it).
TEST(History, WithoutAliasingCopiesStillSitInSwappingSlotHeaps) {
  CompileOptions o;
  o.alias = false;
  const auto plan = compile_ok(taa_graph(), o);
  const auto* cur = plan.placement("accum");
  const auto* prev = plan.placement("accum@prev");
  ASSERT_TRUE(cur && prev);
  ASSERT_GE(cur->heap, 0);
  ASSERT_GE(prev->heap, 0);
  const auto& hc = plan.memory.heaps[static_cast<std::size_t>(cur->heap)];
  const auto& hp = plan.memory.heaps[static_cast<std::size_t>(prev->heap)];
  EXPECT_EQ(hc.role, HeapRole::history_current_slot);
  EXPECT_EQ(hp.role, HeapRole::history_prev_slot);
  EXPECT_EQ(hc.partner, hp.index);
  EXPECT_EQ(hp.partner, hc.index);
  EXPECT_EQ(cur->offset, 0u);
  EXPECT_EQ(prev->offset, 0u);
}

// ---------------------------------------------------------------------------------------------
// History deeper than one frame: `x@prev2` and `x@prev3`

// x written each frame; `back2` reads the frame before last's, and a transient as large as x is
// made after that read (in the oldest copy's dead window) and read by the output's writer.
GraphDesc prev2_graph(bool read_prev_too) {
  GraphBuilder b({640, 360});
  b.texture("x", Format::rgba16f).history(FirstFrame::clear);
  b.texture("a", Format::rgba16f);
  b.texture("late", Format::rgba16f);
  b.texture("b", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("make").write("x", Access::storage_write);              // pos 0
  b.pass("back2").read("x").read_prev("x", 2).write("a");        // pos 1
  if (read_prev_too) b.pass("back1").read_prev("x").write("b");  // pos 2
  b.pass("later").read("a").write("late");
  b.pass("final").read("late").read("x").write("out");
  b.output("out");
  if (read_prev_too) b.output("b");
  return b.build();
}

// Which allocation each slot heap binds on each frame, from the plan alone: on frame 0 each heap
// its own, and on frame f + 1 each heap the one its partner bound on frame f.
std::vector<std::vector<int>> rotate(const CompiledGraph& plan, int frames) {
  const auto& heaps = plan.memory.heaps;
  std::vector<std::vector<int>> bound(static_cast<std::size_t>(frames), std::vector<int>(heaps.size(), -1));
  for (std::size_t h = 0; h < heaps.size(); ++h) bound[0][h] = static_cast<int>(h);
  for (int f = 1; f < frames; ++f)
    for (std::size_t h = 0; h < heaps.size(); ++h)
      bound[static_cast<std::size_t>(f)][h] =
          heaps[h].partner >= 0 ? bound[static_cast<std::size_t>(f - 1)][static_cast<std::size_t>(heaps[h].partner)]
                                : static_cast<int>(h);
  return bound;
}

TEST(HistoryDepth, ReadingPrev2KeepsThreeCopies) {
  const auto plan = compile_ok(prev2_graph(false));
  const int x = logical_index(plan, "x");
  EXPECT_EQ(plan.culled.history_kept[static_cast<std::size_t>(x)], 2);
  const auto* cur = plan.physical("x");
  const auto* p1 = plan.physical("x@prev");
  const auto* p2 = plan.physical("x@prev2");
  ASSERT_TRUE(cur && p1 && p2);
  EXPECT_EQ(plan.physical("x@prev3"), nullptr);
  EXPECT_EQ(cur->role, Role::history_current);
  EXPECT_EQ(p1->role, Role::history_prev);
  EXPECT_EQ(p2->role, Role::history_prev);
  EXPECT_EQ(cur->age, 0);
  EXPECT_EQ(p1->age, 1);
  EXPECT_EQ(p2->age, 2);
  // Nobody reads x@prev, but it is next frame's x@prev2: alive all frame. x@prev2 dies at its read.
  const int last = static_cast<int>(plan.order.size()) - 1;
  EXPECT_EQ(p1->first_use, 0);
  EXPECT_EQ(p1->last_use, last);
  EXPECT_EQ(p2->first_use, 0);
  EXPECT_EQ(p2->last_use, plan.position_of("back2"));
  // The read goes to the copy two frames old.
  const auto& back2 = plan.graph.passes[static_cast<std::size_t>(plan.pass_index("back2"))];
  for (const auto& a : back2.reads)
    EXPECT_EQ(plan.lifetimes.physical_of(a), plan.physical_index(a.prev == 2 ? "x@prev2" : "x"));
  // Three slot heaps, one per copy, each alone at offset 0.
  int slots = 0;
  for (const auto& h : plan.memory.heaps) {
    if (h.history_resource != x) continue;
    ++slots;
    EXPECT_EQ(h.copies, 3);
  }
  EXPECT_EQ(slots, 3);
  for (const char* name : {"x", "x@prev", "x@prev2"}) EXPECT_EQ(plan.placement(name)->offset, 0u) << name;
}

TEST(HistoryDepth, Prev2ReadsTheCopyWrittenTwoFramesAgo) {
  for (bool with_prev : {false, true}) {
    const auto plan = compile_ok(prev2_graph(with_prev));
    const auto bound = rotate(plan, 9);
    const auto heap = [&](const char* name) { return static_cast<std::size_t>(plan.placement(name)->heap); };
    for (int f = 2; f < 9; ++f) {
      const auto now = static_cast<std::size_t>(f);
      EXPECT_EQ(bound[now][heap("x@prev2")], bound[now - 2][heap("x")]) << "frame " << f;
      EXPECT_EQ(bound[now][heap("x@prev")], bound[now - 1][heap("x")]) << "frame " << f;
    }
    // As the backend binds them: the slot of age a on frame f is allocation (f - a) mod 3, the
    // allocations numbered as frame 0 binds them (slot of age a: allocation -a mod 3).
    const auto alloc_of_frame0_heap = [&](int h) {
      return (3 - plan.memory.heaps[static_cast<std::size_t>(h)].age) % 3;
    };
    for (int f = 0; f < 9; ++f)
      for (const char* name : {"x", "x@prev", "x@prev2"}) {
        const int age = plan.memory.heaps[heap(name)].age;
        EXPECT_EQ(alloc_of_frame0_heap(bound[static_cast<std::size_t>(f)][heap(name)]), (f - age + 9) % 3)
            << name << " frame " << f;
      }
  }
}

TEST(HistoryDepth, OldestCopysDeadWindowServesTransients) {
  const auto plan = compile_ok(prev2_graph(false));
  // `late` is made after the last read of x@prev2, as large as x: it takes that copy's memory.
  EXPECT_EQ(plan.placement("late")->heap, plan.placement("x@prev2")->heap);
  // x@prev lives all frame: its slot holds nothing else.
  const int h1 = plan.placement("x@prev")->heap;
  for (std::size_t i = 0; i < plan.lifetimes.phys.size(); ++i)
    if (plan.memory.placements[i].heap == h1) {
      EXPECT_EQ(plan.lifetimes.phys[i].name, "x@prev");
    }
}

TEST(HistoryDepth, EachCopyStartsInTheLayoutTheYoungerOneEnded) {
  for (bool with_prev : {false, true}) {
    const auto plan = compile_ok(prev2_graph(with_prev));
    const auto& il = plan.barriers.initial_layout;
    const auto& fl = plan.barriers.final_layout;
    const auto at = [&](const char* n) { return static_cast<std::size_t>(plan.physical_index(n)); };
    EXPECT_EQ(il[at("x@prev")], fl[at("x")]);
    EXPECT_EQ(il[at("x@prev2")], fl[at("x@prev")]);
    // x is last used sampled; x@prev keeps that layout when nobody reads it.
    if (!with_prev) {
      EXPECT_EQ(il[at("x@prev2")], fl[at("x")]);
    }
    const auto bad = test::BarrierChecker(plan).run();
    EXPECT_TRUE(bad.empty()) << (bad.empty() ? "" : bad.front());
  }
}

TEST(HistoryDepth, OnlyTheCopiesReadBackAreKept) {
  // @prev alone: two copies, as ever, and heaps of two.
  const auto two = compile_ok(taa_graph());
  for (const auto& h : two.memory.heaps)
    if (h.role != HeapRole::general) {
      EXPECT_EQ(h.copies, 2);
    }
  EXPECT_EQ(two.physical("accum@prev2"), nullptr);
  // @prev3 read by a culled pass keeps nothing beyond the live @prev2 read.
  GraphBuilder b({64, 64});
  b.texture("x", Format::rgba16f).history();
  b.texture("a", Format::rgba16f);
  b.texture("dbg", Format::rgba16f);
  b.pass("make").write("x");
  b.pass("use").read_prev("x", 2).write("a");
  b.pass("debug").read_prev("x", 3).write("dbg");
  b.output("a");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(plan.is_culled("debug"));
  EXPECT_NE(plan.physical("x@prev2"), nullptr);
  EXPECT_EQ(plan.physical("x@prev3"), nullptr);
  // The culled pass's deeper read finds no copy (and no other resource's).
  const auto& debug = plan.graph.passes[static_cast<std::size_t>(plan.pass_index("debug"))];
  EXPECT_EQ(plan.lifetimes.physical_of(debug.reads[0]), -1);
}

TEST(HistoryDepth, DeeperThanTheMaximumIsAnError) {
  GraphBuilder b({64, 64});
  b.texture("x", Format::rgba16f).history();
  b.texture("a", Format::rgba16f);
  b.pass("make").write("x");
  b.pass("use").read_prev("x", kMaxHistoryDepth + 1).write("a");
  b.output("a");
  Diagnostics d;
  compile(b.build(), {}, d);
  ASSERT_TRUE(d.has_errors());
  EXPECT_NE(d.format().find("reads 'x@prev4', 4 frames back; history keeps 3 at most"), std::string::npos)
      << d.format();
}

TEST(HistoryDepth, PlanTextAndJsonShowTheCopies) {
  const auto plan = compile_ok(prev2_graph(false));
  const std::string text = to_text(plan);
  EXPECT_NE(text.find("x@prev2"), std::string::npos) << text;
  EXPECT_NE(text.find("copy 2 of 3 (2 frames old)"), std::string::npos) << text;
  const std::string plan_json = to_json(plan);
  EXPECT_NE(plan_json.find("\"name\": \"x@prev2\""), std::string::npos);
  EXPECT_NE(plan_json.find("\"copies\": 3"), std::string::npos);
  EXPECT_NE(to_dot(plan).find("res:x@prev2"), std::string::npos);
  // Two copies print as before: no copy numbers.
  EXPECT_EQ(to_text(compile_ok(taa_graph())).find("copy "), std::string::npos);
}

TEST(HistoryDepth, SplitsReferences) {
  EXPECT_EQ(split_history_ref("x").frames, 0u);
  EXPECT_EQ(split_history_ref("x@prev").frames, 1u);
  EXPECT_EQ(split_history_ref("x@prev").name, "x");
  EXPECT_EQ(split_history_ref("x@prev2").frames, 2u);
  EXPECT_EQ(split_history_ref("x@prev2").name, "x");
  EXPECT_EQ(split_history_ref("x@prev12").frames, 12u);
  EXPECT_EQ(split_history_ref("x@prev999").frames, 255u);
  EXPECT_EQ(split_history_ref("x@prev0").frames, 0u);
  EXPECT_EQ(split_history_ref("x@prev02").frames, 0u);
  EXPECT_EQ(split_history_ref("x@prevy").frames, 0u);
  EXPECT_EQ(split_history_ref("@prev").frames, 0u);
  EXPECT_EQ(history_suffix(0), "");
  EXPECT_EQ(history_suffix(1), "@prev");
  EXPECT_EQ(history_suffix(3), "@prev3");
}

}  // namespace history_test
}  // namespace
}  // namespace fg
