// The pass registry: the built-in schemas are self-consistent, params coerce as documented,
// passes of one family swap without other edits, and every shipped graph compiles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace registry_test {

using test::registry;

using ::testing::HasSubstr;

struct Compiled {
  Diagnostics diags;
  CompiledGraph plan;
  bool loaded = false;
};

Compiled compile_text(const std::string& text, std::optional<Extent2D> size = std::nullopt) {
  Compiled c;
  auto g = yaml::load_graph_string(text, "graph.yaml", registry(), c.diags);
  c.loaded = g.has_value();
  if (!g) return c;
  CompileOptions opts;
  opts.output_size = size;
  c.plan = compile(*g, opts, c.diags);
  return c;
}

// Replaces every occurrence of `from` in `s` (the test fails when there is none).
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  std::size_t n = 0;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
    ++n;
  }
  EXPECT_GT(n, 0u) << "'" << from << "' not found";
  return s;
}

double as_double(const ParamValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v.value)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v.value)) return *d;
  ADD_FAILURE() << "not a number: " << param_to_string(v);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// The built-in schemas.

TEST(Registry, EveryBuiltinTypeIsRegisteredOnce) {
  const std::vector<std::string> expected = {"scene.gbuffer", "scene.lighting",    "hiz.build", "ssr.linear",
                                             "ssr.hiz",       "reflect.reproject", "composite", "taa",
                                             "taa.fast",      "dof.gather",        "dof.naive", "tonemap"};
  const auto names = registry().names();
  const std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size()) << "duplicate type names";
  for (const auto& n : expected) EXPECT_NE(registry().find(n), nullptr) << n;
  EXPECT_GE(names.size(), expected.size());
  for (const auto& t : registry().types()) {
    EXPECT_FALSE(t.family.empty()) << t.name;
    EXPECT_FALSE(t.doc.empty()) << t.name;
  }
}

// The same checks a plugin's schemas get (schema_problems).
TEST(Registry, EveryBuiltinSchemaPassesTheChecksPluginsGet) {
  for (const auto& t : registry().types()) {
    const auto problems = schema_problems(t);
    EXPECT_TRUE(problems.empty()) << t.name << ": " << (problems.empty() ? "" : problems.front());
  }
}

TEST(Registry, SchemaProblemsNameWhatIsWrong) {
  PassType t = *registry().find("tonemap");
  EXPECT_TRUE(schema_problems(t).empty());
  auto expect = [](PassType bad, const std::string& fragment) {
    const auto p = schema_problems(bad);
    ASSERT_FALSE(p.empty()) << fragment;
    EXPECT_NE(p.front().find(fragment), std::string::npos) << p.front();
  };
  PassType bad = t;
  bad.name = "bad name!";
  expect(bad, "letters, digits");
  bad = t;
  bad.family.clear();
  expect(bad, "no family");
  bad = t;
  bad.inputs.push_back(bad.inputs.front());
  expect(bad, "declares input 'color' twice");
  bad = t;
  bad.outputs.front().default_format = Format::undefined;
  expect(bad, "no default format");
  bad = t;
  bad.outputs.front().formats = {Format::rgba16f};
  bad.outputs.front().default_format = Format::rgba8;
  expect(bad, "is not one it accepts");
  bad = t;
  bad.params.push_back(param_float("gain", 5.0, 0.0, 1.0, "a gain"));
  expect(bad, "the default 5 is outside the range");
  bad = t;
  bad.params.push_back(param_enum("mode", "c", {"a", "b"}, "a mode"));
  expect(bad, "'c' is not a choice");
  bad = t;
  bad.params.push_back(param_float("gain", 0.5, 1.0, 0.0, "a gain"));
  expect(bad, "min is above max");
  bad = t;
  auto knob = quality_knob(param_float("gain", 0.5, 0.0, 1.0, "a gain"), {0.5, 2.0});
  bad.params.push_back(knob);
  expect(bad, "a sweep value 2 is outside the range");
}

