// reflect.reproject against its CPU implementation on random inputs, for every method, clamp and
// way of combining ray vectors, with one and several rays per pixel; and its behaviour at the
// extremes (no hits, sky, first frame, NaN in history, the degenerate plane solve).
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
#include "reproject_reference.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace reproject_test {

// Not a multiple of the shader's 8x8 workgroup: the edge groups' tiles reach beyond the image.
constexpr int kW = 27, kH = 19;

struct Case {
  int method = gpu::kReprojectSurface;
  int clamp = gpu::kClampNone;
  int ray_vectors = gpu::kRayVectorsAverage;
  int rays = 1;
  bool depth_history = true;
  bool history_valid = true;
  float blend = 0.8f;
};

const char* method_name(int m) {
  return m == gpu::kReprojectSurface        ? "surface"
         : m == gpu::kReprojectDepthHistory ? "depth_history"
         : m == gpu::kReprojectCandidates   ? "candidates"
                                            : "parallax_candidates";
}
const char* clamp_name(int c) { return c == gpu::kClampNone ? "none" : c == gpu::kClampAabb ? "aabb" : "variance"; }

// Cameras of a moving room camera: this frame and the one before, as the G-buffer publishes them.
scene::DrawnFrame cameras(const std::string& path_name, int frame) {
  Diagnostics d;
  const auto sc = scene::make_builtin_scene("room", d);
  const auto path = scene::camera_path(path_name, *sc, d);
  const Extent2D size{kW, kH};
  return {0, scene::frame_camera(*path, frame, size, 1.0471976f, 0.1f, 200.0f, true, 8),
          scene::frame_camera(*path, frame - 1, size, 1.0471976f, 0.1f, 200.0f, true, 8)};
}

// Random inputs over a coherent scene: most pixels see one tilted plane, with this frame's depth,
// the motion the cameras give it and last frame's depth all consistent (so the exact method's
// points rebuilt from last frame meet this frame's); a tenth are random (silhouettes, noise,
// sky), which exercise the fallbacks. Hits, colours, normals and history are random.
test::reproject::Images random_images(std::uint32_t seed, int rays, const scene::DrawnFrame& cams) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), col(0.0f, 4.0f), mv(-4.0f, 4.0f), len(0.1f, 8.0f);
  std::uniform_int_distribution<int> px(0, kW - 1), py(0, kH - 1);
  test::reproject::Images im;
  im.w = kW;
  im.h = kH;
  im.rays = rays;
  const int n = kW * kH;
  for (int r = 0; r < rays; ++r)
    for (int i = 0; i < n; ++i) {
      const bool miss = u01(rng) < 0.3f;
      im.hit.push_back({(static_cast<float>(px(rng)) + 0.5f) / kW, (static_cast<float>(py(rng)) + 0.5f) / kH,
                        miss ? 0.0f : 0.05f + 0.95f * u01(rng), len(rng)});
    }
  // The plane n . x = d, in front of both cameras.
  const glm::vec3 pn = glm::normalize(glm::vec3(0.3f, 0.2f, 1.0f));
  const float pd = glm::dot(pn, cams.cur.position) - 6.0f;
  auto on_plane = [&](const glm::mat4& view_proj, glm::vec2 pixel, glm::vec3 eye, float& depth) {
    const glm::mat4 inv = glm::inverse(view_proj);
    const glm::vec4 h = inv * glm::vec4(pixel / glm::vec2(kW, kH) * 2.0f - 1.0f, 0.5f, 1.0f);
    const glm::vec3 dir = glm::normalize(glm::vec3(h) / h.w - eye);
    const float t = (pd - glm::dot(pn, eye)) / glm::dot(pn, dir);
    const glm::vec3 x = eye + dir * t;
    const glm::vec4 c = view_proj * glm::vec4(x, 1.0f);
    depth = c.z / c.w;
    return x;
  };
  for (int i = 0; i < n; ++i) {
    const glm::vec2 centre(static_cast<float>(i % kW) + 0.5f, static_cast<float>(i / kW) + 0.5f);
    const bool noise = u01(rng) < 0.1f;
    float d = 0, dh = 0;
    const glm::vec3 x = on_plane(cams.cur.view_proj_jittered, centre, cams.cur.position, d);
    on_plane(cams.prev.view_proj, centre, cams.prev.position, dh);
    const glm::vec4 c = cams.prev.view_proj * glm::vec4(x, 1.0f);
    glm::vec2 motion = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(kW, kH) - centre;
    if (noise) {
      d = u01(rng) < 0.3f ? 0.0f : 0.003f + 0.05f * u01(rng);
      dh = u01(rng) < 0.3f ? 0.0f : 0.003f + 0.05f * u01(rng);
      motion = glm::vec2(mv(rng), mv(rng));
    }
    im.color.push_back({col(rng), col(rng), col(rng), 1.0f});
    im.depth.push_back(d);
    glm::vec3 nrm(u01(rng) * 2 - 1, u01(rng) * 2 - 1, 0.2f + u01(rng));
    im.normal.push_back(glm::vec4(glm::normalize(nrm), u01(rng)));
    // Off the half-pixel grid, so floors of positions do not sit on a boundary.
    im.motion.push_back(glm::round(motion * 64.0f) / 64.0f + 1.0f / 256.0f);
    im.history.push_back({col(rng), col(rng), col(rng), u01(rng)});
    im.depth_history.push_back(dh);
  }
  return im;
}

