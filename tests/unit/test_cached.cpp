// Cached resources: which passes are conditional, where a cached resource lives, the two barrier
// plans (every pass runs, and the steady frames that skip the conditional passes) and how they
// chain, the YAML syntax and its errors, the expect rules, and the printed plan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "barrier_checker.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/expect.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/expect_rules.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace cached_test {

using test::compile_ok;
using test::joined;
using test::registry;

using ::testing::HasSubstr;

// The probe shape: a capture feeding only the prefilter that writes the cached probe; the
// lighting reads it every frame, beside a scene that changes every frame.
GraphDesc probe_graph(CacheUpdate update = CacheUpdate::on_change, std::uint32_t every = 0) {
  GraphBuilder b({640, 360});
  b.texture("scene", Format::rgba16f);
  b.texture("capture", Format::rgba16f).extent(64, 64);
  b.texture("probe", Format::rgba16f).extent(32, 32).mips(0).cached(update, every);
  b.texture("lit", Format::rgba16f);
  b.texture("ldr", Format::rgba8);
  b.pass("gbuffer").write("scene", Access::color).queue(Queue::graphics);
  b.pass("probe_capture").write("capture", Access::color).queue(Queue::graphics);
  b.pass("probe_prefilter").read("capture").write("probe", Access::storage_write);
  b.pass("lighting").read("scene").read("probe").write("lit", Access::storage_write);
  b.pass("tonemap").read("lit").write("ldr", Access::storage_write);
  b.output("ldr");
  return b.build();
}

const Barrier* barrier_on(const BarrierPlan& bp, const CompiledGraph& plan, const std::string& pass,
                          const std::string& phys) {
  const int pos = plan.position_of(pass);
  const int r = plan.physical_index(phys);
  if (pos < 0 || r < 0) return nullptr;
  for (const auto& b : bp.before_pass[static_cast<std::size_t>(pos)])
    if (b.resource == r) return &b;
  return nullptr;
}

TEST(Cached, TheWriterAndWhatOnlyItNeedsAreConditional) {
  const auto plan = compile_ok(probe_graph());
  ASSERT_EQ(plan.conditional.cached.size(), 1u);
  EXPECT_EQ(plan.graph.resources[static_cast<std::size_t>(plan.conditional.cached[0])].name, "probe");
  EXPECT_TRUE(plan.conditional.conditional(plan.pass_index("probe_prefilter")));
  EXPECT_TRUE(plan.conditional.conditional(plan.pass_index("probe_capture")));
  for (const char* p : {"gbuffer", "lighting", "tonemap"})
    EXPECT_FALSE(plan.conditional.conditional(plan.pass_index(p))) << p;
  // All five run on the frames where the probe is stale: they are scheduled as usual.
  EXPECT_EQ(plan.order.size(), 5u);
  EXPECT_TRUE(expect::conditional(plan, "probe_capture"));
  EXPECT_TRUE(expect::every_frame(plan, "lighting"));
  EXPECT_FALSE(expect::conditional(plan, "lighting"));
  EXPECT_THAT(expect::every_frame(plan, "probe_prefilter").message, HasSubstr("'probe' is stale"));
}