TEST(Registry, AddingATakenNameChangesNothing) {
  Registry reg = passes::builtin_registry();
  const auto before = reg.names().size();
  PassType dup;
  dup.name = "taa";
  dup.doc = "an impostor";
  EXPECT_FALSE(reg.add(dup));
  EXPECT_EQ(reg.names().size(), before);
  EXPECT_NE(reg.find("taa")->doc, "an impostor");
}

TEST(Registry, SlotAndParamNamesAreUniquePerType) {
  for (const auto& t : registry().types()) {
    std::set<std::string> ins, outs, params;
    for (const auto& s : t.inputs) EXPECT_TRUE(ins.insert(s.name).second) << t.name << " input " << s.name;
    for (const auto& s : t.outputs) EXPECT_TRUE(outs.insert(s.name).second) << t.name << " output " << s.name;
    for (const auto& p : t.params) EXPECT_TRUE(params.insert(p.name).second) << t.name << " param " << p.name;
  }
}

TEST(Registry, EveryParamDefaultLiesInItsOwnRangeOrChoices) {
  for (const auto& t : registry().types()) {
    for (const auto& p : t.params) {
      const std::string what = t.name + "." + p.name;
      EXPECT_FALSE(p.doc.empty()) << what;
      if (p.min && p.max) {
        EXPECT_LE(*p.min, *p.max) << what;
      }
      switch (p.type) {
        case ParamType::boolean:
          EXPECT_TRUE(std::holds_alternative<bool>(p.default_value.value)) << what;
          break;
        case ParamType::integer:
          ASSERT_TRUE(std::holds_alternative<std::int64_t>(p.default_value.value)) << what;
          [[fallthrough]];
        case ParamType::number: {
          const double x = as_double(p.default_value);
          EXPECT_GE(x, p.min.value_or(x)) << what;
          EXPECT_LE(x, p.max.value_or(x)) << what;
          break;
        }
        case ParamType::enumeration: {
          ASSERT_TRUE(std::holds_alternative<std::string>(p.default_value.value)) << what;
          const auto& d = std::get<std::string>(p.default_value.value);
          EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), d), p.choices.end()) << what << " = " << d;
          const std::set<std::string> unique(p.choices.begin(), p.choices.end());
          EXPECT_EQ(unique.size(), p.choices.size()) << what << " repeats a choice";
          break;
        }
        case ParamType::vec2:
        case ParamType::vec3:
        case ParamType::vec4: {
          ASSERT_TRUE(std::holds_alternative<std::vector<double>>(p.default_value.value)) << what;
          const auto& v = std::get<std::vector<double>>(p.default_value.value);
          const std::size_t n = p.type == ParamType::vec2 ? 2 : p.type == ParamType::vec3 ? 3 : 4;
          EXPECT_EQ(v.size(), n) << what;
          for (double x : v) {
            EXPECT_GE(x, p.min.value_or(x)) << what;
            EXPECT_LE(x, p.max.value_or(x)) << what;
          }
          break;
        }
      }
      // The default goes through the same check as a user's value.
      Diagnostics d;
      EXPECT_TRUE(coerce_param(p, p.default_value, "default", d).has_value()) << what << ": " << d.format();
    }
  }
}

// Quality knobs: every value a sweep tries is one a user could write (it passes the same check),
// a sweep has at least two distinct values, and the families that trade speed for accuracy
// declare their knobs, so a sweep needs no per-pass code.
TEST(Registry, EveryQualityKnobSweepsValidDistinctValues) {
  std::set<std::string> families_with_knobs;
  for (const auto& t : registry().types())
    for (const auto& p : t.params) {
      if (p.sweep.empty()) continue;
      families_with_knobs.insert(t.family);
      const std::string what = t.name + "." + p.name;
      std::set<std::string> distinct;
      for (const auto& v : p.sweep) {
        Diagnostics d;
        const auto c = coerce_param(p, v, "sweep", d);
        EXPECT_TRUE(c.has_value()) << what << " sweeps " << param_to_string(v) << ": " << d.format();
        EXPECT_EQ(v.value.index(), p.default_value.value.index()) << what << ": a sweep value of another type";
        distinct.insert(param_to_string(v));
      }
      EXPECT_GE(distinct.size(), 2u) << what;
      EXPECT_EQ(distinct.size(), p.sweep.size()) << what << " repeats a value";
    }
  for (const char* f : {"taa", "ssr", "reproject", "dof"}) EXPECT_TRUE(families_with_knobs.count(f)) << f;
  const PassType* taa = registry().find("taa");
  ASSERT_NE(taa, nullptr);
  ASSERT_NE(taa->param("motion_blend"), nullptr);
  EXPECT_FALSE(taa->param("motion_blend")->sweep.empty());
  EXPECT_TRUE(taa->param("luma_weighting")->sweep.empty()) << "not every param is a knob";
}

