// Async compute: passes on the compute queue, the batches per queue and the semaphores between
// them, checked by an independent replay (queue_checker.hpp) on the real graphs and random DAGs.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "barrier_checker.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "queue_checker.hpp"
#include "random_graph.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace queues_test {

using test::compile_ok;
using test::joined;
using test::registry;

GraphDesc load(const std::string& name) {
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/" + name, registry(), d);
  EXPECT_TRUE(g && !d.has_errors()) << d.format();
  return g ? *g : GraphDesc{};
}

std::vector<std::string> names_on(const CompiledGraph& plan, SubmitQueue q) {
  std::vector<std::string> out;
  for (std::size_t pos = 0; pos < plan.order.size(); ++pos)
    if (plan.queues.queue_of[pos] == q) out.push_back(plan.graph.passes[static_cast<std::size_t>(plan.order[pos])].name);
  return out;
}

TEST(AsyncCompute, AsyncGraphPutsHizAndDofOnTheComputeQueueAndPassesTheIndependentCheck) {
  const auto plan = compile_ok(load("async.yaml"));
  ASSERT_TRUE(plan.queues.any());
  EXPECT_EQ(names_on(plan, SubmitQueue::compute), (std::vector<std::string>{"hiz", "dof"}));
  EXPECT_EQ(names_on(plan, SubmitQueue::main).size(), plan.order.size() - 2);
  const auto bad = test::QueueChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
  const auto barriers_bad = test::BarrierChecker(plan).run();
  EXPECT_TRUE(barriers_bad.empty()) << joined(barriers_bad);
  // Each compute pass waits for what it reads, the main queue for what it wrote, and the frame
  // joins at the end; the resources both queues touch are shared concurrently.
  const auto& bs = plan.queues.batches;
  EXPECT_EQ(bs.size(), 6u);
  EXPECT_EQ(plan.queues.wait_count(), 5);
  std::vector<std::string> shared;
  for (int l : plan.queues.shared) shared.push_back(plan.graph.resources[static_cast<std::size_t>(l)].name);
  EXPECT_EQ(shared, (std::vector<std::string>{"depth", "hiz", "taa_out", "dof_out"}));
  const int ssr = plan.position_of("ssr");
  const auto& ssr_batch = bs[static_cast<std::size_t>(plan.queues.batch_of(ssr))];
  ASSERT_EQ(ssr_batch.waits.size(), 1u);
  EXPECT_EQ(ssr_batch.waits[0].batch, plan.queues.batch_of(plan.position_of("hiz")));
  EXPECT_EQ(bs.back().first, bs.back().end) << "the join is an empty main batch";
}

TEST(AsyncCompute, OneQueueOptionGivesTheDefaultGraphsPlanExactly) {
  CompileOptions one;
  one.one_queue = true;
  const auto async_one = compile_ok(load("async.yaml"), one);
  const auto def = compile_ok(load("default.yaml"));
  EXPECT_FALSE(async_one.queues.any());
  EXPECT_FALSE(def.queues.any());
  EXPECT_EQ(to_json(async_one), to_json(def));
  EXPECT_EQ(to_text(async_one), to_text(def));
  // The async plan keeps the one-queue plan's order and barriers: only the queues are added.
  const auto async = compile_ok(load("async.yaml"));
  EXPECT_EQ(async.order, def.order);
  auto ja = nlohmann::json::parse(to_json(async)), jd = nlohmann::json::parse(to_json(def));
  ASSERT_TRUE(ja.contains("queues"));
  EXPECT_FALSE(jd.contains("queues"));
  ja.erase("queues");
  for (auto& p : ja["passes"]) p.erase("submit_queue");
  EXPECT_EQ(ja, jd);
}

TEST(AsyncCompute, PlanTextJsonAndDotShowTheQueues) {
  const auto plan = compile_ok(load("async.yaml"));
  const auto j = nlohmann::json::parse(to_json(plan));
  for (const auto& p : j["passes"]) {
    const bool compute = p["name"] == "hiz" || p["name"] == "dof";
    EXPECT_EQ(p["submit_queue"], compute ? "compute" : "main") << p["name"];
  }
  EXPECT_EQ(j["queues"]["semaphore_waits"], 5);
  EXPECT_EQ(j["queues"]["batches"].size(), 6u);
  EXPECT_EQ(j["queues"]["batches"][1]["queue"], "compute");
  EXPECT_EQ(j["queues"]["batches"][1]["passes"], nlohmann::json::array({"hiz"}));
  const auto text = to_text(plan);
  EXPECT_NE(text.find("hiz [hiz.build]  on the compute queue"), std::string::npos) << text;
  EXPECT_NE(text.find("queues: 6 batches, 5 semaphore wait(s)"), std::string::npos) << text;
  const auto dot = to_dot(plan);
  EXPECT_NE(dot.find("compute queue"), std::string::npos);
  EXPECT_NE(dot.find("\"pass:hiz\" -> \"pass:ssr\" [style=bold, color=red, label=\"semaphore: compute_shader\"]"),
            std::string::npos)
      << dot;
}

