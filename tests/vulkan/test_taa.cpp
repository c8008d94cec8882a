// taa against its CPU implementation on random inputs, for every history filter and
// rectification, and its behaviour at the extremes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "framegraph/core/builder.hpp"
#include "framegraph/io/half.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/vk_builtin.hpp"
#include "taa_reference.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace taa_test {

// Not a multiple of the shaders' workgroup size (8x8) in either direction: the groups at the right
// and bottom edges are partly outside the image, and their tiles read texels beyond it.
constexpr int kW = 27, kH = 19;

std::vector<std::uint8_t> halves_of(const std::vector<float>& v) {
  std::vector<std::uint8_t> out(v.size() * 2);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::uint16_t h = io::float_to_half(v[i]);
    std::memcpy(out.data() + 2 * i, &h, 2);
  }
  return out;
}

float rounded(float x) { return io::half_to_float(io::float_to_half(x)); }

// Runs the taa pass once on the given images (imported, so their contents are exactly ours).
std::vector<test::taa::Vec3> run_taa(const test::taa::Images& im, const test::taa::Settings& s) {
  auto& ctx = test::vk_context();
  std::vector<float> color, history, motion;
  for (int i = 0; i < kW * kH; ++i) {
    for (int c = 0; c < 3; ++c) color.push_back(im.color[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)]);
    color.push_back(1.0f);
    for (int c = 0; c < 3; ++c) history.push_back(im.history[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)]);
    history.push_back(1.0f);
    motion.push_back(im.motion[static_cast<std::size_t>(i)][0]);
    motion.push_back(im.motion[static_cast<std::size_t>(i)][1]);
    if (!im.motion_depth.empty()) {
      motion.push_back(im.motion_depth[static_cast<std::size_t>(i)]);
      motion.push_back(0.0f);
    }
  }
  const bool motion4 = !im.motion_depth.empty();
  std::vector<std::uint8_t> depth(im.depth.size() * 4), depth_prev(im.depth.size() * 4);
  std::memcpy(depth.data(), im.depth.data(), depth.size());
  if (!im.depth_history.empty()) std::memcpy(depth_prev.data(), im.depth_history.data(), depth_prev.size());
  vk::Texture2D tc(ctx, kW, kH, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(color));
  vk::Texture2D th(ctx, kW, kH, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(history));
  vk::Texture2D tm(ctx, kW, kH, motion4 ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R16G16_SFLOAT, halves_of(motion));
  vk::Texture2D td(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, depth);
  vk::Texture2D tz(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, depth_prev);

  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  b.texture("cur", Format::rgba16f).extent(kW, kH).imported(ready, ready, true);
  b.texture("hist", Format::rgba16f).extent(kW, kH).imported(ready, ready, true);
  b.texture("mv", motion4 ? Format::rgba16f : Format::rg16f).extent(kW, kH).imported(ready, ready, true);
  b.texture("z", Format::r32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("zh", Format::r32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("out", Format::rgba16f);
  auto p = b.pass("taa", s.fast ? "taa.fast" : "taa");
  if (s.fast) {
    // The schema's range is [0, 0.99] in double; 0.99f widened is a hair above it.
    auto exact = [](float x) { return std::round(static_cast<double>(x) * 1e6) / 1e6; };
    p.param("feedback_min", {exact(s.feedback_min), {}}).param("feedback_max", {exact(s.feedback_max), {}});
  } else {
    p.param("history_filter", {std::string(s.history_filter ? "catmull_rom" : "bilinear"), {}})
        .param("rectification", {std::string(s.rectification == 0   ? "none"
                                             : s.rectification == 1 ? "aabb_clamp"
                                             : s.rectification == 2 ? "aabb_clip"
                                                                    : "variance_clip"),
                                 {}})
        .param("variance_gamma", {static_cast<double>(s.gamma), {}})
        .param("blend", {static_cast<double>(s.blend), {}})
        .param("history_sharpness", {static_cast<double>(s.history_sharpness), {}})
        .param("reconstruction", {std::string(s.reconstruction == 1 ? "unjitter" : "centre"), {}})
        .param("motion_blend", {static_cast<double>(s.motion_blend), {}});
  }
  p.param("luma_weighting", {s.luma, {}})
      .param("dilate_motion", {s.dilate, {}})
      .read("cur", Access::sampled, "color")
      .read("hist", Access::sampled, "history");
  if (s.has_depth) p.read("z", Access::sampled, "depth");
  if (s.has_motion) p.read("mv", Access::sampled, "motion");
  if (s.has_depth_history) p.read("zh", Access::sampled, "depth_history");
  p.param("disocclusion", {static_cast<double>(s.disocclusion), {}});
  p.write("out", Access::storage_write, "color");
  b.output("out");
  vk::GpuGraphOptions o;
  o.imports["cur"] = {tc.image(), tc.view(), {kW, kH}, 1};
  o.imports["hist"] = {th.image(), th.view(), {kW, kH}, 1};
  if (s.has_motion) o.imports["mv"] = {tm.image(), tm.view(), {kW, kH}, 1};
  if (s.has_depth) o.imports["z"] = {td.image(), td.view(), {kW, kH}, 1};
  if (s.has_depth_history) o.imports["zh"] = {tz.image(), tz.view(), {kW, kH}, 1};
  Diagnostics d;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
  EXPECT_TRUE(g.ok()) << d.format();
  if (!g.ok()) return {};
  // The jitter reaches the pass through the frame's view, as an engine hands it in.
  View view;
  view.size = {kW, kH};
  view.jitter_px = {s.jitter[0], s.jitter[1]};
  g.set_view(view);
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  const auto r = g.read("out", 0);
  std::vector<test::taa::Vec3> out;
  for (int i = 0; i < kW * kH; ++i) {
    test::taa::Vec3 v;
    for (int c = 0; c < 3; ++c) {
      std::uint16_t h;
      std::memcpy(&h, r->bytes.data() + (static_cast<std::size_t>(i) * 4 + static_cast<std::size_t>(c)) * 2, 2);
      v[static_cast<std::size_t>(c)] = io::half_to_float(h);
    }
    out.push_back(v);
  }
  return out;
}

test::taa::Images random_images(std::uint32_t seed, float range) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> col(0.0f, range), mv(-3.0f, 3.0f), z(0.0f, 1.0f);
  test::taa::Images im;
  im.w = kW;
  im.h = kH;
  for (int i = 0; i < kW * kH; ++i) {
    im.color.push_back({rounded(col(rng)), rounded(col(rng)), rounded(col(rng))});
    im.history.push_back({rounded(col(rng)), rounded(col(rng)), rounded(col(rng))});
    im.motion.push_back({rounded(mv(rng)), rounded(mv(rng))});
    im.depth.push_back(z(rng));
    // Last frame's depth: mostly the same surface (within 5%), sometimes another one.
    const float now = im.depth.back();
    im.depth_history.push_back(i % 4 == 0 ? z(rng) : now * (1.0f + 0.05f * (z(rng) - 0.5f)));
  }
  return im;
}

