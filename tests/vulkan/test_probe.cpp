// The probe passes against CPU references: probe.capture's cube of a box room against exact ray
// casts from the probe shaded by the same model, distances too (moving objects left out), and probe.brdf_lut's
// table against a CPU integration of the split sum's second factor, and probe.prefilter's rough
// mips against a CPU GGX prefilter of the capture it read; composite's probe fallback against
// the same steps on the CPU.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include "framegraph/core/builder.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/primitives.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/probe/probe_pipeline.hpp"
#include "passes/vk_builtin.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace probe_test {

// shaders/common/lit_shading.glsl, on the CPU.
glm::vec3 lit_shading(glm::vec3 n, glm::vec3 v, glm::vec3 l, float roughness_in, glm::vec3 base, float metal,
                      glm::vec3 light, glm::vec3 ambient) {
  const float roughness = glm::clamp(roughness_in, 0.02f, 1.0f);
  const float ndl = std::max(glm::dot(n, l), 0.0f);
  const glm::vec3 h = glm::normalize(l + v);
  const float shininess = 2.0f / std::max(std::pow(roughness, 4.0f), 1e-4f) - 2.0f;
  const float spec = (shininess + 8.0f) / 25.1327f * std::pow(std::max(glm::dot(n, h), 0.0f), shininess);
  const glm::vec3 f0 = glm::mix(glm::vec3(0.04f), base, metal);
  const glm::vec3 diffuse = base * (1.0f - metal);
  return (diffuse / 3.14159265f + f0 * spec) * light * ndl + ambient * (diffuse + f0 * 0.5f);
}

std::vector<glm::vec4> texels(const vk::Readback& r) {
  std::vector<glm::vec4> out(r.bytes.size() / sizeof(glm::vec4));
  std::memcpy(out.data(), r.bytes.data(), out.size() * sizeof(glm::vec4));
  return out;
}

scene::Scene box_room(bool with_mover) {
  scene::Scene s;
  s.name = "box_room";
  scene::Material m;
  m.base_color = {0.6f, 0.5f, 0.4f, 1.0f};
  m.roughness = 0.5f;
  s.materials.push_back(m);
  s.meshes.push_back(scene::make_box({2.0f, 1.5f, 2.5f}, 0));
  scene::Object room;
  room.mesh = 0;
  s.objects.push_back(room);
  if (with_mover) {  // a small box right above the probe, moving: not the probe's to draw
    s.meshes.push_back(scene::make_box({0.3f, 0.05f, 0.3f}, 0));
    scene::Object mover;
    mover.mesh = 1;
    mover.transform = glm::translate(glm::mat4(1.0f), {0.3f, 1.0f, -0.4f});
    mover.motion.kind = scene::Motion::Kind::sine_translation;
    mover.motion.amplitude = {0.1f, 0.0f, 0.0f};
    mover.motion.angular_frequency = 1.0f;
    s.objects.push_back(mover);
  }
  scene::Probe p;
  p.position = {0.3f, 0.2f, -0.4f};
  p.box.min = {-2.0f, -1.5f, -2.5f};
  p.box.max = {2.0f, 1.5f, 2.5f};
  s.probes.push_back(p);
  s.bounds = scene::compute_bounds(s);
  return s;
}

