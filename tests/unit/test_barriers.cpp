// The barrier plan, checked two ways: exact expectations on small hand-made graphs, and a
// brute-force checker that replays every physical resource's accesses in schedule order through
// the emitted barriers (hand-made graphs and seeded random DAGs).
// The checker and its model are in barrier_checker.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "barrier_checker.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "random_graph.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace barriers_test {

using test::compile_ok;
using test::joined;

using test::BarrierChecker;

// Compiles and runs the checker; fails the test with every violation.
CompiledGraph checked(const GraphDesc& g, const CompileOptions& opts = {}) {
  CompiledGraph plan = compile_ok(g, opts);
  const auto bad = BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
  return plan;
}

std::vector<const Barrier*> barriers_for(const CompiledGraph& plan, const std::string& pass, const std::string& phys) {
  std::vector<const Barrier*> out;
  const int pi = plan.physical_index(phys);
  for (const auto& b : plan.barriers_before(pass))
    if (b.resource == pi) out.push_back(&b);
  return out;
}

const Barrier* one_barrier(const CompiledGraph& plan, const std::string& pass, const std::string& phys) {
  const auto v = barriers_for(plan, pass, phys);
  EXPECT_EQ(v.size(), 1u) << "barriers for '" << phys << "' before '" << pass << "'";
  return v.size() == 1 ? v.front() : nullptr;
}

const Barrier* frame_end_for(const CompiledGraph& plan, const std::string& phys) {
  const int pi = plan.physical_index(phys);
  for (const auto& b : plan.barriers.frame_end)
    if (b.resource == pi) return &b;
  return nullptr;
}

bool covers(StageMask have, StageMask want) { return (have & want) == want; }

constexpr StageMask kGraphicsShaders = kStageVertexShader | kStageFragmentShader;
constexpr StageMask kDepthTests = kStageEarlyFragmentTests | kStageLateFragmentTests;

// ---------------------------------------------------------------------------------------------
// Hand-made graphs with exact expectations

TEST(Barriers, ReadAfterWriteTransitionsAndWaitsForTheWriter) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("w").write("x", Access::storage_write);
  b.pass("r").read("x", Access::sampled).write("out");
  b.output("out");
  const auto plan = checked(b.build());
  const Barrier* first = one_barrier(plan, "w", "x");
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->old_layout, Layout::undefined);
  EXPECT_EQ(first->new_layout, Layout::general);
  EXPECT_FALSE(first->aliasing);
  const Barrier* raw = one_barrier(plan, "r", "x");
  ASSERT_NE(raw, nullptr);
  EXPECT_EQ(raw->old_layout, Layout::general);
  EXPECT_EQ(raw->new_layout, Layout::shader_read_only);
  EXPECT_TRUE(covers(raw->src_stages, kStageComputeShader));
  EXPECT_TRUE(covers(raw->src_access, kAccessShaderStorageWrite));
  EXPECT_TRUE(covers(raw->dst_stages, kStageComputeShader));
  EXPECT_TRUE(covers(raw->dst_access, kAccessShaderSampledRead));
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(plan.physical_index("x"))], Layout::undefined);
}

TEST(Barriers, SecondReadInTheSameLayoutAndStageNeedsNoBarrier) {
  GraphBuilder b;
  b.texture("x", Format::rgba16f);
  for (const char* r : {"o1", "o2", "o3"}) b.texture(r, Format::rgba16f);
  b.pass("w").write("x");
  b.pass("r1").read("x").write("o1");                                        // compute sampled: transition
  b.pass("r2").read("x").write("o2");                                        // compute sampled again: nothing
  b.pass("r3").read("x").write("o3", Access::color).queue(Queue::graphics);  // another stage: a barrier
  b.output("o1").output("o2").output("o3");
  const auto plan = checked(b.build());
  EXPECT_EQ(barriers_for(plan, "r1", "x").size(), 1u);
  EXPECT_TRUE(barriers_for(plan, "r2", "x").empty());
  const Barrier* g = one_barrier(plan, "r3", "x");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->old_layout, Layout::shader_read_only);
  EXPECT_EQ(g->new_layout, Layout::shader_read_only);
  EXPECT_TRUE(covers(g->dst_stages, kGraphicsShaders));
  EXPECT_TRUE(covers(g->dst_access, kAccessShaderSampledRead));
}

