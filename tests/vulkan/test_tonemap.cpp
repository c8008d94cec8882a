// tonemap against a CPU implementation of the same curves and sRGB encoding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/vk_builtin.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace tonemap_test {

float srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}
float aces(float x) { return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f); }
float hable_curve(float x) {
  const float a = 0.15f, b = 0.50f, c = 0.10f, d = 0.20f, e = 0.02f, f = 0.30f;
  return ((x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f)) - e / f;
}
float curve(const std::string& op, float x) {
  if (op == "aces") return aces(x);
  if (op == "reinhard") return x / (1 + x);
  if (op == "hable") return hable_curve(2 * x) / hable_curve(11.2f);
  return x;
}
// The shader reads rgba16f: round the reference input the same way.
float to_half_precision(float x) {
  int e = 0;
  const float m = std::frexp(x, &e);
  return std::ldexp(std::round(m * 2048.0f) / 2048.0f, e);
}

TEST(VkTonemap, MatchesTheCpuCurveForEveryOperator) {
  auto& ctx = test::vk_context();
  for (const std::string op : {"aces", "reinhard", "hable", "clamp"}) {
    SCOPED_TRACE(op);
    ctx.reset_validation_counts();
    constexpr std::uint32_t w = 33, h = 17;
    GraphBuilder b({w, h});
    b.texture("hdr", Format::rgba16f);
    b.texture("ldr", Format::rgba8);
    b.pass("gradient", "test.gradient").param("range", {8.0, {}}).write("hdr", Access::storage_write, "out");
    b.pass("tonemap", "tonemap")
        .param("operator", {op, {}})
        .param("exposure", {-1.0, {}})
        .read("hdr", Access::sampled, "color")
        .write("ldr", Access::storage_write, "color");
    b.output("ldr");
    const auto lib = test::test_pass_library(true);
    Diagnostics d;
    vk::GpuGraph g(ctx, std::move(b).build(), lib, {}, d);
    ASSERT_TRUE(g.ok()) << d.format();
    ASSERT_TRUE(g.bypassed().empty());
    vk::Runner run(ctx);
    run.run_frame(g, 0);
    const auto r = g.read("ldr", 0);
    ASSERT_TRUE(r.has_value());
    int worst = 0;
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x) {
        const float in[3] = {to_half_precision(static_cast<float>(x) / (w - 1) * 8.0f),
                             to_half_precision(static_cast<float>(y) / (h - 1) * 8.0f), 4.0f};
        for (int c = 0; c < 3; ++c) {
          const int want = static_cast<int>(std::lround(srgb(curve(op, in[c] * 0.5f)) * 255.0f));
          const int got = r->bytes[(y * w + x) * 4 + static_cast<std::uint32_t>(c)];
          worst = std::max(worst, std::abs(want - got));
        }
      }
    EXPECT_LE(worst, 1) << "largest difference from the CPU curve, in 8-bit steps";
    EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  }
}

}  // namespace tonemap_test
}  // namespace
}  // namespace fg
