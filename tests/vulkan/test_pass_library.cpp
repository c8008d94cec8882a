// Pass families and implementations as a contributor meets them: a family added from a folder of
// tests/ through fg_add_pass_family runs like a built-in; an implementation that disagrees with
// its schema (a misspelt param, an unmapped enum choice, a missing slot) fails when the library
// is built or the graph is loaded, naming the pass and what is wrong; unimplemented types are
// refused unless bypass is asked for; one-off callback passes run from a lambda.
#include <gtest/gtest.h>

#include <cstring>

#include "fg_vk_shaders.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/vk/callback_pass.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/spirv.hpp"
#include "testkit_shaders.hpp"
#include "passes/vk_builtin.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace pass_library_test {

using Kind = vk::ComputeBinding::Kind;
constexpr std::uint32_t kW = 24, kH = 16;

float pattern(std::uint32_t x, std::uint32_t y, float base) {
  return base + static_cast<float>(x) * 0.5f + static_cast<float>(y) * 0.25f;
}

// fill(base) -> a, then `type` reads a and writes b.
GraphDesc two_pass_graph(const std::string& type, std::map<std::string, ParamValue> params = {}) {
  GraphBuilder b({kW, kH});
  b.texture("a", Format::r32f);
  b.texture("b", Format::r32f);
  b.pass("fill", "test.fill").param("base", {1.0, {}}).write("a", Access::storage_write, "out");
  auto p = b.pass("work", type).read("a", Access::sampled, "in").write("b", Access::storage_write, "out");
  for (auto& [k, v] : params) p.param(k, v);
  b.output("b");
  return std::move(b).build();
}

std::vector<float> run_and_read(vk::GpuGraph& g, const std::string& name) {
  vk::Runner run(test::vk_context());
  run.run_frame(g, 0);
  auto r = g.read(name, 0);
  return r ? test::floats_of(*r) : std::vector<float>{};
}

// Compute dispatches take the workgroup size from the shader's SPIR-V.
TEST(ComputeDispatch, TheGroupSizeIsReadFromTheShader) {
  EXPECT_EQ(vk::local_size(shaders::util::copy_comp()), (Extent2D{8, 8}));
  // A module of a header and one OpExecutionMode %1 LocalSize 16 4 1.
  const std::vector<std::uint32_t> mode{0x07230203u, 0x00010500u, 0, 2, 0, (6u << 16) | 16u, 1, 17, 16, 4, 1};
  EXPECT_EQ(vk::local_size(mode), (Extent2D{16, 4}));
  // Without one (or truncated), the default 8x8.
  EXPECT_EQ(vk::local_size(std::vector<std::uint32_t>(mode.begin(), mode.begin() + 5)), (Extent2D{8, 8}));
  EXPECT_EQ(vk::local_size(std::vector<std::uint32_t>(mode.begin(), mode.begin() + 9)), (Extent2D{8, 8}));
}

TEST(PassLibrary, BuiltinsRegisterWithEveryEnumChoiceMapped) {
  vk::PassLibrary lib;
  ASSERT_NO_THROW(lib = passes::builtin_pass_library());
  for (const char* t : {"scene.gbuffer", "scene.lighting", "taa", "taa.fast", "tonemap"})
    EXPECT_NE(lib.find(t), nullptr) << t;
  // Every implemented type's enum params map every choice (registration would have thrown).
  for (const auto& name : lib.implemented())
    EXPECT_TRUE(enum_map_problems(*lib.schemas().find(name), lib.find(name)->enums).empty()) << name;
}