TEST(Barriers, WriteAfterReadOfABufferWaitsForTheReaders) {
  GraphBuilder b;
  b.buffer("buf", 4096);
  b.buffer("o1", 64);
  b.buffer("o2", 64);
  b.pass("w0").write("buf");
  b.pass("rc").read("buf", Access::storage_read).write("o1");
  b.pass("rg").read("buf", Access::storage_read).write("o2").queue(Queue::graphics);
  b.pass("w1").write("buf", Access::transfer_dst);
  b.output("buf").output("o1").output("o2");
  const auto plan = checked(b.build());
  const Barrier* war = one_barrier(plan, "w1", "buf");
  ASSERT_NE(war, nullptr);
  EXPECT_EQ(war->old_layout, Layout::none);
  EXPECT_EQ(war->new_layout, Layout::none);
  EXPECT_TRUE(covers(war->src_stages, kStageComputeShader | kGraphicsShaders)) << stage_names(war->src_stages);
  EXPECT_TRUE(covers(war->dst_stages, kStageTransfer));
  // Both reads are of the same version, so only the first needed a barrier in compute.
  EXPECT_EQ(barriers_for(plan, "rc", "buf").size(), 1u);
  EXPECT_EQ(barriers_for(plan, "rg", "buf").size(), 1u);  // a different stage
}

TEST(Barriers, WriteAfterReadInTheSameLayoutStillGetsABarrier) {
  GraphBuilder b;
  b.texture("x", Format::r32f);
  b.texture("o", Format::r32f);
  b.pass("w0").write("x", Access::storage_write);
  b.pass("r").read("x", Access::storage_read).write("o");
  b.pass("w1").write("x", Access::storage_write);
  b.output("x").output("o");
  const auto plan = checked(b.build());
  EXPECT_EQ(plan.position_of("w1"), 2);
  const Barrier* war = one_barrier(plan, "w1", "x");
  ASSERT_NE(war, nullptr);
  EXPECT_EQ(war->old_layout, Layout::general);
  EXPECT_EQ(war->new_layout, Layout::general);
  EXPECT_TRUE(covers(war->src_stages, kStageComputeShader));
}

TEST(Barriers, WriteAfterWriteMakesTheFirstWriteAvailable) {
  GraphBuilder b;
  b.texture("x", Format::rgba8);
  b.pass("clear").write("x", Access::color).queue(Queue::graphics);
  b.pass("draw").write("x", Access::color).queue(Queue::graphics);
  b.output("x");
  const auto plan = checked(b.build());
  const Barrier* waw = one_barrier(plan, "draw", "x");
  ASSERT_NE(waw, nullptr);
  EXPECT_EQ(waw->old_layout, Layout::color_attachment);
  EXPECT_TRUE(covers(waw->src_stages, kStageColorAttachmentOutput));
  EXPECT_TRUE(covers(waw->src_access, kAccessColorAttachmentWrite));
}

TEST(Barriers, ReadModifyWriteChainSynchronisesEveryStep) {
  GraphBuilder b;
  b.buffer("acc", 1024);
  b.pass("clear").write("acc", Access::transfer_dst);
  b.pass("a1").read("acc", Access::storage_read).write("acc", Access::storage_write);
  b.pass("a2").read("acc", Access::storage_read).write("acc", Access::storage_write);
  b.output("acc");
  const auto plan = checked(b.build());
  const Barrier* b1 = one_barrier(plan, "a1", "acc");
  ASSERT_NE(b1, nullptr);
  EXPECT_TRUE(covers(b1->src_stages, kStageTransfer));
  EXPECT_TRUE(covers(b1->src_access, kAccessTransferWrite));
  EXPECT_TRUE(covers(b1->dst_access, kAccessShaderStorageRead | kAccessShaderStorageWrite));
  const Barrier* b2 = one_barrier(plan, "a2", "acc");
  ASSERT_NE(b2, nullptr);
  EXPECT_TRUE(covers(b2->src_stages, kStageComputeShader));
  EXPECT_TRUE(covers(b2->src_access, kAccessShaderStorageWrite));
}