// The schedule test the issue asks for: one copy in memory of its own, never aliased, and on the
// frames that skip its writer no barrier waits for it or touches it.
TEST(Cached, NeverAliasedAndUntouchedOnSteadyFrames) {
  const auto plan = compile_ok(probe_graph());
  const auto* probe = plan.physical("probe");
  ASSERT_NE(probe, nullptr);
  EXPECT_EQ(probe->role, Role::cached);
  EXPECT_EQ(plan.physical_index("probe@prev"), -1);
  EXPECT_EQ(probe->first_use, 0);
  EXPECT_EQ(probe->last_use, static_cast<int>(plan.order.size()) - 1);
  const auto& pl = *plan.placement("probe");
  EXPECT_EQ(plan.memory.heaps[static_cast<std::size_t>(pl.heap)].role, HeapRole::cached);
  EXPECT_EQ(pl.offset, 0u);
  for (const auto& p : plan.lifetimes.phys)
    if (p.name != "probe") {
      EXPECT_TRUE(expect::never_share_memory(plan, "probe", p.name.str())) << p.name;
    }
  EXPECT_TRUE(expect::cached_untouched_when_fresh(plan, "probe"));
  const int r = plan.physical_index("probe");
  for (std::size_t pos = 0; pos < plan.steady.before_pass.size(); ++pos)
    for (const auto& b : plan.steady.before_pass[pos]) EXPECT_NE(b.resource, r) << "position " << pos;
  for (const auto& b : plan.steady.frame_end) EXPECT_NE(b.resource, r);
  // The skipped passes record nothing at all on those frames.
  EXPECT_TRUE(plan.steady.before_pass[static_cast<std::size_t>(plan.position_of("probe_capture"))].empty());
  EXPECT_TRUE(plan.steady.before_pass[static_cast<std::size_t>(plan.position_of("probe_prefilter"))].empty());
  // Even with aliasing forced onto small heaps, nothing joins its heap.
  CompileOptions small;
  small.max_heap_bytes = 1u << 20;
  const auto packed = compile_ok(probe_graph(), small);
  const int heap = packed.placement("probe")->heap;
  for (std::size_t i = 0; i < packed.memory.placements.size(); ++i)
    if (static_cast<int>(i) != packed.physical_index("probe")) {
      EXPECT_NE(packed.memory.placements[i].heap, heap);
    }
}

// Where every pass runs, the writer waits for last frame's readers (write after read) and moves
// the probe out of their layout; the reader gets it back. Both plans start and end the probe in
// the reader's layout, so any frame can follow any other.
TEST(Cached, TheRefreshPlanWaitsForLastFramesReadersAndBothEndInTheirLayout) {
  const auto plan = compile_ok(probe_graph());
  const int r = plan.physical_index("probe");
  const auto* w = barrier_on(plan.barriers, plan, "probe_prefilter", "probe");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->old_layout, Layout::shader_read_only);
  EXPECT_EQ(w->new_layout, Layout::general);
  EXPECT_NE(w->src_stages & kStageComputeShader, 0u) << "waits for last frame's lighting";
  EXPECT_FALSE(w->aliasing);
  const auto* rd = barrier_on(plan.barriers, plan, "lighting", "probe");
  ASSERT_NE(rd, nullptr);
  EXPECT_EQ(rd->old_layout, Layout::general);
  EXPECT_EQ(rd->new_layout, Layout::shader_read_only);
  EXPECT_NE(rd->src_access & kAccessShaderStorageWrite, 0u);
  for (const BarrierPlan* bp : {&plan.barriers, &plan.steady}) {
    EXPECT_EQ(bp->initial_layout[static_cast<std::size_t>(r)], Layout::shader_read_only);
    EXPECT_EQ(bp->final_layout[static_cast<std::size_t>(r)], Layout::shader_read_only);
  }
  const auto bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
}

// Two cached resources that go stale independently: the barriers for any mix of them come from
// barriers_for, the two common ones precomputed and equal to it.
TEST(Cached, BarriersForAnyMixOfStaleResources) {
  GraphBuilder b({256, 256});
  b.texture("lut", Format::rg16f).extent(32, 32).cached(CacheUpdate::once);
  b.texture("probe", Format::rgba16f).extent(16, 16).cached();
  b.texture("out", Format::rgba8);
  b.pass("make_lut").write("lut");
  b.pass("prefilter").read("lut").write("probe");
  b.pass("shade").read("probe").read("lut").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  ASSERT_EQ(plan.conditional.cached.size(), 2u);
  const auto skip_lut_only = plan.conditional.skipped(plan.order, {0, 1});  // probe stale, lut fresh
  EXPECT_EQ(skip_lut_only, (std::vector<unsigned char>{1, 0, 0}));
  const auto mixed = barriers_for(plan, {0, 1});
  // The prefilter runs without the LUT's writer: it finds the LUT in shade's layout, made visible
  // on the frame it was written, and needs no barrier for it.
  EXPECT_EQ(barrier_on(mixed, plan, "prefilter", "lut"), nullptr);
  ASSERT_NE(barrier_on(mixed, plan, "prefilter", "probe"), nullptr);
  const auto all = barriers_for(plan, {1, 1});
  const auto none = barriers_for(plan, {0, 0});
  EXPECT_EQ(all.pool.size(), plan.barriers.pool.size());
  EXPECT_EQ(none.pool.size(), plan.steady.pool.size());
  EXPECT_TRUE(none.pool.empty() || none.pool.size() < all.pool.size());
  const auto bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
}

