// The SSR tracers against exact ray casts of the room's mirror floor, and at the extremes:
// grazing rays, rays that leave the screen or reach the sky, normals facing away, the thinnest
// surfaces, roughness 0 and 1, and 1x1 and 3x3 targets.
#include <gtest/gtest.h>

#include <cmath>

#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/vk/upload.hpp"

#include "ssr_harness.hpp"

namespace fg {
namespace {
namespace ssr_test {

using test::ssr::Pipeline;
using test::ssr::Settings;

// A mirror floor seen without jitter: every reflection ray is the exact mirror direction.
Settings mirror_settings(const std::string& tracer, Extent2D size) {
  Settings s;
  s.size = size;
  s.tracer = tracer;
  s.scene.floor_roughness = 0.0f;
  s.gbuffer_jitter = false;
  s.ssr_jitter = false;
  s.edge_fade = 0.0;
  s.max_steps = 512;
  return s;
}

struct Agreement {
  int masked = 0, found = 0, within = 0;
};

Agreement compare_with_ray_cast(Pipeline& run) {
  const auto depth = run.depth();
  const auto hits = run.rgba("hit");
  const auto want = test::ssr::analytic_mirror_hits(run, depth);
  const glm::vec2 size(static_cast<float>(run.settings().size.width), static_cast<float>(run.settings().size.height));
  Agreement a;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (want[i].pixel.x < 0.0f) continue;
    ++a.masked;
    if (!(hits[i].z > 0.0f)) continue;
    ++a.found;
    const glm::vec2 d = glm::abs(glm::vec2(hits[i]) * size - want[i].pixel);
    a.within += std::max(d.x, d.y) <= 1.0f;

  }
  return a;
}

TEST(VkSsr, MirrorFloorHitsAgreeWithAnExactRayCastForBothTracers) {
  auto& ctx = test::vk_context();
  for (const std::string tracer : {"ssr.linear", "ssr.hiz"}) {
    SCOPED_TRACE(tracer);
    ctx.reset_validation_counts();
    Pipeline run(mirror_settings(tracer, {320, 180}));
    ASSERT_TRUE(run.ok());
    run.frame();
    const auto a = compare_with_ray_cast(run);
    std::printf("%s at 320x180: %d floor pixels whose mirror hit is visible; found %d (%.1f%%), within 1 px %d (%.1f%%)\n",
                tracer.c_str(), a.masked, a.found, 100.0 * a.found / a.masked, a.within, 100.0 * a.within / a.masked);
    ASSERT_GT(a.masked, 5000) << "the room's floor should reflect much of the room";
    EXPECT_GE(a.within, 0.95 * a.masked);
    EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  }
}

// Whether the depth around `pixel` (5x5) is one surface: within 5 % in reverse-Z.
bool smooth_around(const std::vector<float>& depth, Extent2D size, glm::vec2 pixel) {
  const glm::ivec2 c(pixel);
  float lo = 1e30f, hi = 0.0f;
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x) {
      const glm::ivec2 q = glm::clamp(c + glm::ivec2(x, y), glm::ivec2(0),
                                      glm::ivec2(static_cast<int>(size.width) - 1, static_cast<int>(size.height) - 1));
      const float d = depth[static_cast<std::size_t>(q.y) * size.width + static_cast<std::size_t>(q.x)];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  return lo > 0.0f && hi <= lo * 1.05f;
}

// The document's exact method, on a static scene under camera translation: the history position
// it computes for each floor pixel against the planar ground truth, the pixel where last frame's
// camera saw the mirror image of the reflected point. It rebuilds the reflected point from last
// frame's depth, so where that point sits on a silhouette it cannot be exact; the claim is held
// on the pixels whose reflected point lies inside a smooth surface, and the rest are reported.
TEST(VkSsr, DepthHistoryFindsWhereThePlanarMirrorSaysTheHistoryIs) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const std::string camera : {"translating", "dolly", "translating jittered"}) {
    SCOPED_TRACE(camera);
    Settings s = mirror_settings("ssr.linear", {320, 180});
    s.camera = camera.substr(0, camera.find(' '));
    s.gbuffer_jitter = camera.find("jittered") != std::string::npos;
    s.scene.moving_objects = false;
    s.method = "depth_history";
    s.reflection_vector = true;
    Pipeline run(s);
    ASSERT_TRUE(run.ok());
    run.rt().path.amplitude *= 2.0f;  // a fast move: a few pixels a frame
    run.rt().path.angular_frequency *= 8.0f;
    for (int f = 0; f < 8; ++f) run.frame();
    const auto depth = run.depth();
    const auto vectors = run.rgba("vector");
    const auto hits = test::ssr::analytic_mirror_hits(run, depth);
    const auto& cam = run.rt().drawn;
    const glm::mat4 mirror = scene::reflection_matrix(*run.rt().scene.mirror_plane);
    int masked = 0, held = 0, within = 0, smooth = 0, smooth_within = 0;
    double motion = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].pixel.x < 0.0f) continue;
      ++masked;
      if (vectors[i].z < 0.5f) continue;
      ++held;
      // The reflected point, then its mirror image, seen from last frame's camera.
      const glm::vec3 image = glm::vec3(mirror * glm::vec4(hits[i].point, 1.0f));
      const glm::vec3 prev = scene::project_to_pixel(cam.prev.view_proj, image, s.size);
      // From where the point this pixel sampled is without this frame's jitter.
      const glm::vec2 here = glm::vec2(static_cast<float>(i % s.size.width) + 0.5f,
                                       static_cast<float>(i / s.size.width) + 0.5f) - cam.cur.jitter_px;
      const glm::vec2 truth = glm::vec2(prev) - here;
      const bool ok = glm::length(glm::vec2(vectors[i]) - truth) <= 0.5f;
      within += ok;
      motion += glm::length(truth);
      if (smooth_around(depth, s.size, hits[i].pixel)) {
        ++smooth;
        smooth_within += ok;
      }
    }
    std::printf("%s: %d masked floor pixels, the method held on %d; within 0.5 px of the planar truth on %d (%.1f%%); "
                "on the %d whose reflected point is inside a smooth surface %d (%.1f%%); mean motion %.2f px\n",
                camera.c_str(), masked, held, within, 100.0 * within / std::max(held, 1), smooth, smooth_within,
                100.0 * smooth_within / std::max(smooth, 1), motion / std::max(held, 1));
    ASSERT_GT(held, masked * 9 / 10);
    ASSERT_GT(smooth, held * 3 / 4);
    EXPECT_GT(motion / held, 1.0) << "the camera should move the reflection by more than a pixel a frame";
    EXPECT_GE(smooth_within, 0.95 * smooth);
    EXPECT_GE(within, 0.85 * held);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