// Depth for the disocclusion test: a smooth surface (a plane seen at an angle) with occluders in
// front of it, boxes that move between frames, so that some pixels are disoccluded and most are
// not. Last frame's depth is the same scene with the occluders elsewhere, within 0.2% noise.
// With `motion_depth`, the motion also carries each surface's depth last frame.
test::taa::Images disocclusion_images(std::uint32_t seed, bool motion_depth) {
  auto im = random_images(seed, 4.0f);
  std::mt19937 rng(seed * 7919u);
  std::uniform_real_distribution<float> noise(-0.002f, 0.002f);
  auto plane = [](int x, int y) { return 0.05f + 0.002f * static_cast<float>(x) + 0.001f * static_cast<float>(y); };
  auto occluder = [](int x, int y, int ox) { return x >= ox && x < ox + 6 && y >= 3 && y < 10; };
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * kW + x);
      const auto& mv = im.motion[i];
      const int px = static_cast<int>(std::floor(static_cast<float>(x) + 0.5f + mv[0]));
      const int py = static_cast<int>(std::floor(static_cast<float>(y) + 0.5f + mv[1]));
      im.depth[i] = occluder(x, y, 4) ? 0.5f : plane(x, y);
      im.depth_history[i] = (occluder(x, y, 9) ? 0.5f : plane(x, y)) * (1.0f + noise(rng));
      if (motion_depth)  // the surface's depth last frame: where it came from, on the plane or an occluder
        im.motion_depth.push_back(rounded(occluder(x, y, 4) ? 0.5f : plane(px, py)));
    }
  return im;
}

void expect_matches_cpu(const test::taa::Images& im, const test::taa::Settings& s, const std::string& what) {
  const auto gpu = run_taa(im, s);
  ASSERT_EQ(gpu.size(), static_cast<std::size_t>(kW * kH)) << what;
  double worst = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto want = test::taa::resolve_any(im, s, x, y);
      const auto& got = gpu[static_cast<std::size_t>(y * kW + x)];
      for (int c = 0; c < 3; ++c) {
        const float w = want[static_cast<std::size_t>(c)], g = got[static_cast<std::size_t>(c)];
        const double rel = std::abs(g - w) / std::max(std::abs(w), 1e-2f);
        worst = std::max(worst, rel);
      }
    }
  EXPECT_LT(worst, 1e-3) << what << ": largest relative difference from the CPU resolve";
}

