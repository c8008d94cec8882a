// scene.gbuffer against analytic values: depth and normal of a known plane at known pixels, and
// motion vectors of a known camera move against the CPU reprojection of the same points.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <sys/wait.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "framegraph/core/builder.hpp"
#include "framegraph/io/half.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace gbuffer_test {

constexpr std::uint32_t kW = 160, kH = 96;

GraphDesc gbuffer_graph(bool jitter, Format motion_format = Format::rg16f) {
  GraphBuilder b({kW, kH});
  b.texture("depth", Format::d32f);
  b.texture("normal", Format::rgba16f);
  b.texture("albedo", Format::rgba8);
  b.texture("motion", motion_format);
  b.pass("gbuffer", "scene.gbuffer")
      .queue(Queue::graphics)
      .param("jitter", {jitter, {}})
      .param("jitter_phases", {std::int64_t{8}, {}})
      .param("object_motion", {true, {}})
      .write("depth", Access::depth_write, "depth")
      .write("normal", Access::color, "normal")
      .write("albedo", Access::color, "albedo")
      .write("motion", Access::color, "motion");
  for (const char* o : {"depth", "normal", "albedo", "motion"}) b.output(o);
  return std::move(b).build();
}

std::vector<float> halves(const vk::Readback& r) {
  std::vector<float> out(r.bytes.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint16_t h;
    std::memcpy(&h, r.bytes.data() + 2 * i, 2);
    out[i] = io::half_to_float(h);
  }
  return out;
}

// The world point the rasteriser sees at pixel centre (x, y): the ray through it under the
// jittered view-projection, met with the plane y = 0.
std::optional<glm::vec3> plane_hit(const scene::FrameCamera& cam, std::uint32_t x, std::uint32_t y) {
  const glm::mat4 inv = glm::inverse(cam.view_proj_jittered);
  const glm::vec2 ndc((static_cast<float>(x) + 0.5f) / kW * 2.0f - 1.0f,
                      (static_cast<float>(y) + 0.5f) / kH * 2.0f - 1.0f);
  glm::vec4 a = inv * glm::vec4(ndc, 1.0f, 1.0f);  // near plane (reverse-Z)
  glm::vec4 b = inv * glm::vec4(ndc, 0.5f, 1.0f);
  const glm::dvec3 p0 = glm::dvec3(a) / static_cast<double>(a.w), p1 = glm::dvec3(b) / static_cast<double>(b.w);
  const glm::dvec3 d = p1 - p0;
  if (std::abs(d.y) < 1e-12) return std::nullopt;
  const double t = -p0.y / d.y;
  if (t <= 0) return std::nullopt;
  return glm::vec3(p0 + t * d);
}

struct Run {
  scene::Runtime rt;
  std::unique_ptr<vk::GpuGraph> graph;
};

std::unique_ptr<Run> make_run(scene::CameraPath path, bool jitter, const std::string& scene_name = "plane",
                              Format motion_format = Format::rg16f) {
  auto run = std::make_unique<Run>();
  Diagnostics d;
  auto sc = scene_name.ends_with(".gltf") ? scene::load_gltf(scene_name, d) : scene::make_builtin_scene(scene_name, d);
  EXPECT_TRUE(sc.has_value()) << d.format();
  if (!sc) return nullptr;
  run->rt.scene = std::move(*sc);
  path.home = run->rt.scene.camera_home;
  run->rt.path = path;
  vk::GpuGraphOptions o;
  o.runtime = &run->rt;
  const auto lib = passes::builtin_pass_library();
  run->graph = std::make_unique<vk::GpuGraph>(test::vk_context(), gbuffer_graph(jitter, motion_format), lib, o, d);
  EXPECT_TRUE(run->graph->ok()) << d.format();
  return run;
}