int non_finite(const std::vector<glm::vec4>& v) {
  int n = 0;
  for (const auto& x : v)
    for (int k = 0; k < 4; ++k) n += !std::isfinite(x[k]);
  return n;
}

// Hits in range: uv in [0, 1], confidence in [0, 1], length >= 0, and nothing non-finite.
void expect_sane_hits(const std::vector<glm::vec4>& hits) {
  int bad = 0;
  for (const auto& h : hits)
    bad += !(h.x >= 0 && h.x <= 1 && h.y >= 0 && h.y <= 1 && h.z >= 0 && h.z <= 1 && h.w >= 0);
  EXPECT_EQ(non_finite(hits), 0);
  EXPECT_EQ(bad, 0);
}

// Mirror rays whose exact first hit is the sky or off the screen are misses, not hits on
// something else; every output is finite; tiny thickness still finds what it finds precisely.
TEST(VkSsr, RaysToTheSkyOrOffTheScreenMissAndThinSurfacesStayPrecise) {
  auto& ctx = test::vk_context();
  for (const std::string tracer : {"ssr.linear", "ssr.hiz"})
    for (const double thickness : {0.1, 0.001}) {
      SCOPED_TRACE(tracer + " thickness " + std::to_string(thickness));
      ctx.reset_validation_counts();
      Settings s = mirror_settings(tracer, {160, 90});
      s.thickness = thickness;
      Pipeline run(s);
      ASSERT_TRUE(run.ok());
      run.frame();
      const auto depth = run.depth();
      const auto hits = run.rgba("hit");
      expect_sane_hits(hits);
      // Floor pixels whose mirror ray finds nothing on screen: the sky or off the screen.
      const auto& cam = run.rt().drawn.cur;
      const glm::mat4 inv = glm::inverse(cam.view_proj_jittered);
      const scene::SceneGeometry geometry(run.rt().scene, cam.seconds);
      int escaping = 0, missed = 0;
      for (std::uint32_t y = 0; y < s.size.height; ++y)
        for (std::uint32_t x = 0; x < s.size.width; ++x) {
          const std::size_t i = std::size_t{y} * s.size.width + x;
          if (!(depth[i] > 0.0f)) continue;
          const glm::vec3 p = scene::unproject(inv, {static_cast<int>(x), static_cast<int>(y)}, depth[i], s.size);
          if (std::abs(p.y) > 0.01f) continue;
          const glm::vec3 dir = glm::reflect(glm::normalize(p - cam.position), glm::vec3(0, 1, 0));
          const auto hit = geometry.raycast(p, dir, 1e-3f, 50.0f);
          bool on_screen = false;
          if (hit) {
            const glm::vec3 q = scene::project_to_pixel(cam.view_proj_jittered, hit->point, s.size);
            on_screen = q.x >= 0 && q.y >= 0 && q.x < static_cast<float>(s.size.width) &&
                        q.y < static_cast<float>(s.size.height) && q.z > 0;
          }
          if (on_screen) continue;
          ++escaping;
          missed += !(hits[i].z > 0.0f);
        }
      const auto a = compare_with_ray_cast(run);
      std::printf("%s thickness %.3f: %d floor rays reach the sky or leave the screen, %d of them missed; hits found "
                  "%d of %d, within 1 px %d\n",
                  tracer.c_str(), thickness, escaping, missed, a.found, a.masked, a.within);
      ASSERT_GT(escaping, 200) << "the room's open top and the screen's edges should take many floor rays";
      EXPECT_GE(missed, 0.97 * escaping);
      EXPECT_GE(a.within, 0.95 * a.found) << "what is found is found precisely";
      EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
    }
}

