// fg::metrics: PSNR, SSIM, FLIP, HDR-FLIP, temporal instability, and `fg compare`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"

namespace {
namespace metrics_test {


using fg::io::Image;

Image uniform(std::uint32_t w, std::uint32_t h, float r, float g, float b) {
  Image img{w, h, 3, {}};
  for (std::uint32_t i = 0; i < w * h; ++i) img.pixels.insert(img.pixels.end(), {r, g, b});
  return img;
}

Image noise(std::uint32_t w, std::uint32_t h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  Image img{w, h, 3, std::vector<float>(static_cast<std::size_t>(w) * h * 3)};
  for (float& v : img.pixels) v = dist(rng);
  return img;
}

// --- an independent, step-by-step evaluation of FLIP for two uniform colours --------------------
// With no spatial structure the CSF filters (normalised kernels, replicated borders) leave each
// colour unchanged and both feature detectors respond with 0, so FLIP = compressed HyAB distance.

double decode_srgb(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

std::array<double, 3> lab_hunt_of_linear(double r, double g, double b) {
  const double X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double Xn = 0.4124564 + 0.3575761 + 0.1804375;  // white = linear (1, 1, 1)
  const double Yn = 0.2126729 + 0.7151522 + 0.0721750;
  const double Zn = 0.0193339 + 0.1191920 + 0.9503041;
  auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
  const double L = 116.0 * f(Y / Yn) - 16.0;
  const double a = 500.0 * (f(X / Xn) - f(Y / Yn));
  const double bb = 200.0 * (f(Y / Yn) - f(Z / Zn));
  return {L, L / 100.0 * a, L / 100.0 * bb};  // Hunt adjustment
}

double hyab_distance(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return std::fabs(p[0] - q[0]) + std::sqrt((p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

double expected_uniform_flip(std::array<double, 3> ref_srgb, std::array<double, 3> test_srgb) {
  const auto ref = lab_hunt_of_linear(decode_srgb(ref_srgb[0]), decode_srgb(ref_srgb[1]), decode_srgb(ref_srgb[2]));
  const auto tst = lab_hunt_of_linear(decode_srgb(test_srgb[0]), decode_srgb(test_srgb[1]), decode_srgb(test_srgb[2]));
  const double qc = 0.7, pc = 0.4, pt = 0.95;
  const double cmax = std::pow(hyab_distance(lab_hunt_of_linear(0, 1, 0), lab_hunt_of_linear(0, 0, 1)), qc);
  const double e = std::pow(hyab_distance(ref, tst), qc);
  if (e < pc * cmax) return pt / (pc * cmax) * e;
  return pt + (e - pc * cmax) / (cmax - pc * cmax) * (1.0 - pt);
}


TEST(MetricsPsnr, IdenticalImagesAreInfinite) {
  const Image a = noise(16, 12, 1);
  EXPECT_EQ(fg::metrics::psnr(a, a), std::numeric_limits<double>::infinity());
}

TEST(MetricsPsnr, UniformOffsetMatchesClosedForm) {
  const float d = 0.125f;  // exact in float
  const Image a = uniform(8, 8, 0.25f, 0.5f, 0.5f);
  const Image b = uniform(8, 8, 0.25f + d, 0.5f - d, 0.5f + d);
  EXPECT_NEAR(fg::metrics::psnr(a, b), 10.0 * std::log10(1.0 / (d * d)), 1e-9);
  EXPECT_NEAR(fg::metrics::psnr(a, b, 2.0), 10.0 * std::log10(4.0 / (d * d)), 1e-9);
}

TEST(MetricsPsnr, IgnoresAlphaAndRejectsMismatch) {
  Image a{4, 4, 4, std::vector<float>(64, 0.5f)};
  Image b = a;
  for (std::size_t i = 3; i < b.pixels.size(); i += 4) b.pixels[i] = 0.0f;  // alpha only
  EXPECT_EQ(fg::metrics::psnr(a, b), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(fg::metrics::psnr(a, uniform(4, 5, 0, 0, 0))));
}

TEST(MetricsSsim, IdenticalImagesGiveOne) {
  const Image a = noise(32, 24, 2);
  EXPECT_NEAR(fg::metrics::ssim(a, a), 1.0, 1e-12);
}

TEST(MetricsSsim, ConstantImagesMatchClosedForm) {
  // Zero variance: SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1), C1 = (K1 L)^2.
  const double c1 = 0.01 * 0.01;
  const Image a = uniform(20, 16, 0.3f, 0.3f, 0.3f);
  const Image b = uniform(20, 16, 0.5f, 0.5f, 0.5f);
  const double x = 0.3f, y = 0.5f;  // the stored float values
  const double expected = (2 * x * y + c1) / (x * x + y * y + c1);
  EXPECT_NEAR(fg::metrics::ssim(a, b), expected, 1e-9);
}

TEST(MetricsSsim, ClampsToUnitRange) {
  // Values above 1 are clamped before SSIM, so 1.0 and 3.0 are the same image.
  EXPECT_NEAR(fg::metrics::ssim(uniform(12, 12, 1, 1, 1), uniform(12, 12, 3, 3, 3)), 1.0, 1e-12);
}

TEST(MetricsSsim, SymmetricAndBelowOneForNoise) {
  const Image a = noise(40, 30, 3);
  const Image b = noise(40, 30, 4);
  const double ab = fg::metrics::ssim(a, b);
  EXPECT_NEAR(ab, fg::metrics::ssim(b, a), 1e-12);
  EXPECT_LT(ab, 0.5);
  EXPECT_GT(ab, -1.0);
}

TEST(MetricsSsim, SmallImagesUseASmallerWindow) {
  const Image a = noise(6, 9, 5);  // window 5x5
  const Image b = noise(6, 9, 6);
  const double v = fg::metrics::ssim(a, b);
  EXPECT_TRUE(std::isfinite(v));
  EXPECT_LT(v, 1.0);
  EXPECT_NEAR(fg::metrics::ssim(a, a), 1.0, 1e-12);
  EXPECT_NEAR(fg::metrics::ssim(uniform(1, 1, 0.2f, 0.2f, 0.2f), uniform(1, 1, 0.2f, 0.2f, 0.2f)), 1.0, 1e-12);
}

TEST(MetricsFlip, IdenticalImagesGiveZero) {
  const Image a = noise(32, 32, 7);
  Image map;
  EXPECT_EQ(fg::metrics::flip(a, a, 67.0, &map), 0.0);
  ASSERT_EQ(map.width, 32u);
  ASSERT_EQ(map.height, 32u);
  ASSERT_EQ(map.channels, 1u);
  for (float v : map.pixels) EXPECT_EQ(v, 0.0f);
}

TEST(MetricsFlip, UniformColoursGiveCompressedHyab) {
  const std::array<std::array<double, 3>, 4> refs{{{0.2, 0.4, 0.6}, {0.0, 0.0, 0.0}, {0.9, 0.1, 0.1}, {0.5, 0.5, 0.5}}};
  const std::array<std::array<double, 3>, 4> tests{{{0.3, 0.4, 0.5}, {1.0, 1.0, 1.0}, {0.1, 0.8, 0.2}, {0.52, 0.5, 0.5}}};
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const auto& r = refs[i];
    const auto& t = tests[i];
    const Image a = uniform(24, 20, static_cast<float>(r[0]), static_cast<float>(r[1]), static_cast<float>(r[2]));
    const Image b = uniform(24, 20, static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]));
    const std::array<double, 3> rf{a.pixels[0], a.pixels[1], a.pixels[2]};
    const std::array<double, 3> tf{b.pixels[0], b.pixels[1], b.pixels[2]};
    const double expected = expected_uniform_flip(rf, tf);
    Image map;
    EXPECT_NEAR(fg::metrics::flip(a, b, 67.0, &map), expected, 1e-6) << "pair " << i;
    for (float v : map.pixels) ASSERT_NEAR(v, expected, 1e-5) << "pair " << i;
  }
  // Black against white is above the compression breakpoint, so in (pt, 1].
  const double bw = fg::metrics::flip(uniform(8, 8, 0, 0, 0), uniform(8, 8, 1, 1, 1));
  EXPECT_GT(bw, 0.95);
  EXPECT_LE(bw, 1.0);
}

TEST(MetricsFlip, IncreasesWithColourDifference) {
  const Image ref = uniform(16, 16, 0.5f, 0.5f, 0.5f);
  double previous = 0.0;
  for (float d : {0.02f, 0.05f, 0.1f, 0.2f, 0.4f}) {
    const double e = fg::metrics::flip(ref, uniform(16, 16, 0.5f + d, 0.5f, 0.5f - d));
    EXPECT_GT(e, previous) << "d = " << d;
    previous = e;
  }
}

TEST(MetricsFlip, StructuredDifferenceStaysInRange) {
  const Image a = noise(32, 32, 8);
  Image b = a;
  for (float& v : b.pixels) v = 0.5f * v + 0.25f;  // lower contrast: edges differ
  Image map;
  const double e = fg::metrics::flip(a, b, 30.0, &map);
  EXPECT_GT(e, 0.0);
  EXPECT_LE(e, 1.0);
  for (float v : map.pixels) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  EXPECT_TRUE(std::isnan(fg::metrics::flip(a, b, 0.0)));
}

// --- banded evaluation (issue 32: fg compare's memory per pixel) ----------------------------------
// FLIP and SSIM run band by band of rows so their working set stays bounded. A band's halo covers
// every filter's reach, so the result must equal what one pass over the image gives: checked on an
// image of three bands against crops small enough for one.

Image rows(const Image& image, std::uint32_t first, std::uint32_t last) {
  const std::size_t row = static_cast<std::size_t>(image.width) * image.channels;
  return Image{image.width, last - first, image.channels,
               std::vector<float>(image.pixels.begin() + static_cast<std::ptrdiff_t>(first * row),
                                  image.pixels.begin() + static_cast<std::ptrdiff_t>(last * row))};
}

TEST(MetricsBanded, FlipAcrossBandEdgesEqualsOnePass) {
  // 2048 wide: 256 rows a band, so rows 255 and 256 lie in different bands. The crop of rows
  // 200..300 is one band; its rows 240..300 are further than any filter reaches (10 rows at 67
  // ppd) from its one cut edge, so they must come out bit for bit as in the whole image.
  const Image a = noise(2048, 300, 21), b = noise(2048, 300, 22);
  Image whole, crop;
  fg::metrics::flip(a, b, 67.0, &whole);
  fg::metrics::flip(rows(a, 200, 300), rows(b, 200, 300), 67.0, &crop);
  for (std::uint32_t y = 240; y < 300; ++y)
    for (std::uint32_t x = 0; x < 2048; x += 3)
      ASSERT_EQ(whole.pixels[y * 2048 + x], crop.pixels[(y - 200) * 2048 + x]) << "x " << x << " y " << y;
}

// SSIM by its definition, window by window, with nothing shared between windows.
double direct_ssim(const Image& a, const Image& b) {
  const int n = 11, w = static_cast<int>(a.width), h = static_cast<int>(a.height);
  std::vector<double> g(n);
  double gs = 0.0;
  for (int i = 0; i < n; ++i) gs += g[i] = std::exp(-(i - 5) * (i - 5) / (2.0 * 1.5 * 1.5));
  auto lum = [](const Image& im, int x, int y) {
    const float* p = im.pixels.data() + (static_cast<std::size_t>(y) * im.width + x) * 3;
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<double>(p[k]), 0.0, 1.0);
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  };
  double total = 0.0;
  for (int y = 0; y + n <= h; ++y)
    for (int x = 0; x + n <= w; ++x) {
      double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double k = g[i] * g[j] / (gs * gs), p = lum(a, x + i, y + j), q = lum(b, x + i, y + j);
          mx += k * p, my += k * q, xx += k * p * p, yy += k * q * q, xy += k * p * q;
        }
      const double c1 = 1e-4, c2 = 9e-4;
      total += ((2 * mx * my + c1) * (2 * (xy - mx * my) + c2)) /
               ((mx * mx + my * my + c1) * ((xx - mx * mx) + (yy - my * my) + c2));
    }
  return total / ((w - n + 1.0) * (h - n + 1.0));
}

TEST(MetricsBanded, SsimOverSeveralBandsEqualsTheDefinition) {
  // 1024 wide: 512 output rows a band, so 1100 rows take three.
  const Image a = noise(1024, 1100, 25);
  Image b = a;
  std::mt19937 rng(26);
  std::normal_distribution<float> jitter(0.0f, 0.1f);
  for (float& v : b.pixels) v += jitter(rng);
  const double want = direct_ssim(a, b);
  EXPECT_NEAR(fg::metrics::ssim(a, b), want, 1e-9);
  EXPECT_LT(want, 0.99);
}

TEST(MetricsTemporal, ConstantSequenceIsZero) {
  const Image a = noise(8, 8, 9);
  EXPECT_EQ(fg::metrics::temporal_instability({a, a, a, a}), 0.0);
  EXPECT_EQ(fg::metrics::temporal_instability({a}), 0.0);
}

TEST(MetricsTemporal, AlternatingImagesGiveTheirMeanDifference) {
  const Image a = uniform(8, 8, 0.2f, 0.2f, 0.2f);
  Image b = a;
  for (std::size_t p = 0; p < 32; ++p)  // half the pixels become 0.6 grey
    for (std::size_t c = 0; c < 3; ++c) b.pixels[p * 3 + c] = 0.6f;
  const double expected = 0.5 * (static_cast<double>(0.6f) - static_cast<double>(0.2f));
  EXPECT_NEAR(fg::metrics::temporal_instability({a, b, a, b, a}), expected, 1e-6);
  EXPECT_TRUE(std::isnan(fg::metrics::temporal_instability({a, uniform(4, 4, 0, 0, 0)})));
}

TEST(MetricsTemporal, ErrorCountsOnlyTheChangeTheReferenceDoesNotHave) {
  const Image a = uniform(8, 8, 0.2f, 0.2f, 0.2f);
  Image b = a;
  for (std::size_t p = 0; p < 32; ++p)
    for (std::size_t c = 0; c < 3; ++c) b.pixels[p * 3 + c] = 0.6f;
  // Following the reference's own change exactly is no error, however large the change.
  EXPECT_NEAR(fg::metrics::temporal_error({a, b, a}, {a, b, a}), 0.0, 1e-12);
  // Standing still while the reference changes misses all of it; so does flickering while it
  // stands still: both are half the pixels off by 0.4 in every pair.
  const double expected = 0.5 * (static_cast<double>(0.6f) - static_cast<double>(0.2f));
  EXPECT_NEAR(fg::metrics::temporal_error({a, a, a}, {a, b, a}), expected, 1e-6);
  EXPECT_NEAR(fg::metrics::temporal_error({a, b, a}, {a, a, a}), expected, 1e-6);
  // An offset that stays put (a steady error) is not flicker.
  const Image brighter = uniform(8, 8, 0.3f, 0.3f, 0.3f);
  EXPECT_NEAR(fg::metrics::temporal_error({brighter, brighter}, {a, a}), 0.0, 1e-12);
  EXPECT_EQ(fg::metrics::temporal_error({a}, {b}), 0.0);
  EXPECT_TRUE(std::isnan(fg::metrics::temporal_error({a, b}, {a})));
  EXPECT_TRUE(std::isnan(fg::metrics::temporal_error({a, b}, {a, uniform(4, 4, 0, 0, 0)})));
}

// A sequence's PSNR is of its frames' mean squared error: one frame off by 0.1 everywhere (MSE
// 0.01) and one exact give 10 log10(1 / 0.005) = 23.01 dB, where the frames' mean PSNR would be
// infinite and the last frame's alone either 20 dB or infinite.
TEST(MetricsPsnrOver, CountsEachFrameBySquaredError) {
  const Image a = uniform(8, 8, 0.2f, 0.2f, 0.2f);
  const Image off = uniform(8, 8, 0.3f, 0.3f, 0.3f);
  const double mse = std::pow(static_cast<double>(0.3f) - static_cast<double>(0.2f), 2.0);
  EXPECT_NEAR(fg::metrics::psnr_over({off, a}, {a, a}), -10.0 * std::log10(mse / 2.0), 1e-6);
  EXPECT_NEAR(fg::metrics::psnr_over({a, off}, {a, a}), -10.0 * std::log10(mse / 2.0), 1e-6);
  EXPECT_NEAR(fg::metrics::psnr_over({off}, {a}), fg::metrics::psnr(off, a), 1e-9);
  // The peak scales as for one frame.
  EXPECT_NEAR(fg::metrics::psnr_over({off, a}, {a, a}, 2.0), -10.0 * std::log10(mse / 2.0 / 4.0), 1e-6);
  EXPECT_TRUE(std::isinf(fg::metrics::psnr_over({a, a}, {a, a})));
  EXPECT_TRUE(std::isnan(fg::metrics::psnr_over({}, {})));
  EXPECT_TRUE(std::isnan(fg::metrics::psnr_over({a, a}, {a})));
  EXPECT_TRUE(std::isnan(fg::metrics::psnr_over({a, a}, {a, uniform(4, 4, 0, 0, 0)})));
  // A frame infinitely off is as one frame's PSNR says (-infinity), never dropped as if exact.
  Image inf = a;
  inf.pixels[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(fg::metrics::psnr(inf, a), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(fg::metrics::psnr_over({inf, a}, {a, a}), -std::numeric_limits<double>::infinity());
  // Masked: each frame's error over the kept pixels only. Half the pixels kept, the frame off
  // there by 0.1 and off by 0.5 elsewhere: as if the whole frame were off by 0.1.
  Image half = off;
  std::vector<std::uint8_t> keep(64, 0);
  for (std::size_t p = 0; p < 64; ++p) {
    keep[p] = p < 32;
    if (p >= 32)
      for (std::size_t c = 0; c < 3; ++c) half.pixels[p * 3 + c] = 0.7f;
  }
  EXPECT_NEAR(fg::metrics::psnr_over_masked({half, a}, {a, a}, keep), -10.0 * std::log10(mse / 2.0), 1e-6);
  EXPECT_NEAR(fg::metrics::psnr_over_masked({half}, {a}, keep), fg::metrics::psnr_masked(half, a, keep), 1e-9);
  EXPECT_TRUE(std::isnan(fg::metrics::psnr_over_masked({half, a}, {a, a}, std::vector<std::uint8_t>(64, 0))));
}

TEST(MetricsNonFinite, CountsPixelsNotSamples) {
  Image a = uniform(4, 4, 0.5f, 0.5f, 0.5f);
  EXPECT_EQ(fg::metrics::non_finite(a), 0u);
  a.pixels[1 * 3 + 2] = std::numeric_limits<float>::quiet_NaN();
  a.pixels[5 * 3 + 0] = std::numeric_limits<float>::infinity();
  a.pixels[5 * 3 + 1] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(fg::metrics::non_finite(a), 2u);
}

TEST(MetricsComparable, ReportsMismatchNamingTheFile) {
  fg::Diagnostics diags;
  EXPECT_TRUE(fg::metrics::comparable(uniform(4, 4, 0, 0, 0), uniform(4, 4, 1, 1, 1), diags));
  EXPECT_FALSE(diags.has_errors());
  EXPECT_FALSE(fg::metrics::comparable(uniform(4, 4, 0, 0, 0), uniform(4, 3, 0, 0, 0), diags, "ref.png", "test.png"));
  EXPECT_NE(diags.format().find("test.png"), std::string::npos);
  fg::Diagnostics bad;
  EXPECT_FALSE(fg::metrics::comparable(Image{2, 2, 3, {}}, uniform(2, 2, 0, 0, 0), bad, "broken.exr"));
  EXPECT_NE(bad.format().find("broken.exr"), std::string::npos);
}

TEST(MetricsHeatMap, DarkToBrightRamp) {
  Image ramp{11, 1, 1, {}};
  for (int i = 0; i <= 10; ++i) ramp.pixels.push_back(static_cast<float>(i) / 10.0f);
  const fg::io::Image8 h = fg::metrics::heat_map(ramp);
  ASSERT_EQ(h.channels, 3u);
  ASSERT_EQ(h.pixels.size(), 33u);
  double previous = -1.0;
  for (int i = 0; i <= 10; ++i) {
    const double luma = 0.2126 * h.pixels[i * 3] + 0.7152 * h.pixels[i * 3 + 1] + 0.0722 * h.pixels[i * 3 + 2];
    EXPECT_GT(luma, previous) << i;
    previous = luma;
  }
  EXPECT_LT(h.pixels[0] + h.pixels[1] + h.pixels[2], 10);
  Image out_of_range{2, 1, 1, {-5.0f, std::numeric_limits<float>::quiet_NaN()}};
  const auto clamped = fg::metrics::heat_map(out_of_range);
  EXPECT_EQ(clamped.pixels[0], h.pixels[0]);
  EXPECT_EQ(clamped.pixels[3], h.pixels[0]);
}

// --- HDR-FLIP -----------------------------------------------------------------------------------
// The definition re-derived here step by step (Andersson, Nilsson, Shirley, Akenine-Möller 2021).


// Narkowicz's ACES fit with the 0.6 pre-exposure folded in, unclamped.
double aces(double x) {
  return (0.6 * 0.6 * 2.51 * x * x + 0.6 * 0.03 * x) / (0.6 * 0.6 * 2.43 * x * x + 0.6 * 0.59 * x + 0.14);
}

// The positive root of aces(x) = 0.85, from the quadratic (a x^2 + b x + c = 0).
double aces_x_max() {
  const double a = 0.6 * 0.6 * 2.51 - 0.85 * 0.6 * 0.6 * 2.43;
  const double b = 0.6 * 0.03 - 0.85 * 0.6 * 0.59;
  const double c = -0.85 * 0.14;
  return (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

double encode_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

// A linear image as HDR-FLIP shows it at exposure c: 2^c v, tone mapped, clamped, sRGB-encoded.
Image exposed_by_hand(const Image& linear, double c) {
  Image out = linear;
  for (float& v : out.pixels)
    v = static_cast<float>(encode_srgb(std::clamp(aces(std::exp2(c) * std::max(0.0, double{v})), 0.0, 1.0)));
  return out;
}

double luminance(const Image& img, std::size_t i) {
  return 0.2126 * img.pixels[i * 3] + 0.7152 * img.pixels[i * 3 + 1] + 0.0722 * img.pixels[i * 3 + 2];
}

// Linear values 2^u, u uniform in [lo, hi).
Image hdr_noise(std::uint32_t w, std::uint32_t h, unsigned seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  Image img{w, h, 3, std::vector<float>(static_cast<std::size_t>(w) * h * 3)};
  for (float& v : img.pixels) v = std::exp2(dist(rng));
  return img;
}


TEST(MetricsHdrFlip, ExposureRangeOfGreysByHand) {
  const double x_max = aces_x_max();
  EXPECT_NEAR(aces(x_max), 0.85, 1e-12);
  EXPECT_GT(x_max, 2.0);
  EXPECT_LT(x_max, 2.2);

  // Greys 0.25, 1, 4, 16: Y = grey, max 16, median (1 + 4) / 2 = 2.5.
  const Image greys{2, 2, 3, {0.25f, 0.25f, 0.25f, 1, 1, 1, 4, 4, 4, 16, 16, 16}};
  const double y_max = 16.0 * (0.2126 + 0.7152 + 0.0722), y_median = 2.5 * (0.2126 + 0.7152 + 0.0722);
  const auto e = fg::metrics::hdr_flip_exposures(greys);
  EXPECT_NEAR(e.start, std::log2(x_max / y_max), 1e-9);
  EXPECT_NEAR(e.stop, std::log2(x_max / y_median), 1e-9);
  EXPECT_NEAR(e.start, -2.9167, 1e-4);
  EXPECT_NEAR(e.stop, -0.2386, 1e-4);
  EXPECT_EQ(e.count, 3);  // ceil(2.678)

  // A narrow range still gets two exposures; an all-black image gets 0 and 0.
  const auto narrow = fg::metrics::hdr_flip_exposures(uniform(3, 3, 5.0f, 5.0f, 5.0f));
  EXPECT_NEAR(narrow.start, std::log2(x_max / 5.0), 1e-6);
  EXPECT_NEAR(narrow.stop, narrow.start, 1e-12);
  EXPECT_EQ(narrow.count, 2);
  const auto black = fg::metrics::hdr_flip_exposures(uniform(3, 3, 0, 0, 0));
  EXPECT_EQ(black.start, 0.0);
  EXPECT_EQ(black.stop, 0.0);
  EXPECT_EQ(black.count, 2);

  // A zero median falls back to the smallest positive luminance (0.5); a negative sample counts as
  // 0 and a NaN pixel is left out. Grey 1-channel images use channel 0 as R = G = B.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Image mostly_black{6, 1, 1, {0.0f, -3.0f, 0.0f, 0.5f, 7.0f, nan}};
  const auto guarded = fg::metrics::hdr_flip_exposures(mostly_black);
  EXPECT_NEAR(guarded.start, std::log2(x_max / 7.0), 1e-6);
  EXPECT_NEAR(guarded.stop, std::log2(x_max / 0.5), 1e-6);
  EXPECT_EQ(guarded.count, 4);  // ceil(log2(14))

  const auto malformed = fg::metrics::hdr_flip_exposures(Image{2, 2, 3, {}});
  EXPECT_TRUE(std::isnan(malformed.start));
  EXPECT_EQ(malformed.count, 0);
}

TEST(MetricsHdrFlip, IdenticalImagesGiveZero) {
  const Image a = hdr_noise(24, 20, 20, -6.0f, 8.0f);
  Image map;
  fg::metrics::HdrFlipExposures used;
  EXPECT_EQ(fg::metrics::hdr_flip(a, a, 67.0, &map, &used), 0.0);
  EXPECT_GT(used.count, 2);  // a wide range: several exposures
  ASSERT_EQ(map.width, 24u);
  ASSERT_EQ(map.height, 20u);
  ASSERT_EQ(map.channels, 1u);
  for (float v : map.pixels) EXPECT_EQ(v, 0.0f);
}

TEST(MetricsHdrFlip, IsTheMaximumOverExposuresOfLdrFlip) {
  // Dim noise in [0.5, 1) with a bright block at 2.2: max Y / median Y < 4, so the range spans
  // less than two stops and there are two exposures, computed here by hand. The test image is
  // brighter in the block (which the lower exposure shows best) and darker in a dim stripe (which
  // the higher one shows best), so the per-pixel maximum draws on both.
  Image ref = hdr_noise(24, 24, 21, -1.0f, 0.0f);
  Image test = ref;
  for (std::uint32_t y = 0; y < 24; ++y)
    for (std::uint32_t x = 0; x < 24; ++x)
      for (std::uint32_t c = 0; c < 3; ++c) {
        const std::size_t i = (y * 24 + x) * 3 + c;
        if (x >= 4 && x < 10 && y >= 4 && y < 10) {
          ref.pixels[i] = 2.2f;
          test.pixels[i] = 2.6f;
        } else if (x >= 14 && x < 20) {
          test.pixels[i] = 0.8f * ref.pixels[i];
        }
      }

  std::vector<double> y(static_cast<std::size_t>(ref.width) * ref.height);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = luminance(ref, i);
  std::sort(y.begin(), y.end());
  const double median = 0.5 * (y[y.size() / 2 - 1] + y[y.size() / 2]);  // even count
  const double start = std::log2(aces_x_max() / y.back()), stop = std::log2(aces_x_max() / median);
  ASSERT_LT(stop - start, 2.0);

  Image map0, map1;
  const double mean0 = fg::metrics::flip(exposed_by_hand(ref, start), exposed_by_hand(test, start), 40.0, &map0);
  const double mean1 = fg::metrics::flip(exposed_by_hand(ref, stop), exposed_by_hand(test, stop), 40.0, &map1);
  double expected = 0.0;
  std::vector<float> worst(map0.pixels.size());
  for (std::size_t i = 0; i < worst.size(); ++i) {
    worst[i] = std::max(map0.pixels[i], map1.pixels[i]);
    expected += worst[i];
  }
  expected /= static_cast<double>(worst.size());

  Image map;
  fg::metrics::HdrFlipExposures used;
  const double hdr = fg::metrics::hdr_flip(ref, test, 40.0, &map, &used);
  EXPECT_EQ(used.count, 2);
  EXPECT_NEAR(used.start, start, 1e-9);
  EXPECT_NEAR(used.stop, stop, 1e-9);
  EXPECT_NEAR(hdr, expected, 1e-6);
  ASSERT_EQ(map.pixels.size(), worst.size());
  for (std::size_t i = 0; i < worst.size(); ++i) ASSERT_NEAR(map.pixels[i], worst[i], 1e-5) << "pixel " << i;
  // The maximum is taken per pixel, not over the means: each exposure wins somewhere.
  std::size_t wins0 = 0, wins1 = 0;
  for (std::size_t i = 0; i < worst.size(); ++i) {
    wins0 += map0.pixels[i] > map1.pixels[i] + 1e-3f;
    wins1 += map1.pixels[i] > map0.pixels[i] + 1e-3f;
  }
  EXPECT_GT(wins0, 0u);
  EXPECT_GT(wins1, 0u);
  EXPECT_GT(hdr, std::max(mean0, mean1) + 1e-4) << mean0 << " " << mean1;
}

TEST(MetricsHdrFlip, SeesErrorsInBrightRegionsThatReinhardHides) {
  Image ref = uniform(32, 32, 0.5f, 0.5f, 0.5f);
  Image test = ref;
  for (std::uint32_t y = 12; y < 20; ++y)
    for (std::uint32_t x = 12; x < 20; ++x)
      for (std::uint32_t c = 0; c < 3; ++c) {
        ref.pixels[(y * 32 + x) * 3 + c] = 50.0f;
        test.pixels[(y * 32 + x) * 3 + c] = 60.0f;
      }
  Image hdr_map, ldr_map;
  const double hdr = fg::metrics::hdr_flip(ref, test, 67.0, &hdr_map);
  const double ldr =
      fg::metrics::flip(fg::metrics::display_encode(ref), fg::metrics::display_encode(test), 67.0, &ldr_map);
  EXPECT_GT(hdr, 0.0);
  EXPECT_GT(hdr, 2.0 * ldr) << "hdr " << hdr << " ldr " << ldr;
  const std::size_t centre = 16 * 32 + 16;
  EXPECT_GT(hdr_map.pixels[centre], 2.0f * ldr_map.pixels[centre]);
}

TEST(MetricsHdrFlip, BadInputIsNaNOrSanitisedNeverACrash) {
  const Image a = hdr_noise(8, 8, 22, -2.0f, 4.0f);
  fg::metrics::HdrFlipExposures used;
  EXPECT_TRUE(std::isnan(fg::metrics::hdr_flip(a, hdr_noise(8, 7, 22, -2.0f, 4.0f), 67.0, nullptr, &used)));
  EXPECT_GE(used.count, 2);  // the reference alone is fine
  EXPECT_TRUE(std::isnan(fg::metrics::hdr_flip(a, a, 0.0)));
  EXPECT_TRUE(std::isnan(fg::metrics::hdr_flip(a, a, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(fg::metrics::hdr_flip(Image{8, 8, 3, {}}, a, 67.0, nullptr, &used)));
  EXPECT_EQ(used.count, 0);

  // NaN counts as 0, +infinity as the brightest value, negatives as 0.
  Image b = a;
  b.pixels[0] = std::numeric_limits<float>::quiet_NaN();
  b.pixels[4] = std::numeric_limits<float>::infinity();
  b.pixels[8] = -std::numeric_limits<float>::infinity();
  b.pixels[12] = -5.0f;
  Image map;
  const double e = fg::metrics::hdr_flip(a, b, 67.0, &map, &used);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_GT(e, 0.0);
  EXPECT_LE(e, 1.0);
  for (float v : map.pixels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << v;
  EXPECT_TRUE(std::isfinite(fg::metrics::hdr_flip(b, a)));  // non-finite reference pixels too
  Image c = b;
  for (float& v : c.pixels) v = std::max(v, 0.0f);  // -inf and -5 become 0 (NaN stays NaN)
  EXPECT_NEAR(fg::metrics::hdr_flip(a, c), e, 1e-12);

  const Image all_nan{2, 2, 1, std::vector<float>(4, std::numeric_limits<float>::quiet_NaN())};
  const auto none = fg::metrics::hdr_flip_exposures(all_nan);
  EXPECT_EQ(none.start, 0.0);
  EXPECT_EQ(none.count, 2);
  EXPECT_EQ(fg::metrics::hdr_flip(all_nan, Image{2, 2, 1, std::vector<float>(4, 0.0f)}), 0.0);
}

// --- fg compare --------------------------------------------------------------------------------


int run_fg(const std::string& args, const std::string& out_file) {
  const std::string cmd = std::string(FG_BINARY_DIR) + "/fg " + args + " > '" + out_file + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write_test_png(const std::string& name, const Image& image) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  fg::Diagnostics diags;
  fg::io::Image8 img8{image.width, image.height, image.channels, {}};
  for (float v : image.pixels) img8.pixels.push_back(static_cast<std::uint8_t>(std::lround(v * 255.0f)));
  EXPECT_TRUE(fg::io::write_png(path, img8, diags)) << diags.format();
  return path;
}


TEST(MetricsCompareCli, ExitCodesAndOutput) {
  const std::string dir = ::testing::TempDir();
  const std::string a = write_test_png("metrics_a.png", noise(16, 16, 10));
  const std::string b = write_test_png("metrics_b.png", noise(16, 16, 11));
  const std::string small = write_test_png("metrics_small.png", noise(8, 16, 12));
  const std::string out = (std::filesystem::path(dir) / "metrics_out.txt").string();
  const std::string heat = (std::filesystem::path(dir) / "metrics_heat.png").string();
  std::filesystem::remove(heat);

  ASSERT_EQ(run_fg("compare '" + a + "' '" + b + "'", out), 0) << slurp(out);
  const std::string text = slurp(out);
  for (const char* key : {"psnr: ", "ssim: ", "flip: ", "non_finite_a: 0", "non_finite_b: 0"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " in\n" << text;

  ASSERT_EQ(run_fg("compare --json --heatmap '" + heat + "' '" + a + "' '" + a + "'", out), 0) << slurp(out);
  const std::string json = slurp(out);
  EXPECT_NE(json.find("\"psnr\": null"), std::string::npos) << json;  // identical: infinite
  EXPECT_NE(json.find("\"flip\": 0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"non_finite_b\""), std::string::npos) << json;
  EXPECT_TRUE(std::filesystem::exists(heat));

  EXPECT_EQ(run_fg("compare '" + a + "' '" + small + "'", out), 1);
  EXPECT_NE(slurp(out).find("metrics_small.png"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_fg("compare '" + a + "' '" + dir + "/metrics_missing.png'", out), 1);
  EXPECT_NE(slurp(out).find("metrics_missing.png"), std::string::npos) << slurp(out);

  EXPECT_EQ(run_fg("compare '" + a + "'", out), 2);
  EXPECT_EQ(run_fg("compare --ppd 0 '" + a + "' '" + b + "'", out), 2);
  EXPECT_EQ(run_fg("compare --bogus '" + a + "' '" + b + "'", out), 2);
}

}  // namespace metrics_test
}  // namespace
