// Accesses declared by ResourceHandle: the same description and plan as by name, and a hint that
// validation checks before it takes it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "tools/bench/synthetic.hpp"

namespace fg {
namespace {
namespace handles_test {

// One graph of each kind of access, declared by handle or by name.
GraphDesc mixed(bool by_handle) {
  GraphBuilder b({320, 180}, "mixed.yaml");
  const ResourceHandle hdr = b.texture("hdr", Format::rgba16f).handle();
  const ResourceHandle depth = b.texture("depth", Format::d32f).handle();
  const ResourceHandle taa = b.texture("taa_out", Format::rgba16f).history().handle();
  const ResourceHandle counts = b.buffer("counts", 256).handle();
  const ResourceHandle ldr = b.texture("ldr", Format::rgba8).handle();
  if (by_handle) {
    b.pass("gbuffer").write(depth, Access::depth_write, "depth").write(hdr, Access::color, "color");
    b.pass("taa", "taa")
        .read(hdr, Access::sampled, "color")
        .read(depth, Access::sampled, "depth")
        .read_prev(taa, Access::sampled, "history")
        .write(taa, Access::storage_write, "out");
    b.pass("count").read(taa).write(counts, Access::transfer_dst);
    b.pass("tonemap").read(taa).read(counts, Access::storage_read).write(ldr);
  } else {
    b.pass("gbuffer").write("depth", Access::depth_write, "depth").write("hdr", Access::color, "color");
    b.pass("taa", "taa")
        .read("hdr", Access::sampled, "color")
        .read("depth", Access::sampled, "depth")
        .read_prev("taa_out", Access::sampled, "history")
        .write("taa_out", Access::storage_write, "out");
    b.pass("count").read("taa_out").write("counts", Access::transfer_dst);
    b.pass("tonemap").read("taa_out").read("counts", Access::storage_read).write("ldr");
  }
  b.output("ldr");
  return std::move(b).build();
}

// Every field of every access but the hint.
void expect_same_accesses(const GraphDesc& a, const GraphDesc& b) {
  ASSERT_EQ(a.passes.size(), b.passes.size());
  for (std::size_t i = 0; i < a.passes.size(); ++i) {
    for (const auto* list : {&a.passes[i].reads, &a.passes[i].writes}) {
      const auto& other = list == &a.passes[i].reads ? b.passes[i].reads : b.passes[i].writes;
      ASSERT_EQ(list->size(), other.size()) << a.passes[i].name;
      for (std::size_t k = 0; k < other.size(); ++k) {
        const auto& x = (*list)[k];
        const auto& y = other[k];
        EXPECT_TRUE(x.resource == y.resource && x.access == y.access && x.prev == y.prev && x.slot == y.slot)
            << a.passes[i].name << " access " << k;
      }
    }
  }
}

std::string plan_json(const GraphDesc& g, std::string* diagnostics = nullptr) {
  Diagnostics d;
  const CompiledGraph plan = compile(g, {}, d);
  if (diagnostics) *diagnostics = d.format();
  return d.has_errors() ? std::string() : to_json(plan);
}

TEST(Handles, AGraphDeclaredByHandleIsTheGraphDeclaredByName) {
  const GraphDesc by_handle = mixed(true);
  const GraphDesc by_name = mixed(false);
  expect_same_accesses(by_handle, by_name);
  // The hints are the resources' indices, and only by handle.
  EXPECT_EQ(by_handle.passes[1].reads[2].declared_index, 2);   // taa_out@prev
  EXPECT_EQ(by_handle.passes[2].writes[0].declared_index, 3);  // counts
  for (const auto& p : by_name.passes)
    for (const auto& a : p.reads) EXPECT_EQ(a.declared_index, -1);
  const std::string text = plan_json(by_handle);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text, plan_json(by_name));

  const GraphDesc chain = bench::synthetic_chain(300);
  const GraphDesc chain_by_handle = bench::synthetic_chain_by_handle(300);
  expect_same_accesses(chain_by_handle, chain);
  EXPECT_EQ(plan_json(chain_by_handle), plan_json(chain));
}

TEST(Handles, AHintThatNoLongerNamesItsResourceIsNotTaken) {
  // An access renamed after it was declared: the hint still points at the old resource, and the
  // plan is the one the new name gives.
  GraphDesc renamed = mixed(true);
  GraphDesc renamed_by_name = mixed(false);
  for (auto* g : {&renamed, &renamed_by_name}) g->passes[3].reads[0].resource = "hdr";
  EXPECT_EQ(renamed.passes[3].reads[0].declared_index, 2);
  const std::string text = plan_json(renamed);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text, plan_json(renamed_by_name));
  EXPECT_NE(text, plan_json(mixed(true)));

