// Two sizes in one graph: the display size and the render size (render_scale), the resources
// sized from either, the slots that say which they take, and the errors a mismatch gets at its
// line. Every YAML text starts on line 1 right after `R"(`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace render_scale_test {

using test::registry;

using ::testing::HasSubstr;

constexpr const char* kUpscaleFile = "upscale.yaml";

struct Loaded {
  Diagnostics diags;
  std::optional<GraphDesc> graph;
  std::optional<CompiledGraph> plan;
};

Loaded load_text(const std::string& text, Extent2D size = {1280, 720}) {
  Loaded r;
  r.graph = yaml::load_graph_string(text, kUpscaleFile, registry(), r.diags);
  if (r.graph) {
    CompileOptions o;
    o.output_size = size;
    auto plan = compile(*r.graph, o, r.diags);
    if (!r.diags.has_errors()) r.plan = std::move(plan);
  }
  return r;
}

const ResolvedResource& resource(const CompiledGraph& plan, const std::string& name) {
  for (const auto& r : plan.graph.resources)
    if (r.name == name) return r;
  ADD_FAILURE() << "no resource " << name;
  static const ResolvedResource none;
  return none;
}

const Diagnostic* error_with(const Diagnostics& d, std::string_view needle) {
  for (const auto& x : d.items())
    if (x.severity == Severity::error && x.message.find(needle) != std::string::npos) return &x;
  return nullptr;
}

::testing::AssertionResult ErrorAt(const Diagnostics& d, std::string_view needle, int line, int column) {
  const Diagnostic* e = error_with(d, needle);
  if (!e) return ::testing::AssertionFailure() << "no error containing \"" << needle << "\"; got:\n" << d.format();
  if (e->loc.file != kUpscaleFile || e->loc.line != line || e->loc.column != column)
    return ::testing::AssertionFailure() << "error \"" << e->message << "\" is at " << e->loc.line << ":"
                                         << e->loc.column << ", expected " << line << ":" << column;
  return ::testing::AssertionSuccess();
}

// The scene at the render size, the upscaler to the display size, a tonemap after it.
constexpr const char* kUpscale = R"(framegraph: 1
render_scale: 0.667
resources:
  depth:   { format: d32f, resolution: render }
  normal:  { format: rgba16f, resolution: render }
  albedo:  { format: rgba8, resolution: render }
  motion:  { format: rg16f, resolution: render }
  hdr:     { format: rgba16f, resolution: render }
  half:    { format: rgba16f, relative_to: hdr, scale: 0.5 }
  taa_out: { format: rgba16f, history: true }
  ldr:     { format: rgba8 }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: up
    type: taa.upscale
    inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion }
    outputs: { color: taa_out, depth: display_depth }
  - name: tonemap
    type: tonemap
    inputs: { color: taa_out }
    outputs: { color: ldr }
outputs: [ ldr, display_depth ]
)";

TEST(RenderScale, ResourcesFollowTheRenderSizeOrTheDisplaySize) {
  const auto r = load_text(kUpscale);
  ASSERT_TRUE(r.plan) << r.diags.format();
  const auto& g = r.plan->graph;
  EXPECT_EQ(g.output_size, (Extent2D{1280, 720}));
  // 1280 x 0.667 = 853.76 and 720 x 0.667 = 480.24, each rounded down.
  EXPECT_EQ(g.render_size, (Extent2D{853, 480}));
  EXPECT_FLOAT_EQ(g.render_scale, 0.667f);
  EXPECT_FLOAT_EQ(g.max_render_scale, 0.667f);
  for (const char* name : {"depth", "normal", "albedo", "motion", "hdr"}) {
    EXPECT_EQ(resource(*r.plan, name).extent, (Extent2D{853, 480})) << name;
    EXPECT_EQ(resource(*r.plan, name).resolution, Resolution::render) << name;
  }
  // Relative to a render-size resource: at the render size too.
  EXPECT_EQ(resource(*r.plan, "half").extent, (Extent2D{426, 240}));
  EXPECT_EQ(resource(*r.plan, "half").resolution, Resolution::render);
  for (const char* name : {"taa_out", "ldr"}) {
    EXPECT_EQ(resource(*r.plan, name).extent, (Extent2D{1280, 720})) << name;
    EXPECT_EQ(resource(*r.plan, name).resolution, Resolution::display) << name;
  }
  // Undeclared, written by a display-size slot: the display size.
  EXPECT_EQ(resource(*r.plan, "display_depth").extent, (Extent2D{1280, 720}));
  EXPECT_EQ(resource(*r.plan, "display_depth").format, Format::r32f);
}