TEST(VkGBuffer, DepthAndNormalOfAKnownPlaneAtKnownPixels) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  scene::CameraPath still;
  still.name = "static";
  still.kind = scene::CameraPath::Kind::fixed;
  for (bool jitter : {false, true}) {
    SCOPED_TRACE(jitter ? "jittered" : "unjittered");
    auto run = make_run(still, jitter);
    ASSERT_TRUE(run && run->graph->ok());
    vk::Runner runner(ctx);
    const std::uint64_t frame = 3;
    for (std::uint64_t f = 0; f <= frame; ++f) runner.run_frame(*run->graph, f);
    const auto cam = run->rt.camera(frame, {kW, kH}, jitter, 8);
    const auto depth = test::floats_of(*run->graph->read("depth", frame));
    const auto normal = halves(*run->graph->read("normal", frame));
    const glm::vec3 want_n = scene::view_space_normal(cam.view, glm::mat4(1.0f), {0, 1, 0});
    int checked = 0;
    for (std::uint32_t y = kH / 2 + 4; y < kH; y += 7)
      for (std::uint32_t x = 3; x < kW; x += 11) {
        const auto hit = plane_hit(cam, x, y);
        ASSERT_TRUE(hit.has_value()) << x << "," << y;
        const float want = scene::project_to_pixel(cam.view_proj_jittered, *hit, {kW, kH}).z;
        const float got = depth[y * kW + x];
        EXPECT_NEAR(got, want, 2e-6f + 1e-4f * want) << "depth at " << x << "," << y;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(normal[(y * kW + x) * 4 + static_cast<std::uint32_t>(c)], want_n[c], 2e-3f)
              << "normal at " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 40);
    // Above the horizon nothing is drawn: depth stays at the far value.
    EXPECT_EQ(depth[2 * kW + kW / 2], 0.0f);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkGBuffer, MotionOfAKnownCameraMoveMatchesTheCpuReprojection) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const auto kind : {scene::CameraPath::Kind::strafe, scene::CameraPath::Kind::orbit}) {
    scene::CameraPath path;
    path.kind = kind;
    path.name = kind == scene::CameraPath::Kind::strafe ? "translating" : "rotating";
    path.amplitude = 1.5f;
    path.angular_frequency = 2.0f;
    path.angular_speed = 1.0f;
    SCOPED_TRACE(path.name);
    for (bool jitter : {false, true}) {
      auto run = make_run(path, jitter);
      ASSERT_TRUE(run && run->graph->ok());
      vk::Runner runner(ctx);
      const std::uint64_t frame = 5;
      for (std::uint64_t f = 0; f <= frame; ++f) runner.run_frame(*run->graph, f);
      const auto cur = run->rt.camera(frame, {kW, kH}, jitter, 8);
      const auto prev = run->rt.camera(frame - 1, {kW, kH}, jitter, 8);
      const auto motion = halves(*run->graph->read("motion", frame));
      double worst = 0, largest = 0;
      for (std::uint32_t y = kH / 2 + 4; y < kH; y += 5)
        for (std::uint32_t x = 2; x < kW; x += 9) {
          const auto hit = plane_hit(cur, x, y);
          ASSERT_TRUE(hit.has_value());
          const glm::vec2 want =
              scene::motion_px(prev.view_proj, glm::mat4(1.0f), cur.view_proj, glm::mat4(1.0f), *hit, {kW, kH});
          const glm::vec2 got(motion[(y * kW + x) * 2], motion[(y * kW + x) * 2 + 1]);
          worst = std::max(worst, static_cast<double>(glm::length(got - want)));
          largest = std::max(largest, static_cast<double>(glm::length(want)));
        }
      EXPECT_GT(largest, 0.5) << "the camera move should be visible";
      EXPECT_LT(worst, 0.01) << "largest motion error in pixels (jitter " << jitter << ")";
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A four-channel motion target also gets, in its third channel, the reverse-Z depth each surface
// point had last frame: what a temporal pass compares last frame's depth buffer with.
TEST(VkGBuffer, FourChannelMotionCarriesLastFramesDepth) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  scene::CameraPath path;
  path.kind = scene::CameraPath::Kind::orbit;
  path.name = "rotating";
  path.angular_speed = 6.0f;
  auto run = make_run(path, true, "plane", Format::rgba16f);
  ASSERT_TRUE(run && run->graph->ok());
  vk::Runner runner(ctx);
  const std::uint64_t frame = 5;
  for (std::uint64_t f = 0; f <= frame; ++f) runner.run_frame(*run->graph, f);
  const auto cur = run->rt.camera(frame, {kW, kH}, true, 8);
  const auto prev = run->rt.camera(frame - 1, {kW, kH}, true, 8);
  const auto motion = halves(*run->graph->read("motion", frame));
  double worst_motion = 0, worst_depth = 0, largest_change = 0;
  int checked = 0;
  for (std::uint32_t y = kH / 2 + 4; y < kH; y += 5)
    for (std::uint32_t x = 2; x < kW; x += 9) {
      const auto hit = plane_hit(cur, x, y);
      ASSERT_TRUE(hit.has_value());
      const glm::vec2 want_mv =
          scene::motion_px(prev.view_proj, glm::mat4(1.0f), cur.view_proj, glm::mat4(1.0f), *hit, {kW, kH});
      const float want_z = scene::project_to_pixel(prev.view_proj, *hit, {kW, kH}).z;
      const float now_z = scene::project_to_pixel(cur.view_proj, *hit, {kW, kH}).z;
      const float* m = &motion[(y * kW + x) * 4];
      worst_motion = std::max(worst_motion, static_cast<double>(glm::length(glm::vec2(m[0], m[1]) - want_mv)));
      worst_depth = std::max(worst_depth, static_cast<double>(std::abs(m[2] - want_z) / want_z));
      largest_change = std::max(largest_change, static_cast<double>(std::abs(want_z - now_z) / now_z));
      ++checked;
    }
  EXPECT_GT(checked, 40);
  EXPECT_LT(worst_motion, 0.01) << "largest motion error in pixels";
  // fp16 rounding alone is up to 2^-12 relative; the rest is the interpolation of clip z and w
  // (measured 9.2e-4 on lavapipe). Treating this frame's depth as last frame's is off by 1e-1.
  EXPECT_LT(worst_depth, 2e-3) << "largest relative error of last frame's depth";
  EXPECT_GT(largest_change, 5e-3) << "the orbit should change the depth of points between frames";
  std::printf("motion depth: worst relative error %.2e, largest frame-to-frame depth change %.2e\n", worst_depth,
              largest_change);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkGBuffer, GltfFileRendersItsMaterials) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  scene::CameraPath still;
  still.name = "static";
  still.kind = scene::CameraPath::Kind::fixed;
  auto run = make_run(still, false, std::string(FG_SOURCE_DIR) + "/tests/data/gltf/two_boxes.gltf");
  ASSERT_TRUE(run && run->graph->ok());
  vk::Runner runner(ctx);
  runner.run_frame(*run->graph, 0);
  const auto albedo = run->graph->read("albedo", 0);
  const auto depth = test::floats_of(*run->graph->read("depth", 0));
  ASSERT_TRUE(albedo.has_value());
  // The file has a plain red dielectric and a textured metal. Every drawn pixel is one or the
  // other: red with metalness 0, or a colour within the range of the (sRGB-decoded) texture.
  const auto& sc = run->rt.scene;
  ASSERT_EQ(sc.materials.size(), 2u);
  const auto& red = sc.materials[0];
  const auto& metal = sc.materials[1];
  ASSERT_EQ(red.base_color_texture, -1);
  ASSERT_GE(metal.base_color_texture, 0);
  const auto& tex = sc.textures[static_cast<std::size_t>(metal.base_color_texture)];
  auto decode = [](std::uint8_t v) {
    const float c = static_cast<float>(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  float lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i + 3 < tex.rgba8.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], decode(tex.rgba8[i + static_cast<std::size_t>(c)]));
      hi[c] = std::max(hi[c], decode(tex.rgba8[i + static_cast<std::size_t>(c)]));
    }
  int drawn = 0, reds = 0, metals = 0, foreign = 0;
  for (std::uint32_t i = 0; i < kW * kH; ++i) {
    if (depth[i] <= 0.0f) continue;
    ++drawn;
    const std::uint8_t* px = &albedo->bytes[i * 4];
    bool is_red = px[3] == 0;
    for (int c = 0; c < 3; ++c)
      is_red = is_red && std::abs(px[c] - static_cast<int>(std::lround(red.base_color[c] * 255.0f))) <= 1;
    bool in_texture = px[3] > 0;
    for (int c = 0; c < 3; ++c) {
      const float v = static_cast<float>(px[c]) / 255.0f;
      in_texture = in_texture && v >= lo[c] - 2.0f / 255 && v <= hi[c] + 2.0f / 255;
    }
    reds += is_red;
    metals += in_texture;
    foreign += !(is_red || in_texture);
  }
  EXPECT_GT(drawn, static_cast<int>(kW * kH / 50)) << "the camera should frame the boxes";
  EXPECT_EQ(foreign, 0) << "pixels matching neither material";
  EXPECT_GT(reds, 0);
  EXPECT_GT(metals, 0);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// `fg run` with a broken glTF file: a clear error and exit 1, never a crash.