TEST(Registry, EveryOutputDefaultFormatIsAnAllowedFormat) {
  for (const auto& t : registry().types()) {
    for (const auto& s : t.outputs) {
      const std::string what = t.name + " output " + s.name;
      if (s.kind != ResourceKind::texture) continue;
      EXPECT_NE(s.default_format, Format::undefined) << what;
      if (!s.formats.empty()) {
        EXPECT_NE(std::find(s.formats.begin(), s.formats.end(), s.default_format), s.formats.end())
            << what << " defaults to " << to_string(s.default_format);
      }
      EXPECT_GT(s.default_scale, 0.0f) << what;
      if (!s.extent_from.empty()) {
        EXPECT_NE(t.input(s.extent_from), nullptr) << what << " extent_from";
      }
      EXPECT_TRUE(is_write(s.access)) << what;
    }
    for (const auto& s : t.inputs) EXPECT_FALSE(is_write(s.access)) << t.name << " input " << s.name;
  }
}

// ---------------------------------------------------------------------------------------------
// coerce_param.

TEST(Registry, CoerceParamAcceptsAnIntegerForAFloat) {
  const ParamSchema s = param_float("gain", 1.0, 0.0, 4.0, "a gain");
  Diagnostics d;
  auto v = coerce_param(s, {std::int64_t{2}, {"g.yaml", 3, 4}}, "p", d);
  ASSERT_TRUE(v.has_value()) << d.format();
  ASSERT_TRUE(std::holds_alternative<double>(v->value));
  EXPECT_EQ(std::get<double>(v->value), 2.0);
  EXPECT_EQ(v->loc.line, 3);
  EXPECT_TRUE(d.empty());

  // ...but still checks the range.
  auto out = coerce_param(s, {std::int64_t{5}, {"g.yaml", 3, 4}}, "p", d);
  EXPECT_FALSE(out.has_value());
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_THAT(d.items()[0].message, HasSubstr("outside [0, 4]"));
  EXPECT_EQ(d.items()[0].loc.column, 4);
}

TEST(Registry, CoerceParamRejectsAFloatForAnInteger) {
  const ParamSchema s = param_int("steps", 8, 1, 64, "steps");
  Diagnostics d;
  EXPECT_FALSE(coerce_param(s, {2.5, {"g.yaml", 7, 9}}, "p", d).has_value());
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_THAT(d.items()[0].message, HasSubstr("param 'steps' of pass 'p' expects an integer, got a number"));
  EXPECT_EQ(d.items()[0].loc.line, 7);
  EXPECT_EQ(d.items()[0].loc.column, 9);

  Diagnostics ok;
  auto v = coerce_param(s, {std::int64_t{16}, {}}, "p", ok);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(std::get<std::int64_t>(v->value), 16);
  EXPECT_FALSE(coerce_param(s, {std::int64_t{0}, {}}, "p", ok).has_value());  // below min
  EXPECT_FALSE(coerce_param(s, {true, {}}, "p", ok).has_value());
}

