// Passes found by the roles their types declare (PassRoles), as the references and fg bench find
// them: no type or family name is asked for. No GPU.
#include <gtest/gtest.h>

#include "framegraph/registry/roles.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"

namespace fg {
namespace {
namespace roles_test {

GraphDesc graph_file(const Registry& reg, const std::string& name) {
  Diagnostics d;
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/" + name, reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  return g ? *g : GraphDesc{};
}

TEST(Roles, TheDefaultGraphsPassesAreFoundByRole) {
  const Registry reg = passes::builtin_registry();
  const GraphDesc g = graph_file(reg, "default.yaml");
  const GraphRoles r = graph_roles(g, reg);
  EXPECT_EQ(r.scene_color, "hdr");
  EXPECT_EQ(r.scene_depth, "depth");
  EXPECT_EQ(r.scene_normal, "normal");
  ASSERT_NE(r.lens_pass, nullptr);
  EXPECT_EQ(r.lens_pass->name, "dof");
  EXPECT_TRUE(r.temporal);
  ASSERT_NE(r.reflection_pass, nullptr);
  EXPECT_EQ(r.reflection_pass->name, "composite");
  EXPECT_EQ(r.reflection, "reflection_blend") << "the probe's blend, which composite writes";
  EXPECT_EQ(r.reflection_normal, "normal");
  ASSERT_TRUE(r.fade_end);
  EXPECT_DOUBLE_EQ(*r.fade_end, 0.6) << "roughness_fade's default end, as the loader fills it in";
  // The lens is the pass's params, the schema's defaults filling the rest (50 mm, 36 mm sensor).
  Diagnostics d;
  const auto lens = graph_lens(r, d);
  ASSERT_TRUE(lens) << d.format();
  EXPECT_DOUBLE_EQ(lens->focus_m, 4.0);
  EXPECT_DOUBLE_EQ(lens->f_number, 2.0);
  EXPECT_DOUBLE_EQ(lens->focal_m, 0.05);
  EXPECT_DOUBLE_EQ(lens->sensor_m, 0.036);
}

// With a probe, composite's optional `reflection` output (role reflection_out) holds the
// reflection it used, SSR blended with the probe: what the mirror reference scores instead of its
// input.
TEST(Roles, TheReflectionScoredIsTheBlendWhenTheCompositeWritesIt) {
  const Registry reg = passes::builtin_registry();
  // The roles point into the graph: it outlives them.
  const GraphDesc with = graph_file(reg, "default.yaml"), without = graph_file(reg, "no_probe.yaml");
  const GraphRoles r = graph_roles(with, reg);
  ASSERT_NE(r.reflection_pass, nullptr);
  EXPECT_EQ(r.reflection_pass->name, "composite");
  EXPECT_EQ(r.reflection, "reflection_blend");
  EXPECT_EQ(graph_roles(without, reg).reflection, "reflection") << "no blend written: the input";
}

// A type plays a role by declaring it, whatever it is called: a renamed copy of scene.lighting
// is the scene's colour, and a graph without any pass of a role has it empty.
TEST(Roles, ARoleFollowsTheDeclarationNotTheName) {
  Registry reg = passes::builtin_registry();
  PassType lit = *reg.find("scene.lighting");
  lit.name = "studio.lights";
  lit.family = "studio";
  ASSERT_TRUE(reg.add(lit));
  GraphDesc g = graph_file(reg, "default.yaml");
  for (auto& p : g.passes)
    if (p.name == "lighting") p.type = Symbol("studio.lights");
  EXPECT_EQ(graph_roles(g, reg).scene_color, "hdr");
  PassType plain = lit;
  plain.name = "studio.plain";
  plain.roles = {};
  ASSERT_TRUE(reg.add(plain));
  for (auto& p : g.passes)
    if (p.name == "lighting") p.type = Symbol("studio.plain");
  EXPECT_EQ(graph_roles(g, reg).scene_color, "");
}

// The references' graph: every estimator out, what read its output reading its input, down to
// the scored resource.
TEST(Roles, EstimatorsAreTakenOutAndTheirReadersRewired) {
  const Registry reg = passes::builtin_registry();
  GraphDesc g = graph_file(reg, "default.yaml");
  std::string output = "ldr";
  Diagnostics d;
  ASSERT_TRUE(take_out_estimators(g, reg, output, d)) << d.format();
  std::vector<std::string> left;
  for (const auto& p : g.passes) left.push_back(p.name);
  // The probe chain stays: nothing reads it any more, and compile culls it.
  EXPECT_EQ(left, (std::vector<std::string>{"gbuffer", "lighting", "hiz", "ssr", "reflections", "probe",
                                            "probe_filter", "brdf_lut", "tonemap"}));
  EXPECT_EQ(output, "ldr");
  for (const auto& p : g.passes)
    if (p.name == "tonemap") {
      EXPECT_EQ(read_slot(p, "color")->resource, "hdr") << "taa, dof and composite forwarded";
    }
  std::string scored = "dof_out";
  GraphDesc again = graph_file(reg, "default.yaml");
  ASSERT_TRUE(take_out_estimators(again, reg, scored, d));
  EXPECT_EQ(scored, "hdr");
}

}  // namespace roles_test
}  // namespace
}  // namespace fg