TEST(VkRun, BrokenGltfGivesAClearErrorAndExitOne) {
  for (const char* f :
       {"broken_missing_buffer.gltf", "broken_index_out_of_range.gltf", "broken_non_finite_position.gltf",
        "broken_position_type.gltf", "broken_accessor_out_of_range.gltf"}) {
    SCOPED_TRACE(f);
    const std::string out = ::testing::TempDir() + "fg_run_broken";
    const std::string log = out + ".log";
    const std::string cmd = std::string(FG_BINARY_DIR) + "/fg run " + FG_SOURCE_DIR +
                            "/graphs/default.yaml --size 64x36 --scene " + FG_SOURCE_DIR + "/tests/data/gltf/" + f +
                            " --out " + out + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("error:"), std::string::npos) << text;
    EXPECT_NE(text.find(f), std::string::npos) << "the error should name the file: " << text;
    EXPECT_FALSE(std::filesystem::exists(out + "/report.json"));
  }
}

TEST(VkRun, RendersTheDefaultGraphToPngAndReport) {
  const std::string out = ::testing::TempDir() + "fg_run_default";
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(FG_BINARY_DIR) + "/fg run " + FG_SOURCE_DIR +
                          "/graphs/default.yaml --size 96x54 --frames 3 --validate --out " + out + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/ldr.png"));
  std::ifstream in(out + "/report.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"device\"", "\"gpu_ms\"", "\"aliased_bytes\"", "\"validation\"", "\"bypassed\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  EXPECT_NE(text.find("\"errors\": 0"), std::string::npos) << text;
  EXPECT_NE(text.find("\"bypassed\": []"), std::string::npos) << "every pass of the default graph is real\n" << text;
}