TEST(VkTaa, ResolveMatchesTheCpuImplementationOnRandomInputs) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::uint32_t seed = 1;
  for (int filter : {0, 1})
    for (int rect : {0, 1, 2, 3})
      for (bool luma : {false, true}) {
        test::taa::Settings s;
        s.history_filter = filter;
        s.rectification = rect;
        s.luma = luma;
        expect_matches_cpu(
            random_images(seed++, 4.0f), s,
            "filter " + std::to_string(filter) + " rect " + std::to_string(rect) + " luma " + std::to_string(luma));
      }
  // With last frame's depth: disoccluded history is rejected, and both outcomes occur.
  for (bool motion_depth : {false, true})
    for (int rect : {0, 3}) {
      test::taa::Settings d;
      d.has_depth_history = true;
      d.rectification = rect;
      const auto im = disocclusion_images(seed++, motion_depth);
      int rejected = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          bool r = false;
          test::taa::resolve_any(im, d, x, y, &r);
          rejected += r;
        }
      const std::string what =
          std::string("depth history, ") + (motion_depth ? "motion depth, " : "") + "rect " + std::to_string(rect);
      EXPECT_GT(rejected, kW * kH / 50) << what << ": the inputs should exercise rejection";
      EXPECT_LT(rejected, kW * kH / 2) << what << ": most history should be kept";
      expect_matches_cpu(im, d, what);
    }
  // The motion-adaptive knobs: a sharper history cubic, this frame registered to the pixel's
  // unjittered centre, and more of this frame where resampled history is blurred, with jitter.
  for (float sharpness : {0.0f, 1.0f})
    for (int recon : {0, 1})
      for (float motion_blend : {0.0f, 0.6f}) {
        test::taa::Settings m;
        m.gamma = 3.0f;
        m.history_sharpness = sharpness;
        m.reconstruction = recon;
        m.motion_blend = motion_blend;
        m.jitter = {0.31f, -0.27f};
        expect_matches_cpu(random_images(seed++, 4.0f), m,
                           "sharpness " + std::to_string(sharpness) + " reconstruction " + std::to_string(recon) +
                               " motion_blend " + std::to_string(motion_blend));
      }
  // Without depth (no dilation) and without motion (static camera).
  test::taa::Settings s;
  s.has_depth = false;
  expect_matches_cpu(random_images(seed++, 4.0f), s, "no depth");
  s.has_motion = false;
  expect_matches_cpu(random_images(seed++, 4.0f), s, "no depth, no motion");
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// taa.fast against its CPU resolve: with and without luma weighting, dilation, depth and
// motion, with the depth disocclusion test, and at feedback extremes.
TEST(VkTaa, FastResolveMatchesTheCpuImplementationOnRandomInputs) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::uint32_t seed = 100;
  for (bool luma : {false, true})
    for (bool dilate : {false, true}) {
      test::taa::Settings s;
      s.fast = true;
      s.luma = luma;
      s.dilate = dilate;
      expect_matches_cpu(random_images(seed++, 4.0f), s,
                         "fast, luma " + std::to_string(luma) + " dilate " + std::to_string(dilate));
    }
  test::taa::Settings s;
  s.fast = true;
  // Dark pixels, where the luminance difference is taken relative to its floor of 0.2.
  expect_matches_cpu(random_images(seed++, 0.3f), s, "fast, dark");
  s.has_depth_history = true;
  expect_matches_cpu(disocclusion_images(seed++, true), s, "fast, depth history");
  s.has_depth_history = false;
  s.feedback_min = 0.0f;
  s.feedback_max = 0.99f;
  expect_matches_cpu(random_images(seed++, 4.0f), s, "fast, feedback 0..0.99");
  s.has_depth = false;
  s.has_motion = false;
  expect_matches_cpu(random_images(seed++, 4.0f), s, "fast, no depth, no motion");
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// Flat images: this frame's colour `now`, history `then`, one depth, one motion everywhere.
test::taa::Images flat_images(test::taa::Vec3 now, test::taa::Vec3 then, std::array<float, 2> motion) {
  test::taa::Images im;
  im.w = kW;
  im.h = kH;
  for (int i = 0; i < kW * kH; ++i) {
    im.color.push_back(now);
    im.history.push_back(then);
    im.motion.push_back(motion);
    im.depth.push_back(0.5f);
    im.depth_history.push_back(0.5f);
  }
  return im;
}

float worst_relative(const std::vector<test::taa::Vec3>& got, test::taa::Vec3 want) {
  float worst = got.empty() ? 1.0f : 0.0f;
  for (const auto& v : got)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(v[static_cast<std::size_t>(c)] - want[static_cast<std::size_t>(c)]) /
                                  std::max(std::abs(want[static_cast<std::size_t>(c)]), 1e-2f));
  return worst;
}