TEST(Barriers, DepthWriteThenTestThenSample) {
  GraphBuilder b;
  b.texture("depth", Format::d32f);
  b.texture("color", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("prepass").write("depth", Access::depth_write).queue(Queue::graphics);
  b.pass("shade").read("depth", Access::depth_read).write("color", Access::color).queue(Queue::graphics);
  b.pass("fog").read("depth", Access::sampled).read("color").write("out");
  b.output("out");
  const auto plan = checked(b.build());
  const Barrier* t1 = one_barrier(plan, "shade", "depth");
  ASSERT_NE(t1, nullptr);
  EXPECT_EQ(t1->old_layout, Layout::depth_attachment);
  EXPECT_EQ(t1->new_layout, Layout::depth_read_only);
  EXPECT_TRUE(covers(t1->src_stages, kDepthTests));
  EXPECT_TRUE(covers(t1->src_access, kAccessDepthStencilWrite));
  const Barrier* t2 = one_barrier(plan, "fog", "depth");
  ASSERT_NE(t2, nullptr);
  EXPECT_EQ(t2->old_layout, Layout::depth_read_only);
  EXPECT_EQ(t2->new_layout, Layout::shader_read_only);
  EXPECT_TRUE(covers(t2->dst_stages, kStageComputeShader));
}

TEST(Barriers, DepthTestAndWriteInOnePassShareTheWritableLayout) {
  GraphBuilder b;
  b.texture("depth", Format::d24s8);
  b.pass("prepass").write("depth", Access::depth_write).queue(Queue::graphics);
  b.pass("decals").read("depth", Access::depth_read).write("depth", Access::depth_write).queue(Queue::graphics);
  b.output("depth");
  const auto plan = checked(b.build());
  const Barrier* t = one_barrier(plan, "decals", "depth");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::depth_attachment);
  EXPECT_EQ(t->new_layout, Layout::depth_attachment);
  EXPECT_TRUE(covers(t->src_access, kAccessDepthStencilWrite));
}

TEST(Barriers, AliasingHandoverStartsFromUndefinedAndWaitsForThePreviousOccupant) {
  GraphBuilder b({512, 512});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");                                                  // compute
  b.pass("pb").read("a").write("b", Access::color).queue(Queue::graphics);  // a's last use: fragment/vertex
  b.pass("pc").read("b").write("c");                                        // c takes a's memory
  b.pass("pd").read("c").write("out");
  b.output("out");
  const auto plan = checked(b.build());
  const auto* pa = plan.placement("a");
  const auto* pc = plan.placement("c");
  ASSERT_TRUE(pa && pc);
  ASSERT_EQ(pa->heap, pc->heap);
  ASSERT_EQ(pa->offset, pc->offset);
  const Barrier* h = one_barrier(plan, "pc", "c");
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->aliasing);
  EXPECT_EQ(h->old_layout, Layout::undefined);
  EXPECT_EQ(h->new_layout, Layout::general);
  EXPECT_TRUE(covers(h->src_stages, kGraphicsShaders)) << stage_names(h->src_stages);
  // a's own first barrier takes over the memory from last frame's c: aliasing as well.
  const Barrier* ha = one_barrier(plan, "pa", "a");
  ASSERT_NE(ha, nullptr);
  EXPECT_TRUE(ha->aliasing);
  // b never shares memory within the frame.
  BarrierChecker checker(plan);
  checker.run();
  const auto& preds = checker.predecessors();
  EXPECT_EQ(preds[static_cast<std::size_t>(plan.physical_index("c"))], std::vector<int>({plan.physical_index("a")}));
}

TEST(Barriers, NoAliasingMeansNoHandovers) {
  GraphBuilder b({512, 512});
  for (const char* r : {"a", "b", "c", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");
  b.pass("pb").read("a").write("b");
  b.pass("pc").read("b").write("c");
  b.pass("pd").read("c").write("out");
  b.output("out");
  CompileOptions o;
  o.alias = false;
  const auto plan = checked(b.build(), o);
  for (const auto& list : plan.barriers.before_pass)
    for (const auto& bar : list) EXPECT_FALSE(bar.aliasing);
}

TEST(Barriers, ImportedSwapchainIsTransitionedToPresentAtFrameEnd) {
  GraphBuilder b;
  b.texture("hdr", Format::rgba16f);
  b.texture("swap", Format::bgra8_srgb).imported({}, {Layout::present_src, kStageNone, kAccessNone}, false);
  b.pass("render").write("hdr");
  b.pass("blit").read("hdr").write("swap", Access::color).queue(Queue::graphics);
  const auto plan = checked(b.build());
  EXPECT_FALSE(plan.is_culled("blit"));
  const int swap = plan.physical_index("swap");
  ASSERT_GE(swap, 0);
  EXPECT_EQ(plan.lifetimes.phys[static_cast<std::size_t>(swap)].role, Role::imported);
  EXPECT_EQ(plan.memory.placements[static_cast<std::size_t>(swap)].heap, -1);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(swap)], Layout::undefined);
  const Barrier* first = one_barrier(plan, "blit", "swap");
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->old_layout, Layout::undefined);
  EXPECT_EQ(first->new_layout, Layout::color_attachment);
  const Barrier* end = frame_end_for(plan, "swap");
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->old_layout, Layout::color_attachment);
  EXPECT_EQ(end->new_layout, Layout::present_src);
  EXPECT_TRUE(covers(end->src_stages, kStageColorAttachmentOutput));
  EXPECT_TRUE(covers(end->src_access, kAccessColorAttachmentWrite));
  EXPECT_EQ(frame_end_for(plan, "hdr"), nullptr);
}