using test::run_fg;

TEST(VkRun, SetAndDumpOverrideParamsAndWriteExr) {
  const std::string out = ::testing::TempDir() + "fg_run_set";
  std::filesystem::remove_all(out);
  const std::string graph = std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml --size 64x36 --out " + out;
  std::string text;
  EXPECT_EQ(run_fg("run " + graph + " --set tonemap.exposure=1.5 --set gbuffer.jitter=false --dump hdr", &text), 0)
      << text;
  EXPECT_TRUE(std::filesystem::exists(out + "/ldr.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/hdr.exr"));
  EXPECT_EQ(run_fg("run " + graph + " --reference ssaa:4", &text), 0) << text;
  EXPECT_TRUE(std::filesystem::exists(out + "/reference.exr"));
  EXPECT_EQ(run_fg("run " + graph + " --reference ssaa:x", &text), 2) << text;
  EXPECT_EQ(run_fg("run " + graph + " --reference ssaa:4:nope", &text), 1) << text;
  EXPECT_EQ(run_fg("run " + graph + " --set taa.blend=5", &text), 1);
  EXPECT_NE(text.find("outside [0.01, 1]"), std::string::npos) << text;
  EXPECT_EQ(run_fg("run " + graph + " --set tonemap.exposur=1", &text), 1);
  EXPECT_NE(text.find("did you mean 'exposure'"), std::string::npos) << text;
  EXPECT_EQ(run_fg("run " + graph + " --set nonsense", &text), 2) << text;
  EXPECT_EQ(run_fg("run " + graph + " --dump nope", &text), 1) << text;
  EXPECT_EQ(run_fg("run " + graph + " --frames 0", &text), 2) << text;
  EXPECT_EQ(run_fg("run " + graph + " --scene nowhere", &text), 1) << text;
  EXPECT_NE(text.find("room"), std::string::npos) << "the error should list the scenes: " << text;
}