// A camera at floor height: every floor ray grazes it. Rough surfaces beyond max_roughness get
// no ray; roughness 1 with the cutoff at 1 draws rays over the whole hemisphere. All finite.
TEST(VkSsr, GrazingCameraAndRoughnessExtremesStayFinite) {
  auto& ctx = test::vk_context();
  struct Case {
    std::string name, camera;
    float floor_roughness;
    double max_roughness;
  };
  for (const Case& c : {Case{"grazing mirror", "grazing", 0.0f, 0.6}, Case{"grazing rough", "grazing", 1.0f, 1.0},
                       Case{"rough floor cut off", "static", 1.0f, 0.6}, Case{"rough floor traced", "static", 1.0f, 1.0}})
    for (const std::string tracer : {"ssr.linear", "ssr.hiz"}) {
      SCOPED_TRACE(c.name + " " + tracer);
      ctx.reset_validation_counts();
      Settings s;
      s.size = {96, 54};
      s.tracer = tracer;
      s.camera = c.camera;
      s.scene.floor_roughness = c.floor_roughness;
      s.max_roughness = c.max_roughness;
      s.rays = 2;
      s.method = "candidates";
      s.clamp = "variance";
      Pipeline run(s);
      ASSERT_TRUE(run.ok());
      for (int f = 0; f < 3; ++f) run.frame();
      const auto hits = run.rgba("hit");
      expect_sane_hits(hits);
      EXPECT_EQ(non_finite(run.rgba("reflection")), 0);
      EXPECT_EQ(non_finite(run.rgba("lit")), 0);
      const auto normal = run.rgba("normal");
      int cut = 0, cut_hits = 0;
      for (std::size_t i = 0; i < normal.size(); ++i)
        if (normal[i].w > static_cast<float>(c.max_roughness) + 1e-3f) {
          ++cut;
          cut_hits += hits[i].z > 0.0f;
        }
      EXPECT_EQ(cut_hits, 0) << "surfaces rougher than max_roughness get no ray (" << cut << " such pixels)";
      if (c.name == "rough floor traced") {
        int found = 0;
        for (const auto& h : hits) found += h.z > 0.0f;
        EXPECT_GT(found, static_cast<int>(hits.size()) / 10) << "rough rays still find the room";
      }
      EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
    }
}

