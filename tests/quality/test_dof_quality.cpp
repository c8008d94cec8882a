// Depth of field against the lens-accumulation ground truth in the room at 320x180: the origin
// document's shader as written (dof.naive) against scatter-as-gather (dof.gather) in the band
// around the near object's silhouette, and the signed CoC against abs(coc) where an in-focus
// object stands before a blurred background. Margins are set from what was measured on lavapipe
// (numbers in passes/dof/README.md).
#include <gtest/gtest.h>

#include <map>

#include "framegraph/metrics/metrics.hpp"
#include "passes/dof/study.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

namespace study = passes::dof_study;

constexpr Extent2D kSize{320, 180};
constexpr int kSamples = 256;

const vk::PassLibrary& library() {
  static const vk::PassLibrary lib = passes::builtin_pass_library();
  return lib;
}

const io::Image& truth(const study::Case& c) {
  static std::map<std::string, io::Image> cache;
  auto it = cache.find(c.name);
  if (it != cache.end()) return it->second;
  Diagnostics d;
  auto img = study::reference(test::vk_context(), c, kSize, kSamples, d);
  EXPECT_TRUE(img.has_value()) << d.format();
  return cache[c.name] = img ? *img : io::Image{};
}

struct Measured {
  study::Error error;
  study::Render render;
};

Measured measure(const study::Case& c, const study::Variant& v) {
  Diagnostics d;
  auto r = study::render(test::vk_context(), c, v, kSize, d, library());
  EXPECT_TRUE(r.has_value()) << d.format();
  if (!r) return {};
  const int radius = static_cast<int>(std::ceil(std::abs(c.lens(kSize.width).coc_px(c.near_object_m * 0.5, kSize.width))));
  const auto band = study::silhouette_band(c, r->depth, kSize, std::max(radius, 4));
  Measured m{study::compare(truth(c), r->dof, band), std::move(*r)};
  EXPECT_GT(m.error.band_pixels, 500u) << c.name << ": the band should hold the silhouette";
  EXPECT_EQ(metrics::non_finite(m.render.dof), 0u);
  return m;
}

study::Variant gather(std::map<std::string, ParamValue> p = {}) { return {"dof.gather", "dof.gather", std::move(p)}; }
study::Variant naive(const std::string& coc_sign = "abs", bool spread = false) {
  return {"dof.naive " + coc_sign + (spread ? " spread" : ""), "dof.naive",
          {{"coc_sign", {coc_sign, {}}}, {"spread", {spread, {}}}}};
}

TEST(DofQuality, TheLensReferenceIsSharpAtTheFocusAndBlurredAwayFromIt) {
  // Without depth of field the scene is what the reference shows at the focal plane; away from
  // it the two differ, and the gather closes most of the gap.
  const auto c = *study::find_case("portrait");
  const auto none = measure(c, gather({{"max_coc", {0.0, {}}}}));
  const auto g = measure(c, gather());
  std::printf("[dof] portrait: no blur %.2f dB (band %.2f), gather %.2f dB (band %.2f)\n", none.error.psnr,
              none.error.psnr_band, g.error.psnr, g.error.psnr_band);
  EXPECT_GT(g.error.psnr, none.error.psnr + 8.0);  // measured 39.5 against 29.2
  EXPECT_GT(g.error.psnr_band, none.error.psnr_band + 6.0);  // 32.4 against 24.4
}

TEST(DofQuality, GatherBeatsTheDocumentsShaderAroundTheNearObject) {
  // Measured (band PSNR / FLIP): portrait 32.4 / 0.067 against 17.1 / 0.448; foreground 28.1 /
  // 0.174 against 24.5 / 0.281.
  for (const char* name : {"portrait", "foreground"}) {
    const auto c = *study::find_case(name);
    const auto g = measure(c, gather());
    const auto n = measure(c, naive());
    std::printf("[dof] %s band: gather %.2f dB / FLIP %.4f, naive %.2f dB / FLIP %.4f; whole: %.2f vs %.2f dB\n", name,
                g.error.psnr_band, g.error.flip_band, n.error.psnr_band, n.error.flip_band, g.error.psnr, n.error.psnr);
    EXPECT_GT(g.error.psnr_band, n.error.psnr_band + 2.0) << name;
    EXPECT_LT(g.error.flip_band, n.error.flip_band - 0.05) << name;
  }
}

TEST(DofQuality, TheHaloOfAnInFocusObjectGoesWithTheSpreadTermAndTheSignHelpsThen) {
  // The document's question 3: abs(coc) "doesn't work for focused objects on top of unfocused".
  // Measured on the portrait (band PSNR): abs 17.1, signed 16.7 dB: the sign alone does not remove
  // the halo, because the in-focus object's samples still count where their CoC does not reach.
  // With the spread term both are ~17 dB better, and then the signed CoC is ahead (34.3 against
  // 33.7 dB).
  const auto c = *study::find_case("portrait");
  const auto abs_ = measure(c, naive("abs")), signed_ = measure(c, naive("signed"));
  const auto abs_spread = measure(c, naive("abs", true)), signed_spread = measure(c, naive("signed", true));
  std::printf("[dof] portrait band: abs %.2f, signed %.2f, abs+spread %.2f, signed+spread %.2f dB\n",
              abs_.error.psnr_band, signed_.error.psnr_band, abs_spread.error.psnr_band, signed_spread.error.psnr_band);
  EXPECT_LT(signed_.error.psnr_band, abs_spread.error.psnr_band - 10.0) << "the sign alone leaves the halo";
  EXPECT_LT(abs_.error.psnr_band, abs_spread.error.psnr_band - 10.0);
  EXPECT_GT(signed_spread.error.psnr_band, abs_spread.error.psnr_band + 0.3);
}

TEST(DofQuality, ASignedCocKeepsABlurredForegroundFromBleedingIntoTheBackground) {
  // The reverse case: dof.gather sorting near from far by the CoC's sign against sorting by depth
  // from the tile's closest depth (the document's DepthCmp2, what abs(coc) needs). Measured on the
  // foreground case (band PSNR): 28.1 against 25.6 dB.
  const auto c = *study::find_case("foreground");
  const auto by_sign = measure(c, gather());
  const auto by_depth = measure(c, gather({{"separation", {std::string("tile_depth"), {}}}}));
  std::printf("[dof] foreground band: signed_coc %.2f dB / FLIP %.4f, tile_depth %.2f dB / FLIP %.4f\n",
              by_sign.error.psnr_band, by_sign.error.flip_band, by_depth.error.psnr_band, by_depth.error.flip_band);
  EXPECT_GT(by_sign.error.psnr_band, by_depth.error.psnr_band + 1.5);
  EXPECT_LT(by_sign.error.flip_band, by_depth.error.flip_band);
}

}  // namespace
}  // namespace fg