TEST(AsyncCompute, DefaultGraphsHaveNoQueuePlan) {
  for (const char* name : {"default.yaml", "no_probe.yaml", "taa_only.yaml"}) {
    const auto plan = compile_ok(load(name));
    EXPECT_FALSE(plan.queues.any()) << name;
    EXPECT_EQ(to_json(plan).find("submit_queue"), std::string::npos) << name;
  }
}

// A graphics pass reads in the fragment stage what a compute-queue pass wrote: the barrier on
// the main queue must take the wait's stage into its source, or its layout transition would not
// wait for the semaphore. The checker catches a plan without it, a missing wait, a missing join,
// and a resource used on both queues left exclusive.
GraphDesc cross_graph() {
  GraphBuilder b({256, 256});
  b.texture("x", Format::rgba16f);
  b.texture("out", Format::rgba8);
  b.pass("make").write("x", Access::storage_write).async_compute();
  b.pass("draw").read("x", Access::sampled).write("out", Access::color).queue(Queue::graphics);
  b.output("out");
  return b.build();
}

TEST(AsyncCompute, CheckerAcceptsTheCrossQueuePlan) {
  const auto plan = compile_ok(cross_graph());
  const auto bad = test::QueueChecker(plan).run();
  EXPECT_TRUE(bad.empty()) << joined(bad);
  ASSERT_EQ(plan.queues.batches.size(), 4u);  // the empty head, make, draw, the empty join
  const int draw = plan.position_of("draw");
  const auto x = plan.physical_index("x");
  EXPECT_TRUE(plan.queues.crosses(draw, x));
  for (const auto& bar : plan.barriers.before_pass[static_cast<std::size_t>(draw)])
    if (bar.resource == x) {
      const Barrier rec = for_queue(bar, SubmitQueue::main, true);
      EXPECT_TRUE(rec.src_stages & kStageFragmentShader) << stage_names(rec.src_stages);
    }
}

TEST(AsyncCompute, CheckerRejectsABarrierThatDoesNotChainAfterTheWait) {
  auto plan = compile_ok(cross_graph());
  for (auto& c : plan.queues.cross) c.clear();
  const auto bad = test::QueueChecker(plan).run();
  ASSERT_FALSE(bad.empty());
  EXPECT_NE(joined(bad).find("does not chain after the wait"), std::string::npos) << joined(bad);
}

TEST(AsyncCompute, CheckerRejectsAMissingWait) {
  auto plan = compile_ok(load("async.yaml"));
  const int ssr_batch = plan.queues.batch_of(plan.position_of("ssr"));
  plan.queues.batches[static_cast<std::size_t>(ssr_batch)].waits.clear();
  const auto bad = test::QueueChecker(plan).run();
  ASSERT_FALSE(bad.empty());
  EXPECT_NE(joined(bad).find("'ssr' (main queue) uses 'hiz' after pass 'hiz'"), std::string::npos) << joined(bad);
}

TEST(AsyncCompute, CheckerRejectsAWaitAtTooFewStages) {
  auto plan = compile_ok(cross_graph());
  bool cut = false;
  for (auto& b : plan.queues.batches)
    for (auto& w : b.waits)
      if (b.queue == SubmitQueue::main && b.first < b.end) w.stages = kStageComputeShader, cut = true;
  ASSERT_TRUE(cut);
  EXPECT_FALSE(test::QueueChecker(plan).run().empty());
}

TEST(AsyncCompute, CheckerRejectsAMissingJoinAndAnExclusiveSharedResource) {
  {
    auto plan = compile_ok(load("async.yaml"));
    plan.queues.batches.back().waits.clear();
    EXPECT_NE(joined(test::QueueChecker(plan).run()).find("does not wait for the compute queue's last batch"),
              std::string::npos);
  }
  {
    auto plan = compile_ok(load("async.yaml"));
    plan.queues.shared.erase(plan.queues.shared.begin());  // depth
    EXPECT_NE(joined(test::QueueChecker(plan).run()).find("'depth' is used on both queues"), std::string::npos);
  }
}

TEST(AsyncCompute, ComputeQueueBarriersNameOnlyComputeStages) {
  Barrier b;
  b.src_stages = kStageColorAttachmentOutput | kStageFragmentShader;
  b.src_access = kAccessColorAttachmentWrite;
  b.dst_stages = kStageComputeShader;
  b.dst_access = kAccessShaderSampledRead;
  const Barrier rec = for_queue(b, SubmitQueue::compute, false);
  EXPECT_EQ(rec.src_stages, kStageComputeShader);
  EXPECT_EQ(rec.src_access, kAccessNone);
  const Barrier same = for_queue(b, SubmitQueue::main, false);
  EXPECT_EQ(same.src_stages, b.src_stages);
}