// Normals that face away from the camera (seen from behind) get no ray.
TEST(VkSsr, NormalsFacingAwayFromTheCameraGetNoRay) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr std::uint32_t w = 32, h = 24;
  const auto cams = [] {
    Diagnostics d;
    const auto sc = scene::make_builtin_scene("room", d);
    const auto path = scene::camera_path("static", *sc, d);
    scene::DrawnFrame f;
    f.frame = 0;
    f.cur = f.prev = scene::frame_camera(*path, 0, {w, h}, 1.0471976f, 0.1f, 200.0f, false, 1);
    return f;
  }();
  for (const std::string tracer : {"ssr.linear", "ssr.hiz"}) {
    SCOPED_TRACE(tracer);
    // A wall 3 m away whose normals point away from the eye (+z in view space is towards it).
    std::vector<float> depth(w * h, 0.1f / 3.0f);
    std::vector<glm::vec4> normal(w * h, glm::vec4(0.0f, 0.0f, -1.0f, 0.0f));
    std::vector<std::uint8_t> db(depth.size() * 4), nb(normal.size() * 16);
    std::memcpy(db.data(), depth.data(), db.size());
    std::memcpy(nb.data(), normal.data(), nb.size());
    vk::Texture2D dt(ctx, w, h, VK_FORMAT_R32_SFLOAT, db), nt(ctx, w, h, VK_FORMAT_R32G32B32A32_SFLOAT, nb);
    const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
    GraphBuilder b({w, h});
    b.texture("depth", Format::r32f).extent(w, h).imported(ready, ready, true);
    b.texture("normal", Format::rgba32f).extent(w, h).imported(ready, ready, true);
    b.texture("hit", Format::rgba32f);
    const bool hiz = tracer == "ssr.hiz";
    if (hiz) {
      b.texture("hiz", Format::r32f).mips(0);
      b.pass("hiz", "hiz.build").read("depth", Access::sampled, "depth").write("hiz", Access::storage_write, "hiz");
    }
    auto p = b.pass("ssr", tracer).read("depth", Access::sampled, "depth").read("normal", Access::sampled, "normal");
    if (hiz) p.read("hiz", Access::sampled, "hiz");
    p.write("hit", Access::storage_write, "hit");
    b.output("hit");
    vk::GpuGraphOptions o;
    o.imports["depth"] = {dt.image(), dt.view(), {w, h}, 1};
    o.imports["normal"] = {nt.image(), nt.view(), {w, h}, 1};
    Diagnostics d;
    vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
    ASSERT_TRUE(g.ok()) << d.format();
    g.set_view(scene::make_view(cams.cur, cams.prev));  // the cameras, as an engine hands them in
    vk::Runner runner(ctx);
    runner.run_frame(g, 0);
    const auto r = g.read("hit", 0);
    std::vector<glm::vec4> hits(w * h);
    std::memcpy(hits.data(), r->bytes.data(), hits.size() * sizeof(glm::vec4));
    int found = 0;
    for (const auto& x : hits) found += x != glm::vec4(0.0f);
    EXPECT_EQ(found, 0);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// 1x1 and 3x3 targets: the whole reflection pipeline runs, validation-clean and finite.
TEST(VkSsr, TinyTargetsRunAndStayFinite) {
  auto& ctx = test::vk_context();
  for (const Extent2D size : {Extent2D{1, 1}, Extent2D{3, 3}})
    for (const std::string tracer : {"ssr.linear", "ssr.hiz"})
      for (const std::string method : {"surface", "depth_history", "candidates", "parallax_candidates"}) {
        SCOPED_TRACE(std::to_string(size.width) + " " + tracer + " " + method);
        ctx.reset_validation_counts();
        Settings s;
        s.size = size;
        s.tracer = tracer;
        s.method = method;
        s.clamp = "variance";
        s.camera = "combined";
        s.rays = 2;
        Pipeline run(s);
        ASSERT_TRUE(run.ok());
        for (int f = 0; f < 3; ++f) run.frame();
        expect_sane_hits(run.rgba("hit"));
        EXPECT_EQ(non_finite(run.rgba("reflection")), 0);
        EXPECT_EQ(non_finite(run.rgba("lit")), 0);
        EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
      }
}

// On the first frame there is no history: the reflection is this frame's resolve, whatever the
// blend (a pipeline that never blends gives the same image).
TEST(VkSsr, TheFirstFrameIsThisFramesResolve) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Settings s;
  s.method = "depth_history";
  s.clamp = "variance";
  Settings none = s;
  none.blend = 0.0;
  Pipeline a(s), b(none);
  ASSERT_TRUE(a.ok() && b.ok());
  a.frame();
  b.frame();
  const auto ra = a.rgba("reflection"), rb = b.rgba("reflection");
  ASSERT_EQ(ra.size(), rb.size());
  int differ = 0, lit = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    differ += ra[i] != rb[i];
    lit += ra[i].w > 0.0f;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(lit, static_cast<int>(ra.size()) / 10) << "the frame should hold reflections";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// NaN poured into reflection@prev is dropped (history invalid where its footprint is not
// finite) and gone from the output at once.
TEST(VkSsr, NanInReflectionHistoryIsGoneTheNextFrame) {
  auto& ctx = test::vk_context();
  for (const std::string clamp : {"none", "variance"}) {
    SCOPED_TRACE(clamp);
    ctx.reset_validation_counts();
    Settings s;
    s.method = "candidates";
    s.clamp = clamp;
    Pipeline run(s);
    ASSERT_TRUE(run.ok());
    for (int f = 0; f < 6; ++f) run.frame();
    auto& g = run.gpu();
    const auto* img = g.image("reflection", run.last());
    ASSERT_NE(img, nullptr);
    const VkImageLayout layout =
        vk::to_vk(g.plan().barriers.final_layout[static_cast<std::size_t>(g.plan().physical_index("reflection"))]);
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      const VkClearColorValue nan{{std::nanf(""), std::nanf(""), std::nanf(""), std::nanf("")}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &nan, 1, &range);
      vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, layout,
                        VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    });
    EXPECT_GT(non_finite(run.rgba("reflection")), 0) << "the poison should be in place";
    run.frame();
    EXPECT_EQ(non_finite(run.rgba("reflection")), 0);
    EXPECT_EQ(non_finite(run.rgba("lit")), 0);
    run.frame();
    EXPECT_EQ(non_finite(run.rgba("reflection")), 0);
    EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  }
}

