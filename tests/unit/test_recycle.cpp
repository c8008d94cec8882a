// Rebuilding a graph into last frame's storage: GraphBuilder's recycling constructor and the
// compiler's `storage` arguments. What they make must be exactly what a fresh builder and a
// compile without storage make, whatever the recycled graph held; and the storage must really be
// reused (the same buffers), or the feature does nothing.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "random_graph.hpp"

namespace fg {
namespace {
namespace recycle_test {

bool same_loc(const SourceLoc& a, const SourceLoc& b) {
  return a.file == b.file && a.line == b.line && a.column == b.column;
}

bool same_state(const ExternalState& a, const ExternalState& b) {
  return a.layout == b.layout && a.stages == b.stages && a.access == b.access;
}

// Every field of two descriptions, with the first difference named.
::testing::AssertionResult same_desc(const GraphDesc& a, const GraphDesc& b) {
  auto fail = [](const std::string& what) { return ::testing::AssertionFailure() << what; };
  if (!(a.output_size == b.output_size)) return fail("output_size");
  if (a.source != b.source) return fail("source");
  if (a.outputs != b.outputs) return fail("outputs");
  if (a.output_locs.size() != b.output_locs.size()) return fail("output_locs");
  for (std::size_t i = 0; i < a.output_locs.size(); ++i)
    if (!same_loc(a.output_locs[i], b.output_locs[i])) return fail("output_locs[" + std::to_string(i) + "]");
  if (a.resources.size() != b.resources.size()) return fail("resource count");
  for (std::size_t i = 0; i < a.resources.size(); ++i) {
    const auto& x = a.resources[i];
    const auto& y = b.resources[i];
    const std::string at = "resource " + std::to_string(i) + " ";
    if (x.name != y.name) return fail(at + "name");
    if (x.kind != y.kind || x.format != y.format || x.layers != y.layers || x.buffer_bytes != y.buffer_bytes)
      return fail(at + "kind, format, layers or bytes");
    if (x.history != y.history || x.imported != y.imported || x.exported != y.exported ||
        x.first_frame != y.first_frame || x.keep_contents != y.keep_contents)
      return fail(at + "flags");
    if (!same_state(x.entry, y.entry) || !same_state(x.exit, y.exit)) return fail(at + "external states");
    const auto& e = x.extent;
    const auto& f = y.extent;
    if (e.relative != f.relative || !(e.absolute == f.absolute) || e.scale_x != f.scale_x || e.scale_y != f.scale_y ||
        e.relative_to != f.relative_to || e.at_least_one != f.at_least_one)
      return fail(at + "extent");
    if (x.mips != y.mips || x.reported != y.reported || !same_loc(x.loc, y.loc))
      return fail(at + "mips, reported or loc");
  }
  if (a.passes.size() != b.passes.size()) return fail("pass count");
  for (std::size_t i = 0; i < a.passes.size(); ++i) {
    const auto& x = a.passes[i];
    const auto& y = b.passes[i];
    const std::string at = "pass " + std::to_string(i) + " ";
    if (x.name != y.name || x.type != y.type || x.queue != y.queue) return fail(at + "name, type or queue");
    if (x.side_effect != y.side_effect || x.bypass != y.bypass || x.reported != y.reported || !same_loc(x.loc, y.loc))
      return fail(at + "flags or loc");
    if (x.params.size() != y.params.size()) return fail(at + "param count");
    for (auto it = x.params.begin(), jt = y.params.begin(); it != x.params.end(); ++it, ++jt)
      if (it->first != jt->first || it->second.value != jt->second.value || !same_loc(it->second.loc, jt->second.loc))
        return fail(at + "param " + it->first);
    for (const auto* lists : {&x.reads, &x.writes}) {
      const auto& other = lists == &x.reads ? y.reads : y.writes;
      if (lists->size() != other.size()) return fail(at + "access count");
      for (std::size_t k = 0; k < other.size(); ++k) {
        const auto& p = (*lists)[k];
        const auto& q = other[k];
        if (p.resource != q.resource || p.access != q.access || p.prev != q.prev || p.slot != q.slot ||
            p.declared_index != q.declared_index || !same_loc(p.loc, q.loc))
          return fail(at + "access " + std::to_string(k));
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// A graph that sets every field away from its default, to recycle into one that sets none.
GraphDesc everything_set() {
  GraphBuilder b({640, 360}, "old.yaml");
  const ExternalState in{Layout::general, kStageComputeShader, kAccessShaderStorageWrite};
  const ExternalState out{Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead};
  b.texture("a_rather_long_name_for_a_texture", Format::rgba16f)
      .extent(100, 50)
      .mips(0)
      .layers(4)
      .history(FirstFrame::clear)
      .imported(in, out, false)
      .at({"old.yaml", 3, 4})
      .reported();
  b.texture("b", Format::d32f).scale_of("a_rather_long_name_for_a_texture", 0.5f).exported(out);
  b.buffer("c", 4096);
  b.pass("first_pass_with_a_long_name", "taa")
      .read("a_rather_long_name_for_a_texture", Access::storage_read, "colour")
      .access_at({"old.yaml", 7, 9})
      .read_prev("a_rather_long_name_for_a_texture")
      .write("b", Access::depth_write, "depth")
      .queue(Queue::graphics)
      .side_effect()
      .param("blend", ParamValue{0.25, {"old.yaml", 8, 2}})
      .param("mode", ParamValue{std::string("a string param long enough to allocate"), {}})
      .at({"old.yaml", 6, 1})
      .reported();
  b.edit().passes.back().bypass = true;
  b.pass("second").read("b").write("c", Access::transfer_dst).param("mode", ParamValue{std::int64_t{3}, {}});
  b.pass("third").write("c");
  b.output("b", {"old.yaml", 20, 3});
  b.output("c");
  return std::move(b).build();
}

// What a caller declares into whichever builder it gets.
void declare_plain(GraphBuilder& b) {
  b.texture("x", Format::rgba8);
  b.texture("y", Format::rgba8).scale(0.5f);
  b.pass("p0").write("x");
  b.pass("p1").read("x").write("y").param("mode", ParamValue{std::int64_t{1}, {}});
  b.output("y");
}

TEST(RecycleBuilder, NothingOfTheRecycledGraphSurvivesInTheNewOne) {
  GraphBuilder fresh({320, 180});
  declare_plain(fresh);
  const GraphDesc want = std::move(fresh).build();

  GraphBuilder recycling(everything_set(), {320, 180});
  declare_plain(recycling);
  const GraphDesc got = std::move(recycling).build();
  EXPECT_TRUE(same_desc(got, want));
}

TEST(RecycleBuilder, MoreThanTheRecycledGraphHeldIsDeclaredAsUsual) {
  GraphBuilder small({64, 64});
  small.texture("only", Format::r8);
  small.pass("one").write("only");
  small.output("only");
  for (const std::uint32_t seed : {3u, 17u, 29u}) {
    GraphDesc recycled = GraphBuilder(small).build();
    const GraphDesc want = test::random_graph(seed, 60);
    const GraphDesc got = test::random_graph(seed, 60, {}, &recycled);
    EXPECT_TRUE(same_desc(got, want)) << "seed " << seed;
  }
}

TEST(RecycleBuilder, PeekAndEditSeeOnlyWhatWasDeclared) {
  GraphBuilder b(everything_set(), {320, 180});
  b.texture("x", Format::rgba8);
  b.pass("p0").write("x");
  ASSERT_EQ(b.peek().resources.size(), 1u);
  ASSERT_EQ(b.peek().passes.size(), 1u);
  EXPECT_EQ(b.peek().passes.back().name, "p0");
  // Declaring goes on as usual after the recycled rest was given up, edits included.
  b.edit().resources.back().mips = 3;
  b.texture("y", Format::rgba8).scale(0.5f);
  b.pass("p1").read("x").write("y").param("mode", ParamValue{std::int64_t{1}, {}});
  b.output("y");
  GraphBuilder fresh({320, 180});
  declare_plain(fresh);
  fresh.edit().resources.front().mips = 3;
  EXPECT_TRUE(same_desc(std::move(b).build(), std::move(fresh).build()));
}

TEST(RecycleBuilder, TheSameShapeDeclaredAgainKeepsItsBuffers) {
  GraphDesc last = everything_set();
  const auto* res_name = last.resources[0].name.data();  // long enough to be on the heap
  const auto* reads = last.passes[0].reads.data();
  const auto* writes = last.passes[0].writes.data();
  const auto* outputs = last.outputs.data();
  const std::string* param_key = &last.passes[0].params.find("mode")->first;
  GraphDesc again = [&] {
    GraphBuilder b(std::move(last), {640, 360}, "old.yaml");
    b.texture("a_rather_long_name_for_a_texture", Format::rgba16f);
    b.pass("first_pass_with_a_long_name", "taa")
        .read("a_rather_long_name_for_a_texture")
        .write("b")
        .param("mode", ParamValue{std::string("another string, also long enough"), {}});
    b.output("b");
    return std::move(b).build();
  }();
  EXPECT_EQ(again.resources[0].name.data(), res_name);
  EXPECT_EQ(again.passes[0].reads.data(), reads);
  EXPECT_EQ(again.passes[0].writes.data(), writes);
  EXPECT_EQ(again.outputs.data(), outputs);
  EXPECT_EQ(&again.passes[0].params.find("mode")->first, param_key);
  EXPECT_EQ(std::get<std::string>(again.passes[0].params.at("mode").value), "another string, also long enough");
  EXPECT_EQ(again.passes[0].params.size(), 1u);  // "blend" was not declared again
  EXPECT_FALSE(again.resources[0].history);
  EXPECT_FALSE(again.passes[0].side_effect);
  EXPECT_EQ(again.passes[0].reads.size(), 1u);
}

CompiledGraph compile_into(const GraphDesc& g, CompiledGraph storage = {}) {
  Diagnostics d;
  CompiledGraph plan = compile(g, {}, d, std::move(storage));
  EXPECT_FALSE(d.has_errors()) << d.format();
  return plan;
}

// What to_json leaves out: the validated graph's edges and versions, the writers, the final layouts.
void expect_same_plan(const CompiledGraph& a, const CompiledGraph& b, const std::string& what) {
  EXPECT_EQ(to_json(a), to_json(b)) << what;
  ASSERT_EQ(a.graph.passes.size(), b.graph.passes.size()) << what;
  for (std::size_t i = 0; i < a.graph.passes.size(); ++i) {
    const auto& x = a.graph.passes[i];
    const auto& y = b.graph.passes[i];
    EXPECT_TRUE(x.deps == y.deps && x.producers == y.producers && x.side_effect == y.side_effect)
        << what << " pass " << i;
    ASSERT_EQ(x.reads.size(), y.reads.size()) << what;
    for (std::size_t k = 0; k < x.reads.size(); ++k) EXPECT_EQ(x.reads[k].version, y.reads[k].version) << what;
    for (std::size_t k = 0; k < x.writes.size(); ++k) EXPECT_EQ(x.writes[k].version, y.writes[k].version) << what;
  }
  ASSERT_EQ(a.graph.writers.size(), b.graph.writers.size()) << what;
  for (std::size_t r = 0; r < a.graph.writers.size(); ++r)
    EXPECT_TRUE(a.graph.writers[r] == b.graph.writers[r]) << what;
  EXPECT_EQ(a.culled.pass_alive, b.culled.pass_alive) << what;
  EXPECT_EQ(a.culled.history_kept, b.culled.history_kept) << what;
  EXPECT_EQ(a.lifetimes.current_of, b.lifetimes.current_of) << what;
  EXPECT_EQ(a.lifetimes.prev_of, b.lifetimes.prev_of) << what;
  EXPECT_EQ(a.barriers.final_layout, b.barriers.final_layout) << what;
  EXPECT_EQ(a.memory.placements.size(), b.memory.placements.size()) << what;
}

TEST(RecycleCompile, APlanCompiledIntoAnotherGraphsPlanIsThePlanCompiledFresh) {
  // Each graph compiled into the plan of the one before: larger, smaller, with and without
  // history and imports, so every list shrinks and grows. The first storage is the incomplete
  // plan of a graph with errors.
  Diagnostics errors;
  CompiledGraph last = compile(everything_set(), {}, errors);
  for (std::uint32_t seed = 400; seed < 430; ++seed) {
    const int n = seed % 3 == 0 ? 12 : test::random_pass_count(seed);
    const test::RandomGraphOptions opt{seed % 2 == 0, seed % 5 != 0};
    const GraphDesc g = test::random_graph(seed, n, opt);
    const CompiledGraph fresh = compile_into(g);
    CompiledGraph recycled = compile_into(g, std::move(last));
    expect_same_plan(recycled, fresh, "seed " + std::to_string(seed));
    last = std::move(recycled);
  }
}

TEST(RecycleCompile, ErrorsAreTheSameWithStorage) {
  GraphBuilder b({320, 180});
  b.texture("x", Format::rgba8);
  b.pass("p").read("missing").write("x");
  b.output("x");
  const GraphDesc bad = std::move(b).build();
  Diagnostics fresh;
  (void)compile(bad, {}, fresh);
  Diagnostics recycled;
  (void)compile(bad, {}, recycled, compile_into(test::random_graph(7, 80)));
  ASSERT_TRUE(fresh.has_errors());
  EXPECT_EQ(recycled.format(), fresh.format());
}

TEST(RecycleCompile, AGraphOfTheSameShapeCompiledAgainReusesThePlansArrays) {
  // Without cached resources: this seed's graph with them needs more room in the recycled edge
  // pool while its last pass's edges are sorted than the trimmed pool keeps (validate.cpp).
  const GraphDesc g = test::random_graph(11, 200, {true, true, false});
  CompiledGraph first = compile_into(g);
  const auto* resources = first.graph.resources.data();
  const auto* accesses = first.graph.access_pool.data();
  const auto* edges = first.graph.edge_pool.data();
  const auto* phys = first.lifetimes.phys.data();
  const auto* placements = first.memory.placements.data();
  const auto* lists = first.barriers.before_pass.starts().data();
  ASSERT_FALSE(first.barriers.pool.empty());
  const auto* barriers = first.barriers.pool.data();

  const CompiledGraph fresh = compile_into(g);
  const CompiledGraph again = compile_into(g, std::move(first));
  expect_same_plan(again, fresh, "same graph");
  EXPECT_EQ(again.graph.resources.data(), resources);
  EXPECT_EQ(again.graph.access_pool.data(), accesses);
  EXPECT_EQ(again.graph.edge_pool.data(), edges);
  EXPECT_EQ(again.lifetimes.phys.data(), phys);
  EXPECT_EQ(again.memory.placements.data(), placements);
  EXPECT_EQ(again.barriers.before_pass.starts().data(), lists);
  EXPECT_EQ(again.barriers.pool.data(), barriers);
}

// Four passes, each writing `writes[i]` textures that the next pass reads, so that the barriers
// before each pass follow those counts.
GraphDesc four_passes(const std::array<int, 4>& writes) {
  GraphBuilder b({64, 64});
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < writes[static_cast<std::size_t>(i)]; ++k)
      b.texture('t' + std::to_string(i) + "_" + std::to_string(k), Format::rgba8);
  for (int i = 0; i < 4; ++i) {
    auto p = b.pass('p' + std::to_string(i));
    if (i > 0)
      for (int k = 0; k < writes[static_cast<std::size_t>(i - 1)]; ++k)
        p.read('t' + std::to_string(i - 1) + "_" + std::to_string(k));
    for (int k = 0; k < writes[static_cast<std::size_t>(i)]; ++k)
      p.write('t' + std::to_string(i) + "_" + std::to_string(k));
  }
  b.output("t3_0");
  return std::move(b).build();
}

TEST(RecycleCompile, BarrierListsOfOtherLengthsAtTheSameNumberOfPassesAreThoseCompiledFresh) {
  // A recycled plan lays its barrier lists out as the last plan's were. Here the new graph has
  // as many passes as the last one and fewer barriers before some: with more before none, the
  // lists close up; with more before another, that list outgrows its room.
  const GraphDesc a = four_passes({1, 3, 1, 1});
  const GraphDesc b = four_passes({3, 1, 2, 1});
  const GraphDesc c = four_passes({3, 3, 2, 1});
  struct Case {
    const GraphDesc* from;
    const GraphDesc* to;
    bool longer;  // a list of the new plan is longer than the last plan's at the same position
  };
  for (const auto& [from, to, want_longer] : {Case{&a, &b, true}, Case{&b, &a, true}, Case{&c, &a, false}}) {
    CompiledGraph last = compile_into(*from);
    const CompiledGraph fresh = compile_into(*to);
    ASSERT_EQ(last.barriers.before_pass.size(), fresh.barriers.before_pass.size());
    bool longer = false, shorter = false;
    for (std::size_t pos = 0; pos < fresh.barriers.before_pass.size(); ++pos) {
      longer = longer || fresh.barriers.before_pass[pos].size() > last.barriers.before_pass[pos].size();
      shorter = shorter || fresh.barriers.before_pass[pos].size() < last.barriers.before_pass[pos].size();
    }
    ASSERT_TRUE(shorter) << "the new graph should need fewer barriers before some pass";
    ASSERT_EQ(longer, want_longer) << "the new graph should need more barriers before some pass, or before none";
    const CompiledGraph recycled = compile_into(*to, std::move(last));
    expect_same_plan(recycled, fresh, "recycled into the other graph's plan");
    ASSERT_EQ(recycled.barriers.before_pass.size(), fresh.barriers.before_pass.size());
    std::size_t total = 0;
    for (std::size_t pos = 0; pos < fresh.barriers.before_pass.size(); ++pos) {
      const auto& x = recycled.barriers.before_pass[pos];
      const auto& y = fresh.barriers.before_pass[pos];
      ASSERT_EQ(x.size(), y.size()) << "position " << pos;
      for (std::size_t k = 0; k < x.size(); ++k) {
        EXPECT_EQ(x[k].resource, y[k].resource);
        EXPECT_EQ(x[k].new_layout, y[k].new_layout);
        EXPECT_EQ(x[k].src_stages, y[k].src_stages);
      }
      // The lists lie one after another in the pool, with nothing between them.
      EXPECT_EQ(x.data(), recycled.barriers.pool.data() + total) << "position " << pos;
      total += x.size();
    }
    EXPECT_EQ(recycled.barriers.pool.size(), total);
  }
}

TEST(RecycleCompile, AFrameLoopOfBuilderAndPlanRecyclingCompilesLikeFreshOnes) {
  // What an engine does each frame: last frame's description and plan handed to this frame's
  // builder and compile, the graph changing shape now and then.
  GraphDesc desc;
  CompiledGraph plan;
  for (int frame = 0; frame < 12; ++frame) {
    const std::uint32_t seed = 900 + static_cast<std::uint32_t>(frame / 3);
    const int n = 40 + 30 * (frame / 3);
    desc = test::random_graph(seed, n, {}, &desc);
    plan = compile_into(desc, std::move(plan));
    const GraphDesc want_desc = test::random_graph(seed, n);
    EXPECT_TRUE(same_desc(desc, want_desc)) << "frame " << frame;
    expect_same_plan(plan, compile_into(want_desc), "frame " + std::to_string(frame));
  }
}

}  // namespace recycle_test
}  // namespace
}  // namespace fg