TEST(Registry, CoerceParamChecksVectorLengthsAndComponents) {
  const ParamSchema s = param_vec("dir", {0.0, -1.0, 0.0}, -1.0, 1.0, "a direction");
  ASSERT_EQ(s.type, ParamType::vec3);
  Diagnostics d;
  auto v = coerce_param(s, {std::vector<double>{0.5, -0.5, 1.0}, {}}, "p", d);
  ASSERT_TRUE(v.has_value()) << d.format();
  EXPECT_EQ(std::get<std::vector<double>>(v->value).size(), 3u);

  Diagnostics short_d;
  EXPECT_FALSE(coerce_param(s, {std::vector<double>{0.5, -0.5}, {}}, "p", short_d).has_value());
  ASSERT_EQ(short_d.error_count(), 1);
  EXPECT_THAT(short_d.items()[0].message, HasSubstr("expects vec3 (a list of 3 numbers), got a list of 2"));
  EXPECT_THAT(short_d.items()[0].hint, HasSubstr("[x, y, z]"));

  Diagnostics long_d;
  EXPECT_FALSE(coerce_param(s, {std::vector<double>{0, 0, 0, 1}, {}}, "p", long_d).has_value());
  EXPECT_THAT(long_d.items().at(0).message, HasSubstr("got a list of 4"));

  Diagnostics scalar_d;
  EXPECT_FALSE(coerce_param(s, {1.0, {}}, "p", scalar_d).has_value());
  EXPECT_THAT(scalar_d.items().at(0).message, HasSubstr("got a number"));

  Diagnostics range_d;
  EXPECT_FALSE(coerce_param(s, {std::vector<double>{0, 2, 0}, {}}, "p", range_d).has_value());
  EXPECT_THAT(range_d.items().at(0).message, HasSubstr("outside [-1, 1]"));

  const ParamSchema v2 = param_vec("uv", {0.5, 0.5}, 0.0, 1.0, "a point");
  const ParamSchema v4 = param_vec("rgba", {1, 1, 1, 1}, 0.0, 1.0, "a colour");
  EXPECT_EQ(v2.type, ParamType::vec2);
  EXPECT_EQ(v4.type, ParamType::vec4);
  Diagnostics d24;
  EXPECT_TRUE(coerce_param(v2, {std::vector<double>{0, 1}, {}}, "p", d24).has_value());
  EXPECT_FALSE(coerce_param(v4, {std::vector<double>{0, 1, 0}, {}}, "p", d24).has_value());
}

TEST(Registry, CoerceParamChecksBoolsAndEnums) {
  Diagnostics d;
  const ParamSchema b = param_bool("on", true, "a switch");
  EXPECT_TRUE(coerce_param(b, {false, {}}, "p", d).has_value());
  EXPECT_FALSE(coerce_param(b, {std::int64_t{1}, {}}, "p", d).has_value());
  const ParamSchema e = param_enum("mode", "a", {"a", "b"}, "a mode");
  EXPECT_TRUE(coerce_param(e, {std::string("b"), {}}, "p", d).has_value());
  EXPECT_FALSE(coerce_param(e, {std::string("c"), {}}, "p", d).has_value());
  EXPECT_FALSE(coerce_param(e, {std::int64_t{0}, {}}, "p", d).has_value());
  EXPECT_EQ(d.error_count(), 3) << d.format();
}

// ---------------------------------------------------------------------------------------------
// Swapping a pass for another of its family.

// G-buffer, optionally Hi-Z, SSR of type TYPE with INPUTS, reprojection: only TYPE and the
// SSR pass's inputs change between variants.
constexpr const char* kSsrGraph = R"(framegraph: 1
size: [320, 180]
resources:
  reflection: { format: rgba16f, history: true }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: hiz
    type: hiz.build
    inputs: { depth: depth }
    outputs: { hiz: hiz }
  - name: ssr
    type: TYPE
    params: { rays_per_pixel: 2, thickness: 0.2, max_distance: 20 }
    inputs: { depth: depth, normal: normal INPUTS}
    outputs: { hit: hit }
  - name: reflections
    type: reflect.reproject
    inputs: { hit: hit, color: hdr, depth: depth, normal: normal, motion: motion, history: reflection@prev }
    outputs: { reflection: reflection }
outputs: [ reflection ]
)";

std::string ssr_variant(const std::string& type, const std::string& inputs) {
  return replace_all(replace_all(kSsrGraph, "TYPE", type), " INPUTS", inputs);
}

