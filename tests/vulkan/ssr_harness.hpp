#pragma once
// Shared by the SSR tests: the room's reflection pipeline declared in code with the knobs a test
// turns, run on the device, and the images a test compares (hits, reflection, depth, the lit
// frame), plus the CPU ground truths: analytic mirror hits and the planar mirror reference.

#include <glm/glm.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/scene/reference.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg::test::ssr {

/// The knobs of the room's reflection pipeline.
struct Settings {
  Extent2D size{160, 90};
  std::string camera = "static";
  scene::SceneOptions scene;
  bool gbuffer_jitter = true;
  std::string tracer = "ssr.linear";  ///< or ssr.hiz
  int rays = 1;
  bool ssr_jitter = true;
  int max_steps = 256;                ///< max_steps or max_iterations
  double stride = 1.0;
  double thickness = 0.1;
  double edge_fade = 0.1;
  double max_roughness = 0.6;
  std::string method = "surface";
  std::string clamp = "none";
  std::string ray_vectors = "average";
  double blend = 0.9;
  bool reflection_vector = false;  ///< also write reflect.reproject's `vector` output
};

/// gbuffer -> lighting -> [hiz] -> ssr -> reflections -> composite, every resource an output so
/// that a test can read any of them after the frame.
inline GraphDesc pipeline(const Settings& s) {
  GraphBuilder b(s.size);
  b.texture("depth", Format::d32f).history();
  b.texture("normal", Format::rgba16f);
  b.texture("albedo", Format::rgba8);
  b.texture("motion", Format::rgba16f);
  b.texture("hdr", Format::rgba16f);
  b.texture("hit", Format::rgba32f).layers(static_cast<std::uint32_t>(s.rays));
  b.texture("reflection", Format::rgba32f).history();
  b.texture("vector", Format::rgba32f);
  b.texture("lit", Format::rgba16f);
  b.pass("gbuffer", "scene.gbuffer")
      .queue(Queue::graphics)
      .param("jitter", {s.gbuffer_jitter, {}})
      .write("depth", Access::depth_write, "depth")
      .write("normal", Access::color, "normal")
      .write("albedo", Access::color, "albedo")
      .write("motion", Access::color, "motion");
  b.pass("lighting", "scene.lighting")
      .read("depth", Access::sampled, "depth")
      .read("normal", Access::sampled, "normal")
      .read("albedo", Access::sampled, "albedo")
      .write("hdr", Access::storage_write, "color");
  const bool hiz = s.tracer == "ssr.hiz";
  if (hiz) {
    b.texture("hiz", Format::r32f).mips(0);
    b.pass("hiz", "hiz.build").read("depth", Access::sampled, "depth").write("hiz", Access::storage_write, "hiz");
  }
  auto t = b.pass("ssr", s.tracer)
               .param("rays_per_pixel", {std::int64_t{s.rays}, {}})
               .param("jitter", {s.ssr_jitter, {}})
               .param(hiz ? "max_iterations" : "max_steps", {std::int64_t{s.max_steps}, {}})
               .param("thickness", {s.thickness, {}})
               .param("edge_fade", {s.edge_fade, {}})
               .param("max_roughness", {s.max_roughness, {}})
               .read("depth", Access::sampled, "depth")
               .read("normal", Access::sampled, "normal");
  if (hiz) t.read("hiz", Access::sampled, "hiz");
  else t.param("stride", {s.stride, {}});
  t.write("hit", Access::storage_write, "hit");
  auto r = b.pass("reflections", "reflect.reproject")
               .param("method", {s.method, {}})
               .param("clamp", {s.clamp, {}})
               .param("ray_vectors", {s.ray_vectors, {}})
               .param("blend", {s.blend, {}})
               .read("hit", Access::sampled, "hit")
               .read("hdr", Access::sampled, "color")
               .read("depth", Access::sampled, "depth")
               .read("normal", Access::sampled, "normal")
               .read("motion", Access::sampled, "motion")
               .read_prev("reflection", Access::sampled, "history");
  if (s.method == "depth_history") r.read_prev("depth", Access::sampled, "depth_history");
  r.write("reflection", Access::storage_write, "reflection");
  if (s.reflection_vector) r.write("vector", Access::storage_write, "vector");
  b.pass("composite", "composite")
      .read("hdr", Access::sampled, "color")
      .read("reflection", Access::sampled, "reflection")
      .read("normal", Access::sampled, "normal")
      .read("albedo", Access::sampled, "albedo")
      .write("lit", Access::storage_write, "color");
  for (const char* o : {"depth", "normal", "hdr", "hit", "reflection", "lit"}) b.output(o);
  if (s.reflection_vector) b.output("vector");
  return std::move(b).build();
}

