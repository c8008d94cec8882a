// `schedule: memory` (framegraph/core/schedule_memory.cpp): hand-made graphs where the order it
// picks and the peak it reaches are known, the YAML key and the option that overrides it, and a
// property test over seeded random DAGs: a valid topological order, side effects in their
// declared order, plans the barrier checker accepts, never a higher peak, the same order twice.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "barrier_checker.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "random_graph.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace schedule_memory_test {

using test::registry;

constexpr std::uint64_t kMiB = 1 << 20;
constexpr std::uint64_t kSmall = 65536;  // one alignment unit of the texel size model

CompiledGraph compiled(const GraphDesc& g, std::optional<Schedule> s) {
  CompileOptions opts;
  opts.schedule = s;
  Diagnostics d;
  CompiledGraph plan = compile(g, opts, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return plan;
}

std::vector<std::string> names(const CompiledGraph& plan) {
  std::vector<std::string> out;
  for (int p : plan.order) out.emplace_back(plan.graph.passes[static_cast<std::size_t>(p)].name);
  return out;
}

// Two independent chains, each a big intermediate and a small output, declared interleaved.
GraphDesc two_chains() {
  GraphBuilder b({64, 64});
  b.buffer("x", 4 * kMiB);
  b.buffer("y", 4 * kMiB);
  b.buffer("a", kSmall);
  b.buffer("b", kSmall);
  b.pass("make_x").write("x");
  b.pass("make_y").write("y");
  b.pass("use_x").read("x", Access::storage_read).write("a");
  b.pass("use_y").read("y", Access::storage_read).write("b");
  b.output("a").output("b");
  return std::move(b).build();
}

TEST(ScheduleMemory, RunsEachChainToItsEndBeforeStartingTheNext) {
  const GraphDesc g = two_chains();
  const auto decl = compiled(g, std::nullopt);
  EXPECT_THAT(names(decl), ::testing::ElementsAre("make_x", "make_y", "use_x", "use_y"));
  EXPECT_EQ(decl.memory.peak_live_bytes, 8 * kMiB + 2 * kSmall);
  const auto mem = compiled(g, Schedule::memory);
  EXPECT_THAT(names(mem), ::testing::ElementsAre("make_x", "use_x", "make_y", "use_y"));
  EXPECT_EQ(mem.memory.peak_live_bytes, 4 * kMiB + 2 * kSmall);
  EXPECT_EQ(mem.memory.aliased_bytes, 4 * kMiB + 2 * kSmall);
  EXPECT_TRUE(test::BarrierChecker(mem).run().empty());
}

TEST(ScheduleMemory, TheGraphsKeyAsksForItAndTheOptionOverridesIt) {
  GraphDesc g = two_chains();
  g.schedule = Schedule::memory;
  EXPECT_THAT(names(compiled(g, std::nullopt)), ::testing::ElementsAre("make_x", "use_x", "make_y", "use_y"));
  EXPECT_THAT(names(compiled(g, Schedule::declaration)), ::testing::ElementsAre("make_x", "make_y", "use_x", "use_y"));
}

// Last frame's copy lives from the frame's start to its last @prev read: reading it first frees it
// before this frame's copy and the transient are made.
TEST(ScheduleMemory, ReadsLastFramesCopyEarlyToFreeIt) {
  GraphBuilder b({64, 64});
  b.buffer("h", 4 * kMiB).history();
  b.buffer("t", 4 * kMiB);
  b.buffer("o1", kSmall);
  b.buffer("o2", kSmall);
  b.pass("make_t").write("t");
  b.pass("use_t").read("t", Access::storage_read).write("o1");
  b.pass("make_h").write("h");
  b.pass("read_prev").read_prev("h", Access::storage_read).write("o2");
  b.output("o1").output("o2");
  const GraphDesc g = std::move(b).build();
  const auto decl = compiled(g, std::nullopt);
  EXPECT_EQ(decl.memory.peak_live_bytes, 8 * kMiB + 2 * kSmall);
  const auto mem = compiled(g, Schedule::memory);
  EXPECT_THAT(names(mem), ::testing::ElementsAre("read_prev", "make_t", "use_t", "make_h"));
  EXPECT_EQ(mem.memory.peak_live_bytes, 4 * kMiB + 2 * kSmall);
  EXPECT_TRUE(test::BarrierChecker(mem).run().empty());
}

// A side effect (say, a readback) declared after another keeps running after it, even where the
// other order would free memory sooner.
TEST(ScheduleMemory, SideEffectsKeepTheirDeclaredOrder) {
  GraphBuilder b({64, 64});
  b.buffer("x", 4 * kMiB);
  b.buffer("y", 4 * kMiB);
  b.pass("make_x").write("x");
  b.pass("first_effect").write("y").side_effect();
  b.pass("second_effect").read("x", Access::storage_read).side_effect();
  b.pass("use_y").read("y", Access::storage_read).side_effect();
  const auto mem = compiled(std::move(b).build(), Schedule::memory);
  const auto order = names(mem);
  const auto at = [&](const std::string& n) { return std::find(order.begin(), order.end(), n) - order.begin(); };
  EXPECT_LT(at("first_effect"), at("second_effect"));
  EXPECT_LT(at("second_effect"), at("use_y"));
}

constexpr const char* kPipeline = R"(framegraph: 1
schedule: %s
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

std::optional<GraphDesc> load_with(const std::string& value, Diagnostics& d) {
  std::string text = kPipeline;
  text.replace(text.find("%s"), 2, value);
  return yaml::load_graph_string(text, "pipeline.yaml", registry(), d);
}

TEST(ScheduleMemory, TheYamlKeyTakesDeclarationOrMemory) {
  Diagnostics d;
  auto g = load_with("memory", d);
  ASSERT_TRUE(g) << d.format();
  EXPECT_EQ(g->schedule, Schedule::memory);
  g = load_with("declaration", d);
  ASSERT_TRUE(g) << d.format();
  EXPECT_EQ(g->schedule, Schedule::declaration);

  Diagnostics bad;
  EXPECT_FALSE(load_with("fastest", bad));
  ASSERT_EQ(bad.error_count(), 1) << bad.format();
  const auto& e = bad.items().front();
  EXPECT_THAT(e.message, ::testing::HasSubstr("schedule must be `declaration` or `memory`, not 'fastest'"));
  EXPECT_EQ(e.loc.file, "pipeline.yaml");
  EXPECT_EQ(e.loc.line, 2);
  EXPECT_THAT(e.hint, ::testing::HasSubstr("schedule: memory"));
}

// Over seeded random DAGs of 10 to 500 passes, with history, imports, exports and side effects.
TEST(ScheduleMemory, RandomDagsGetAValidOrderNeverAboveTheDeclarationsPeak) {
  int lower = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const GraphDesc g = test::random_graph(seed, test::random_pass_count(seed));
    const auto decl = compiled(g, std::nullopt);
    const auto mem = compiled(g, Schedule::memory);
    const std::string what = "seed " + std::to_string(seed);
    // The same live passes, each after every live pass it depends on.
    ASSERT_EQ(mem.order.size(), decl.order.size()) << what;
    std::vector<int> pos(g.passes.size(), -1);
    for (std::size_t k = 0; k < mem.order.size(); ++k)
      pos[static_cast<std::size_t>(mem.order[k])] = static_cast<int>(k);
    for (int p : decl.order) {
      ASSERT_GE(pos[static_cast<std::size_t>(p)], 0) << what;
      for (int d : mem.graph.passes[static_cast<std::size_t>(p)].deps) {
        if (mem.culled.pass_alive[static_cast<std::size_t>(d)]) {
          EXPECT_LT(pos[static_cast<std::size_t>(d)], pos[static_cast<std::size_t>(p)]) << what;
        }
      }
    }
    int last_effect = -1;
    for (int p : decl.order) {
      if (!mem.graph.passes[static_cast<std::size_t>(p)].side_effect) continue;
      EXPECT_GT(pos[static_cast<std::size_t>(p)], last_effect) << what;
      last_effect = pos[static_cast<std::size_t>(p)];
    }
    const auto bad = test::BarrierChecker(mem).run();
    EXPECT_TRUE(bad.empty()) << what << ": " << (bad.empty() ? "" : bad.front());
    EXPECT_LE(mem.memory.peak_live_bytes, decl.memory.peak_live_bytes) << what;
    EXPECT_LE(mem.memory.peak_live_bytes, mem.memory.aliased_bytes) << what;
    EXPECT_EQ(compiled(g, Schedule::memory).order, mem.order) << what;
    lower += mem.memory.peak_live_bytes < decl.memory.peak_live_bytes;
  }
  // The generator's independent chains leave room: a third of them get lower (100 of 300 today).
  EXPECT_GE(lower, 60);
}

}  // namespace schedule_memory_test
}  // namespace
}  // namespace fg