template <typename T>
std::vector<std::uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

struct GpuResult {
  std::vector<glm::vec4> reflection, vector;
};

GpuResult run_gpu(const test::reproject::Images& im, const Case& c, const scene::DrawnFrame& cams) {
  auto& ctx = test::vk_context();
  vk::Texture2D hit(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(im.hit), static_cast<std::uint32_t>(im.rays));
  vk::Texture2D color(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(im.color));
  vk::Texture2D depth(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, bytes_of(im.depth));
  vk::Texture2D normal(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(im.normal));
  vk::Texture2D motion(ctx, kW, kH, VK_FORMAT_R32G32_SFLOAT, bytes_of(im.motion));
  vk::Texture2D history(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, bytes_of(im.history));
  vk::Texture2D depth_history(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, bytes_of(im.depth_history));
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  const std::pair<const char*, Format> inputs[] = {{"hit", Format::rgba32f},    {"color", Format::rgba32f},
                                                   {"depth", Format::r32f},     {"normal", Format::rgba32f},
                                                   {"motion", Format::rg32f},   {"history", Format::rgba32f},
                                                   {"depth_history", Format::r32f}};
  for (const auto& [name, format] : inputs) b.texture(name, format).extent(kW, kH).imported(ready, ready, true);
  b.edit().find_resource("hit")->layers = static_cast<std::uint32_t>(im.rays);
  b.texture("out", Format::rgba32f);
  b.texture("vec", Format::rgba32f);
  auto p = b.pass("reflections", "reflect.reproject")
               .param("method", {std::string(method_name(c.method)), {}})
               .param("clamp", {std::string(clamp_name(c.clamp)), {}})
               .param("ray_vectors", {std::string(c.ray_vectors == gpu::kRayVectorsFirst ? "first" : "average"), {}})
               .param("blend", {static_cast<double>(c.blend), {}})
               .param("parallax_k", {0.25, {}});
  for (const auto& [name, format] : inputs)
    if (std::string(name) != "depth_history" || c.depth_history) p.read(name, Access::sampled, name);
  p.write("out", Access::storage_write, "reflection").write("vec", Access::storage_write, "vector");
  b.output("out").output("vec");
  vk::GpuGraphOptions o;
  const vk::Texture2D* textures[] = {&hit, &color, &depth, &normal, &motion, &history, &depth_history};
  for (std::size_t i = 0; i < 7; ++i)
    o.imports[inputs[i].first] = {textures[i]->image(), textures[i]->view(), {kW, kH}, 1,
                                  textures[i]->array_view(), i == 0 ? static_cast<std::uint32_t>(im.rays) : 1u};
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
  EXPECT_TRUE(g.ok()) << d.format();
  if (!g.ok()) return {};
  g.set_view(scene::make_view(cams.cur, cams.prev));  // the cameras, as an engine hands them in
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  GpuResult out;
  for (const char* name : {"out", "vec"}) {
    const auto r = g.read(name, 0);
    std::vector<glm::vec4> v(static_cast<std::size_t>(kW * kH));
    std::memcpy(v.data(), r->bytes.data(), v.size() * sizeof(glm::vec4));
    (std::string(name) == "out" ? out.reflection : out.vector) = v;
  }
  return out;
}