  // A resource taken out of the list in front of the others: every later hint is one off.
  GraphDesc shifted = mixed(true);
  GraphDesc shifted_by_name = mixed(false);
  for (auto* g : {&shifted, &shifted_by_name}) {
    g->resources.erase(g->resources.begin());  // hdr
    g->passes[0].writes.pop_back();
    g->passes[1].reads.erase(g->passes[1].reads.begin());
  }
  const std::string shifted_json = plan_json(shifted);
  ASSERT_FALSE(shifted_json.empty());
  EXPECT_EQ(shifted_json, plan_json(shifted_by_name));
}

TEST(Handles, DiagnosticsAreThoseOfTheGraphDeclaredByName) {
  // Errors the accesses take part in, with names repeated and empty, so that the name lookup and
  // the hint could disagree: each reported as declared by name.
  const auto declare = [](bool by_handle) {
    GraphBuilder b({64, 64}, "bad.yaml");
    const ResourceHandle a1 = b.texture("a", Format::rgba8).handle();
    const ResourceHandle a2 = b.texture("a", Format::r32f).history().handle();
    const ResourceHandle empty = b.texture("", Format::rgba8).handle();
    const ResourceHandle out = b.texture("out", Format::rgba8).handle();
    if (by_handle) {
      b.pass("p0").write(a1);
      b.pass("p1").read(a2).read_prev(a2).write(out);
      b.pass("p2").read(empty).write(out);
    } else {
      b.pass("p0").write("a");
      b.pass("p1").read("a").read_prev("a").write("out");
      b.pass("p2").read("").write("out");
    }
    b.output("out");
    return std::move(b).build();
  };
  std::string by_handle, by_name;
  plan_json(declare(true), &by_handle);
  plan_json(declare(false), &by_name);
  EXPECT_NE(by_name.find("declared twice"), std::string::npos) << by_name;
  EXPECT_NE(by_name.find("is not a history resource"), std::string::npos) << by_name;
  EXPECT_EQ(by_handle, by_name);
}

TEST(Handles, AHandleThatIsNoneOfTheBuildersResourcesIsAnUndefinedResource) {
  GraphBuilder b({64, 64});
  const ResourceHandle out = b.texture("out", Format::rgba8).handle();
  b.pass("p").read(ResourceHandle{7}).read(ResourceHandle{}).write(out);
  b.output("out");
  const GraphDesc g = std::move(b).build();
  EXPECT_EQ(g.passes[0].reads[0].resource, "#7");
  EXPECT_EQ(g.passes[0].reads[0].declared_index, -1);
  std::string diagnostics;
  EXPECT_TRUE(plan_json(g, &diagnostics).empty());
  EXPECT_NE(diagnostics.find("reads undefined resource '#7'"), std::string::npos) << diagnostics;
  EXPECT_NE(diagnostics.find("reads undefined resource '#-1'"), std::string::npos) << diagnostics;
}

TEST(Handles, ARecycledBuilderResetsTheHintAndCountsOnlyWhatIsDeclared) {
  GraphDesc last = mixed(true);
  // Declared over by name: no hint survives.
  GraphBuilder by_name(std::move(last), {320, 180});
  by_name.texture("x", Format::rgba8);
  by_name.pass("p").write("x");
  by_name.output("x");
  GraphDesc g = std::move(by_name).build();
  EXPECT_EQ(g.passes[0].writes[0].declared_index, -1);
  // A handle past what this frame declared so far is not one of its resources, although the
  // recycled description still holds an element there.
  GraphDesc again = mixed(true);
  GraphBuilder b(std::move(again), {320, 180});
  const ResourceHandle x = b.texture("x", Format::rgba8).handle();
  b.pass("p").read(ResourceHandle{3}).write(x);
  b.output("x");
  g = std::move(b).build();
  EXPECT_EQ(g.passes[0].reads[0].resource, "#3");
  EXPECT_EQ(g.passes[0].writes[0].resource, "x");
  EXPECT_EQ(g.passes[0].writes[0].declared_index, 0);
}

}  // namespace handles_test
}  // namespace
}  // namespace fg
