// The schedule assertions users test their graphs with (framegraph/core/expect.hpp), and the
// expectations files `fg plan --expect` reads (framegraph/yaml/expect_rules.hpp): each assertion
// holds where it should, fails where it should, and says why in the graph's names.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/expect.hpp"
#include "framegraph/yaml/expect_rules.hpp"

namespace fg {
namespace {
namespace expect_test {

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
}

// A rule that names what the plan lacks checks nothing, so it never holds: `never_share_memory:
// [zzz, yyy]` used to hold (the fg before this fix: "1 of 1 expectation(s) hold", exit 0).
TEST(Expect, ARuleNamingWhatThePlanLacksNeverHolds) {
  const auto plan = small_plan();
  const auto none = expect::never_share_memory(plan, "zzz", "yyy");
  EXPECT_FALSE(none);
  EXPECT_THAT(none.message, HasSubstr("the graph declares no resource 'zzz' (its resources: gbuffer, lit,"));
  const auto second = expect::never_share_memory(plan, "lit", "yyy");
  EXPECT_FALSE(second);
  EXPECT_THAT(second.message, HasSubstr("no resource 'yyy'"));
  // Declared, but culled with debug_view: the plan gives it no memory, so there is nothing to compare.
  const auto culled = expect::never_share_memory(plan, "debug", "lit");
  EXPECT_FALSE(culled);
  EXPECT_THAT(culled.message, HasSubstr("resource 'debug' is culled with every pass that uses it"));
  EXPECT_THAT(expect::never_share_memory(plan, "lit", "lit@prev").message,
              HasSubstr("'lit' is not a history resource, so it has no copy 'lit@prev'"));
  EXPECT_THAT(expect::share_memory(plan, "nosuch", "lit").message, HasSubstr("declares no resource 'nosuch'"));
  EXPECT_THAT(expect::no_barrier_between(plan, "lighting", "tonemap", "zzz").message,
              HasSubstr("declares no resource 'zzz'"));
  // What the plan has still holds.
  EXPECT_TRUE(expect::never_share_memory(plan, "taa", "taa@prev"));
  EXPECT_TRUE(expect::never_share_memory(plan, "gbuffer", "ldr"));
}

// A rule that compares a thing with itself says nothing about the plan: it fails, saying so.
// (Before: `never_share_memory: [lit, lit]` said lit and lit "share memory: their lifetimes do
// not overlap", and `share_memory: [lit, lit]` held.)
TEST(Expect, TheSameNameTwiceIsAFailureSayingSo) {
  const auto plan = small_plan();
  for (const auto& r : {expect::never_share_memory(plan, "lit", "lit"), expect::share_memory(plan, "lit", "lit")}) {
    EXPECT_FALSE(r);
    EXPECT_THAT(r.message, HasSubstr("it names 'lit' twice"));
    EXPECT_THAT(r.message, ::testing::Not(HasSubstr("lifetimes")));
  }
  const auto before = expect::runs_before(plan, "lighting", "lighting");
  EXPECT_FALSE(before);
  EXPECT_THAT(before.message, HasSubstr("it names pass 'lighting' twice"));
  EXPECT_FALSE(expect::no_barrier_between(plan, "lighting", "lighting", "gbuffer"))
      << "an empty range of passes would hold vacuously";
}

// `two_copies: x@prev` used to look for `x@prev@prev` ("has one copy: no live pass reads
// 'taa_out@prev@prev'"); it names the resource to write instead.
TEST(Expect, TwoCopiesOfAPrevCopyNamesTheResourceToWrite) {
  const auto plan = small_plan();
  const auto r = expect::two_copies(plan, "taa@prev");
  EXPECT_FALSE(r);
  EXPECT_THAT(r.message, HasSubstr("name the history resource itself, 'taa': 'taa@prev' is its previous-frame copy"));
  EXPECT_THAT(r.message, ::testing::Not(HasSubstr("@prev@prev")));
  EXPECT_TRUE(expect::two_copies(plan, "taa"));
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
  EXPECT_THAT(text, HasSubstr("bad.yaml:3:13: error: culled takes 1 name, got 2"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:4:21: error: memory_at_most takes a size"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:5:5: error: each expectation is one"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:6:17: error: two_copies takes 1 name, got a map"));
  EXPECT_THAT(text, HasSubstr("bad.yaml:7:1: error: unknown key 'extra'"));

  Diagnostics e;
  EXPECT_FALSE(yaml::load_expect_rules_string("- culled: a\n", "list.yaml", e));
  EXPECT_THAT(e.format(), HasSubstr("a map with an `expect:` list"));
  Diagnostics f;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect: [ [", "syntax.yaml", f));
  EXPECT_TRUE(f.has_errors());
  Diagnostics g;
  EXPECT_FALSE(yaml::load_expect_rules_file(::testing::TempDir() + "/no_such_rules.yaml", g));
  EXPECT_THAT(g.format(), HasSubstr("no_such_rules.yaml: error: cannot read: file not found"));
}

// The fg before this fix read past a second `expect:` key (the parser's duplicate-key error was
// counted before the loader looked, so `fg plan` used the first block and printed no error) and
// took `expect: []` as "0 of 0 hold", exit 0.
TEST(ExpectRules, DuplicateKeysAndAnEmptyListAreErrors) {
  Diagnostics d;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect:\n  - culled: a\nexpect:\n  - live: b\n", "dup.yaml", d));
  EXPECT_EQ(d.error_count(), 1) << d.format();
  EXPECT_THAT(d.format(), HasSubstr("dup.yaml:3:1: error: duplicate key 'expect' (first at line 1)"));

  Diagnostics inner;  // two rules in one entry: the second would be dropped
  EXPECT_FALSE(yaml::load_expect_rules_string("expect:\n  - { culled: a, culled: b }\n", "inner.yaml", inner));
  EXPECT_THAT(inner.format(), HasSubstr("inner.yaml:2:18: error: duplicate key 'culled'"));

  Diagnostics blank;  // the hint is for a rules file, not a pipeline
  EXPECT_FALSE(yaml::load_expect_rules_string("# nothing\n", "blank.yaml", blank));
  EXPECT_THAT(
      blank.format(),
      HasSubstr("blank.yaml:1:1: error: the file is empty\n  hint: an expectations file starts with `expect:`"));

  Diagnostics empty;
  EXPECT_FALSE(yaml::load_expect_rules_string("expect: []\n", "empty.yaml", empty));
  EXPECT_THAT(empty.format(), HasSubstr("empty.yaml:1:9: error: the `expect:` list is empty, so it checks nothing"));
}

// "runs_before takes 2 name(s), got 2" was the message for `[taa, ""]`: two items, one of them
// empty. Each problem is now said as it is, at the item.
TEST(ExpectRules, ANameThatIsNotANameIsSaidAtIt) {
  const auto error_of = [](const std::string& rule) {
    Diagnostics d;
    EXPECT_FALSE(yaml::load_expect_rules_string("expect:\n  - " + rule + "\n", "r.yaml", d)) << rule;
    EXPECT_EQ(d.error_count(), 1) << d.format();
    return d.format();
  };
  EXPECT_THAT(error_of("runs_before: [taa, \"\"]"),
              HasSubstr("r.yaml:2:24: error: runs_before: name 2 of 2 is empty, not a pass or resource name"));
  EXPECT_THAT(error_of("share_memory: [[a], b]"),
              HasSubstr("r.yaml:2:20: error: share_memory: name 1 of 2 is a list, not a pass or resource name"));
  EXPECT_THAT(error_of("no_barrier_between: [a, b, {c: d}]"), HasSubstr("name 3 of 3 is a map"));
  EXPECT_THAT(error_of("culled:"), HasSubstr("r.yaml:2:5: error: culled: its name is empty"));
  EXPECT_THAT(error_of("runs_before: [a, b, c]"), HasSubstr("runs_before takes 2 names, got 3"));
  EXPECT_THAT(error_of("live: [a, b]"), HasSubstr("live takes 1 name, got 2"));
  const std::string twice = error_of("never_share_memory: [lit, lit]");
  EXPECT_THAT(twice, HasSubstr("r.yaml:2:31: error: never_share_memory names 'lit' twice"));
  EXPECT_THAT(error_of("no_barrier_between: [taa, taa, lit]"), HasSubstr("no_barrier_between names 'taa' twice"));
  // A pass and a resource may share a name: only names of one kind are compared.
  Diagnostics ok;
  EXPECT_TRUE(
      yaml::load_expect_rules_string("expect:\n  - no_barrier_between: [gbuffer, lighting, gbuffer]\n", "ok.yaml", ok))
      << ok.format();
}

// yaml-cpp reads a NUL as the start of an escape: the fg before this fix said "YAML syntax
// error: unknown escape character" for one at the start of a line, and read `live: t<NUL>aa` as
// the pass 't\x07a'.
TEST(ExpectRules, ANulByteIsNamedWithItsLineAndColumn) {
  using namespace std::string_literals;
  for (const auto& [text, line, column] :
       {std::tuple{"expect:\n  - live: t\0aa\n"s, 2, 12}, std::tuple{"expect:\n  - live: taa\n\0\n"s, 3, 1}}) {
    Diagnostics d;
    EXPECT_FALSE(yaml::load_expect_rules_string(text, "nul.yaml", d));
    ASSERT_EQ(d.error_count(), 1) << d.format();
    const auto& e = d.items().front();
    EXPECT_EQ(e.loc.line, line);
    EXPECT_EQ(e.loc.column, column);
    EXPECT_EQ(e.message,
              "the file contains a NUL byte at line " + std::to_string(line) + ", column " + std::to_string(column));
    EXPECT_THAT(e.hint, HasSubstr("UTF-8"));
  }
}

// A rules file is read as a regular file with its limit: the fg before this fix read a link to
// /dev/zero until std::bad_alloc aborted it, and blocked forever on a FIFO.
TEST(ExpectRules, OnlyARegularFileWithinTheLimitIsRead) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("fg_rules_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string zero = (dir / "zero.yaml").string(), fifo = (dir / "fifo.yaml").string();
  const std::string big = (dir / "big.yaml").string();
  fs::create_symlink("/dev/zero", zero);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(big, std::ios::binary) << "expect:\n" << std::string((1u << 20) + 1, '#');
  for (const auto& [path, says] : {std::pair{zero, "cannot read: it is a character device, not a regular file"},
                                   std::pair{fifo, "cannot read: it is a FIFO (named pipe), not a regular file"},
                                   std::pair{big, "the expectations file is larger than the limit of 1048576 bytes"}}) {
    Diagnostics d;
    EXPECT_FALSE(yaml::load_expect_rules_file(path, d));
    ASSERT_EQ(d.error_count(), 1) << d.format();
    EXPECT_EQ(d.items().front().loc.file.str(), path);
    EXPECT_EQ(d.items().front().message, says);
  }
  fs::remove_all(dir);
}

}  // namespace expect_test
}  // namespace
}  // namespace fg