// A transient's memory that a conditional pass used last frame: the first user this frame waits
// for it whichever plan last frame ran, and the checker sees both plans after either.
TEST(Cached, TransientsSharingMemoryWithConditionalPassesAreSynchronisedOnBothPlans) {
  GraphBuilder b({512, 512});
  b.texture("big_capture", Format::rgba32f).extent(512, 512);
  b.texture("probe", Format::rgba16f).extent(16, 16).cached();
  b.texture("a", Format::rgba32f).extent(512, 512);
  b.texture("c", Format::rgba32f).extent(512, 512);
  b.texture("out", Format::rgba8);
  b.pass("capture").write("big_capture", Access::color).queue(Queue::graphics);
  b.pass("prefilter").read("big_capture").write("probe");
  b.pass("pa").write("a");
  b.pass("pc").read("a").write("c", Access::transfer_dst).queue(Queue::transfer);
  b.pass("shade").read("c").read("probe").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  const auto bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
  // The capture's memory is taken over later in the frame, or by the next frame's first user.
  bool shared = false;
  for (const char* x : {"a", "c"}) shared = shared || expect::share_memory(plan, "big_capture", x);
  EXPECT_TRUE(shared) << to_text(plan);
}

TEST(Cached, AWriterThatMustRunEveryFrameIsAnError) {
  {
    GraphBuilder b({64, 64});
    b.texture("probe", Format::rgba16f).cached();
    b.texture("out", Format::rgba8);
    b.pass("both").write("probe").write("out").at({"g.yaml", 7, 5});
    b.pass("read").read("probe").write("out2");
    b.texture("out2", Format::rgba8);
    b.output("out");
    b.output("out2");
    Diagnostics d;
    compile(b.build(), {}, d);
    ASSERT_TRUE(d.has_errors());
    const auto& e = d.items().front();
    EXPECT_EQ(e.loc.file, "g.yaml");
    EXPECT_EQ(e.loc.line, 7);
    EXPECT_EQ(e.loc.column, 5);
    EXPECT_THAT(e.message, HasSubstr("writes the cached resource 'probe' but must run every frame"));
    EXPECT_THAT(e.message, HasSubstr("output 'out'"));
  }
  {
    GraphBuilder b({64, 64});
    b.texture("probe", Format::rgba16f).cached();
    b.texture("side", Format::rgba16f);
    b.texture("out", Format::rgba8);
    b.pass("writer").write("probe").write("side");
    b.pass("uses_side").read("side").read("probe").write("out");
    b.output("out");
    Diagnostics d;
    compile(b.build(), {}, d);
    ASSERT_TRUE(d.has_errors());
    EXPECT_THAT(d.format(), HasSubstr("'uses_side', which runs every frame, reads what it writes"));
  }
}

TEST(Cached, AReaderBetweenTwoWritersIsAnError) {
  GraphBuilder b({64, 64});
  b.texture("probe", Format::rgba16f).cached();
  b.texture("early", Format::rgba8);
  b.texture("out", Format::rgba8);
  b.pass("w1").write("probe");
  b.pass("peek").read("probe").write("early").at({"g.yaml", 9, 5});
  b.pass("w2").read("probe", Access::storage_read).write("probe");
  b.pass("final").read("probe").read("early").write("out");
  b.output("out");
  Diagnostics d;
  compile(b.build(), {}, d);
  ASSERT_TRUE(d.has_errors());
  EXPECT_THAT(d.format(), HasSubstr("g.yaml:9:5"));
  EXPECT_THAT(d.format(), HasSubstr("reads the cached resource 'probe' between its writers 'w1' and 'w2'"));
}