// Known answers, independent of the CPU resolve. Zero motion over flat images: `taa` without
// rectification or luma weighting blends exactly (1 - blend) * history + blend * colour with
// either filter (Catmull-Rom at a texel centre is that texel); taa.fast clamps the history to
// the flat neighbourhood, so it returns this frame's colour. Motion pointing off-screen, or not a
// number, rejects the history: the output is this frame's colour.
TEST(VkTaa, KnownAnswersForZeroAndOffScreenMotion) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const test::taa::Vec3 now{rounded(0.8f), rounded(0.4f), rounded(0.2f)},
      then{rounded(0.1f), rounded(0.3f), rounded(0.9f)};
  for (int filter : {0, 1}) {
    test::taa::Settings s;
    s.history_filter = filter;
    s.rectification = 0;
    s.luma = false;
    s.blend = 0.25f;
    const test::taa::Vec3 want{0.75f * then[0] + 0.25f * now[0], 0.75f * then[1] + 0.25f * now[1],
                               0.75f * then[2] + 0.25f * now[2]};
    EXPECT_LT(worst_relative(run_taa(flat_images(now, then, {0, 0}), s), want), 2e-3f) << "filter " << filter;
  }
  test::taa::Settings fast;
  fast.fast = true;
  EXPECT_LT(worst_relative(run_taa(flat_images(now, then, {0, 0}), fast), now), 2e-3f) << "taa.fast";
  for (const std::array<float, 2> away : {std::array<float, 2>{1000.0f, 0.0f}, std::array<float, 2>{0.0f, -1000.0f},
                                          std::array<float, 2>{std::nanf(""), 0.0f}})
    for (bool is_fast : {false, true}) {
      test::taa::Settings s;
      s.fast = is_fast;
      s.rectification = 0;
      EXPECT_LT(worst_relative(run_taa(flat_images(now, then, away), s), now), 2e-3f)
          << (is_fast ? "taa.fast" : "taa") << " motion " << away[0] << "," << away[1];
    }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkTaa, NonFiniteHistoryIsRejectedAndHdrStaysBounded) {
  auto im = random_images(99, 4.0f);
  const float nan = std::nanf("");
  for (int i = 0; i < kW * kH; i += 3) im.history[static_cast<std::size_t>(i)] = {nan, 1.0f, INFINITY};
  im.color[static_cast<std::size_t>(kW * 5 + 7)] = {1e4f, 1e4f, 1e4f};  // a firefly
  for (bool fast : {false, true}) {
    test::taa::Settings s;
    s.fast = fast;
    const auto gpu = run_taa(im, s);
    int non_finite = 0;
    float brightest = 0;
    for (const auto& v : gpu)
      for (float c : v) {
        non_finite += !std::isfinite(c);
        brightest = std::max(brightest, c);
      }
    const std::string what = fast ? "taa.fast" : "taa";
    EXPECT_EQ(non_finite, 0) << what;
    EXPECT_LE(brightest, 1e4f * 1.001f) << what << ": no pixel brighter than the brightest input";
    expect_matches_cpu(im, s, what + ", non-finite history");
  }
}