TEST(VkProbe, CaptureMatchesRayCastsFromTheProbeWithoutMovingObjects) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr std::uint32_t kFace = 32;
  scene::Runtime rt;
  rt.scene = box_room(true);
  GraphBuilder b({64, 64});
  b.texture("cube", Format::rgba32f).extent(kFace, kFace).cube();
  b.pass("probe", "probe.capture").write("cube", Access::color, "cube");
  b.output("cube");
  vk::GpuGraphOptions o;
  o.runtime = &rt;
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);

  const scene::SceneGeometry geometry(box_room(false), 0.0);  // the static scene alone
  const glm::vec3 eye = rt.scene.probes[0].position;
  const glm::vec3 l = glm::normalize(-glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f)));  // the params' defaults
  const glm::vec3 light = glm::vec3(1.0f, 0.95f, 0.9f) * 3.0f, ambient(0.3f);
  const glm::vec3 base = glm::round(glm::vec3(0.6f, 0.5f, 0.4f) * 255.0f) / 255.0f;
  int wrong = 0, total = 0;
  for (int face = 0; face < 6; ++face) {
    const auto r = g.read("cube", 0, static_cast<std::uint32_t>(face));
    ASSERT_TRUE(r.has_value());
    const auto got = texels(*r);
    ASSERT_EQ(got.size(), std::size_t{kFace} * kFace);
    for (std::uint32_t y = 0; y < kFace; ++y)
      for (std::uint32_t x = 0; x < kFace; ++x) {
        const glm::vec3 dir = passes::cube_direction(face, (glm::vec2(x, y) + 0.5f) / float(kFace));
        const auto hit = geometry.raycast(eye, dir, 0.0f, 100.0f);
        ASSERT_TRUE(hit.has_value()) << "the room is closed";
        // Where two walls meet the texel may show either: rasterisation and the ray cast break
        // the tie apart.
        const glm::vec3 to_wall = glm::vec3(2.0f, 1.5f, 2.5f) - glm::abs(hit->point);
        const int near_walls = (to_wall.x < 0.05f) + (to_wall.y < 0.05f) + (to_wall.z < 0.05f);
        if (near_walls > 1) continue;
        const glm::vec3 want = lit_shading(hit->normal, -dir, l, 0.5f, base, 0.0f, light, ambient);
        const glm::vec3 have(got[y * kFace + x]);
        const float distance = got[y * kFace + x].w;  // metres from the probe, for composite's march
        ++total;
        if ((glm::length(have - want) > 0.01f * std::max(1.0f, glm::length(want)) ||
             std::abs(distance - hit->t) > 1e-3f * hit->t) &&
            wrong++ < 5)
          ADD_FAILURE() << "face " << face << " texel " << x << "," << y << ": " << have.x << " " << have.y << " "
                        << have.z << " at " << distance << " m, CPU " << want.x << " " << want.y << " " << want.z
                        << " at " << hit->t << " m";
      }
  }
  EXPECT_EQ(wrong, 0) << "of " << total;
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The face and bilinear lookup of a samplerCube, on the CPU, within the face (Vulkan filters
// across the seams; texels at a face's edge differ by that alone).
glm::vec4 cube_lookup(const std::vector<std::vector<glm::vec4>>& faces, std::uint32_t size, glm::vec3 d) {
  const glm::vec3 a = glm::abs(d);
  int face;
  float sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x > 0 ? 0 : 1, sc = d.x > 0 ? -d.z : d.z, tc = -d.y, ma = a.x;
  } else if (a.y >= a.z) {
    face = d.y > 0 ? 2 : 3, sc = d.x, tc = d.y > 0 ? d.z : -d.z, ma = a.y;
  } else {
    face = d.z > 0 ? 4 : 5, sc = d.z > 0 ? d.x : -d.x, tc = -d.y, ma = a.z;
  }
  const float u = (sc / ma + 1.0f) * 0.5f * float(size) - 0.5f, v = (tc / ma + 1.0f) * 0.5f * float(size) - 0.5f;
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const float fx = u - float(x0), fy = v - float(y0);
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, static_cast<int>(size) - 1);
    y = std::clamp(y, 0, static_cast<int>(size) - 1);
    return faces[static_cast<std::size_t>(face)][static_cast<std::size_t>(y) * size + static_cast<std::size_t>(x)];
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

float radical_inverse(std::uint32_t bits) {
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return static_cast<float>(bits * 2.3283064365386963e-10);
}