TEST(Barriers, ImportedEntryStateIsWhereTheFirstBarrierStarts) {
  GraphBuilder b;
  b.texture("sim", Format::rgba16f)
      .imported({Layout::general, kStageComputeShader, kAccessShaderStorageWrite},
                {Layout::general, kStageComputeShader, kAccessShaderStorageRead | kAccessShaderStorageWrite});
  b.texture("out", Format::rgba16f);
  b.pass("view").read("sim").write("out");
  b.output("out").output("sim");
  const auto plan = checked(b.build());
  const int sim = plan.physical_index("sim");
  ASSERT_GE(sim, 0);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(sim)], Layout::general);
  const Barrier* t = one_barrier(plan, "view", "sim");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::general);
  EXPECT_EQ(t->new_layout, Layout::shader_read_only);
  EXPECT_TRUE(covers(t->src_stages, kStageComputeShader));
  EXPECT_TRUE(covers(t->src_access, kAccessShaderStorageWrite));
  const Barrier* end = frame_end_for(plan, "sim");
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->old_layout, Layout::shader_read_only);
  EXPECT_EQ(end->new_layout, Layout::general);
  EXPECT_TRUE(covers(end->src_stages, kStageComputeShader));
  EXPECT_TRUE(covers(end->dst_stages, kStageComputeShader));
}

TEST(Barriers, ImportedWithoutKeptContentsStartsUndefined) {
  GraphBuilder b;
  b.texture("scratch", Format::rgba8)
      .imported({Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead}, {}, false);
  b.pass("fill").write("scratch", Access::storage_write);
  const auto plan = checked(b.build());
  const int s = plan.physical_index("scratch");
  ASSERT_GE(s, 0);
  EXPECT_EQ(plan.barriers.initial_layout[static_cast<std::size_t>(s)], Layout::undefined);
  const Barrier* t = one_barrier(plan, "fill", "scratch");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->old_layout, Layout::undefined);
  // The engine's reads on entry still have to finish before the write.
  EXPECT_TRUE(covers(t->src_stages, kStageFragmentShader));
  // No exit state: nothing at frame end.
  EXPECT_EQ(frame_end_for(plan, "scratch"), nullptr);
}

TEST(Barriers, ExportedResourceGetsItsExitStateAndStaysPlacedAllFrame) {
  GraphBuilder b;
  b.texture("lum", Format::r32f).exported({Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead});
  b.texture("plain", Format::r32f).exported();
  b.pass("measure").write("lum").write("plain");
  const auto plan = checked(b.build());
  EXPECT_FALSE(plan.is_culled("measure"));
  const Barrier* end = frame_end_for(plan, "lum");
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->old_layout, Layout::general);
  EXPECT_EQ(end->new_layout, Layout::shader_read_only);
  EXPECT_TRUE(covers(end->src_access, kAccessShaderStorageWrite));
  EXPECT_TRUE(covers(end->dst_stages, kStageFragmentShader));
  EXPECT_EQ(frame_end_for(plan, "plain"), nullptr);
}