TEST(RenderScale, PlansShowBothSizes) {
  const auto r = load_text(kUpscale);
  ASSERT_TRUE(r.plan) << r.diags.format();
  const std::string text = to_text(*r.plan);
  EXPECT_THAT(text, HasSubstr("output 1280x720 (display), render 853x480 (scale 0.667)"));
  EXPECT_THAT(text, HasSubstr("853x480 rgba16f (render size)"));
  const auto j = nlohmann::json::parse(to_json(*r.plan));
  EXPECT_EQ(j["render_size"], nlohmann::json::array({853, 480}));
  EXPECT_NEAR(j["render_scale"].get<double>(), 0.667, 1e-6);
  bool saw_render = false, saw_display = false;
  for (const auto& res : j["resources"]) {
    saw_render = saw_render || (res["name"] == "hdr" && res["resolution"] == "render");
    saw_display = saw_display || (res["name"] == "ldr" && res["resolution"] == "display");
  }
  EXPECT_TRUE(saw_render && saw_display) << j["resources"].dump(1);
}

TEST(RenderScale, AGraphAtOneSizeSaysNothingOfTwo) {
  // No render_scale, no render-size resource: the plan reads as it did before there were two.
  const auto r = load_text(R"(framegraph: 1
resources:
  a: { format: rgba16f, imported: true }
  b: { format: rgba16f }
passes:
  - name: t
    type: tonemap
    inputs: { color: a }
    outputs: { color: b }
outputs: [ b ]
)");
  ASSERT_TRUE(r.plan) << r.diags.format();
  EXPECT_THAT(to_text(*r.plan), HasSubstr("output 1280x720, "));
  EXPECT_EQ(to_text(*r.plan).find("render"), std::string::npos);
  const auto j = nlohmann::json::parse(to_json(*r.plan));
  EXPECT_FALSE(j.contains("render_size"));
  EXPECT_FALSE(j["resources"][0].contains("resolution"));
}