// shaders/probe/prefilter.comp on the CPU: the GGX lobe about n importance-sampled, weighted by N.L.
glm::vec4 cpu_prefilter(const std::vector<std::vector<glm::vec4>>& faces, std::uint32_t size, glm::vec3 n,
                        float roughness, int samples) {
  const float alpha = roughness * roughness, a2 = alpha * alpha;
  const float sign = n.z >= 0 ? 1.0f : -1.0f, a = -1.0f / (sign + n.z), c = n.x * n.y * a;
  const glm::vec3 t(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x), b(c, sign + n.y * n.y * a, -n.y);
  glm::vec4 sum(0.0f);
  float weight = 0;
  for (int i = 0; i < samples; ++i) {
    const float u = (float(i) + 0.5f) / float(samples), w = radical_inverse(static_cast<std::uint32_t>(i));
    const float cos_t = std::sqrt(std::max((1.0f - w) / (1.0f + (a2 - 1.0f) * w), 0.0f));
    const float sin_t = std::sqrt(std::max(1.0f - cos_t * cos_t, 0.0f));
    const glm::vec3 h = sin_t * std::cos(6.2831853f * u) * t + sin_t * std::sin(6.2831853f * u) * b + cos_t * n;
    const glm::vec3 l = 2.0f * glm::dot(n, h) * h - n;
    const float n_dot_l = glm::dot(n, l);
    if (n_dot_l <= 0) continue;
    sum += cube_lookup(faces, size, l) * n_dot_l;
    weight += n_dot_l;
  }
  return sum / std::max(weight, 1e-6f);
}

TEST(VkProbe, PrefilterMatchesACpuGgxPrefilterOfTheCapture) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr std::uint32_t kFace = 16;
  constexpr int kSamples = 128;
  scene::Runtime rt;
  rt.scene = box_room(false);
  GraphBuilder b({64, 64});
  b.texture("raw", Format::rgba32f).extent(kFace, kFace).cube();
  b.texture("pre", Format::rgba32f).extent(kFace, kFace).cube().mips(3);
  b.texture("mip1", Format::rgba32f).extent(kFace / 2, kFace / 2).layers(6);
  b.texture("mip2", Format::rgba32f).extent(kFace / 4, kFace / 4).layers(6);
  b.pass("probe", "probe.capture").write("raw", Access::color, "cube");
  b.pass("filter", "probe.prefilter")
      .param("samples", {std::int64_t{kSamples}, {}})
      .read("raw", Access::sampled, "cube")
      .write("pre", Access::storage_write, "prefiltered");
  for (int m = 1; m <= 2; ++m)
    b.pass("read" + std::to_string(m), "test.cube_mip")
        .param("mip", {std::int64_t{m}, {}})
        .read("pre", Access::sampled, "cube")
        .write("mip" + std::to_string(m), Access::storage_write, "out");
  b.output("raw");
  b.output("mip1");
  b.output("mip2");
  vk::GpuGraphOptions o;
  o.runtime = &rt;
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), test::test_pass_library(true), o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  std::vector<std::vector<glm::vec4>> raw;
  for (std::uint32_t f = 0; f < 6; ++f) raw.push_back(texels(*g.read("raw", 0, f)));
  int wrong = 0, total = 0;
  std::ostringstream worst;
  for (int m = 1; m <= 2; ++m) {
    const std::uint32_t size = kFace >> m;
    const float roughness = float(m) / 2.0f;
    for (std::uint32_t f = 0; f < 6; ++f) {
      const auto got = texels(*g.read("mip" + std::to_string(m), 0, f));
      ASSERT_EQ(got.size(), std::size_t{size} * size);
      for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x) {
          const glm::vec3 n = passes::cube_direction(static_cast<int>(f), (glm::vec2(x, y) + 0.5f) / float(size));
          const glm::vec4 want = cpu_prefilter(raw, kFace, n, roughness, kSamples);
          const glm::vec4 have = got[y * size + x];
          ++total;
          // Vulkan filters across the faces' seams and the CPU lookup does not: a texel whose lobe
          // reaches over a seam may differ by a little more, never by much.
          const float error =
              std::max(glm::length(glm::vec3(have) - glm::vec3(want)) / std::max(0.5f, glm::length(glm::vec3(want))),
                       std::abs(have.w - want.w) / want.w);
          EXPECT_LT(error, 0.1f) << "mip " << m << " face " << f << " texel " << x << "," << y;
          if (error > 0.02f && wrong++ < 5)
            worst << "\n  mip " << m << " face " << f << " texel " << x << "," << y << ": " << have.x << " " << have.y
                  << " " << have.z << " " << have.w << ", CPU " << want.x << " " << want.y << " " << want.z << " "
                  << want.w;
        }
    }
  }
  EXPECT_LE(wrong, total / 100) << "of " << total << worst.str();
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Trilinear over a cube's mips on the CPU (each mip bilinear within its faces).
struct CpuCube {
  std::vector<std::vector<std::vector<glm::vec4>>> mips;  // mip, face, texels
  std::uint32_t size = 0;
  glm::vec4 at(glm::vec3 d, float lod) const {
    const float l = glm::clamp(lod, 0.0f, float(mips.size() - 1));
    const auto m0 = static_cast<std::size_t>(std::floor(l));
    const std::size_t m1 = std::min(m0 + 1, mips.size() - 1);
    return glm::mix(cube_lookup(mips[m0], std::max(1u, size >> m0), d),
                    cube_lookup(mips[m1], std::max(1u, size >> m1), d), l - float(m0));
  }
};