// Last frame's current copy of h was read in the transfer stage (copy) and in graphics (look).
// This frame, h@prev is read in graphics only, which needs no barrier, and then a transient t
// takes over h@prev's slot. Nothing this frame has waited for last frame's transfer read yet, so
// t's handover barrier must.
TEST(Barriers, TransientInThePrevSlotWaitsForLastFramesReadsOfTheCurrentCopy) {
  GraphBuilder b;
  b.buffer("h", 1 << 20).history();
  for (const char* r : {"p", "t", "out", "c", "o"}) b.buffer(r, 65536);
  b.pass("use_prev").read_prev("h", Access::storage_read).write("p").queue(Queue::graphics);
  b.pass("tw").read("p", Access::storage_read).write("t");
  b.pass("fin").read("t", Access::storage_read).write("out");
  b.pass("make").write("h");
  b.pass("copy").read("h", Access::transfer_src).write("c", Access::transfer_dst).queue(Queue::transfer);
  b.pass("look").read("h", Access::storage_read).write("o").queue(Queue::graphics);
  b.output("out").output("c").output("o");
  const auto plan = compile_ok(b.build());
  ASSERT_EQ(plan.position_of("use_prev"), 0);
  ASSERT_EQ(plan.position_of("tw"), 1);
  const auto* t = plan.placement("t");
  const auto* prev = plan.placement("h@prev");
  ASSERT_TRUE(t && prev);
  ASSERT_EQ(t->heap, prev->heap) << "t should fill h@prev's slot after its last read";
  EXPECT_TRUE(barriers_for(plan, "use_prev", "h@prev").empty());
  const Barrier* h = one_barrier(plan, "tw", "t");
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->aliasing);
  EXPECT_TRUE(covers(h->src_stages, kGraphicsShaders)) << stage_names(h->src_stages);
  EXPECT_TRUE(covers(h->src_stages, kStageTransfer)) << stage_names(h->src_stages);
  const auto bad = BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
}

TEST(Barriers, HistoryGraphPassesTheChecker) {
  GraphBuilder b({1280, 720});
  b.texture("color", Format::rgba16f);
  b.texture("depth", Format::d32f);
  b.texture("accum", Format::rgba16f).history(FirstFrame::clear);
  b.texture("moments", Format::rg32f).history();
  b.texture("out", Format::rgba8);
  b.pass("gbuf").write("depth", Access::depth_write).write("color", Access::color).queue(Queue::graphics);
  b.pass("taa").read("color").read("depth").read_prev("accum").read_prev("moments").write("accum");
  b.pass("var").read("accum", Access::storage_read).read_prev("moments", Access::storage_read).write("moments");
  b.pass("tone").read("accum").read("moments").write("out", Access::color).queue(Queue::graphics);
  b.output("out");
  checked(b.build());
  CompileOptions o;
  o.alias = false;
  checked(b.build(), o);
}

// ---------------------------------------------------------------------------------------------
// The checker itself must fail on broken plans.

// a [0,2], b [1,3], d [2,3], c [3,4] (takes a's memory), out [0,4].
GraphDesc small_chain() {
  GraphBuilder b({256, 256});
  for (const char* r : {"a", "b", "c", "d", "out"}) b.texture(r, Format::rgba16f);
  b.pass("pa").write("a");
  b.pass("pb").read("a").write("b");
  b.pass("pb2").read("a").write("d");
  b.pass("pc").read("b").read("d").write("c");
  b.pass("pd").read("c").write("out", Access::color).queue(Queue::graphics);
  b.output("out");
  return b.build();
}

// Edits one position's list. The lists are slices of one pool, back to back, so the pool and
// the lists' starts are made again around the edited list.
template <typename Edit>
void edit_barriers(BarrierPlan& plan, std::size_t pos, Edit&& edit) {
  std::vector<std::vector<Barrier>> lists;
  for (const auto& list : plan.before_pass) lists.emplace_back(list.begin(), list.end());
  edit(lists.at(pos));
  plan.pool.clear();
  std::vector<std::uint32_t> starts{0};
  for (const auto& list : lists) {
    plan.pool.insert(plan.pool.end(), list.begin(), list.end());
    starts.push_back(static_cast<std::uint32_t>(plan.pool.size()));
  }
  plan.before_pass.assign(plan.pool.data(), std::move(starts));
}

// Adds a barrier at the end of one position's list.
void append_barrier(BarrierPlan& plan, std::size_t pos, const Barrier& extra) {
  edit_barriers(plan, pos, [&](std::vector<Barrier>& list) { list.push_back(extra); });
}

TEST(BarrierChecker, AcceptsTheRealPlan) {
  const auto plan = compile_ok(small_chain());
  EXPECT_TRUE(BarrierChecker(plan).run().empty()) << joined(BarrierChecker(plan).run());
}