// taa.upscale with the earlier frames' render-size colour bound (color_history, color_history2,
// color_history3, motion_history and motion_history2): against the upscaler's accumulation
// computed here, on images where every other term is known. This frame and history are flat (so
// this frame's estimate is its colour, and history's resampling returns it), the earlier frames'
// colours are random with non-finite texels, the three motions are uniform and fractional,
// rectification is off and luma weighting too (every step is then linear). On the fourth frame,
// each display pixel must hold (history x kept + this frame x its weight + each earlier frame's
// samples, at their jittered positions in that frame followed back by the motions, x their
// Gaussian weights x that frame's weight) over the weights.
TEST(VkTaaUpscale, EarlierFramesSamplesAreGatheredWhereTheyLieThisFrame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  constexpr int rw = 18, rh = 12, dw = 27, dh = 18;  // render scale 2/3
  const std::array<float, 3> now{0.8f, 0.5f, 0.2f}, then{0.1f, 0.3f, 0.9f};
  const float then_weight = 0.3f;  // history's accumulated weight (its alpha)
  // Motion this frame, last and the frame before (render pixels), and each frame's jitter, frames 0 to 3.
  const std::array<float, 2> motion{0.6f, -0.4f}, last_motion{-0.35f, 0.55f}, last2_motion{0.45f, 0.3f};
  const std::array<std::array<float, 2>, 4> jitters{{{0.3f, -0.2f}, {-0.1f, 0.35f}, {-0.25f, 0.15f}, {0.2f, -0.3f}}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> col(0.0f, 2.0f);
  std::vector<float> cur, last, last2, last3, mv, mv_last, mv_last2, hist;
  for (int i = 0; i < rw * rh; ++i) {
    for (int c = 0; c < 3; ++c) {
      cur.push_back(now[static_cast<std::size_t>(c)]);
      last.push_back(i % 11 == 3 ? (c == 1 ? std::nanf("") : INFINITY) : rounded(col(rng)));
      last2.push_back(i % 13 == 5 ? std::nanf("") : rounded(col(rng)));
      last3.push_back(i % 7 == 2 ? -INFINITY : rounded(col(rng)));
    }
    cur.push_back(1.0f);
    last.push_back(1.0f);
    last2.push_back(1.0f);
    last3.push_back(1.0f);
    mv.insert(mv.end(), motion.begin(), motion.end());
    mv_last.insert(mv_last.end(), last_motion.begin(), last_motion.end());
    mv_last2.insert(mv_last2.end(), last2_motion.begin(), last2_motion.end());
  }
  for (int i = 0; i < dw * dh; ++i) {
    for (int c = 0; c < 3; ++c) hist.push_back(then[static_cast<std::size_t>(c)]);
    hist.push_back(then_weight);
  }
  vk::Texture2D tc(ctx, rw, rh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(cur));
  vk::Texture2D tl(ctx, rw, rh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(last));
  vk::Texture2D tl2(ctx, rw, rh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(last2));
  vk::Texture2D tl3(ctx, rw, rh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(last3));
  vk::Texture2D tm(ctx, rw, rh, VK_FORMAT_R16G16_SFLOAT, halves_of(mv));
  vk::Texture2D tml(ctx, rw, rh, VK_FORMAT_R16G16_SFLOAT, halves_of(mv_last));
  vk::Texture2D tml2(ctx, rw, rh, VK_FORMAT_R16G16_SFLOAT, halves_of(mv_last2));
  vk::Texture2D th(ctx, dw, dh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(hist));
  const float sigma = 0.3f, per = 2.0f / 3.0f;
  auto gaussian = [&](float dx, float dy) { return std::exp(-(dx * dx + dy * dy) / (2.0f * sigma * sigma)); };
  // A frame's samples around `at` (render pixels in it), drawn with `jitter`: their
  // Gaussian-weighted sum and weight, non-finite texels left out.
  auto gather = [&](const std::vector<float>& img, float ax, float ay, const std::array<float, 2>& jitter,
                    std::array<float, 3>& sum, float& weight) {
    const int bx = static_cast<int>(std::floor(ax + jitter[0] - 0.5f)),
              by = static_cast<int>(std::floor(ay + jitter[1] - 0.5f));
    for (int j = -1; j <= 2; ++j)
      for (int i = -1; i <= 2; ++i) {
        const int tx = bx + i, ty = by + j;
        if (tx < 0 || ty < 0 || tx >= rw || ty >= rh) continue;
        const auto at = static_cast<std::size_t>((ty * rw + tx) * 4);
        if (!std::isfinite(img[at]) || !std::isfinite(img[at + 1]) || !std::isfinite(img[at + 2])) continue;
        const float w = gaussian((static_cast<float>(tx) + 0.5f - jitter[0] - ax) / per,
                                 (static_cast<float>(ty) + 0.5f - jitter[1] - ay) / per);
        for (std::size_t c = 0; c < 3; ++c) sum[c] += w * img[at + c];
        weight += w;
      }
  };

  struct Case {
    float previous_weight, before_last_weight, third_back_weight;
  };
  for (const Case k : {Case{1.0f, 0.5f, 0.5f}, Case{0.0f, 0.0f, 0.0f}, Case{1.5f, 1.0f, 0.0f}, Case{0.0f, 0.5f, 1.0f},
                       Case{0.0f, 0.0f, 0.75f}}) {
    const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
    GraphBuilder b({dw, dh});
    for (const char* name : {"cur", "last", "last2", "last3"})
      b.texture(name, Format::rgba16f).extent(rw, rh).imported(ready, ready, true);
    for (const char* name : {"mv", "mv_last", "mv_last2"}) b.texture(name, Format::rg16f).extent(rw, rh).imported(ready, ready, true);
    b.texture("hist", Format::rgba16f).extent(dw, dh).imported(ready, ready, true);
    b.texture("out", Format::rgba16f).extent(dw, dh);
    b.pass("taa", "taa.upscale")
        .param("rectification", {std::string("none"), {}})
        .param("luma_weighting", {false, {}})
        .param("previous_weight", {static_cast<double>(k.previous_weight), {}})
        .param("before_last_weight", {static_cast<double>(k.before_last_weight), {}})
        .param("third_back_weight", {static_cast<double>(k.third_back_weight), {}})
        .read("cur", Access::sampled, "color")
        .read("hist", Access::sampled, "history")
        .read("mv", Access::sampled, "motion")
        .read("last", Access::sampled, "color_history")
        .read("last2", Access::sampled, "color_history2")
        .read("mv_last", Access::sampled, "motion_history")
        .read("last3", Access::sampled, "color_history3")
        .read("mv_last2", Access::sampled, "motion_history2")
        .write("out", Access::storage_write, "color");
    b.output("out");
    vk::GpuGraphOptions o;
    o.imports["cur"] = {tc.image(), tc.view(), {rw, rh}, 1};
    o.imports["last"] = {tl.image(), tl.view(), {rw, rh}, 1};
    o.imports["last2"] = {tl2.image(), tl2.view(), {rw, rh}, 1};
    o.imports["last3"] = {tl3.image(), tl3.view(), {rw, rh}, 1};
    o.imports["mv"] = {tm.image(), tm.view(), {rw, rh}, 1};
    o.imports["mv_last"] = {tml.image(), tml.view(), {rw, rh}, 1};
    o.imports["mv_last2"] = {tml2.image(), tml2.view(), {rw, rh}, 1};
    o.imports["hist"] = {th.image(), th.view(), {dw, dh}, 1};
    Diagnostics d;
    const auto lib = passes::builtin_pass_library();
    vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
    ASSERT_TRUE(g.ok()) << d.format();
    // Four frames: the frame before last's jitter is the one frame 1 was recorded with, three
    // frames back's frame 0's.
    vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 4; ++f) {
      View view;
      view.size = {rw, rh};
      view.jitter_px = jitters[f];
      view.prev_jitter_px = jitters[f > 0 ? f - 1 : 0];
      g.set_view(view);
      run.run_frame(g, f);
    }
    const auto r = g.read("out", 3);
    ASSERT_TRUE(r);

    // Defaults: blend 0.1, motion_blend 0.5; every pixel's history lands 0.9, 0.4 of a display
    // pixel off a centre, so history moves fully there: this frame's share is motion_blend and
    // history keeps at most (1 / 0.5 - 1) x the kernel's integral.
    const std::array<float, 2>& jitter = jitters[3];
    const float cap = 2.0f * 3.14159265f * sigma * sigma;
    float worst = 0.0f, earlier_total = 0.0f;
    for (int y = 0; y < dh; ++y)
      for (int x = 0; x < dw; ++x) {
        const float qx = (static_cast<float>(x) + 0.5f) * per, qy = (static_cast<float>(y) + 0.5f) * per;
        // This frame's weight: its samples' Gaussian weights, gathered as the earlier frames' are.
        std::array<float, 3> unused{0, 0, 0};
        float conf = 0.0f;
        gather(cur, qx, qy, jitter, unused, conf);
        const float hx = static_cast<float>(x) + 0.5f + motion[0] / per,
                    hy = static_cast<float>(y) + 0.5f + motion[1] / per;
        const bool on_screen = hx >= 0.0f && hy >= 0.0f && hx <= dw && hy <= dh;
        std::array<float, 3> want = now;
        if (on_screen) {
          const float px = qx + motion[0], py = qy + motion[1];  // where the pixel was last frame
          std::array<float, 3> s1{0, 0, 0}, s2{0, 0, 0}, s3{0, 0, 0};
          float w1 = 0.0f, w2 = 0.0f, w3 = 0.0f;
          gather(last, px, py, jitters[2], s1, w1);
          gather(last2, px + last_motion[0], py + last_motion[1], jitters[1], s2, w2);
          gather(last3, px + last_motion[0] + last2_motion[0], py + last_motion[1] + last2_motion[1], jitters[0], s3,
                 w3);
          const float pw = w1 * k.previous_weight + w2 * k.before_last_weight + w3 * k.third_back_weight;
          earlier_total += pw;
          const float kept = std::min(then_weight, cap);
          for (std::size_t c = 0; c < 3; ++c)
            want[c] = (then[c] * kept + now[c] * conf + s1[c] * k.previous_weight + s2[c] * k.before_last_weight +
                       s3[c] * k.third_back_weight) /
                      (kept + conf + pw);
        }
        for (std::size_t c = 0; c < 3; ++c) {
          std::uint16_t h;
          std::memcpy(&h, r->bytes.data() + ((static_cast<std::size_t>(y) * dw + static_cast<std::size_t>(x)) * 4 + c) * 2, 2);
          const float got = io::half_to_float(h);
          ASSERT_TRUE(std::isfinite(got)) << "pixel " << x << "," << y;
          worst = std::max(worst, std::abs(got - want[c]) / std::max(std::abs(want[c]), 0.05f));
        }
      }
    EXPECT_LT(worst, 4e-3f) << "previous_weight " << k.previous_weight << ", before_last_weight " << k.before_last_weight
                            << ", third_back_weight " << k.third_back_weight;
    if (k.previous_weight + k.before_last_weight + k.third_back_weight > 0.0f) {
      EXPECT_GT(earlier_total, 0.05f * dw * dh) << "the earlier frames' samples weigh something";
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// taa.upscale at render scale 2/3 (render rw x rh, display dw x dh) on imported colour and
// motion (render size) and history (display size), rectification and luma weighting off, with
// `params`, two frames drawn with `jitter`: frame 1's output, RGBA as floats (empty on failure).
constexpr int kUpRw = 18, kUpRh = 12, kUpDw = 27, kUpDh = 18;
constexpr float kUpPer = 2.0f / 3.0f;  // render pixels per display pixel
constexpr float kUpSigma = 0.3f;       // the Gaussian's default, display pixels
std::vector<float> run_upscaler(const vk::Texture2D& cur, const vk::Texture2D& mv, const vk::Texture2D& hist,
                                const std::vector<std::pair<std::string, ParamValue>>& params,
                                const std::array<float, 2>& jitter) {
  auto& ctx = test::vk_context();
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kUpDw, kUpDh});
  b.texture("cur", Format::rgba16f).extent(kUpRw, kUpRh).imported(ready, ready, true);
  b.texture("mv", Format::rg16f).extent(kUpRw, kUpRh).imported(ready, ready, true);
  b.texture("hist", Format::rgba16f).extent(kUpDw, kUpDh).imported(ready, ready, true);
  b.texture("out", Format::rgba16f).extent(kUpDw, kUpDh);
  auto pass = b.pass("taa", "taa.upscale");
  pass.param("rectification", {std::string("none"), {}}).param("luma_weighting", {false, {}});
  for (const auto& [name, value] : params) pass.param(name, value);
  pass.read("cur", Access::sampled, "color")
      .read("hist", Access::sampled, "history")
      .read("mv", Access::sampled, "motion")
      .write("out", Access::storage_write, "color");
  b.output("out");
  vk::GpuGraphOptions o;
  o.imports["cur"] = {cur.image(), cur.view(), {kUpRw, kUpRh}, 1};
  o.imports["mv"] = {mv.image(), mv.view(), {kUpRw, kUpRh}, 1};
  o.imports["hist"] = {hist.image(), hist.view(), {kUpDw, kUpDh}, 1};
  Diagnostics d;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
  EXPECT_TRUE(g.ok()) << d.format();
  if (!g.ok()) return {};
  vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 2; ++f) {
    View view;
    view.size = {kUpRw, kUpRh};
    view.jitter_px = jitter;
    view.prev_jitter_px = jitter;
    g.set_view(view);
    run.run_frame(g, f);
  }
  const auto r = g.read("out", 1);
  EXPECT_TRUE(r);
  std::vector<float> out;
  if (!r) return out;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kUpDw * kUpDh * 4); ++i) {
    std::uint16_t h;
    std::memcpy(&h, r->bytes.data() + i * 2, 2);
    out.push_back(io::half_to_float(h));
  }
  return out;
}