// shaders/composite/composite_probe.comp's probe_direction on the CPU.
glm::vec3 cpu_probe_direction(const CpuCube& cube, const scene::Probe& probe, glm::vec3 pos, glm::vec3 dir, int steps) {
  const glm::vec3 safe(dir.x < 0 ? -1e-6f : 1e-6f, dir.y < 0 ? -1e-6f : 1e-6f, dir.z < 0 ? -1e-6f : 1e-6f);
  const glm::vec3 d(std::abs(dir.x) < 1e-6f ? safe.x : dir.x, std::abs(dir.y) < 1e-6f ? safe.y : dir.y,
                    std::abs(dir.z) < 1e-6f ? safe.z : dir.z);
  const glm::vec3 t_far = glm::max((probe.box.max - pos) / d, (probe.box.min - pos) / d);
  const float t_box = std::max(std::min({t_far.x, t_far.y, t_far.z}), 0.0f);
  const glm::vec3 from = pos - probe.position;
  const float step_len = t_box / float(std::max(steps, 1));
  float t_prev = 0, gap_prev = -1;
  for (int i = 1; i <= steps; ++i) {
    const float t = step_len * float(i);
    const glm::vec3 q = from + t * dir;
    const float len = glm::length(q), gap = len - cube.at(q, 0.0f).w, bias = 0.01f + 0.004f * len;
    if (gap > bias && gap < step_len + bias && gap_prev <= bias) {
      const float s = glm::clamp(gap_prev / std::min(gap_prev - gap, -1e-6f), 0.0f, 1.0f);
      return from + glm::mix(t_prev, t, s) * dir;
    }
    t_prev = t;
    gap_prev = gap;
  }
  return from + t_box * dir;
}