TEST(BarrierChecker, RejectsAMissingReadBarrier) {
  auto plan = compile_ok(small_chain());
  const int a = plan.physical_index("a");
  bool removed = false;
  edit_barriers(plan.barriers, static_cast<std::size_t>(plan.position_of("pb")), [&](std::vector<Barrier>& list) {
    const auto kept = std::remove_if(list.begin(), list.end(), [&](const Barrier& x) { return x.resource == a; });
    removed = kept != list.end();
    list.erase(kept, list.end());
  });
  ASSERT_TRUE(removed);
  EXPECT_FALSE(BarrierChecker(plan).run().empty());
}

TEST(BarrierChecker, RejectsASrcThatMissesTheWriter) {
  auto plan = compile_ok(small_chain());
  for (auto& bar : plan.barriers.before_pass[static_cast<std::size_t>(plan.position_of("pb"))])
    if (bar.resource == plan.physical_index("a")) bar.src_stages = kStageTransfer;
  EXPECT_FALSE(BarrierChecker(plan).run().empty());
}

TEST(BarrierChecker, RejectsARedundantSecondReadBarrier) {
  auto plan = compile_ok(small_chain());
  const int a = plan.physical_index("a");
  ASSERT_TRUE(plan.barriers_before("pb2").empty() ||
              std::none_of(plan.barriers_before("pb2").begin(), plan.barriers_before("pb2").end(),
                           [&](const Barrier& x) { return x.resource == a; }));
  Barrier extra;
  extra.resource = a;
  extra.old_layout = extra.new_layout = Layout::shader_read_only;
  extra.src_stages = extra.dst_stages = kStageComputeShader;
  extra.dst_access = kAccessShaderSampledRead;
  append_barrier(plan.barriers, static_cast<std::size_t>(plan.position_of("pb2")), extra);
  EXPECT_FALSE(BarrierChecker(plan).run().empty());
}

TEST(BarrierChecker, RejectsAWrongLayoutAndAMissingAliasingFlag) {
  {
    auto plan = compile_ok(small_chain());
    for (auto& bar : plan.barriers.before_pass[static_cast<std::size_t>(plan.position_of("pd"))])
      if (bar.resource == plan.physical_index("out")) bar.new_layout = Layout::general;
    EXPECT_FALSE(BarrierChecker(plan).run().empty());
  }
  {
    auto plan = compile_ok(small_chain());
    bool flipped = false;
    for (const Slice<Barrier> list : plan.barriers.before_pass)
      for (auto& bar : list)
        if (bar.aliasing) {
          bar.aliasing = false;
          flipped = true;
        }
    ASSERT_TRUE(flipped) << "the chain should alias something";
    EXPECT_FALSE(BarrierChecker(plan).run().empty());
  }
  {
    auto plan = compile_ok(small_chain());
    plan.barriers.initial_layout[0] = Layout::general;
    EXPECT_FALSE(BarrierChecker(plan).run().empty());
  }
}

TEST(Barriers, AHeapOfManyRangesHandsMemoryOverAsExactlyAsOneOfFew) {
  // 100 textures of mixed sizes alive at once fill one heap with more distinct ranges than the
  // planner keeps in its short list; the chain after the gather then takes that memory over in
  // ranges that straddle theirs. Every handover must wait for all it overlaps.
  GraphBuilder b({640, 360});
  const Format formats[] = {Format::rgba16f, Format::rgba8, Format::r32f, Format::rg16f, Format::r8};
  const float scales[] = {1.0f, 0.75f, 0.5f, 0.3f, 0.9f, 0.6f};
  for (int i = 0; i < 100; ++i) {
    const std::string t = 's' + std::to_string(i);
    b.texture(t, formats[i % 5]).scale(scales[i % 6]);
    b.pass("make" + std::to_string(i)).write(t);
  }
  b.texture("g", Format::rgba16f);
  auto gather = b.pass("gather");
  for (int i = 0; i < 100; ++i) gather.read('s' + std::to_string(i));
  gather.write("g");
  std::string prev = "g";
  for (int i = 0; i < 60; ++i) {
    const std::string t = 'c' + std::to_string(i);
    b.texture(t, formats[(i + 2) % 5]).scale(scales[(i * 5 + 1) % 6]);
    b.pass("chain" + std::to_string(i)).read(prev).write(t);
    prev = t;
  }
  b.output(prev);
  const auto plan = checked(std::move(b).build());
  // What the test is about: the gathered textures sit in one heap, each in a range of its own.
  std::vector<std::pair<int, std::uint64_t>> ranges;
  for (int i = 0; i < 100; ++i) {
    const auto& pl = plan.memory.placements[static_cast<std::size_t>(plan.physical_index('s' + std::to_string(i)))];
    ranges.emplace_back(pl.heap, pl.offset);
  }
  std::sort(ranges.begin(), ranges.end());
  EXPECT_EQ(std::unique(ranges.begin(), ranges.end()) - ranges.begin(), 100);
  EXPECT_EQ(ranges.front().first, ranges.back().first) << "one heap";
  int handovers = 0;
  for (int i = 0; i < 60; ++i)
    for (const auto* bar : barriers_for(plan, "chain" + std::to_string(i), 'c' + std::to_string(i)))
      if (bar->aliasing) ++handovers;
  EXPECT_GT(handovers, 30) << "the chain should take over the gathered textures' memory";
}

