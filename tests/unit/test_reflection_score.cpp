// metrics::reflection_scores: the mirror group's numbers (PSNR with misses black, FLIP, coverage,
// covered PSNR) over two masks of a small image pair, against the same numbers worked out here
// step by step (Reinhard, the sRGB curve, the mean square error) from the pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "framegraph/metrics/reflection_score.hpp"

namespace {
namespace reflection_score_test {

using fg::io::Image;

// display_encode written out: Reinhard x / (1 + x), then the sRGB transfer curve.
double encode(double x) {
  const double r = x / (1.0 + x);
  return r <= 0.0031308 ? 12.92 * r : 1.055 * std::pow(r, 1.0 / 2.4) - 0.055;
}

// PSNR (peak 1) over the RGB of `pixels` of two 4-channel images, b's colour divided by its alpha
// when `divide`.
double psnr_by_hand(const Image& a, const Image& b, const std::vector<int>& pixels, bool divide) {
  double sum = 0;
  for (int i : pixels)
    for (int c = 0; c < 3; ++c) {
      const double alpha = divide ? b.pixels[static_cast<std::size_t>(i) * 4 + 3] : 1.0;
      const double d = encode(a.pixels[static_cast<std::size_t>(i) * 4 + c]) -
                       encode(b.pixels[static_cast<std::size_t>(i) * 4 + c] / alpha);
      sum += d * d;
    }
  return 10.0 * std::log10(1.0 / (sum / (3.0 * static_cast<double>(pixels.size()))));
}

// A 4x2 truth and a reflection: pixels 0-2 hit (confidence 1, 0.8, 0.6; the colour premultiplied),
// pixel 3 is a weak hit (0.3), 4-7 miss (black, confidence 0). The present mask is pixels 0-3;
// the whole floor is 0-6 (pixel 7 is not floor).
struct Pair {
  Image truth{4, 2, 4, {}}, test{4, 2, 4, {}};
  std::vector<std::uint8_t> present{1, 1, 1, 1, 0, 0, 0, 0}, floor{1, 1, 1, 1, 1, 1, 1, 0};
  Pair() {
    const float colour[8][3] = {{0.5f, 0.25f, 1.0f}, {2.0f, 0.1f, 0.3f}, {0.05f, 0.6f, 0.9f}, {0.7f, 0.7f, 0.2f},
                                {0.4f, 0.3f, 0.2f},  {1.5f, 1.2f, 0.9f}, {0.2f, 0.9f, 0.1f},  {3.0f, 3.0f, 3.0f}};
    const float found[8][3] = {{0.5f, 0.25f, 1.0f}, {1.8f, 0.1f, 0.35f}, {0.1f, 0.55f, 0.9f}, {0.6f, 0.8f, 0.2f},
                               {0, 0, 0},           {0, 0, 0},           {0, 0, 0},           {0, 0, 0}};
    const float conf[8] = {1.0f, 0.8f, 0.6f, 0.3f, 0, 0, 0, 0};
    for (int i = 0; i < 8; ++i) {
      truth.pixels.insert(truth.pixels.end(), {colour[i][0], colour[i][1], colour[i][2], 1.0f});
      test.pixels.insert(test.pixels.end(),
                         {found[i][0] * conf[i], found[i][1] * conf[i], found[i][2] * conf[i], conf[i]});
    }
  }
};

TEST(ReflectionScore, EachMaskScoresWhatItsPixelsGiveByHand) {
  const Pair p;
  const auto s = fg::metrics::reflection_scores(p.truth, p.test, {p.present, p.floor}, 0.5);
  ASSERT_EQ(s.size(), 2u);
  // The present mask: 4 of 8 pixels; 0-2 confident.
  EXPECT_DOUBLE_EQ(s[0].pixel_share, 0.5);
  EXPECT_NEAR(s[0].psnr, psnr_by_hand(p.truth, p.test, {0, 1, 2, 3}, false), 1e-4);
  EXPECT_DOUBLE_EQ(s[0].coverage, 0.75);
  EXPECT_NEAR(s[0].covered_psnr, psnr_by_hand(p.truth, p.test, {0, 1, 2}, true), 1e-4);
  // The whole floor: 7 of 8; the misses count black, so its PSNR is lower.
  EXPECT_DOUBLE_EQ(s[1].pixel_share, 7.0 / 8.0);
  EXPECT_NEAR(s[1].psnr, psnr_by_hand(p.truth, p.test, {0, 1, 2, 3, 4, 5, 6}, false), 1e-4);
  EXPECT_LT(s[1].psnr, s[0].psnr - 1.0);
  EXPECT_DOUBLE_EQ(s[1].coverage, 3.0 / 7.0);
  EXPECT_NEAR(s[1].covered_psnr, s[0].covered_psnr, 1e-9) << "the same confident pixels";
  // FLIP: an error in [0, 1], larger over the floor, whose extra pixels are all misses.
  for (const auto& r : s) {
    EXPECT_GT(r.flip, 0.0);
    EXPECT_LE(r.flip, 1.0);
  }
  EXPECT_GT(s[1].flip, s[0].flip);
  EXPECT_NEAR(s[1].covered_flip, s[0].covered_flip, 1e-9);
}

TEST(ReflectionScore, AnEmptyMaskOrAMismatchIsNaNNotAPlausibleNumber) {
  const Pair p;
  const std::vector<std::uint8_t> none(8, 0), short_mask(5, 1);
  const auto s = fg::metrics::reflection_scores(p.truth, p.test, {none, short_mask}, 0.5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].pixel_share, 0.0);
  EXPECT_TRUE(std::isnan(s[0].psnr) && std::isnan(s[0].coverage) && std::isnan(s[0].covered_psnr));
  EXPECT_TRUE(std::isnan(s[1].pixel_share) && std::isnan(s[1].psnr) && std::isnan(s[1].flip));
  Image small = p.truth;
  small.width = 2;
  small.pixels.resize(2 * 2 * 4);
  const auto m = fg::metrics::reflection_scores(small, p.test, {p.present}, 0.5);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(std::isnan(m[0].psnr) && std::isnan(m[0].pixel_share));
}

}  // namespace reflection_score_test
}  // namespace