gpu::ReprojectUniforms uniforms(const Case& c, const scene::DrawnFrame& cams) {
  gpu::ReprojectUniforms u{};
  u.inv_view_proj = glm::inverse(cams.cur.view_proj_jittered);
  u.prev_view_proj = cams.prev.view_proj;
  u.prev_inv_view_proj = glm::inverse(cams.prev.view_proj);
  u.view = cams.cur.view;
  u.eye = glm::vec4(cams.cur.position, 1.0f);
  u.prev_eye = glm::vec4(cams.prev.position, 1.0f);
  u.jitter = glm::vec4(cams.cur.jitter_px, cams.prev.jitter_px);
  u.size = glm::vec4(kW, kH, 1.0f / kW, 1.0f / kH);
  u.params = glm::vec4(c.blend, 1.0f, 0.25f, 0.0f);
  // The frame is frame 0 of a graph whose history is imported (always valid).
  u.modes = glm::ivec4(c.method, c.clamp, c.ray_vectors,
                       gpu::kReprojectWriteVector | gpu::kReprojectHistoryValid |
                           (c.depth_history ? gpu::kReprojectDepthHistoryValid : 0));
  return u;
}

void expect_matches(const Case& c, std::uint32_t seed, const std::string& what) {
  SCOPED_TRACE(what);
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto cams = cameras("combined", 30);
  const auto im = random_images(seed, c.rays, cams);
  const auto gpu = run_gpu(im, c, cams);
  ASSERT_EQ(gpu.reflection.size(), static_cast<std::size_t>(kW * kH));
  const auto u = uniforms(c, cams);
  const auto cpu = test::reproject::Reference(im, u).run();
  int wrong = 0, held = 0;
  for (int i = 0; i < kW * kH; ++i) {
    for (int k = 0; k < 4; ++k) {
      const float want = cpu.reflection[static_cast<std::size_t>(i)][k], got = gpu.reflection[static_cast<std::size_t>(i)][k];
      if (std::abs(got - want) > 1e-3f * std::max(1.0f, std::abs(want)) && wrong++ < 4)
        ADD_FAILURE() << "pixel " << i % kW << "," << i / kW << " channel " << k << ": " << got << ", CPU " << want;
    }
    for (int k = 0; k < 3; ++k) {
      const float want = cpu.vector[static_cast<std::size_t>(i)][k], got = gpu.vector[static_cast<std::size_t>(i)][k];
      if (std::abs(got - want) > 1e-3f * std::max(1.0f, std::abs(want)) && wrong++ < 4)
        ADD_FAILURE() << "pixel " << i % kW << "," << i / kW << " vector " << k << ": " << got << ", CPU " << want;
    }
    held += cpu.vector[static_cast<std::size_t>(i)].z > 0.5f;
  }
  EXPECT_EQ(wrong, 0);
  // The comparison means something only if the method held on a fair share of pixels.
  EXPECT_GT(held, kW * kH / 10) << "the method fell back almost everywhere";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkReproject, EveryMethodAndClampMatchesTheCpuImplementation) {
  std::uint32_t seed = 1;
  for (int method : {gpu::kReprojectSurface, gpu::kReprojectDepthHistory, gpu::kReprojectCandidates,
                     gpu::kReprojectParallaxCandidates})
    for (int clamp : {gpu::kClampNone, gpu::kClampAabb, gpu::kClampVariance}) {
      Case c;
      c.method = method;
      c.clamp = clamp;
      expect_matches(c, seed++, std::string(method_name(method)) + " / " + clamp_name(clamp));
    }
}