TEST(AsyncCompute, ARasterPassCannotAskForTheComputeQueue) {
  GraphBuilder b({64, 64});
  b.texture("out", Format::rgba8);
  b.pass("draw").write("out", Access::color).queue(Queue::graphics).async_compute();
  b.output("out");
  Diagnostics d;
  compile(b.build(), {}, d);
  ASSERT_TRUE(d.has_errors());
  EXPECT_NE(d.format().find("pass 'draw' asks for the compute queue"), std::string::npos) << d.format();
}

TEST(AsyncCompute, YamlQueueOnATypedPass) {
  const std::string head = "framegraph: 1\nsize: [64, 64]\nresources:\n  depth: { format: d32f }\n"
                           "  normal: { format: rgba16f }\n  albedo: { format: rgba8 }\n  motion: { format: rg16f }\n"
                           "  hiz: { format: r32f, mips: full }\npasses:\n";
  const std::string gbuffer =
      "  - name: gbuffer\n    type: scene.gbuffer\n    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }\n";
  const std::string hiz = "  - name: hiz\n    type: hiz.build\n    inputs: { depth: depth }\n    outputs: { hiz: hiz }\n";
  const std::string tail = "outputs: [ hiz ]\n";
  {
    Diagnostics d;
    auto g = yaml::load_graph_string(head + gbuffer + hiz + "    queue: compute\n" + tail, "q.yaml", registry(), d);
    ASSERT_TRUE(g && !d.has_errors()) << d.format();
    const auto plan = compile_ok(*g);
    EXPECT_EQ(names_on(plan, SubmitQueue::compute), (std::vector<std::string>{"hiz"}));
  }
  {
    Diagnostics d;
    auto g = yaml::load_graph_string(head + gbuffer + "    queue: compute\n" + hiz + tail, "q.yaml", registry(), d);
    Diagnostics cd;
    if (g && !d.has_errors()) compile(*g, {}, cd);
    const std::string all = d.format() + cd.format();
    EXPECT_NE(all.find("pass 'gbuffer' asks for the compute queue"), std::string::npos) << all;
  }
  {
    Diagnostics d;
    yaml::load_graph_string(head + gbuffer + hiz + "    queue: transfer\n" + tail, "q.yaml", registry(), d);
    ASSERT_TRUE(d.has_errors());
    EXPECT_NE(d.format().find("q.yaml:17:12"), std::string::npos) << d.format();
    EXPECT_NE(d.format().find("must be graphics (the main queue) or compute"), std::string::npos) << d.format();
  }
}

// Random DAGs: some compute passes moved to the compute queue.
void check_random_async(std::uint32_t first, int count, const CompileOptions& opts, test::RandomGraphOptions gopt = {}) {
  int failures = 0, async_plans = 0, waits = 0;
  for (std::uint32_t seed = first; seed < first + static_cast<std::uint32_t>(count) && failures < 3; ++seed) {
    auto g = test::random_graph(seed, test::random_pass_count(seed), gopt);
    test::assign_compute_queue(g, seed, 50);
    Diagnostics d;
    const auto plan = compile(g, opts, d);
    ASSERT_FALSE(d.has_errors()) << "seed " << seed << "\n" << d.format();
    async_plans += plan.queues.any();
    waits += plan.queues.wait_count();
    auto bad = test::QueueChecker(plan).run();
    const auto barriers_bad = test::BarrierChecker(plan).run();
    bad.insert(bad.end(), barriers_bad.begin(), barriers_bad.end());
    if (!bad.empty()) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << ":\n" << joined(bad);
    }
  }
  EXPECT_GT(async_plans, count / 2) << "most random graphs should put a pass on the compute queue";
  EXPECT_GT(waits, count) << "and wait across queues";
}

TEST(AsyncComputeProperty, RandomDagsWithoutHistory) { check_random_async(1, 200, {}, {false, true, false}); }

TEST(AsyncComputeProperty, RandomDagsWithHistoryAndCachedResources) { check_random_async(300, 200, {}); }

TEST(AsyncComputeProperty, RandomDagsWithSmallHeaps) {
  CompileOptions o;
  o.max_heap_bytes = 4u << 20;
  check_random_async(600, 100, o, {false, true});
}

TEST(AsyncComputeProperty, RandomDagsWithoutAliasing) {
  CompileOptions o;
  o.alias = false;
  check_random_async(800, 100, o);
}

TEST(AsyncComputeProperty, TheQueuesChangeNeitherOrderNorBarriers) {
  for (std::uint32_t seed = 1000; seed < 1040; ++seed) {
    auto g = test::random_graph(seed, test::random_pass_count(seed));
    const auto one = compile_ok(g);
    test::assign_compute_queue(g, seed, 50);
    const auto two = compile_ok(g);
    EXPECT_EQ(one.order, two.order) << seed;
    auto ja = nlohmann::json::parse(to_json(two));
    ja.erase("queues");
    for (auto& p : ja["passes"]) p.erase("submit_queue");
    EXPECT_EQ(ja, nlohmann::json::parse(to_json(one))) << seed;
  }
}

}  // namespace queues_test
}  // namespace
}  // namespace fg