TEST(Registry, SsrLinearAndHizSwapWithOnlyTheHizInput) {
  const auto linear = compile_text(ssr_variant("ssr.linear", ""));
  EXPECT_TRUE(linear.loaded);
  EXPECT_FALSE(linear.diags.has_errors()) << linear.diags.format();
  EXPECT_GE(linear.plan.position_of("ssr"), 0);
  EXPECT_TRUE(linear.plan.is_culled("hiz"));  // nothing reads the pyramid

  const auto hiz = compile_text(ssr_variant("ssr.hiz", ", hiz: hiz"));
  EXPECT_TRUE(hiz.loaded);
  EXPECT_FALSE(hiz.diags.has_errors()) << hiz.diags.format();
  EXPECT_GE(hiz.plan.position_of("ssr"), 0);
  EXPECT_LT(hiz.plan.position_of("hiz"), hiz.plan.position_of("ssr"));

  // The hiz input is what ssr.hiz needs; without it the error says so.
  const auto missing = compile_text(ssr_variant("ssr.hiz", ""));
  EXPECT_TRUE(missing.diags.has_errors());
  EXPECT_THAT(missing.diags.format(), HasSubstr("needs input slot 'hiz'"));
}

constexpr const char* kDofGraph = R"(framegraph: 1
size: [320, 180]
resources:
  depth: { format: d32f, imported: true }
  hdr: { format: rgba16f, imported: true }
passes:
  - name: dof
    type: TYPE
    params: { focus_distance: 3.0, f_number: 4.0, focal_length: 35, max_coc: 12, tile_size: 16, tile_sampling: point, background_range: 3 }
    inputs: { color: hdr, depth: depth }
    outputs: { color: dof_out }
  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

TEST(Registry, DofGatherAndNaiveSwapWithNoOtherEdits) {
  for (const char* type : {"dof.gather", "dof.naive"}) {
    const auto c = compile_text(replace_all(kDofGraph, "TYPE", type));
    EXPECT_TRUE(c.loaded) << type << "\n" << c.diags.format();
    EXPECT_FALSE(c.diags.has_errors()) << type << "\n" << c.diags.format();
    EXPECT_EQ(c.plan.position_of("dof"), 0) << type;
    EXPECT_EQ(c.plan.position_of("tonemap"), 1) << type;
  }
}

TEST(Registry, ALensThatCannotFocusThereIsAnErrorAtItsParam) {
  for (const char* type : {"dof.gather", "dof.naive"}) {
    std::string text = replace_all(kDofGraph, "TYPE", type);
    text = replace_all(text, "focus_distance: 3.0", "focus_distance: 0.03");
    const auto c = compile_text(text);
    EXPECT_TRUE(c.diags.has_errors()) << type;
    EXPECT_THAT(c.diags.format(), HasSubstr("focuses at 0.03 m, inside its focal length of 35 mm")) << type;
    EXPECT_THAT(c.diags.format(), HasSubstr("graph.yaml:9:15: error")) << "the error names the param\n" << c.diags.format();
  }
}

TEST(Registry, DofScratchImagesAreBoundPerPassAndPlanned) {
  const auto c = compile_text(replace_all(kDofGraph, "TYPE", "dof.gather"));
  ASSERT_FALSE(c.diags.has_errors()) << c.diags.format();
  // coc (full size, r16f), tiles (a quarter, rg32f, near and dilated layers), layers and the
  // median's output: transients of the pass like any other, aliased with the rest.
  for (const char* name : {"dof.coc", "dof.tiles", "dof.layers", "dof.filtered"})
    EXPECT_GE(c.plan.physical_index(name), 0) << name;
  const auto no_median = compile_text(
      replace_all(replace_all(kDofGraph, "TYPE", "dof.gather"), "background_range: 3", "background_range: 3, median: false"));
  ASSERT_FALSE(no_median.diags.has_errors()) << no_median.diags.format();
  EXPECT_LT(no_median.plan.physical_index("dof.filtered"), 0) << "no median, no memory for its output";
  EXPECT_LT(no_median.plan.memory.unaliased_bytes, c.plan.memory.unaliased_bytes);
}

constexpr const char* kTaaGraph = R"(framegraph: 1
size: [320, 180]
resources:
  depth: { format: d32f, history: true }
  motion: { format: rgba16f }
  hdr: { format: rgba16f, imported: true }
  taa_out: { format: rgba16f, history: true, first_frame: invalid }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: taa
    type: TYPE
    PARAMS
    inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion, depth_history: depth@prev }
    outputs: { color: taa_out }
  - name: tonemap
    type: tonemap
    inputs: { color: taa_out }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