/// The room with the settings' scene options and camera path.
inline scene::Runtime runtime(const Settings& s) {
  Diagnostics d;
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  scene::apply_scene_options(rt.scene, s.scene, d);
  rt.path = *scene::camera_path(s.camera, rt.scene, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return rt;
}

/// A pipeline on the device with its runtime; frames are run in order.
struct Pipeline {
  Settings settings;
  GraphDesc graph;
  scene::Runtime rt;
  std::unique_ptr<vk::GpuGraph> gpu;
  std::unique_ptr<vk::Runner> runner;
  std::uint64_t next = 0;

  explicit Pipeline(const Settings& s) : settings(s), graph(pipeline(s)), rt(runtime(s)) {
    vk::GpuGraphOptions o;
    o.compile.output_size = s.size;
    o.user = &rt;
    Diagnostics d;
    gpu = std::make_unique<vk::GpuGraph>(vk_context(), graph, passes::builtin_pass_library(), o, d);
    EXPECT_TRUE(gpu->ok()) << d.format();
    runner = std::make_unique<vk::Runner>(vk_context());
  }
  bool ok() const { return gpu && gpu->ok(); }
  void frame() { runner->run_frame(*gpu, next++); }
  std::uint64_t last() const { return next - 1; }
  /// Four floats per texel (rgba16f and rgba32f resources), layer 0.
  std::vector<glm::vec4> rgba(const std::string& name) const {
    const auto r = gpu->read(name, last());
    std::vector<glm::vec4> out;
    if (!r) return out;
    const std::size_t n = std::size_t{r->extent.width} * r->extent.height;
    out.resize(n);
    if (r->format == Format::rgba32f) {
      std::memcpy(out.data(), r->bytes.data(), n * sizeof(glm::vec4));
    } else {
      const auto img = passes::hdr_image(*r);
      for (std::size_t i = 0; i < n; ++i)
        out[i] = {img.pixels[4 * i], img.pixels[4 * i + 1], img.pixels[4 * i + 2], img.pixels[4 * i + 3]};
    }
    return out;
  }
  std::vector<float> depth() const {
    const auto r = gpu->read("depth", last());
    std::vector<float> out(r ? r->bytes.size() / 4 : 0);
    if (r) std::memcpy(out.data(), r->bytes.data(), r->bytes.size());
    return out;
  }
};

/// Where a perfect mirror floor's reflection ray from a pixel hits, by an exact CPU ray cast.
struct MirrorHit {
  glm::vec2 pixel{-1.0f};  ///< in this frame (continuous); x < 0: not on the floor, or hidden, or off screen
  glm::vec3 point{0.0f};   ///< world space
};

/// The exact mirror hits of this frame's floor pixels, cast against the scene's triangles: for
/// the pixels on the floor whose hit is on screen and visible to the camera.
inline std::vector<MirrorHit> analytic_mirror_hits(const Pipeline& run, const std::vector<float>& depth) {
  const Extent2D size = run.settings.size;
  const scene::FrameCamera& cam = run.rt.drawn.cur;
  const glm::mat4 inv = glm::inverse(cam.view_proj_jittered);
  const scene::SceneGeometry geometry(run.rt.scene, cam.seconds);
  const glm::vec4 plane = *run.rt.scene.mirror_plane;
  const glm::vec3 n(plane);
  std::vector<MirrorHit> out(depth.size());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t{y} * size.width + x;
      if (!(depth[i] > 0.0f)) continue;
      const glm::vec3 p = scene::unproject(inv, {static_cast<int>(x), static_cast<int>(y)}, depth[i], size);
      if (std::abs(glm::dot(n, p) + plane.w) > 0.01f) continue;
      const glm::vec3 dir = glm::reflect(glm::normalize(p - cam.position), n);
      const auto hit = geometry.raycast(p, dir, 1e-3f, 50.0f);
      if (!hit) continue;
      const glm::vec3 q = scene::project_to_pixel(cam.view_proj_jittered, hit->point, size);
      if (!(q.x >= 0 && q.y >= 0 && q.x < static_cast<float>(size.width) && q.y < static_cast<float>(size.height)))
        continue;
      const std::size_t j = std::size_t(q.y) * size.width + std::size_t(q.x);
      const float seen = scene::linearize_depth(depth[j], cam.near, cam.far);
      const float want = scene::linearize_depth(q.z, cam.near, cam.far);
      if (std::abs(seen - want) > 0.02f * want + 0.02f) continue;  // hidden from the camera: SSR cannot see it
      out[i] = {glm::vec2(q), hit->point};
    }
  return out;
}

}  // namespace fg::test::ssr
