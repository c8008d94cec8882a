// The schedule assertions users test their graphs with (framegraph/core/expect.hpp), and the
// expectations files `fg plan --expect` reads (framegraph/yaml/expect_rules.hpp): each assertion
// holds where it should, fails where it should, and says why in the graph's names.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/expect.hpp"
#include "framegraph/yaml/expect_rules.hpp"

namespace fg {
namespace {

using ::testing::HasSubstr;

// gbuffer -> lighting -> bloom -> tonemap, a culled debug view, and TAA on history.
CompiledGraph small_plan() {
  GraphBuilder b({640, 360});
  b.texture("gbuffer", Format::rgba16f);
  b.texture("lit", Format::rgba16f);
  b.texture("debug", Format::rgba8);
  b.texture("bloom", Format::rgba16f);
  b.texture("taa", Format::rgba16f).history();
  b.texture("ldr", Format::rgba8);
  b.pass("gbuffer").write("gbuffer");
  b.pass("lighting").read("gbuffer").write("lit");
  b.pass("debug_view").read("gbuffer").write("debug");
  b.pass("bloom").read("lit").write("bloom");
  b.pass("temporal").read("bloom").read_prev("taa").write("taa");
  b.pass("tonemap").read("taa").read("gbuffer").write("ldr");
  b.output("ldr");
  Diagnostics d;
  auto plan = compile(std::move(b).build(), {}, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return plan;
}

TEST(Expect, OrderAndCulling) {
  const auto plan = small_plan();
  EXPECT_TRUE(expect::runs_before(plan, "gbuffer", "tonemap"));
  const auto r = expect::runs_before(plan, "tonemap", "gbuffer");
  EXPECT_FALSE(r);
  EXPECT_THAT(r.message, HasSubstr("'tonemap' runs at position"));
  EXPECT_THAT(r.message, HasSubstr("after 'gbuffer' at position 0"));
  EXPECT_TRUE(expect::culled(plan, "debug_view"));
  EXPECT_THAT(expect::culled(plan, "bloom").message, HasSubstr("'bloom' is live"));
  EXPECT_TRUE(expect::live(plan, "bloom"));
  EXPECT_THAT(expect::live(plan, "debug_view").message, HasSubstr("'debug_view' is culled"));
  EXPECT_THAT(expect::runs_before(plan, "debug_view", "tonemap").message, HasSubstr("'debug_view' is culled"));
  const auto unknown = expect::live(plan, "lightning");
  EXPECT_THAT(unknown.message, HasSubstr("no pass 'lightning'"));
  EXPECT_THAT(unknown.message, HasSubstr("lighting"));  // the passes there are
  std::ostringstream s;
  s << expect::live(plan, "bloom") << " / " << unknown;
  EXPECT_THAT(s.str(), HasSubstr("holds / the graph has no pass"));
}

TEST(Expect, MemorySharingAndTotals) {
  const auto plan = small_plan();
  // lit is dead once bloom has read it; the temporal pass's output may take its bytes, or
  // another transient may: find a pair the placer aliased and one it could not.
  EXPECT_TRUE(expect::never_share_memory(plan, "gbuffer", "ldr"));  // both alive at the end
  EXPECT_TRUE(expect::never_share_memory(plan, "taa", "taa@prev"));
  const auto both = expect::share_memory(plan, "gbuffer", "ldr");
  EXPECT_FALSE(both);
  EXPECT_THAT(both.message, HasSubstr("do not share memory"));
  EXPECT_THAT(both.message, HasSubstr("heap"));
  bool found = false;
  for (const char* a : {"lit", "bloom"})
    for (const char* b : {"taa", "ldr", "bloom", "lit"})
      if (std::string(a) != b && expect::share_memory(plan, a, b)) {
        found = true;
        const auto never = expect::never_share_memory(plan, a, b);
        EXPECT_FALSE(never);
        EXPECT_THAT(never.message, HasSubstr("share memory"));
      }
  EXPECT_TRUE(found) << "some transient should alias in this plan";
  EXPECT_TRUE(expect::memory_at_most(plan, plan.memory.aliased_bytes));
  const auto over = expect::memory_at_most(plan, plan.memory.aliased_bytes - 1);
  EXPECT_FALSE(over);
  EXPECT_THAT(over.message, HasSubstr("the plan allocates " + std::to_string(plan.memory.aliased_bytes) + " bytes"));
  EXPECT_THAT(expect::share_memory(plan, "nosuch", "lit").message, HasSubstr("no resource 'nosuch'"));
  EXPECT_TRUE(expect::never_share_memory(plan, "debug", "lit")) << "what is culled shares nothing";
}

TEST(Expect, BarriersAndHistory) {
  const auto plan = small_plan();
  // gbuffer is read by lighting and by tonemap, both sampled: no barrier on it between them.
  EXPECT_TRUE(expect::no_barrier_between(plan, "lighting", "tonemap", "gbuffer"));
  const auto written = expect::no_barrier_between(plan, "gbuffer", "lighting", "gbuffer");
  EXPECT_FALSE(written);
  EXPECT_THAT(written.message, HasSubstr("a barrier on 'gbuffer' is recorded before pass 'lighting'"));
  EXPECT_THAT(expect::no_barrier_between(plan, "tonemap", "lighting", "gbuffer").message, HasSubstr("after"));
  EXPECT_TRUE(expect::two_copies(plan, "taa"));
  EXPECT_THAT(expect::two_copies(plan, "lit").message, HasSubstr("not a history resource"));

  // A history resource nothing reads as @prev keeps one copy.
  GraphBuilder b({64, 64});
  b.texture("acc", Format::rgba16f).history();
  b.pass("p").write("acc");
  b.output("acc");
  Diagnostics d;
  const auto one = compile(std::move(b).build(), {}, d);
  const auto r = expect::two_copies(one, "acc");
  EXPECT_FALSE(r);
  EXPECT_THAT(r.message, HasSubstr("one copy: no live pass reads 'acc@prev'"));
}

TEST(ExpectRules, EveryRuleOfAFileIsCheckedByName) {
  const auto plan = small_plan();
  Diagnostics d;
  const auto rules = yaml::load_expect_rules_string(R"(expect:
  - runs_before: [gbuffer, bloom]
  - culled: debug_view
  - live: temporal
  - never_share_memory: [taa, taa@prev]
  - memory_at_most: 1 GiB
  - no_barrier_between: [lighting, tonemap, gbuffer]
  - two_copies: taa
  - runs_before: [tonemap, gbuffer]
  - memory_at_most: 1024
)",
                                                    "rules.yaml", d);
  ASSERT_TRUE(rules.has_value()) << d.format();
  ASSERT_EQ(rules->size(), 9u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_TRUE(yaml::check_rule(plan, (*rules)[i])) << (*rules)[i].text;
  EXPECT_FALSE(yaml::check_rule(plan, (*rules)[7]));
  EXPECT_EQ((*rules)[7].text, "runs_before: [tonemap, gbuffer]");
  EXPECT_EQ((*rules)[7].loc.line, 9);
  EXPECT_EQ((*rules)[8].bytes, 1024u);
  EXPECT_FALSE(yaml::check_rule(plan, (*rules)[8]));
  EXPECT_EQ((*rules)[4].bytes, 1ull << 30);
}

TEST(ExpectRules, AMalformedFileGetsOneErrorPerProblemWithItsPosition) {
  Diagnostics d;
  const auto rules = yaml::load_expect_rules_string(R"(expect:
  - runs_befor: [a, b]
  - culled: [a, b]
  - memory_at_most: lots
  - 12
  - two_copies: { name: x }
extra: 1
)",
                                                    "bad.yaml", d);
  EXPECT_FALSE(rules.has_value());
  const std::string text = d.format();
  EXPECT_EQ(d.error_count(), 6) << text;
  EXPECT_THAT(text, HasSubstr("bad.yaml:2:5: error: unknown expectation 'runs_befor'"));
  EXPECT_THAT(text, HasSubstr("did you mean 'runs_before'?"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:3:13: error: culled takes 1 name(s), got 2"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:4:21: error: memory_at_most takes a size"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:5:5: error: each expectation is one"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:6:17: error: two_copies takes 1 name(s)"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:7:1: error: unknown key 'extra'"));

  Diagnostics e;
  EXPECT_FALSE(yaml::load_expect_rules_string("- culled: a\n", "list.yaml", e));
  EXPECT_THAT(e.format(), HasSubstr("a map with an `expect:` list"));
  Diagnostics f;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect: [ [", "syntax.yaml", f));
  EXPECT_TRUE(f.has_errors());
  Diagnostics g;
  EXPECT_FALSE(yaml::load_expect_rules_file(::testing::TempDir() + "/no_such_rules.yaml", g));
  EXPECT_THAT(g.format(), HasSubstr("cannot open the file"));
}

}  // namespace
}  // namespace fg