std::string taa_variant(const std::string& type, const std::string& params) {
  return replace_all(replace_all(kTaaGraph, "TYPE", type), "PARAMS", params);
}

TEST(Registry, TaaAndTaaFastSwapWithOnlyTheirParams) {
  const auto taa = compile_text(taa_variant("taa", "params: { history_filter: bilinear, blend: 0.2 }"));
  const auto fast = compile_text(taa_variant("taa.fast", "params: { feedback_min: 0.8 }"));
  for (const auto* c : {&taa, &fast}) {
    EXPECT_TRUE(c->loaded) << c->diags.format();
    EXPECT_FALSE(c->diags.has_errors()) << c->diags.format();
  }
  // The same schedule, lifetimes, memory and barriers: the plans differ in the pass's type alone.
  const std::string fast_as_taa = replace_all(to_json(fast.plan), "\"type\": \"taa.fast\"", "\"type\": \"taa\"");
  EXPECT_NE(to_json(fast.plan), fast_as_taa);
  EXPECT_TRUE(to_json(taa.plan) == fast_as_taa) << "the plans differ beyond the pass type";
  EXPECT_EQ(taa.plan.memory.aliased_bytes, fast.plan.memory.aliased_bytes);
  EXPECT_EQ(taa.plan.order.size(), fast.plan.order.size());

  // Keeping the old type's params is an error that names the param and the new type's own.
  const auto kept = compile_text(taa_variant("taa.fast", "params: { history_filter: bilinear }"));
  EXPECT_TRUE(kept.diags.has_errors());
  EXPECT_THAT(kept.diags.format(), HasSubstr("history_filter"));
  EXPECT_THAT(kept.diags.format(), HasSubstr("feedback_min"));
}

TEST(Registry, ReplacementProblemsNameWhatASwapWouldBreak) {
  const PassType* taa = registry().find("taa");
  const PassType* fast = registry().find("taa.fast");
  ASSERT_TRUE(taa && fast);
  EXPECT_THAT(replacement_problems(*taa, *fast), ::testing::IsEmpty());
  EXPECT_THAT(replacement_problems(*fast, *taa), ::testing::IsEmpty());
  EXPECT_THAT(replacements(registry(), *taa), ::testing::ElementsAre("taa.fast"));

  // tonemap has a colour input and output but no history slot.
  const auto tonemap = replacement_problems(*taa, *registry().find("tonemap"));
  EXPECT_THAT(tonemap, ::testing::Contains(HasSubstr("no input slot 'history'")));

  // Hand-made types for each rule.
  PassType a;
  a.name = "a";
  a.inputs = {in_texture("color", {Format::rgba16f, Format::rgba32f}, "in"), in_texture("aux", {}, "aux", true),
              in_history("prev", {Format::rgba16f}, "prev")};
  a.outputs = {out_texture("out", Access::storage_write, Format::rgba16f, {Format::rgba16f}, "out")};
  auto problems_with = [&](auto edit) {
    PassType b = a;
    b.name = "b";
    edit(b);
    return replacement_problems(a, b);
  };
  EXPECT_THAT(problems_with([](PassType&) {}), ::testing::IsEmpty());
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs[0].formats = {Format::rgba16f}; }),
              ::testing::ElementsAre("input 'color' does not accept rgba32f"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs[1].optional = false; }),
              ::testing::ElementsAre("input 'aux' is required"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs[1].formats = {Format::r32f}; }),
              ::testing::ElementsAre("input 'aux' does not accept any"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs[2].expects_prev = false; }),
              ::testing::ElementsAre("input 'prev' does not take last frame's value"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs.pop_back(); }), ::testing::ElementsAre("no input slot 'prev'"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs.push_back(in_texture("extra", {}, "extra")); }),
              ::testing::ElementsAre("requires input slot 'extra'"));
  EXPECT_THAT(problems_with([](PassType& b) { b.inputs.push_back(in_texture("extra", {}, "extra", true)); }),
              ::testing::IsEmpty());
  EXPECT_THAT(problems_with([](PassType& b) { b.outputs[0].name = "result"; }),
              ::testing::ElementsAre("no output slot 'out'", "requires output slot 'result'"));
}

