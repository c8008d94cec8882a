// composite against a CPU implementation of the same Schlick Fresnel, roughness fade and
// premultiplied add, on random inputs; and what it does where SSR found nothing.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "framegraph/core/builder.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace composite_test {

constexpr std::uint32_t kW = 24, kH = 16;

std::vector<std::uint8_t> bytes_of(const std::vector<glm::vec4>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(glm::vec4));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

glm::vec3 cpu_composite(glm::ivec2 p, glm::vec4 lit, glm::vec4 refl, glm::vec4 nr, glm::vec4 am, const glm::mat4& inv_proj,
                        float intensity, float fade0, float fade1) {
  if (glm::dot(glm::vec3(nr), glm::vec3(nr)) <= 0.0f) return glm::vec3(lit);
  const glm::vec3 n = glm::normalize(glm::vec3(nr));
  const glm::vec2 ndc = (glm::vec2(p) + 0.5f) / glm::vec2(kW, kH) * 2.0f - 1.0f;
  const glm::vec4 h = inv_proj * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 v = -glm::normalize(glm::vec3(h) / h.w);
  const float c = glm::clamp(glm::dot(n, v), 0.0f, 1.0f);
  const glm::vec3 f0 = glm::mix(glm::vec3(0.04f), glm::vec3(am), glm::clamp(am.w, 0.0f, 1.0f));
  const glm::vec3 fresnel = f0 + (1.0f - f0) * std::pow(1.0f - c, 5.0f);
  const float fade = 1.0f - glm::smoothstep(fade0, fade1, glm::clamp(nr.w, 0.0f, 1.0f));
  return glm::vec3(lit) + intensity * fade * fresnel * glm::max(glm::vec3(refl), glm::vec3(0.0f));
}

TEST(VkComposite, MatchesTheCpuFresnelAndFade) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const std::size_t n = kW * kH;
  std::vector<glm::vec4> lit(n), refl(n), normal(n), albedo(n);
  for (std::size_t i = 0; i < n; ++i) {
    lit[i] = {4 * u01(rng), 4 * u01(rng), 4 * u01(rng), 1};
    const float a = u01(rng) < 0.3f ? 0.0f : u01(rng);  // some misses: nothing to add
    refl[i] = glm::vec4(4 * u01(rng), 4 * u01(rng), 4 * u01(rng), 1) * a;
    normal[i] = glm::vec4(glm::normalize(glm::vec3(u01(rng) * 2 - 1, u01(rng) * 2 - 1, 0.1f + u01(rng))), u01(rng));
    if (i % 17 == 0) normal[i] = glm::vec4(0.0f);  // the sky: no normal
    albedo[i] = {u01(rng), u01(rng), u01(rng), u01(rng) < 0.5f ? 1.0f : 0.0f};
  }
  vk::Texture2D tl(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(lit)),
      tr(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(refl)),
      tn(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(normal)),
      ta(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(albedo));
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  for (const char* name : {"lit", "refl", "normal", "albedo"})
    b.texture(name, Format::rgba32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("out", Format::rgba32f);
  b.pass("composite", "composite")
      .param("reflection_intensity", {1.5, {}})
      .param("roughness_fade", {std::vector<double>{0.3, 0.7}, {}})
      .read("lit", Access::sampled, "color")
      .read("refl", Access::sampled, "reflection")
      .read("normal", Access::sampled, "normal")
      .read("albedo", Access::sampled, "albedo")
      .write("out", Access::storage_write, "color");
  b.output("out");
  vk::GpuGraphOptions o;
  o.imports["lit"] = {tl.image(), tl.view(), {kW, kH}, 1};
  o.imports["refl"] = {tr.image(), tr.view(), {kW, kH}, 1};
  o.imports["normal"] = {tn.image(), tn.view(), {kW, kH}, 1};
  o.imports["albedo"] = {ta.image(), ta.view(), {kW, kH}, 1};
  Diagnostics d;
  scene::Runtime rt;
  const auto sc = scene::make_builtin_scene("room", d);
  const auto path = scene::camera_path("static", *sc, d);
  rt.drawn.frame = 0;
  rt.drawn.cur = rt.drawn.prev = scene::frame_camera(*path, 0, {kW, kH}, 1.0471976f, 0.1f, 200.0f, true, 8);
  vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  g.set_view(scene::make_view(rt.drawn.cur, rt.drawn.prev));  // the camera, as an engine hands it in
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  const auto r = g.read("out", 0);
  std::vector<glm::vec4> got(n);
  std::memcpy(got.data(), r->bytes.data(), n * sizeof(glm::vec4));
  const glm::mat4 inv = glm::inverse(rt.drawn.cur.proj_jittered);
  int wrong = 0, added = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::ivec2 p(static_cast<int>(i % kW), static_cast<int>(i / kW));
    const glm::vec3 want = cpu_composite(p, lit[i], refl[i], normal[i], albedo[i], inv, 1.5f, 0.3f, 0.7f);
    for (int k = 0; k < 3; ++k)
      if (std::abs(got[i][k] - want[k]) > 1e-3f * std::max(1.0f, std::abs(want[k])) && wrong++ < 4)
        ADD_FAILURE() << "pixel " << p.x << "," << p.y << ": " << got[i][k] << ", CPU " << want[k];
    added += glm::length(glm::vec3(got[i]) - glm::vec3(lit[i])) > 1e-3f;
    if (refl[i].w == 0.0f) {
      EXPECT_EQ(glm::vec3(got[i]), glm::vec3(lit[i])) << "a miss adds nothing";
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(added, static_cast<int>(n) / 3) << "reflections should show";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace composite_test
}  // namespace
}  // namespace fg