TEST(VkRun, TheLensReferenceTakesTheDepthOfFieldPassesLens) {
  const std::string out = ::testing::TempDir() + "fg_run_lens";
  std::filesystem::remove_all(out);
  const std::string dof =
      std::string(FG_SOURCE_DIR) + "/graphs/dof_only.yaml --size 64x36 --camera portrait --out " + out;
  std::string text;
  EXPECT_EQ(run_fg("run " + dof + " --set dof.focus_distance=3.4 --reference lens:16 --dump hdr", &text), 0) << text;
  EXPECT_TRUE(std::filesystem::exists(out + "/reference.exr"));
  std::ifstream in(out + "/report.json");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"method\": \"lens\"", "\"lens_of_pass\": \"dof\"", "\"focus_distance_m\": 3.4", "\"bypassed\": []"})
    EXPECT_NE(report.find(key), std::string::npos) << key << "\n" << report;
  // No depth-of-field pass, no lens; a bad sample count is a usage error; an unknown view is named.
  const std::string taa = std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml --size 64x36 --out " + out;
  EXPECT_EQ(run_fg("run " + taa + " --reference lens:16", &text), 1) << text;
  EXPECT_NE(text.find("depth-of-field pass"), std::string::npos) << text;
  EXPECT_EQ(run_fg("run " + dof + " --reference lens:0", &text), 2) << text;
  EXPECT_EQ(run_fg("run " + taa + " --camera portrat", &text), 1) << text;
  EXPECT_NE(text.find("portrait"), std::string::npos) << "the error should suggest the view: " << text;
  EXPECT_EQ(run_fg("run " + dof + " --set dof.focus_distance=0.02", &text), 1) << text;
  EXPECT_NE(text.find("inside its focal length"), std::string::npos) << text;
}

}  // namespace gbuffer_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace gbuffer_test {

TEST(VkRun, AFailedRunLeavesThePreviousOutputsNotAMix) {
  // The previous run's ldr.png stays when this run cannot write its report (report.json is a
  // directory here): before, the new ldr.png replaced the old one and then the run failed.
  const std::string out = ::testing::TempDir() + "fg_run_no_mix";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out + "/report.json");
  std::ofstream(out + "/ldr.png") << "previous";
  std::string text;
  EXPECT_EQ(run_fg("run " + std::string(FG_SOURCE_DIR) + "/graphs/default.yaml --size 64x36 --out " + out, &text), 1)
      << text;
  EXPECT_NE(text.find("report.json: error: cannot replace it: it is a directory"), std::string::npos) << text;
  std::ifstream in(out + "/ldr.png");
  const std::string ldr((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(ldr, "previous");
  // Nothing else is left behind: no staging folder, no temporary files.
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(out)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"ldr.png", "report.json"}));
  std::filesystem::remove(out + "/report.json");
  EXPECT_EQ(run_fg("run " + std::string(FG_SOURCE_DIR) + "/graphs/default.yaml --size 64x36 --out " + out, &text), 0)
      << text;
  EXPECT_NE(std::filesystem::file_size(out + "/ldr.png"), std::string("previous").size());
  EXPECT_TRUE(std::filesystem::is_regular_file(out + "/report.json"));
}

}  // namespace gbuffer_test
}  // namespace
}  // namespace fg