// The weight of this frame's samples at display pixel (x, y) in run_upscaler's images: the
// Gaussians of the 4x4 render texels' jittered samples around its centre.
float frame_weight_at(int x, int y, const std::array<float, 2>& jitter) {
  const float qx = (static_cast<float>(x) + 0.5f) * kUpPer, qy = (static_cast<float>(y) + 0.5f) * kUpPer;
  const int bx = static_cast<int>(std::floor(qx + jitter[0] - 0.5f)),
            by = static_cast<int>(std::floor(qy + jitter[1] - 0.5f));
  float w = 0.0f;
  for (int j = -1; j <= 2; ++j)
    for (int i = -1; i <= 2; ++i) {
      const int tx = bx + i, ty = by + j;
      if (tx < 0 || ty < 0 || tx >= kUpRw || ty >= kUpRh) continue;
      const float dx = (static_cast<float>(tx) + 0.5f - jitter[0] - qx) / kUpPer,
                  dy = (static_cast<float>(ty) + 0.5f - jitter[1] - qy) / kUpPer;
      w += std::exp(-(dx * dx + dy * dy) / (2.0f * kUpSigma * kUpSigma));
    }
  return w;
}

// Flat colour and uniform motion (render pixels) at run_upscaler's render size.
std::vector<float> flat_texels(const std::vector<float>& texel, int count) {
  std::vector<float> v;
  for (int i = 0; i < count; ++i) v.insert(v.end(), texel.begin(), texel.end());
  return v;
}