TEST(PassLibrary, AFamilyFromATestFolderRunsLikeABuiltin) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto lib = test::test_pass_library();
  ASSERT_NE(lib.schemas().find("test.select"), nullptr);
  EXPECT_EQ(lib.schemas().find("test.select")->family, "testkit");
  for (const auto& [choice, factor] : std::vector<std::pair<std::string, float>>{{"one", 1}, {"three", 3}}) {
    SCOPED_TRACE(choice);
    Diagnostics d;
    vk::GpuGraph g(ctx, two_pass_graph("test.select", {{"factor", {choice, {}}}}), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    const auto v = run_and_read(g, "b");
    ASSERT_EQ(v.size(), std::size_t{kW} * kH);
    int wrong = 0;
    for (std::uint32_t y = 0; y < kH; ++y)
      for (std::uint32_t x = 0; x < kW; ++x) wrong += std::abs(v[y * kW + x] - factor * pattern(x, y, 1.0f)) > 1e-5f;
    EXPECT_EQ(wrong, 0);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(PassLibrary, AnUnmappedEnumChoiceFailsAtRegistration) {
  Registry reg;
  test::register_test_families(reg);
  vk::PassLibrary lib(std::move(reg));
  try {
    lib.add("test.select", [](vk::CreateContext&) -> std::unique_ptr<vk::PassImpl> { return nullptr; },
            {{"factor", {{"one", 1}, {"two", 2}}}});
    FAIL() << "registration should throw";
  } catch (const vk::RegistrationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test.select"), std::string::npos) << m;
    EXPECT_NE(m.find("'three'"), std::string::npos) << m;
    EXPECT_NE(m.find("'factor'"), std::string::npos) << m;
  }
  // No map at all, a map naming a choice the schema lacks, and a type without a schema.
  EXPECT_THROW(lib.add("test.select", [](vk::CreateContext&) -> std::unique_ptr<vk::PassImpl> { return nullptr; }),
               vk::RegistrationError);
  EXPECT_THROW(lib.add("test.select", [](vk::CreateContext&) -> std::unique_ptr<vk::PassImpl> { return nullptr; },
                       {{"factor", {{"one", 1}, {"two", 2}, {"three", 3}, {"four", 4}}}}),
               vk::RegistrationError);
  EXPECT_THROW(lib.add("test.nope", [](vk::CreateContext&) -> std::unique_ptr<vk::PassImpl> { return nullptr; }),
               vk::RegistrationError);
}

// The test library, but with test.mad's implementation running `body` first, for the ways an
// implementation can disagree with its schema.
vk::PassLibrary library_with_mad(std::function<void(vk::CreateContext&)> body) {
  const vk::PassLibrary full = test::test_pass_library();
  Registry reg;
  test::register_test_families(reg);
  vk::PassLibrary lib(std::move(reg));
  for (const auto& name : full.implemented())
    if (name != "test.mad") lib.add(name, full.find(name)->create, full.find(name)->enums);
  lib.add("test.mad", [body, mad = full.find("test.mad")->create](vk::CreateContext& cc) {
    body(cc);
    return mad(cc);
  });
  return lib;
}

std::string build_error(const vk::PassLibrary& lib, const GraphDesc& g) {
  Diagnostics d;
  vk::GpuGraph gpu(test::vk_context(), g, lib, {}, d);
  EXPECT_FALSE(gpu.ok());
  return d.format();
}

TEST(PassLibrary, AMisspeltParamInAnImplementationFailsNamingPassAndParam) {
  const auto lib = library_with_mad([](vk::CreateContext& cc) { (void)cc.params.as_double("scael"); });
  const std::string e = build_error(lib, two_pass_graph("test.mad"));
  EXPECT_NE(e.find("pass 'work' (test.mad)"), std::string::npos) << e;
  EXPECT_NE(e.find("'scael'"), std::string::npos) << e;
  EXPECT_NE(e.find("scale, offset"), std::string::npos) << "the error lists the declared params: " << e;
}

TEST(PassLibrary, AParamReadAsTheWrongTypeFailsNamingIt) {
  const auto lib = library_with_mad([](vk::CreateContext& cc) { (void)cc.params.as_bool("scale"); });
  const std::string e = build_error(lib, two_pass_graph("test.mad"));
  EXPECT_NE(e.find("'scale' as a bool"), std::string::npos) << e;
  EXPECT_NE(e.find("declares a float"), std::string::npos) << e;
}

TEST(PassLibrary, AMissingSlotInAnImplementationFailsNamingPassAndSlot) {
  const auto lib = library_with_mad([](vk::CreateContext& cc) { (void)cc.input("inn"); });
  const std::string e = build_error(lib, two_pass_graph("test.mad"));
  EXPECT_NE(e.find("pass 'work' (test.mad)"), std::string::npos) << e;
  EXPECT_NE(e.find("input slot 'inn'"), std::string::npos) << e;
  EXPECT_NE(e.find("inputs: in"), std::string::npos) << e;
  // The line that asked, where the compiler gives default arguments the caller's place (GCC;
  // clang from 16), and never the declaration's own.
#if defined(__clang__) && __clang_major__ < 16
  EXPECT_EQ(e.find(" at "), std::string::npos) << e;
#else
  EXPECT_NE(e.find("at tests/vulkan/test_pass_library.cpp:"), std::string::npos) << "the line that asked: " << e;
#endif
  EXPECT_EQ(e.find("framegraph/vk/pass.hpp"), std::string::npos) << e;
}

// The implementation's binding list in another order than the shader's layout(binding = N):
// an error naming the pass, the shader, the binding and both kinds, before any Vulkan object is
// made from the disagreeing pair (unchecked, it wrote a storage-image descriptor into a sampler's
// binding and the run crashed).
TEST(PassLibrary, BindingsOutOfTheShadersOrderFailNamingPassShaderAndKinds) {
  const vk::PassLibrary lib = test::test_pass_library();
  auto swapped = [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<vk::ComputePass>(
        cc, shaders::util::copy_comp(),
        std::vector<vk::ComputeBinding>{{cc.output("out"), Kind::storage_image}, {cc.input("in"), Kind::sampled}}, 0,
        cc.output("out"));
  };
  Registry reg;
  test::register_test_families(reg);
  vk::PassLibrary mine(std::move(reg));
  for (const auto& name : lib.implemented())
    if (name != "test.mad") mine.add(name, lib.find(name)->create, lib.find(name)->enums);
  mine.add("test.mad", swapped);
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const std::string e = build_error(mine, two_pass_graph("test.mad"));
  EXPECT_NE(e.find("pass 'work' (test.mad)"), std::string::npos) << e;
  EXPECT_NE(e.find("util/copy.comp"), std::string::npos) << e;
  EXPECT_NE(e.find("binding 0 ('src'): the pass binds a storage image, the shader declares a sampled image"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("binding 1 ('dst'): the pass binds a sampled image, the shader declares a storage image"),
            std::string::npos)
      << e;
  EXPECT_EQ(ctx.validation_counts().errors, 0) << "the check comes before Vulkan sees the layout: "
                                                 << test::validation_text(ctx);
}

// A binding the shader declares and the pass leaves out, and a push-constant block larger than
// what the pass pushes, are found the same way.
TEST(PassLibrary, AMissingBindingOrAShortPushFailNamingTheShader) {
  const auto info = vk::reflect_spirv(shaders::test::mad_comp());
  ASSERT_TRUE(info);
  EXPECT_EQ(info->push_constant_bytes, 8u) << "mad pushes scale and offset";
  EXPECT_TRUE(vk::interface_problems(*info, {Kind::sampled, Kind::storage_image}, 8).empty());
  const auto short_push = vk::interface_problems(*info, {Kind::sampled, Kind::storage_image}, 4);
  ASSERT_EQ(short_push.size(), 1u);
  EXPECT_NE(short_push[0].find("push-constant block is 8 bytes, the pass pushes 4"), std::string::npos)
      << short_push[0];
  const auto missing = vk::interface_problems(*info, {Kind::sampled}, 8);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(missing[0].find("binding 1"), std::string::npos) << missing[0];
  EXPECT_NE(missing[0].find("the pass binds 1 resource(s)"), std::string::npos) << missing[0];
  const auto extra = vk::interface_problems(*info, {Kind::sampled, Kind::storage_image, Kind::storage_buffer}, 8);
  ASSERT_EQ(extra.size(), 1u);
  EXPECT_NE(extra[0].find("binding 2: the pass binds a storage buffer, which the shader does not declare"),
            std::string::npos)
      << extra[0];
}

TEST(PassLibrary, AnUnboundRequiredSlotInACppGraphIsAnError) {
  GraphBuilder b({kW, kH});
  b.texture("b", Format::r32f);
  b.pass("work", "test.mad").write("b", Access::storage_write, "out");
  b.output("b");
  const std::string e = build_error(test::test_pass_library(), std::move(b).build());
  EXPECT_NE(e.find("pass 'work' (test.mad) needs input slot 'in'"), std::string::npos) << e;
}

TEST(PassLibrary, ParamsOfACppGraphAreCheckedAgainstTheSchema) {
  const auto lib = test::test_pass_library();
  const std::string unknown = build_error(lib, two_pass_graph("test.mad", {{"sclae", {2.0, {}}}}));
  EXPECT_NE(unknown.find("has no param 'sclae'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean 'scale'"), std::string::npos) << unknown;
  const std::string bad = build_error(lib, two_pass_graph("test.select", {{"factor", {std::string("four"), {}}}}));
  EXPECT_NE(bad.find("has no value 'four'"), std::string::npos) << bad;
}

TEST(PassLibrary, DefaultsFillParamsACppGraphLeavesOut) {
  auto& ctx = test::vk_context();
  Diagnostics d;
  vk::GpuGraph g(ctx, two_pass_graph("test.mad"), test::test_pass_library(), {}, d);  // scale 1, offset 0
  ASSERT_TRUE(g.ok()) << d.format();
  const auto v = run_and_read(g, "b");
  ASSERT_EQ(v.size(), std::size_t{kW} * kH);
  EXPECT_FLOAT_EQ(v[kW + 3], pattern(3, 1, 1.0f));
}

TEST(PassLibrary, UnimplementedTypesAreRefusedUnlessBypassIsAllowed) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  GraphBuilder b({kW, kH});
  b.texture("g", Format::rgba16f);
  b.texture("out", Format::rgba16f);
  b.pass("grad", "test.gradient").param("range", {4.0, {}}).write("g", Access::storage_write, "out");
  b.pass("todo", "test.unimplemented")
      .read("g", Access::sampled, "color")
      .read("g", Access::sampled, "extra")
      .write("out", Access::storage_write, "color");
  b.output("out");
  const GraphDesc g = std::move(b).build();
  const auto lib = test::test_pass_library();
  {
    const std::string e = build_error(lib, g);
    EXPECT_NE(e.find("pass 'todo' has type 'test.unimplemented', which has no implementation"), std::string::npos)
        << e;
    EXPECT_NE(e.find("--allow-bypass"), std::string::npos) << e;
  }
  Diagnostics d;
  vk::GpuGraphOptions o;
  o.allow_bypass = true;
  vk::GpuGraph gpu(ctx, g, lib, o, d);
  ASSERT_TRUE(gpu.ok()) << d.format();
  EXPECT_EQ(gpu.bypassed(), std::vector<std::string>{"todo"});
  vk::Runner run(ctx);
  run.run_frame(gpu, 0);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(PassLibrary, ACallbackPassRunsFromALambdaWithItsSlotsResolvedOnce) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  vk::PassLibrary lib = test::test_pass_library();
  GraphBuilder b({kW, kH});
  b.texture("a", Format::r32f);
  b.texture("b", Format::r32f);
  b.pass("fill", "test.fill").param("base", {2.0, {}}).write("a", Access::storage_write, "out");
  int created = 0, recorded = 0;
  vk::add_callback_pass(b, lib, "copy", {{"src", "a"}}, {{"dst", "b", Access::storage_write}},
                        [&](vk::CreateContext& cc) {
                          ++created;
                          auto pass = std::make_shared<vk::ComputePass>(
                              cc, shaders::util::copy_comp(),
                              std::vector<vk::ComputeBinding>{{cc.input("src"), Kind::sampled},
                                                              {cc.output("dst"), Kind::storage_image}},
                              0, cc.output("dst"));
                          return vk::RecordFn([pass, &recorded](vk::RecordContext& rc) {
                            ++recorded;
                            pass->record(rc);
                          });
                        });
  b.output("b");
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  EXPECT_EQ(lib.schemas().find("callback.copy")->inputs.front().name, "src");
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  run.run_frame(g, 1);
  EXPECT_EQ(created, 1);
  EXPECT_EQ(recorded, 2);
  const auto v = test::floats_of(*g.read("b", 1));
  ASSERT_EQ(v.size(), std::size_t{kW} * kH);
  EXPECT_FLOAT_EQ(v[2 * kW + 5], pattern(5, 2, 2.0f));
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  GraphBuilder again({kW, kH});
  EXPECT_THROW(vk::add_callback_pass(again, lib, "copy", {}, {}, nullptr), vk::RegistrationError);
}

}  // namespace pass_library_test
}  // namespace
}  // namespace fg