TEST(Registry, SameFamilyTypesShareSlots) {
  // What makes the swaps above work: within a family, every slot of one type that the other also
  // has takes the same formats and access.
  for (const auto& a : registry().types()) {
    for (const auto& b : registry().types()) {
      if (&a == &b || a.family != b.family) continue;
      for (const auto& s : a.outputs) {
        if (s.scratch) continue;  // each type's own working space, bound by the library
        const SlotSchema* o = b.output(s.name);
        ASSERT_NE(o, nullptr) << a.name << " output " << s.name << " missing from " << b.name;
        EXPECT_EQ(o->formats, s.formats) << a.name << " vs " << b.name << " output " << s.name;
      }
      for (const auto& s : a.inputs) {
        const SlotSchema* i = b.input(s.name);
        if (!i) continue;
        EXPECT_EQ(i->formats, s.formats) << a.name << " vs " << b.name << " input " << s.name;
        EXPECT_EQ(i->expects_prev, s.expects_prev) << a.name << " vs " << b.name << " input " << s.name;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Shipped graphs and the documented example.

TEST(Registry, EveryShippedGraphCompilesAt320x180) {
  const std::filesystem::path dir = std::filesystem::path(FG_SOURCE_DIR) / "graphs";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no graphs in " << dir;
  bool saw_default = false;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    saw_default = saw_default || f.filename() == "default.yaml";
    Diagnostics diags;
    auto g = yaml::load_graph_file(f.string(), registry(), diags);
    ASSERT_TRUE(g.has_value()) << diags.format();
    CompileOptions opts;
    opts.output_size = Extent2D{320, 180};
    const auto plan = compile(*g, opts, diags);
    EXPECT_EQ(diags.error_count(), 0) << diags.format();
    EXPECT_FALSE(plan.order.empty());
    EXPECT_EQ(plan.graph.output_size, (Extent2D{320, 180}));
  }
  EXPECT_TRUE(saw_default);
}

// The example from the YAML format's documentation, with HDR_DECL and EXTRA_PASS filled in.
constexpr const char* kDocExample =
    R"(framegraph: 1                  # schema version; another number is an error naming the supported ones
size: [1920, 1080]
resources:
  hdr:     { format: rgba16f HDR_DECL}
  half:    { format: rgba16f, scale: 0.5 }
  lut:     { format: r32f, extent: [256, 256] }
  taa_out: { format: rgba16f, history: true }
passes:
EXTRA_PASS  - name: taa
    type: taa
    params: { rectification: variance_clip }
    inputs:  { color: hdr, history: taa_out@prev }
    outputs: { color: taa_out }
  - name: shadow               # an abstract pass: no type, accesses declared inline
    reads:   { hdr: sampled }
    writes:  { lut: storage }
outputs: [ taa_out ]
)";

std::string doc_example(const std::string& hdr_decl, const std::string& extra_pass) {
  return replace_all(replace_all(kDocExample, " HDR_DECL", hdr_decl), "EXTRA_PASS", extra_pass);
}

TEST(Registry, DocumentedExampleNeedsHdrProduced) {
  // As written nothing produces `hdr`, and that is the only complaint.
  const auto as_is = compile_text(doc_example("", ""));
  EXPECT_TRUE(as_is.loaded) << as_is.diags.format();
  EXPECT_TRUE(as_is.diags.has_errors());
  for (const auto& d : as_is.diags.items())
    if (d.severity == Severity::error) {
      EXPECT_THAT(d.message, HasSubstr("'hdr', but no pass writes it"));
    }
}

TEST(Registry, DocumentedExamplePlansWithHdrImported) {
  const auto c = compile_text(doc_example(", imported: true", ""));
  ASSERT_TRUE(c.loaded) << c.diags.format();
  EXPECT_FALSE(c.diags.has_errors()) << c.diags.format();
  EXPECT_EQ(c.plan.position_of("taa"), 0);
  EXPECT_TRUE(c.plan.is_culled("shadow"));  // `lut` reaches no output
  ASSERT_NE(c.plan.physical("taa_out"), nullptr);
  EXPECT_NE(c.plan.physical("taa_out@prev"), nullptr);
}

TEST(Registry, DocumentedExamplePlansWithHdrWrittenByAPass) {
  const auto c = compile_text(doc_example("", "  - name: render\n    writes: { hdr: color }\n"));
  ASSERT_TRUE(c.loaded) << c.diags.format();
  EXPECT_FALSE(c.diags.has_errors()) << c.diags.format();
  EXPECT_EQ(c.plan.position_of("render"), 0);
  EXPECT_EQ(c.plan.position_of("taa"), 1);
  EXPECT_TRUE(c.plan.is_culled("shadow"));
}

// Two types of one family, the second lacking an input and a param of the first and giving a
// shared param another default: swap_pass_type keeps what the new type has, drops the rest, and
// lets a param left at the old default take the new one.
TEST(Registry, SwapPassTypeKeepsWhatTheNewTypeHasAndTakesItsDefaults) {
  Registry reg;
  PassType a;
  a.name = "swap.wide";
  a.family = "swap";
  a.doc = "two inputs";
  a.inputs = {in_texture("src", {}, "source"), in_texture("aux", {}, "extra")};
  a.outputs = {out_texture("dst", Access::storage_write, Format::rgba16f, {}, "result")};
  a.params = {param_int("steps", 8, 1, 64, "steps"), param_float("gain", 1.0, 0.0, 4.0, "gain"),
              param_bool("wide_only", true, "only the wide type has it")};
  PassType b = a;
  b.name = "swap.narrow";
  b.doc = "one input";
  b.inputs = {in_texture("src", {}, "source")};
  b.params = {param_int("steps", 16, 1, 64, "steps"), param_float("gain", 2.0, 0.0, 4.0, "gain")};
  ASSERT_TRUE(reg.add(a));
  ASSERT_TRUE(reg.add(b));
  Diagnostics d;
  auto g = yaml::load_graph_string(R"(framegraph: 1
resources:
  x: { format: rgba16f }
  y: { format: rgba16f }
  z: { format: rgba16f }
passes:
  - { name: p, type: swap.wide, params: { gain: 3.0 }, inputs: { src: x, aux: y }, outputs: { dst: z } }
outputs: [ z ]
)",
                                   "swap.yaml", reg, d);
  ASSERT_TRUE(g) << d.format();
  ASSERT_EQ(g->passes.back().params.count("steps"), 1u);  // the loader filled in the wide default
  ASSERT_TRUE(swap_pass_type(*g, "p", reg, "swap.narrow", d)) << d.format();
  const PassDesc& p = g->passes.back();
  EXPECT_EQ(p.type, "swap.narrow");
  ASSERT_EQ(p.reads.size(), 1u);
  EXPECT_EQ(p.reads[0].slot, "src");
  ASSERT_EQ(p.writes.size(), 1u);
  EXPECT_EQ(p.params.count("wide_only"), 0u);
  EXPECT_EQ(p.params.count("steps"), 0u) << "left at the wide default, it takes the narrow one";
  ASSERT_EQ(p.params.count("gain"), 1u);
  EXPECT_EQ(std::get<double>(p.params.at("gain").value), 3.0) << "given by the graph, it stays";
  const auto bound = bind_pass(decl_of(p), *reg.find("swap.narrow"), d);
  EXPECT_EQ(std::get<std::int64_t>(bound.at("steps").value), 16);
  EXPECT_FALSE(d.has_errors()) << d.format();

  Diagnostics bad;
  EXPECT_FALSE(swap_pass_type(*g, "p", reg, "swap.narow", bad));
  ASSERT_EQ(bad.error_count(), 1);
  EXPECT_NE(bad.items()[0].hint.find("swap.narrow"), std::string::npos) << bad.format();
  Diagnostics none;
  EXPECT_FALSE(swap_pass_type(*g, "q", reg, "swap.narrow", none));
  EXPECT_NE(none.format().find("no pass 'q'"), std::string::npos) << none.format();
}

}  // namespace registry_test
}  // namespace
}  // namespace fg