TEST(RenderScale, APassThatMixesTheSizesIsRefusedAtTheBinding) {
  // lighting reads render-size depth and writes a display-size hdr.
  const auto r = load_text(R"(framegraph: 1
render_scale: 0.5
resources:
  depth:  { format: d32f, resolution: render }
  normal: { format: rgba16f, resolution: render }
  albedo: { format: rgba8, resolution: render }
  hdr:    { format: rgba16f }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
outputs: [ hdr ]
)");
  EXPECT_FALSE(r.graph);
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'lighting' (scene.lighting) works at one size", 15, 23));
  EXPECT_THAT(error_with(r.diags, "works at one size")->message,
              HasSubstr("'depth' is at the render size and 'hdr' at the display size"));
  EXPECT_THAT(error_with(r.diags, "works at one size")->hint, HasSubstr("taa.upscale"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(RenderScale, AnUpscalerBoundTheWrongWayRoundIsRefused) {
  // Its colour at the display size, its output at the render size.
  const auto r = load_text(R"(framegraph: 1
render_scale: 0.5
resources:
  hdr:     { format: rgba16f, imported: true }
  taa_out: { format: rgba16f, history: true, resolution: render }
passes:
  - name: up
    type: taa.upscale
    inputs: { color: hdr, history: taa_out@prev }
    outputs: { color: taa_out }
outputs: [ taa_out ]
)");
  EXPECT_FALSE(r.graph);
  EXPECT_TRUE(ErrorAt(r.diags, "slot 'color' of pass 'up' (taa.upscale) takes a texture at the render size", 9, 22));
  EXPECT_THAT(error_with(r.diags, "takes a texture at the render size")->hint, HasSubstr("resolution: render"));
  EXPECT_TRUE(ErrorAt(r.diags, "slot 'history' of pass 'up' (taa.upscale) takes a texture at the display size", 9, 36));
  EXPECT_TRUE(ErrorAt(r.diags, "slot 'color' of pass 'up' (taa.upscale) takes a texture at the display size", 10, 23));
  EXPECT_EQ(r.diags.error_count(), 3) << r.diags.format();
}

TEST(RenderScale, FixedExtentsSuitEitherSize) {
  // A lookup table of its own extent beside render-size inputs is no mismatch.
  const auto r = load_text(R"(framegraph: 1
render_scale: 0.5
resources:
  depth:  { format: d32f, resolution: render }
  normal: { format: rgba16f, resolution: render }
  albedo: { format: rgba8, extent: [64, 64] }
  hdr:    { format: rgba16f, resolution: render }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: scratch_albedo }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
outputs: [ hdr ]
)");
  EXPECT_EQ(error_with(r.diags, "pass 'lighting'"), nullptr) << r.diags.format();
  // The G-buffer's undeclared albedo takes the size of the pass's other textures: there are no
  // inputs, so the display size, and it then mixes with the render-size depth.
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'gbuffer' (scene.gbuffer) works at one size", 11, 54));
}

TEST(RenderScale, UndeclaredOutputsAndScratchFollowThePassSize) {
  const auto r = load_text(R"(framegraph: 1
render_scale: 0.5
resources:
  depth:  { format: d32f, resolution: render }
  normal: { format: rgba16f, resolution: render }
  albedo: { format: rgba8, resolution: render }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
outputs: [ hdr ]
)");
  ASSERT_TRUE(r.plan) << r.diags.format();
  EXPECT_EQ(resource(*r.plan, "hdr").extent, (Extent2D{640, 360}));
  EXPECT_EQ(resource(*r.plan, "hdr").resolution, Resolution::render);
}

TEST(RenderScale, BadScalesAreErrorsAtTheirLine) {
  const auto zero = load_text("framegraph: 1\nrender_scale: 0\nresources:\n  a: { format: rgba16f, imported: true }\n"
                         "passes:\n  - name: t\n    type: tonemap\n    inputs: { color: a }\n    outputs: { color: b }\n"
                         "outputs: [ b ]\n");
  EXPECT_TRUE(ErrorAt(zero.diags, "render_scale must be in (0, 4]", 2, 15));
  const auto below = load_text("framegraph: 1\nrender_scale: { scale: 0.8, max: 0.5 }\nresources:\n"
                          "  a: { format: rgba16f, imported: true }\npasses:\n  - name: t\n    type: tonemap\n"
                          "    inputs: { color: a }\n    outputs: { color: b }\noutputs: [ b ]\n");
  EXPECT_TRUE(ErrorAt(below.diags, "render_scale's max is below its scale", 2, 34));
  const auto word = load_text("framegraph: 1\nresources:\n  a: { format: rgba16f, resolution: half }\npasses:\n"
                         "  - name: t\n    type: tonemap\n    inputs: { color: a }\n    outputs: { color: b }\n"
                         "outputs: [ b ]\n");
  EXPECT_TRUE(ErrorAt(word.diags, "resolution of resource 'a' must be `render` or `display`", 3, 37));
}

TEST(RenderScale, ALargestScaleAllocatesForItAndExtentsAtLowerScalesArePartsOfIt) {
  GraphBuilder b({1920, 1080});
  b.render_scale(0.5f, 1.0f);
  b.texture("hdr", Format::rgba16f).render_scale();
  b.texture("quarter", Format::rgba16f).scale_of("hdr", 0.25f);
  b.texture("out", Format::rgba16f);
  b.pass("a").write("hdr").write("quarter");
  b.pass("b").read("hdr").read("quarter").write("out");
  b.output("out");
  Diagnostics d;
  const auto plan = compile(std::move(b).build(), {}, d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  const auto& g = plan.graph;
  EXPECT_EQ(g.render_size, (Extent2D{1920, 1080}));  // allocated for the largest
  const auto& hdr = resource(plan, "hdr");
  const auto& quarter = resource(plan, "quarter");
  EXPECT_EQ(hdr.extent, (Extent2D{1920, 1080}));
  EXPECT_EQ(render_extent_at(g, hdr, 0.5f), (Extent2D{960, 540}));
  EXPECT_EQ(render_extent_at(g, quarter, 0.5f), (Extent2D{240, 135}));
  EXPECT_EQ(render_extent_at(g, hdr, 1.0f), hdr.extent);
  EXPECT_EQ(render_extent_at(g, quarter, 1.0f), quarter.extent);
  EXPECT_EQ(render_extent_at(g, resource(plan, "out"), 0.5f), (Extent2D{1920, 1080}));  // display size
  // Every scale in between stays within the allocation.
  for (float s = 0.05f; s <= 1.0f; s += 0.01f) {
    const Extent2D e = render_extent_at(g, hdr, s);
    EXPECT_LE(e.width, hdr.extent.width);
    EXPECT_LE(e.height, hdr.extent.height);
    EXPECT_GE(e.width, 1u);
  }
  // The compile option overrides the graph's scale, and lifts the largest with it.
  CompileOptions o;
  o.render_scale = 0.75f;
  Diagnostics d2;
  GraphBuilder b2({1000, 1000});
  b2.render_scale(0.5f);
  b2.texture("x", Format::rgba16f).render_scale();
  b2.pass("a").write("x");
  b2.output("x");
  const auto p2 = compile(std::move(b2).build(), o, d2);
  EXPECT_EQ(p2.graph.render_size, (Extent2D{750, 750}));
}

}  // namespace render_scale_test
}  // namespace
}  // namespace fg