// taa.upscale's history cap at rest and moving: a flat frame over a flat history whose weight is
// past any cap, with uniform motion, motion_blend 0 (so the share does not depend on where history
// lands between pixels) and rectification off. Each display pixel must hold (history x cap + this
// frame x its weight) over their sum, the cap (1 / share - 1) x the kernel's integral, the share
// `still_blend` without motion, `blend` from half a display pixel a frame, and between them in
// proportion to the motion.
TEST(VkTaaUpscale, HistoryKeepsStillBlendsCapAtRestAndBlendsMoving) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const std::array<float, 3> now{0.8f, 0.5f, 0.2f}, then{0.1f, 0.3f, 0.9f};
  const float still_blend = 0.05f, blend = 0.1f;
  const std::array<float, 2> jitter{0.15f, -0.2f};
  vk::Texture2D tc(ctx, kUpRw, kUpRh, VK_FORMAT_R16G16B16A16_SFLOAT,
                   halves_of(flat_texels({now[0], now[1], now[2], 1.0f}, kUpRw * kUpRh)));
  vk::Texture2D th(ctx, kUpDw, kUpDh, VK_FORMAT_R16G16B16A16_SFLOAT,
                   halves_of(flat_texels({then[0], then[1], then[2], 1000.0f}, kUpDw * kUpDh)));
  // Motion in display pixels per frame: none, a quarter (half way to blend's), one and a half.
  for (const float speed : {0.0f, 0.25f, 1.5f}) {
    const float mx = rounded(speed * kUpPer * 0.6f), my = rounded(-speed * kUpPer * 0.8f);  // render pixels
    vk::Texture2D tm(ctx, kUpRw, kUpRh, VK_FORMAT_R16G16_SFLOAT, halves_of(flat_texels({mx, my}, kUpRw * kUpRh)));
    const auto out = run_upscaler(tc, tm, th,
                                  {{"motion_blend", {0.0, {}}},
                                   {"blend", {static_cast<double>(blend), {}}},
                                   {"still_blend", {static_cast<double>(still_blend), {}}}},
                                  jitter);
    ASSERT_EQ(out.size(), static_cast<std::size_t>(kUpDw * kUpDh * 4));

    const float moved = std::min(std::hypot(mx, my) / kUpPer / 0.5f, 1.0f);
    const float share = still_blend + (blend - still_blend) * moved;
    const float cap = (1.0f / share - 1.0f) * 2.0f * 3.14159265f * kUpSigma * kUpSigma;
    float worst = 0.0f;
    int kept_pixels = 0;
    for (int y = 0; y < kUpDh; ++y)
      for (int x = 0; x < kUpDw; ++x) {
        const float conf = frame_weight_at(x, y, jitter);
        const float hx = static_cast<float>(x) + 0.5f + mx / kUpPer, hy = static_cast<float>(y) + 0.5f + my / kUpPer;
        std::array<float, 3> want = now;
        if (hx >= 0.0f && hy >= 0.0f && hx <= kUpDw && hy <= kUpDh) {
          ++kept_pixels;
          for (std::size_t c = 0; c < 3; ++c) want[c] = (then[c] * cap + now[c] * conf) / (cap + conf);
        }
        for (std::size_t c = 0; c < 3; ++c) {
          const float got = out[static_cast<std::size_t>((y * kUpDw + x) * 4) + c];
          ASSERT_TRUE(std::isfinite(got)) << "pixel " << x << "," << y;
          worst = std::max(worst, std::abs(got - want[c]) / std::max(std::abs(want[c]), 0.05f));
        }
      }
    EXPECT_LT(worst, 4e-3f) << "motion " << speed << " display pixels a frame";
    EXPECT_GT(kept_pixels, kUpDw * kUpDh / 2) << "most pixels keep history";
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// taa.upscale's history resampling where the pixel moves: a flat frame over a random history
// whose weight is past any cap, with a uniform fractional motion (0.7 display pixels a frame, so
// the cap is blend's), motion_blend 0 and rectification off. With history_filter lanczos3 (the
// default) each display pixel must hold history resampled here by Lanczos 3 over the 6x6 pixels
// around where it was (edges clamped), held within the 2x2 around, blended with this frame by
// their weights; the cubic must give another image.
TEST(VkTaaUpscale, MovedHistoryIsResampledByLanczos3) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const std::array<float, 3> now{0.8f, 0.5f, 0.2f};
  const float blend = 0.1f;
  const std::array<float, 2> jitter{-0.2f, 0.1f};
  const float mx = rounded(0.37f * kUpPer), my = rounded(-0.61f * kUpPer);  // render pixels
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> col(0.0f, 1.0f);
  std::vector<float> hist;
  for (int i = 0; i < kUpDw * kUpDh; ++i)
    hist.insert(hist.end(), {rounded(col(rng)), rounded(col(rng)), rounded(col(rng)), 1000.0f});
  vk::Texture2D tc(ctx, kUpRw, kUpRh, VK_FORMAT_R16G16B16A16_SFLOAT,
                   halves_of(flat_texels({now[0], now[1], now[2], 1.0f}, kUpRw * kUpRh)));
  vk::Texture2D th(ctx, kUpDw, kUpDh, VK_FORMAT_R16G16B16A16_SFLOAT, halves_of(hist));
  vk::Texture2D tm(ctx, kUpRw, kUpRh, VK_FORMAT_R16G16_SFLOAT, halves_of(flat_texels({mx, my}, kUpRw * kUpRh)));
  auto run_with = [&](const std::string& filter) {
    return run_upscaler(tc, tm, th,
                        {{"motion_blend", {0.0, {}}},
                         {"blend", {static_cast<double>(blend), {}}},
                         {"history_filter", {filter, {}}}},
                        jitter);
  };
  const auto lanczos = run_with("lanczos3"), cubic = run_with("cubic");
  ASSERT_EQ(lanczos.size(), static_cast<std::size_t>(kUpDw * kUpDh * 4));
  ASSERT_EQ(cubic.size(), lanczos.size());

  auto l3 = [](float x) {
    x = std::abs(x);
    if (x < 1e-4f) return 1.0f;
    if (x >= 3.0f) return 0.0f;
    const float a = 3.14159265f * x;
    return 3.0f * std::sin(a) * std::sin(a / 3.0f) / (a * a);
  };
  auto hist_at = [&](int x, int y, std::size_t c) {
    x = std::clamp(x, 0, kUpDw - 1);
    y = std::clamp(y, 0, kUpDh - 1);
    return hist[static_cast<std::size_t>((y * kUpDw + x) * 4) + c];
  };
  const float cap = (1.0f / blend - 1.0f) * 2.0f * 3.14159265f * kUpSigma * kUpSigma;
  float worst = 0.0f, apart = 0.0f;
  int kept_pixels = 0;
  for (int y = 0; y < kUpDh; ++y)
    for (int x = 0; x < kUpDw; ++x) {
      const float conf = frame_weight_at(x, y, jitter);
      const float hx = static_cast<float>(x) + 0.5f + mx / kUpPer, hy = static_cast<float>(y) + 0.5f + my / kUpPer;
      std::array<float, 3> want = now;
      if (hx >= 0.0f && hy >= 0.0f && hx <= kUpDw && hy <= kUpDh) {
        ++kept_pixels;
        const int ix = static_cast<int>(std::floor(hx - 0.5f)), iy = static_cast<int>(std::floor(hy - 0.5f));
        const float fx = hx - 0.5f - static_cast<float>(ix), fy = hy - 0.5f - static_cast<float>(iy);
        for (std::size_t c = 0; c < 3; ++c) {
          float sum = 0.0f, wsum = 0.0f, lo = 1e30f, hi = -1e30f;
          for (int j = -2; j <= 3; ++j)
            for (int i = -2; i <= 3; ++i) {
              const float w = l3(static_cast<float>(i) - fx) * l3(static_cast<float>(j) - fy);
              const float v = hist_at(ix + i, iy + j, c);
              sum += w * v;
              wsum += w;
              if ((i == 0 || i == 1) && (j == 0 || j == 1)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
              }
            }
          const float h = std::clamp(sum / wsum, lo, hi);
          want[c] = (h * cap + now[c] * conf) / (cap + conf);
        }
      }
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t at = static_cast<std::size_t>((y * kUpDw + x) * 4) + c;
        ASSERT_TRUE(std::isfinite(lanczos[at])) << "pixel " << x << "," << y;
        worst = std::max(worst, std::abs(lanczos[at] - want[c]) / std::max(std::abs(want[c]), 0.05f));
        apart = std::max(apart, std::abs(cubic[at] - lanczos[at]));
      }
    }
  EXPECT_LT(worst, 4e-3f);
  EXPECT_GT(kept_pixels, kUpDw * kUpDh / 2) << "most pixels keep history";
  EXPECT_GT(apart, 0.02f) << "history_filter: cubic resamples history otherwise";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace taa_test
}  // namespace
}  // namespace fg
