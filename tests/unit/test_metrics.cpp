// fg::metrics: PSNR, SSIM, FLIP, temporal instability, and `fg compare`.
#include <gtest/gtest.h>
#include <sys/wait.h>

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

}  // namespace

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

// --- fg compare --------------------------------------------------------------------------------

namespace {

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

}  // namespace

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