// Model only what the scene requires: with every material rougher than SSR's cutoff, the default
// graph runs no SSR, reflection or composite pass, keeps no Hi-Z or reflection history, and
// renders the same image as with every pass forced on (which traces no ray there anyway).
TEST(VkSsr, ARoughRoomSkipsSsrAndRendersTheSameImage) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, d);
  ASSERT_TRUE(g.has_value()) << d.format();
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  scene::SceneOptions rough;
  rough.min_roughness = 0.7f;
  ASSERT_TRUE(scene::apply_scene_options(rt.scene, rough, d));
  rt.path = *scene::camera_path("rotating", rt.scene, d);
  const auto lib = passes::builtin_pass_library();
  struct Result {
    std::vector<std::uint8_t> image;
    std::uint64_t bytes = 0;
  };
  auto render = [&](bool skip, std::unique_ptr<vk::GpuGraph>& out) {
    vk::GpuGraphOptions o;
    o.compile.output_size = Extent2D{160, 90};
    o.runtime = &rt;
    if (skip) o.scene_facts = SceneFacts{scene::smoothest_roughness(rt.scene)};
    out = std::make_unique<vk::GpuGraph>(ctx, *g, lib, o, d);
    EXPECT_TRUE(out->ok()) << d.format();
    Result r;
    if (!out->ok()) return r;
    vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 4; ++f) run.run_frame(*out, f);
    r.image = out->read("ldr", 3)->bytes;
    r.bytes = out->allocated_bytes();
    return r;
  };
  std::unique_ptr<vk::GpuGraph> skipped, forced;
  const Result a = render(true, skipped), b = render(false, forced);
  ASSERT_TRUE(skipped && forced && skipped->ok() && forced->ok());
  std::vector<std::string> names;
  for (const auto& sp : skipped->skipped()) names.push_back(sp.pass);
  EXPECT_EQ(names,
            (std::vector<std::string>{"ssr", "reflections", "probe", "probe_filter", "brdf_lut", "composite"}));
  const auto& plan = skipped->plan();
  for (const char* pass : {"hiz", "ssr", "reflections", "probe", "probe_filter", "brdf_lut", "composite"})
    EXPECT_TRUE(plan.is_culled(pass) || plan.graph.passes.end() == std::find_if(plan.graph.passes.begin(),
                                                                                  plan.graph.passes.end(),
                                                                                  [&](const ResolvedPass& p) {
                                                                                    return p.name == pass;
                                                                                  }))
        << pass << " should not run";
  for (const char* res : {"hiz", "reflection", "reflection@prev", "ssr_hit", "probe", "brdf_lut"}) {
    const Placement* pl = plan.placement(res);
    EXPECT_TRUE(pl == nullptr || pl->size == 0) << res << " should take no memory";
  }
  EXPECT_NE(forced->plan().placement("reflection@prev"), nullptr) << "forced on, the history is kept";
  EXPECT_LT(a.bytes, b.bytes);
  std::printf("rough room: device memory %.2f MiB with skipping, %.2f MiB forced on\n", static_cast<double>(a.bytes) / 1048576.0,
              static_cast<double>(b.bytes) / 1048576.0);
  ASSERT_EQ(a.image.size(), b.image.size());
  int worst = 0;
  for (std::size_t i = 0; i < a.image.size(); ++i) worst = std::max(worst, std::abs(int(a.image[i]) - int(b.image[i])));
  EXPECT_LE(worst, 1) << "the images should agree to one 8-bit step";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace ssr_test
}  // namespace
}  // namespace fg
