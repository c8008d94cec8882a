// skip_unneeded_passes: the passes a scene does not need leave the graph with everything only
// they needed; their outputs are forwarded or dropped, or the pass stays as a bypass. No GPU.
#include <gtest/gtest.h>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/registry/skip.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"

namespace fg {
namespace {
namespace skip_test {

GraphDesc default_graph(const Registry& reg) {
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return *g;
}

std::vector<std::string> skipped_names(const std::vector<SkippedPass>& s) {
  std::vector<std::string> n;
  for (const auto& x : s) n.push_back(x.pass);
  return n;
}

const PassDesc* find_pass(const GraphDesc& g, const std::string& name) {
  for (const auto& p : g.passes)
    if (p.name == name) return &p;
  return nullptr;
}

TEST(Skip, ARoughSceneDropsSsrAndEverythingOnlyItNeeded) {
  const Registry reg = passes::builtin_registry();
  const GraphDesc g = default_graph(reg);
  const auto r = skip_unneeded_passes(g, reg, SceneFacts{0.7});
  // The probe chain, which only composite reads, goes with SSR: nothing is smooth enough to show it.
  EXPECT_EQ(skipped_names(r.skipped),
            (std::vector<std::string>{"ssr", "reflections", "probe", "probe_filter", "brdf_lut", "composite"}));
  EXPECT_NE(r.skipped[0].reason.find("smoother than max_roughness 0.6"), std::string::npos) << r.skipped[0].reason;
  EXPECT_NE(r.skipped[1].reason.find("input 'hit' comes from skipped pass 'ssr'"), std::string::npos)
      << r.skipped[1].reason;
  // TAA now reads the lit colour the composite would have added to.
  const PassDesc* taa = find_pass(r.graph, "taa");
  ASSERT_NE(taa, nullptr);
  EXPECT_EQ(taa->reads.front().resource, "hdr");
  for (const char* gone : {"ssr_hit", "reflection", "lit", "probe_raw", "probe", "brdf_lut", "reflection_blend"})
    EXPECT_EQ(r.graph.find_resource(gone), nullptr) << gone;
  // Compiled: Hi-Z feeds nothing and is culled; the reflection history is no longer kept.
  Diagnostics d;
  const auto plan = compile(r.graph, {}, d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  EXPECT_TRUE(plan.is_culled("hiz"));
  EXPECT_LT(plan.physical_index("reflection@prev"), 0);
  const auto full = compile(g, {}, d);
  EXPECT_LT(plan.memory.aliased_bytes, full.memory.aliased_bytes);
}

TEST(Skip, APinholeLensDropsDepthOfFieldAndItsScratchImages) {
  const Registry reg = passes::builtin_registry();
  for (const auto& [param, value] : {std::pair{"f_number", 64.0}, std::pair{"max_coc", 0.0}}) {
    GraphDesc g = default_graph(reg);
    for (auto& p : g.passes)
      if (p.name == "dof") p.params[param] = ParamValue{value, {}};
    const auto r = skip_unneeded_passes(g, reg, SceneFacts{0.02});
    ASSERT_EQ(skipped_names(r.skipped), (std::vector<std::string>{"dof"})) << param;
    EXPECT_NE(r.skipped[0].reason.find("pinhole"), std::string::npos) << r.skipped[0].reason;
    const PassDesc* tonemap = find_pass(r.graph, "tonemap");
    ASSERT_NE(tonemap, nullptr);
    EXPECT_EQ(tonemap->reads.front().resource, "taa_out") << "the tonemap reads what depth of field would have blurred";
    for (const char* gone : {"dof_out", "dof.coc", "dof.tiles", "dof.layers", "dof.filtered"})
      EXPECT_EQ(r.graph.find_resource(gone), nullptr) << gone;
    Diagnostics d;
    const auto plan = compile(r.graph, {}, d);
    ASSERT_FALSE(d.has_errors()) << d.format();
    // Its images are gone from the plan; aliased, the peak may lie elsewhere in the frame.
    const auto whole = compile(g, {}, d);
    EXPECT_LT(plan.memory.unaliased_bytes, whole.memory.unaliased_bytes);
    EXPECT_LE(plan.memory.aliased_bytes, whole.memory.aliased_bytes);
  }
}

TEST(Skip, NothingIsSkippedWhenTheSceneIsSmoothOrUnknown) {
  const Registry reg = passes::builtin_registry();
  const GraphDesc g = default_graph(reg);
  for (const SceneFacts facts : {SceneFacts{0.02}, SceneFacts{}}) {
    const auto r = skip_unneeded_passes(g, reg, facts);
    EXPECT_TRUE(r.skipped.empty());
    EXPECT_EQ(r.graph.passes.size(), g.passes.size());
    EXPECT_EQ(r.graph.resources.size(), g.resources.size());
  }
}

// A registry with a type that is never needed, to exercise forwarding and its limits.
Registry optional_registry() {
  Registry reg;
  PassType src;
  src.name = "t.src";
  src.outputs = {out_texture("out", Access::storage_write, Format::rgba16f, {}, "")};
  reg.add(src);
  PassType idle;
  idle.name = "t.idle";
  idle.inputs = {in_texture("color", {}, "")};
  idle.outputs = {out_texture("color", Access::storage_write, Format::rgba16f, {}, "")};
  idle.needed = [](const Params&, const SceneFacts&) { return std::optional<std::string>("not today"); };
  reg.add(idle);
  PassType use;
  use.name = "t.use";
  use.inputs = {in_texture("color", {}, ""), in_texture("extra", {}, "", true)};
  use.outputs = {out_texture("out", Access::storage_write, Format::rgba16f, {}, "")};
  reg.add(use);
  return reg;
}

TEST(Skip, AnOutputTheGraphNeedsKeepsThePassAsABypass) {
  const Registry reg = optional_registry();
  GraphBuilder b({8, 8});
  b.texture("a", Format::rgba16f);
  b.texture("b", Format::rgba16f);
  b.pass("src", "t.src").write("a", Access::storage_write, "out");
  b.pass("idle", "t.idle").read("a", Access::sampled, "color").write("b", Access::storage_write, "color");
  b.output("b");
  const auto r = skip_unneeded_passes(std::move(b).build(), reg, {});
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].reason.find("not today; it writes 'b', which must still be written, so it runs as a bypass"),
            std::string::npos)
      << r.skipped[0].reason;
  const PassDesc* idle = find_pass(r.graph, "idle");
  ASSERT_NE(idle, nullptr);
  EXPECT_TRUE(idle->bypass);
}

TEST(Skip, ForwardsOnlyBetweenLikeResourcesAndDropsOptionalInputs) {
  const Registry reg = optional_registry();
  for (const Format out_format : {Format::rgba16f, Format::rgba32f}) {
    GraphBuilder b({8, 8});
    b.texture("a", Format::rgba16f);
    b.texture("b", out_format);
    b.texture("c", Format::rgba16f);
    b.pass("src", "t.src").write("a", Access::storage_write, "out");
    b.pass("idle", "t.idle").read("a", Access::sampled, "color").write("b", Access::storage_write, "color");
    b.pass("use", "t.use").read("b", Access::sampled, "color").write("c", Access::storage_write, "out");
    b.output("c");
    const auto r = skip_unneeded_passes(std::move(b).build(), reg, {});
    const PassDesc* use = find_pass(r.graph, "use");
    ASSERT_NE(use, nullptr);
    if (out_format == Format::rgba16f) {
      EXPECT_EQ(find_pass(r.graph, "idle"), nullptr);
      EXPECT_EQ(use->reads.front().resource, "a") << "readers of the skipped output read its input";
      EXPECT_EQ(r.graph.find_resource("b"), nullptr);
    } else {
      ASSERT_NE(find_pass(r.graph, "idle"), nullptr) << "an rgba32f output cannot stand for an rgba16f input";
      EXPECT_TRUE(find_pass(r.graph, "idle")->bypass);
    }
  }
  // An output with no same-named input is gone; a reader with that slot optional only loses it.
  Registry reg2 = optional_registry();
  PassType gen;
  gen.name = "t.gen";
  gen.outputs = {out_texture("extra", Access::storage_write, Format::rgba16f, {}, "")};
  gen.needed = [](const Params&, const SceneFacts&) { return std::optional<std::string>("idle"); };
  reg2.add(gen);
  GraphBuilder b({8, 8});
  for (const char* n : {"a", "e", "c"}) b.texture(n, Format::rgba16f);
  b.pass("src", "t.src").write("a", Access::storage_write, "out");
  b.pass("gen", "t.gen").write("e", Access::storage_write, "extra");
  b.pass("use", "t.use")
      .read("a", Access::sampled, "color")
      .read("e", Access::sampled, "extra")
      .write("c", Access::storage_write, "out");
  b.output("c");
  const auto r = skip_unneeded_passes(std::move(b).build(), reg2, {});
  EXPECT_EQ(skipped_names(r.skipped), std::vector<std::string>{"gen"});
  const PassDesc* use = find_pass(r.graph, "use");
  ASSERT_NE(use, nullptr);
  ASSERT_EQ(use->reads.size(), 1u);
  EXPECT_EQ(use->reads.front().slot, "color");
}

}  // namespace skip_test
}  // namespace
}  // namespace fg