// ---------------------------------------------------------------------------------------------
// Random DAGs

void check_random(std::uint32_t first, int count, const CompileOptions& opts, test::RandomGraphOptions gopt = {}) {
  int failures = 0;
  for (std::uint32_t seed = first; seed < first + static_cast<std::uint32_t>(count) && failures < 3; ++seed) {
    const int n = test::random_pass_count(seed);
    Diagnostics d;
    const auto plan = compile(test::random_graph(seed, n, gopt), opts, d);
    ASSERT_FALSE(d.has_errors()) << "seed " << seed << "\n" << d.format();
    const auto bad = BarrierChecker(plan).run();
    if (!bad.empty()) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << ", " << n << " passes:\n" << joined(bad);
    }
  }
}

TEST(BarrierProperty, RandomDagsWithoutHistoryAreSynchronisedCorrectly) { check_random(1, 250, {}, {false, true}); }

TEST(BarrierProperty, RandomDagsWithHistoryAreSynchronisedCorrectly) { check_random(1, 250, {}); }

TEST(BarrierProperty, RandomDagsWithDeeperHistoryAreSynchronisedCorrectly) {
  test::RandomGraphOptions gopt;
  gopt.history_depth = static_cast<int>(kMaxHistoryDepth);
  check_random(1, 150, {}, gopt);
}

TEST(BarrierProperty, RandomDagsWithoutAliasing) {
  CompileOptions o;
  o.alias = false;
  check_random(700, 100, o);
}

TEST(BarrierProperty, RandomDagsWithSmallHeaps) {
  CompileOptions o;
  o.max_heap_bytes = 4u << 20;
  check_random(900, 100, o, {false, true});
}

TEST(BarrierProperty, CompilingTwiceGivesIdenticalBarriers) {
  for (std::uint32_t seed = 1100; seed < 1130; ++seed) {
    const auto g = test::random_graph(seed, test::random_pass_count(seed));
    const auto a = compile_ok(g);
    const auto b = compile_ok(g);
    ASSERT_EQ(a.barriers.before_pass.size(), b.barriers.before_pass.size());
    auto same = [](const Barrier& x, const Barrier& y) {
      return x.resource == y.resource && x.old_layout == y.old_layout && x.new_layout == y.new_layout &&
             x.src_stages == y.src_stages && x.dst_stages == y.dst_stages && x.src_access == y.src_access &&
             x.dst_access == y.dst_access && x.aliasing == y.aliasing;
    };
    for (std::size_t p = 0; p < a.barriers.before_pass.size(); ++p) {
      const auto& x = a.barriers.before_pass[p];
      const auto& y = b.barriers.before_pass[p];
      ASSERT_EQ(x.size(), y.size()) << "seed " << seed;
      for (std::size_t k = 0; k < x.size(); ++k) EXPECT_TRUE(same(x[k], y[k])) << "seed " << seed;
    }
    ASSERT_EQ(a.barriers.frame_end.size(), b.barriers.frame_end.size());
    for (std::size_t k = 0; k < a.barriers.frame_end.size(); ++k)
      EXPECT_TRUE(same(a.barriers.frame_end[k], b.barriers.frame_end[k]));
    EXPECT_EQ(a.barriers.initial_layout, b.barriers.initial_layout);
  }
}

}  // namespace barriers_test
}  // namespace
}  // namespace fg