// Two writers (a capture then a mip chain, say) are both conditional; the reader after both runs
// every frame.
TEST(Cached, SeveralWritersAreAllConditional) {
  GraphBuilder b({64, 64});
  b.texture("probe", Format::rgba16f).extent(16, 16).mips(0).cached();
  b.texture("out", Format::rgba8);
  b.pass("w1").write("probe");
  b.pass("w2").read("probe", Access::storage_read).write("probe");
  b.pass("final").read("probe").write("out");
  b.output("out");
  const auto plan = compile_ok(b.build());
  EXPECT_TRUE(expect::conditional(plan, "w1"));
  EXPECT_TRUE(expect::conditional(plan, "w2"));
  EXPECT_TRUE(expect::every_frame(plan, "final"));
  EXPECT_TRUE(expect::cached_untouched_when_fresh(plan, "probe"));
  const auto bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
}

TEST(Cached, BadCombinationsAreErrorsAtTheResource) {
  const auto error_for = [](auto&& declare) {
    GraphBuilder b({64, 64});
    auto r = b.texture("probe", Format::rgba16f);
    r.at({"g.yaml", 3, 3});
    declare(r);
    b.texture("out", Format::rgba8);
    b.pass("w").write("probe");
    b.pass("r").read("probe").write("out");
    b.output("out");
    Diagnostics d;
    compile(b.build(), {}, d);
    return d;
  };
  const auto hist = error_for([](ResourceBuilder& r) { r.cached().history(); });
  EXPECT_THAT(hist.format(), HasSubstr("g.yaml:3:3"));
  EXPECT_THAT(hist.format(), HasSubstr("both cached and history"));
  EXPECT_THAT(error_for([](ResourceBuilder& r) { r.cached().imported(); }).format(),
              HasSubstr("both cached and imported"));
  EXPECT_THAT(error_for([](ResourceBuilder& r) { r.cached().exported(); }).format(),
              HasSubstr("both cached and exported"));
  EXPECT_THAT(error_for([](ResourceBuilder& r) { r.cached(CacheUpdate::every, 0); }).format(),
              HasSubstr("updated every 0 frames"));
}

// ---------------------------------------------------------------------------------------------
// YAML

constexpr const char* kProbeYaml = R"(framegraph: 1
resources:
  capture: { format: rgba16f, extent: [64, 64] }
  probe: { format: rgba16f, extent: [32, 32], cached: true, update: { every: 30 } }
  lut: { format: rg16f, extent: [32, 32], cached: true, update: once }
  out: { format: rgba8 }
passes:
  - name: probe_capture
    writes: { capture: color }
  - name: probe_prefilter
    reads: { capture: sampled, lut: sampled }
    writes: { probe: storage }
  - name: make_lut
    writes: { lut: storage }
  - name: shade
    reads: { probe: sampled }
    writes: { out: storage }
outputs: [out]
)";

TEST(CachedYaml, CachedAndItsUpdatePolicyLoad) {
  Diagnostics d;
  const auto g = yaml::load_graph_string(kProbeYaml, "probe.yaml", registry(), d);
  ASSERT_TRUE(g) << d.format();
  const auto* probe = g->find_resource("probe");
  ASSERT_NE(probe, nullptr);
  EXPECT_TRUE(probe->cached);
  EXPECT_EQ(probe->update, CacheUpdate::every);
  EXPECT_EQ(probe->every, 30u);
  EXPECT_EQ(g->find_resource("lut")->update, CacheUpdate::once);
  EXPECT_FALSE(g->find_resource("out")->cached);
  const auto plan = compile_ok(*g);
  // make_lut is conditional on the LUT; the capture and prefilter on the probe.
  EXPECT_TRUE(expect::conditional(plan, "make_lut"));
  EXPECT_TRUE(expect::conditional(plan, "probe_capture"));
  Diagnostics rd;
  const auto rules = yaml::load_expect_rules_string(R"(expect:
  - conditional: [probe_capture, probe_prefilter, make_lut]
  - every_frame: [shade]
  - cached_untouched_when_fresh: probe
  - cached_untouched_when_fresh: lut
)",
                                                    "rules.yaml", rd);
  ASSERT_TRUE(rules) << rd.format();
  for (const auto& rule : *rules)
    EXPECT_TRUE(yaml::check_rule(plan, rule)) << rule.text << ": " << yaml::check_rule(plan, rule);
  const auto bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
}