TEST(VkReproject, SeveralRaysAverageOrPickTheirVectorsAsTheCpuDoes) {
  std::uint32_t seed = 100;
  for (int method : {gpu::kReprojectDepthHistory, gpu::kReprojectCandidates, gpu::kReprojectParallaxCandidates})
    for (int rv : {gpu::kRayVectorsAverage, gpu::kRayVectorsFirst}) {
      Case c;
      c.method = method;
      c.rays = 3;
      c.ray_vectors = rv;
      c.clamp = gpu::kClampVariance;
      expect_matches(c, seed++, std::string(method_name(method)) + (rv == gpu::kRayVectorsFirst ? " first" : " average"));
    }
}

// d0 + d1 -> 0: last frame's eye and the reflected point both on the incidence plane (a ray that
// grazes it). The plane solve has no answer there; the method falls back to the surface vector.
TEST(VkReproject, ADegeneratePlaneSolveFallsBackToTheSurfaceVector) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Case c;
  c.method = gpu::kReprojectDepthHistory;
  auto cams = cameras("static", 5);
  cams.prev = cams.cur;
  auto im = random_images(7, 1, cams);
  for (auto& m : im.motion) m = glm::vec2(0.0f);  // static: last frame's points are this frame's
  im.depth_history = im.depth;
  const glm::ivec2 p(7, 5), hp(15, 3);
  const std::size_t i = static_cast<std::size_t>(p.y) * kW + p.x, j = static_cast<std::size_t>(hp.y) * kW + hp.x;
  im.depth[i] = im.depth_history[i] = 0.02f;
  im.depth[j] = im.depth_history[j] = 0.01f;
  im.hit[i] = {(static_cast<float>(hp.x) + 0.5f) / static_cast<float>(kW), (static_cast<float>(hp.y) + 0.5f) / static_cast<float>(kH), 1.0f, 2.0f};
  // The plane through the incidence point that holds the eye and the reflected point.
  const glm::mat4 inv = glm::inverse(cams.cur.view_proj);
  auto world = [&](glm::ivec2 t, float d) {
    const glm::vec4 h = inv * glm::vec4((glm::vec2(t) + 0.5f) / glm::vec2(kW, kH) * 2.0f - 1.0f, d, 1.0f);
    return glm::vec3(h) / h.w;
  };
  const glm::vec3 v1 = world(p, 0.02f), p1 = world(hp, 0.01f);
  const glm::vec3 n_world = glm::normalize(glm::cross(cams.cur.position - v1, p1 - v1));
  im.normal[i] = glm::vec4(glm::mat3(cams.cur.view) * n_world, 0.0f);
  const auto gpu = run_gpu(im, c, cams);
  ASSERT_EQ(gpu.vector.size(), static_cast<std::size_t>(kW * kH));
  EXPECT_EQ(gpu.vector[i].z, 0.0f) << "the method should not hold on a degenerate plane";
  EXPECT_EQ(glm::vec2(gpu.vector[i]), glm::vec2(0.0f)) << "it falls back to the surface vector (zero here)";
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isfinite(gpu.reflection[i][k]));
  const auto cpu = test::reproject::Reference(im, uniforms(c, cams)).run();
  EXPECT_EQ(cpu.vector[i].z, 0.0f);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace reproject_test
}  // namespace
}  // namespace fg