TEST(VkProbe, CompositeBlendsTheProbeWhereSsrMissed) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr std::uint32_t kW = 32, kH = 24, kFace = 32, kMips = 3;
  scene::Runtime rt;
  rt.scene = box_room(false);
  rt.scene.camera_home = {{0.5f, 0.6f, 1.8f}, {-0.3f, -1.2f, -1.0f}};
  Diagnostics d;
  rt.path = *scene::camera_path("static", rt.scene, d);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const std::size_t n = kW * kH;
  std::vector<glm::vec4> lit(n), refl(n), normal(n), albedo(n);
  for (std::size_t i = 0; i < n; ++i) {
    lit[i] = {2 * u01(rng), 2 * u01(rng), 2 * u01(rng), 1};
    const float a = i % 3 == 0 ? 0.0f : i % 3 == 1 ? 1.0f : u01(rng);  // misses, hits and partial
    refl[i] = glm::vec4(2 * u01(rng), 2 * u01(rng), 2 * u01(rng), 1) * a;
    normal[i] = glm::vec4(glm::normalize(glm::vec3(u01(rng) * 2 - 1, u01(rng) * 2 - 1, 0.2f + u01(rng))), u01(rng));
    albedo[i] = {u01(rng), u01(rng), u01(rng), u01(rng) < 0.5f ? 1.0f : 0.0f};
  }
  auto bytes_of = [](const std::vector<glm::vec4>& v) {
    std::vector<std::uint8_t> b(v.size() * sizeof(glm::vec4));
    std::memcpy(b.data(), v.data(), b.size());
    return b;
  };
  vk::Texture2D tl(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(lit)),
      tr(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(refl)),
      tn(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(normal)),
      ta(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(albedo));
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  for (const char* name : {"lit", "refl", "normal", "albedo"})
    b.texture(name, Format::rgba32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("depth", Format::d32f);
  b.texture("gnormal", Format::rgba16f);
  b.texture("galbedo", Format::rgba8);
  b.texture("raw", Format::rgba32f).extent(kFace, kFace).cube();
  b.texture("pre", Format::rgba32f).extent(kFace, kFace).cube().mips(kMips);
  b.texture("lut", Format::rgba32f).extent(16, 16);
  b.pass("gbuffer", "scene.gbuffer")
      .write("depth", Access::depth_write, "depth")
      .write("gnormal", Access::color, "normal")
      .write("galbedo", Access::color, "albedo");
  b.pass("probe", "probe.capture").write("raw", Access::color, "cube");
  b.pass("filter", "probe.prefilter")
      .param("samples", {std::int64_t{32}, {}})
      .read("raw", Access::sampled, "cube")
      .write("pre", Access::storage_write, "prefiltered");
  b.pass("lutp", "probe.brdf_lut").param("samples", {std::int64_t{64}, {}}).write("lut", Access::storage_write, "lut");
  for (const int steps : {0, 16}) {
    const std::string k = std::to_string(steps);
    b.texture("out" + k, Format::rgba32f);
    b.texture("blend" + k, Format::rgba32f);
    b.pass("composite" + k, "composite")
        .param("probe_steps", {std::int64_t{steps}, {}})
        .read("lit", Access::sampled, "color")
        .read("refl", Access::sampled, "reflection")
        .read("normal", Access::sampled, "normal")
        .read("albedo", Access::sampled, "albedo")
        .read("pre", Access::sampled, "probe")
        .read("lut", Access::sampled, "brdf_lut")
        .read("depth", Access::sampled, "depth")
        .write("out" + k, Access::storage_write, "color")
        .write("blend" + k, Access::storage_write, "reflection");
    b.output("out" + k);
    b.output("blend" + k);
  }
  for (std::uint32_t m = 0; m < kMips; ++m) {
    b.texture("mip" + std::to_string(m), Format::rgba32f).extent(kFace >> m, kFace >> m).layers(6);
    b.pass("read" + std::to_string(m), "test.cube_mip")
        .param("mip", {std::int64_t{m}, {}})
        .read("pre", Access::sampled, "cube")
        .write("mip" + std::to_string(m), Access::storage_write, "out");
    b.output("mip" + std::to_string(m));
  }
  b.output("depth");
  b.output("lut");
  vk::GpuGraphOptions o;
  o.imports["lit"] = {tl.image(), tl.view(), {kW, kH}, 1};
  o.imports["refl"] = {tr.image(), tr.view(), {kW, kH}, 1};
  o.imports["normal"] = {tn.image(), tn.view(), {kW, kH}, 1};
  o.imports["albedo"] = {ta.image(), ta.view(), {kW, kH}, 1};
  o.runtime = &rt;
  vk::GpuGraph g(ctx, std::move(b).build(), test::test_pass_library(true), o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);

  CpuCube cube;
  cube.size = kFace;
  for (std::uint32_t m = 0; m < kMips; ++m) {
    cube.mips.emplace_back();
    for (std::uint32_t f = 0; f < 6; ++f) cube.mips.back().push_back(texels(*g.read("mip" + std::to_string(m), 0, f)));
  }
  const auto lut = texels(*g.read("lut", 0));
  auto lut_at = [&](float x, float y) {  // bilinear, clamped to the edge
    const float u = glm::clamp(x * 16.0f - 0.5f, 0.0f, 15.0f), v = glm::clamp(y * 16.0f - 0.5f, 0.0f, 15.0f);
    const int x0 = std::min(static_cast<int>(u), 14), y0 = std::min(static_cast<int>(v), 14);
    auto t = [&](int i, int j) { return lut[static_cast<std::size_t>(j * 16 + i)]; };
    return glm::mix(glm::mix(t(x0, y0), t(x0 + 1, y0), u - float(x0)),
                    glm::mix(t(x0, y0 + 1), t(x0 + 1, y0 + 1), u - float(x0)), v - float(y0));
  };
  const auto depth_rb = g.read("depth", 0);
  ASSERT_EQ(depth_rb->bytes.size(), n * sizeof(float));
  std::vector<float> depth(n);
  std::memcpy(depth.data(), depth_rb->bytes.data(), depth_rb->bytes.size());
  const glm::mat4 inv_proj = glm::inverse(rt.drawn.cur.proj_jittered), inv_view = glm::inverse(rt.drawn.cur.view);
  const scene::Probe& probe = rt.scene.probes[0];
  for (const int steps : {0, 16}) {
    const auto out = texels(*g.read("out" + std::to_string(steps), 0));
    const auto blend = texels(*g.read("blend" + std::to_string(steps), 0));
    int wrong = 0, filled = 0;
    std::ostringstream worst;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_GT(depth[i], 0.0f) << "the camera is inside the room";
      const glm::ivec2 p(static_cast<int>(i % kW), static_cast<int>(i / kW));
      const glm::vec3 nv = glm::normalize(glm::vec3(normal[i]));
      const glm::vec2 ndc = (glm::vec2(p) + 0.5f) / glm::vec2(kW, kH) * 2.0f - 1.0f;
      const glm::vec4 h = inv_proj * glm::vec4(ndc, 1.0f, 1.0f);
      const glm::vec3 v = -glm::normalize(glm::vec3(h) / h.w);
      const float c = glm::clamp(glm::dot(nv, v), 0.0f, 1.0f);
      const glm::vec3 f0 = glm::mix(glm::vec3(0.04f), glm::vec3(albedo[i]), albedo[i].w);
      const glm::vec3 fresnel = f0 + (1.0f - f0) * std::pow(1.0f - c, 5.0f);
      const float rough = glm::clamp(normal[i].w, 0.0f, 1.0f);
      const float fade = 1.0f - glm::smoothstep(0.4f, 0.6f, rough);
      const glm::vec4 hp = inv_proj * glm::vec4(ndc, depth[i], 1.0f);
      const glm::vec3 pos = glm::vec3(inv_view * glm::vec4(glm::vec3(hp) / hp.w, 1.0f));
      const glm::vec3 r = glm::normalize(glm::mat3(inv_view) * glm::reflect(-v, nv));
      const glm::vec3 env =
          glm::max(glm::vec3(cube.at(cpu_probe_direction(cube, probe, pos, r, steps), rough * float(kMips - 1))),
                   glm::vec3(0.0f));
      const glm::vec4 ab = lut_at(c, rough);
      const float miss = 1.0f - glm::clamp(refl[i].w, 0.0f, 1.0f);
      const glm::vec3 ssr = glm::max(glm::vec3(refl[i]), glm::vec3(0.0f));
      const glm::vec3 want = glm::vec3(lit[i]) + fade * (fresnel * ssr + miss * (f0 * ab.x + ab.y) * env);
      const glm::vec3 want_blend = ssr + miss * env;
      filled += miss > 0.0f && glm::length(env) > 0.05f;
      const float err =
          std::max(glm::length(glm::vec3(out[i]) - want) / std::max(1.0f, glm::length(want)),
                   glm::length(glm::vec3(blend[i]) - want_blend) / std::max(1.0f, glm::length(want_blend)));
      if (err > 0.02f && wrong++ < 5)
        worst << "\n  pixel " << p.x << "," << p.y << ": blend " << blend[i].x << " " << blend[i].y << " " << blend[i].z
              << ", CPU " << want_blend.x << " " << want_blend.y << " " << want_blend.z;
      if (refl[i].w == 1.0f) {
        EXPECT_EQ(glm::vec3(blend[i]), glm::vec3(refl[i])) << "SSR's hits stay as they are";
      }
      EXPECT_EQ(blend[i].w, 1.0f) << "the blend is confident everywhere";
    }
    // Filtering across the faces' seams and a march step's decision near a surface may differ.
    EXPECT_LE(wrong, static_cast<int>(n) / 50)
        << "probe_steps " << steps << ": " << wrong << " of " << n << worst.str();
    EXPECT_GT(filled, static_cast<int>(n) / 3) << "the probe should fill SSR's misses";
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The split sum's second factor by the steps of shaders/probe/brdf_lut.comp, in double, with
// many more samples than the pass takes.
glm::dvec2 cpu_brdf(double n_dot_v, double roughness, int samples) {
  const double alpha = roughness * roughness, k = alpha / 2.0;
  const glm::dvec3 v(std::sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
  double a = 0, b = 0;
  for (int i = 0; i < samples; ++i) {
    const double u = (i + 0.5) / samples;
    std::uint32_t bits = static_cast<std::uint32_t>(i);
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    const double w = bits * 2.3283064365386963e-10;
    const double cos_t = std::sqrt((1.0 - w) / (1.0 + (alpha * alpha - 1.0) * w));
    const double sin_t = std::sqrt(std::max(1.0 - cos_t * cos_t, 0.0));
    const glm::dvec3 h(sin_t * std::cos(6.283185307179586 * u), sin_t * std::sin(6.283185307179586 * u), cos_t);
    const double v_dot_h = glm::dot(v, h);
    const glm::dvec3 l = 2.0 * v_dot_h * h - v;
    if (l.z <= 0.0 || v_dot_h <= 0.0) continue;
    const double g = n_dot_v / (n_dot_v * (1 - k) + k) * l.z / (l.z * (1 - k) + k);
    const double vis = g * v_dot_h / (h.z * n_dot_v);
    const double fc = std::pow(1.0 - v_dot_h, 5.0);
    a += (1.0 - fc) * vis;
    b += fc * vis;
  }
  return {a / samples, b / samples};
}

TEST(VkProbe, BrdfLutMatchesACpuIntegration) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr std::uint32_t kSize = 16;
  GraphBuilder b({64, 64});
  b.texture("lut", Format::rgba32f).extent(kSize, kSize);
  b.pass("lut", "probe.brdf_lut").param("samples", {std::int64_t{512}, {}}).write("lut", Access::storage_write, "lut");
  b.output("lut");
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), {}, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  const auto r = g.read("lut", 0);
  ASSERT_TRUE(r.has_value());
  const auto got = texels(*r);
  int wrong = 0;
  for (std::uint32_t y = 0; y < kSize; ++y)
    for (std::uint32_t x = 0; x < kSize; ++x) {
      const double n_dot_v = (x + 0.5) / kSize, roughness = (y + 0.5) / kSize;
      const glm::dvec2 want = cpu_brdf(n_dot_v, roughness, 65536);
      const glm::vec4 have = got[y * kSize + x];
      if ((std::abs(have.x - want.x) > 0.01 || std::abs(have.y - want.y) > 0.01) && wrong++ < 5)
        ADD_FAILURE() << "cos " << n_dot_v << " roughness " << roughness << ": " << have.x << ", " << have.y << "; CPU "
                      << want.x << ", " << want.y;
      // A mirror seen head-on reflects F0 and nothing more; at grazing angles the bias grows.
      if (y == 0 && x == kSize - 1) {
        EXPECT_NEAR(have.x + have.y, 1.0, 0.02);
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(got[kSize - 1].x, got[(kSize - 1) * kSize + kSize - 1].x) << "rough surfaces reflect less head-on";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace probe_test
}  // namespace
}  // namespace fg