TEST(CachedYaml, BadPoliciesAreErrorsAtTheirPosition) {
  const auto errors = [](const std::string& resource_line) {
    const std::string text = "framegraph: 1\nresources:\n" + resource_line +
                             "\n  out: { format: rgba8 }\npasses:\n  - name: w\n    writes: { out: storage }\n"
                             "outputs: [out]\n";
    Diagnostics d;
    (void)yaml::load_graph_string(text, "bad.yaml", registry(), d);
    return d;
  };
  const auto unknown = errors("  probe: { format: rgba16f, cached: true, update: sometimes }");
  ASSERT_TRUE(unknown.has_errors());
  EXPECT_EQ(unknown.items().front().loc.line, 3);
  EXPECT_EQ(unknown.items().front().loc.column, 51);
  EXPECT_THAT(unknown.items().front().message, HasSubstr("unknown update 'sometimes'"));
  EXPECT_THAT(unknown.items().front().hint, HasSubstr("update: { every: N }"));
  const auto zero = errors("  probe: { format: rgba16f, cached: true, update: { every: 0 } }");
  EXPECT_THAT(zero.format(), HasSubstr("must be 1..1000000 frames"));
  const auto not_cached = errors("  probe: { format: rgba16f, update: once }");
  EXPECT_THAT(not_cached.format(), HasSubstr("`update` applies to cached resources only"));
  const auto typo = errors("  probe: { format: rgba16f, cached: true, update: { evry: 3 } }");
  EXPECT_TRUE(typo.has_errors());
  const auto not_bool = errors("  probe: { format: rgba16f, cached: yes }");
  EXPECT_THAT(not_bool.format(), HasSubstr("cached must be true or false"));
}

TEST(CachedExpectRules, AListOfPassesAndItsErrors) {
  Diagnostics d;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect:\n  - conditional: []\n", "r.yaml", d));
  EXPECT_THAT(d.format(), HasSubstr("conditional takes one or more names"));
  Diagnostics twice;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect:\n  - every_frame: [a, b, a]\n", "r.yaml", twice));
  EXPECT_THAT(twice.format(), HasSubstr("r.yaml:2:25"));
  EXPECT_THAT(twice.format(), HasSubstr("names 'a' twice"));
  const auto plan = compile_ok(probe_graph());
  EXPECT_THAT(expect::conditional(plan, "tonemap").message, HasSubstr("runs every frame"));
  EXPECT_THAT(expect::conditional(plan, "nope").message, HasSubstr("has no pass 'nope'"));
  EXPECT_THAT(expect::cached_untouched_when_fresh(plan, "lit").message, HasSubstr("is not cached"));
}

// ---------------------------------------------------------------------------------------------
// Printing

TEST(CachedPrint, TextJsonAndDotShowConditionalPassesAndTheSteadyPlan) {
  const auto plan = compile_ok(probe_graph(CacheUpdate::every, 4));
  const std::string text = to_text(plan);
  EXPECT_THAT(text, HasSubstr("probe_prefilter (abstract)  conditional: runs when probe is stale"));
  // The steady plan's barriers where they differ: lighting finds the probe ready.
  EXPECT_THAT(text, HasSubstr("on steady frames (no barrier on probe):"));
  EXPECT_THAT(text, HasSubstr("steady frames (every cached resource fresh): 2 conditional pass(es) skipped"));
  EXPECT_THAT(text, HasSubstr("probe  32x32 rgba16f  cached"));
  const std::string json = to_json(plan);
  EXPECT_THAT(json, HasSubstr("\"conditional_on\": [\n        \"probe\"\n      ]"));
  EXPECT_THAT(json, HasSubstr("\"steady_barriers\""));
  EXPECT_THAT(json, HasSubstr("\"update\": {\n        \"every\": 4\n      }"));
  EXPECT_THAT(json, HasSubstr("\"role\": \"cached\""));
  const std::string dot = to_dot(plan);
  EXPECT_THAT(dot, HasSubstr("when probe stale"));
  // A graph without cached resources prints as before: no conditional keys.
  GraphBuilder b({64, 64});
  b.texture("out", Format::rgba8);
  b.pass("w").write("out");
  b.output("out");
  const auto plain = compile_ok(b.build());
  EXPECT_THAT(to_json(plain), ::testing::Not(HasSubstr("conditional_on")));
  EXPECT_THAT(to_text(plain), ::testing::Not(HasSubstr("steady")));
}

}  // namespace cached_test
}  // namespace
}  // namespace fg
