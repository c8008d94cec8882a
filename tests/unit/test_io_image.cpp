#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "framegraph/io/image.hpp"

namespace fg::io {
namespace {
namespace io_image_test {

namespace fs = std::filesystem;

// A fresh, empty directory for one test, removed when the test ends. The process id is in the
// name because two build trees may run this binary at the same time on one machine.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (fs::path(::testing::TempDir()) /
             ("fg_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name()))
                .string();
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t count) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(count));
}

std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Image8 noise8(std::uint32_t w, std::uint32_t h, std::uint32_t c, unsigned seed) {
  std::mt19937 rng(seed);
  Image8 image{w, h, c, std::vector<std::uint8_t>(std::size_t{w} * h * c)};
  for (auto& v : image.pixels) v = static_cast<std::uint8_t>(rng() & 0xffu);
  return image;
}

Image noise_float(std::uint32_t w, std::uint32_t h, std::uint32_t c, float range, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-range, range);
  Image image{w, h, c, std::vector<float>(std::size_t{w} * h * c)};
  for (auto& v : image.pixels) v = dist(rng);
  return image;
}

bool same_bits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

// The value of a half bit pattern from its definition, as an independent check on half_to_float.
double half_reference(std::uint16_t h) {
  const int exp = (h >> 10) & 0x1f;
  const int mant = h & 0x3ff;
  const double sign = (h & 0x8000) ? -1.0 : 1.0;
  if (exp == 0) return sign * std::ldexp(mant, -24);
  if (exp == 31) return mant == 0 ? sign * std::numeric_limits<double>::infinity() : std::nan("");
  return sign * std::ldexp(1024 + mant, exp - 25);
}

// ---------------------------------------------------------------------------------------------
// Half conversion

TEST(IoHalf, EveryBitPatternWidensExactlyAndRoundTrips) {
  int failures = 0;
  std::uint32_t first_bad = 0;
  for (std::uint32_t bits = 0; bits <= 0xffffu; ++bits) {
    const auto h = static_cast<std::uint16_t>(bits);
    const float f = half_to_float(h);
    const bool is_nan = ((bits >> 10) & 0x1f) == 31 && (bits & 0x3ff) != 0;
    bool ok = float_to_half(f) == h && std::isnan(f) == is_nan;
    if (!is_nan) ok = ok && static_cast<double>(f) == half_reference(h);
    if (!ok && failures++ == 0) first_bad = bits;
  }
  EXPECT_EQ(failures, 0) << "first failing pattern 0x" << std::hex << first_bad;
}

TEST(IoHalf, KnownValues) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half(-2.0f), 0xc000);
  EXPECT_EQ(float_to_half(0.5f), 0x3800);
  EXPECT_EQ(float_to_half(0.1f), 0x2e66);
  EXPECT_EQ(float_to_half(1.0f / 3.0f), 0x3555);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);   // largest finite half
  EXPECT_EQ(float_to_half(65519.99f), 0x7bff);  // just below the midpoint to infinity
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);   // the midpoint: ties to even, which is infinity
  EXPECT_EQ(float_to_half(1e10f), 0x7c00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::max()), 0xfc00);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);  // half of it: tie to even zero
  EXPECT_EQ(float_to_half(std::ldexp(1.5f, -25)), 0x0001);  // above the tie
  EXPECT_EQ(float_to_half(-1e-8f), 0x8000);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::denorm_min()), 0x0000);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(half_to_float(0x3c00), 1.0f);
  EXPECT_EQ(half_to_float(0x7bff), 65504.0f);
  EXPECT_EQ(half_to_float(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(half_to_float(0xfc00), -std::numeric_limits<float>::infinity());

  // NaN stays NaN, sign kept, even when its payload lives only in bits a half cannot hold.
  for (std::uint32_t nan_bits : {0x7fc00000u, 0xffc00000u, 0x7f800001u, 0x7fa00000u}) {
    const std::uint16_t h = float_to_half(std::bit_cast<float>(nan_bits));
    EXPECT_EQ(h & 0x7c00, 0x7c00) << std::hex << nan_bits;
    EXPECT_NE(h & 0x03ff, 0) << std::hex << nan_bits;
    EXPECT_EQ(std::uint32_t{h} & 0x8000u, (nan_bits >> 16) & 0x8000u) << std::hex << nan_bits;
    EXPECT_TRUE(std::isnan(half_to_float(h)));
  }
}

TEST(IoHalf, TiesRoundToEvenBetweenEveryPairOfNeighbours) {
  // Between two neighbouring halves the midpoint needs 12 significant bits, which a float holds
  // exactly, so each midpoint can be tested as a tie.
  int failures = 0;
  for (std::uint32_t h = 0; h < 0x7bff; ++h) {
    const float lo = half_to_float(static_cast<std::uint16_t>(h));
    const float hi = half_to_float(static_cast<std::uint16_t>(h + 1));
    const float mid = static_cast<float>((static_cast<double>(lo) + hi) / 2.0);
    const std::uint16_t even = static_cast<std::uint16_t>((h & 1u) ? h + 1 : h);
    if (float_to_half(mid) != even) ++failures;
    if (float_to_half(-mid) != (even | 0x8000)) ++failures;
    if (std::uint32_t{float_to_half(std::nextafter(mid, 0.0f))} != h) ++failures;
    if (std::uint32_t{float_to_half(std::nextafter(mid, 1e30f))} != h + 1) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

TEST(IoHalf, RandomFloatsGoToTheNearestHalf) {
  // Reference: search the sorted table of positive finite halves for the nearest, ties to even.
  std::vector<float> table;
  for (std::uint32_t h = 0; h <= 0x7bff; ++h) table.push_back(half_to_float(static_cast<std::uint16_t>(h)));
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> bits(0, 0x47800000u);  // up to 65536
  int failures = 0;
  for (int i = 0; i < 200000; ++i) {
    const float f = std::bit_cast<float>(bits(rng));
    const auto above = std::lower_bound(table.begin(), table.end(), f);
    std::uint16_t expected = 0x7c00;
    if (above != table.end()) {
      const auto hi = static_cast<std::uint16_t>(above - table.begin());
      if (*above == f || hi == 0) {
        expected = hi;
      } else {
        const double down = static_cast<double>(f) - table[hi - 1u];
        const double up = static_cast<double>(*above) - f;
        expected = (up < down || (up == down && (hi & 1u) == 0)) ? hi : static_cast<std::uint16_t>(hi - 1u);
      }
    } else if (static_cast<double>(f) - 65504.0 < 16.0) {
      expected = 0x7bff;
    }
    if (float_to_half(f) != expected) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

// ---------------------------------------------------------------------------------------------
// Conversions

TEST(IoSrgb, EncodesKnownValuesClampsAndZeroesNan) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Image image{3, 1, 3, {0.0f, 1.0f, 0.5f, 2.0f, -1.0f, nan, inf, -inf, 0.002f}};
  const Image8 out = to_srgb8(image);
  ASSERT_EQ(out.pixels.size(), 9u);
  EXPECT_EQ(out.width, 3u);
  EXPECT_EQ(out.channels, 3u);
  const std::vector<std::uint8_t> expected{0, 255, 188, 255, 0, 0, 255, 0, 7};  // 0.002 is on the linear toe
  EXPECT_EQ(out.pixels, expected);
}

TEST(IoSrgb, TransferCurvesInvertEachOtherAndMeetAtTheToe) {
  EXPECT_DOUBLE_EQ(srgb_encode(0.0031308), 12.92 * 0.0031308);
  EXPECT_NEAR(srgb_encode(0.5), 0.7353569830524495, 1e-12);
  EXPECT_DOUBLE_EQ(srgb_decode(0.04045), 0.04045 / 12.92);
  for (double v : {0.0, 0.001, 0.0031308, 0.2, 0.5, 1.0}) EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-12) << v;
}

TEST(IoSrgb, AlphaOfRgbaIsScaledLinearly) {
  const Image image{1, 1, 4, {0.5f, 0.5f, 0.5f, 0.5f}};
  EXPECT_EQ(to_srgb8(image).pixels, (std::vector<std::uint8_t>{188, 188, 188, 128}));
  EXPECT_TRUE(to_srgb8(Image{2, 2, 3, {0.5f}}).pixels.empty()) << "malformed input gives an empty image";
}

TEST(IoConvert, FromRgba16fHonoursRowPitchAndAlignment) {
  // 3x2 RGBA16F rows padded to 32 bytes, starting at an odd address as a mapped buffer may.
  std::vector<unsigned char> storage(1 + 32 * 2, 0xff);
  unsigned char* base = storage.data() + 1;
  for (std::uint32_t y = 0; y < 2; ++y) {
    for (std::uint32_t i = 0; i < 12; ++i) {
      const std::uint16_t h = float_to_half(static_cast<float>(y * 100 + i) * 0.25f);
      std::memcpy(base + y * 32 + i * 2, &h, 2);
    }
  }
  const Image image = from_rgba16f(base, 3, 2, 32, 4);
  ASSERT_EQ(image.pixels.size(), 24u);
  EXPECT_EQ(image.width, 3u);
  EXPECT_EQ(image.height, 2u);
  EXPECT_EQ(image.channels, 4u);
  for (std::uint32_t y = 0; y < 2; ++y) {
    for (std::uint32_t i = 0; i < 12; ++i) EXPECT_EQ(image.pixels[y * 12 + i], static_cast<float>(y * 100 + i) * 0.25f);
  }
}

TEST(IoConvert, FromRgba32fAndRgba8CopyRowsUnchanged) {
  const std::vector<float> floats{1.0f, -2.0f, 99.0f, 0.0f /* pad */, 3.0f, 4.5f, 1e30f, 0.0f /* pad */};
  const Image f = from_rgba32f(floats.data(), 3, 2, 4 * sizeof(float), 1);
  EXPECT_EQ(f.pixels, (std::vector<float>{1.0f, -2.0f, 99.0f, 3.0f, 4.5f, 1e30f}));
  const std::vector<std::uint8_t> bytes{1, 2, 3, 4, 0, 0, 5, 6, 7, 8, 0, 0};
  const Image8 b = from_rgba8(bytes.data(), 2, 2, 6, 2);
  EXPECT_EQ(b.pixels, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(b.channels, 2u);
}

TEST(IoConvert, BadReadbackDescriptionsGiveEmptyImages) {
  const std::vector<float> data(64, 1.0f);
  EXPECT_EQ(from_rgba32f(nullptr, 2, 2, 32, 4).width, 0u);
  EXPECT_EQ(from_rgba32f(data.data(), 2, 2, 31, 4).width, 0u) << "pitch shorter than a row";
  EXPECT_EQ(from_rgba32f(data.data(), 2, 2, 32, 0).width, 0u);
  EXPECT_EQ(from_rgba32f(data.data(), 2, 2, 32, 5).width, 0u);
  EXPECT_EQ(from_rgba16f(data.data(), 0, 2, 32, 4).width, 0u);
  EXPECT_TRUE(from_rgba8(data.data(), 2, 0, 8, 4).pixels.empty());
}

TEST(IoConvert, CountsPixelsWithAnyNonFiniteChannel) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Image image{4, 1, 2, {0.0f, 1.0f, nan, 1.0f, inf, -inf, 5.0f, 1e38f}};
  EXPECT_EQ(count_non_finite_pixels(image), 2u);
  EXPECT_EQ(count_non_finite_pixels(Image{}), 0u);
}

// ---------------------------------------------------------------------------------------------
// PNG and EXR round trips

TEST(IoPng, RoundTripsEveryChannelCountWithoutSrgbDecoding) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  for (std::uint32_t c = 1; c <= 4; ++c) {
    const Image8 image = noise8(7, 5, c, c);
    const std::string path = dir + "/noise" + std::to_string(c) + ".png";
    Diagnostics diags;
    ASSERT_TRUE(write_png(path, image, diags)) << diags.format();
    const auto back = read_image(path, diags);
    ASSERT_TRUE(back.has_value()) << diags.format();
    EXPECT_TRUE(diags.empty()) << diags.format();
    ASSERT_EQ(back->width, 7u);
    ASSERT_EQ(back->height, 5u);
    ASSERT_EQ(back->channels, c);
    ASSERT_EQ(back->pixels.size(), image.pixels.size());
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      ASSERT_EQ(back->pixels[i], static_cast<float>(image.pixels[i]) / 255.0f) << "channels " << c << " sample " << i;
    }
  }
}

TEST(IoPng, EncodedSrgbReadsBackAsCodeValues) {
  const ScratchDir scratch;
  const std::string path = scratch.path() + "/grey.png";
  Diagnostics diags;
  ASSERT_TRUE(write_png(path, to_srgb8(Image{1, 1, 1, {0.5f}}), diags)) << diags.format();
  const auto back = read_image(path, diags);
  ASSERT_TRUE(back.has_value()) << diags.format();
  EXPECT_EQ(back->pixels, std::vector<float>{188.0f / 255.0f}) << "read_image must not decode sRGB";
}

TEST(IoExr, FloatRoundTripIsBitExact) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const float specials[] = {0.0f,
                            -0.0f,
                            1e-40f,
                            -3e38f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::bit_cast<float>(0x7fc01234u),
                            65536.5f};
  for (const ExrCompression compression : {ExrCompression::none, ExrCompression::zip}) {
    for (std::uint32_t c = 1; c <= 4; ++c) {
      Image image = noise_float(37, 41, c, 1e6f, c);  // 41 rows: not a multiple of ZIP's 16-line blocks
      std::copy(std::begin(specials), std::end(specials), image.pixels.begin());
      const std::string path = dir + "/f" + std::to_string(c) + ".exr";
      Diagnostics diags;
      ASSERT_TRUE(write_exr(path, image, diags, {ExrPixelType::float32, compression})) << diags.format();
      const auto back = read_image(path, diags);
      ASSERT_TRUE(back.has_value()) << diags.format();
      EXPECT_TRUE(diags.empty()) << diags.format();
      ASSERT_EQ(back->width, 37u);
      ASSERT_EQ(back->height, 41u);
      ASSERT_EQ(back->channels, c);
      ASSERT_EQ(back->pixels.size(), image.pixels.size());
      for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        ASSERT_TRUE(same_bits(back->pixels[i], image.pixels[i])) << "channels " << c << " sample " << i;
      }
    }
  }
}

TEST(IoExr, HalfRoundTripKeepsHalfPrecision) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  for (std::uint32_t c = 1; c <= 4; ++c) {
    Image image = noise_float(19, 17, c, 1000.0f, 10 + c);
    image.pixels[0] = std::numeric_limits<float>::quiet_NaN();
    image.pixels[1] = 1e6f;  // beyond half range: stored as infinity
    const std::string path = dir + "/h" + std::to_string(c) + ".exr";
    Diagnostics diags;
    ASSERT_TRUE(write_exr(path, image, diags)) << diags.format();  // half is the default
    const auto back = read_image(path, diags);
    ASSERT_TRUE(back.has_value()) << diags.format();
    ASSERT_EQ(back->channels, c);
    ASSERT_EQ(back->pixels.size(), image.pixels.size());
    EXPECT_TRUE(std::isnan(back->pixels[0]));
    EXPECT_EQ(back->pixels[1], std::numeric_limits<float>::infinity());
    for (std::size_t i = 2; i < image.pixels.size(); ++i) {
      const float v = image.pixels[i];
      ASSERT_EQ(back->pixels[i], half_to_float(float_to_half(v))) << "sample " << i;
      ASSERT_LE(std::fabs(back->pixels[i] - v), std::fabs(v) * 0x1p-11f + 0x1p-25f) << "sample " << i;
    }
  }
}

TEST(IoRead, RecognisesFormatByMagicNotExtension) {
  const ScratchDir scratch;
  const std::string path = scratch.path() + "/actually_exr.png";
  Diagnostics diags;
  ASSERT_TRUE(write_exr(path, Image{2, 1, 1, {0.25f, 8.0f}}, diags)) << diags.format();
  FileKind kind = FileKind::png;
  const auto back = read_image(path, diags, &kind);
  ASSERT_TRUE(back.has_value()) << diags.format();
  EXPECT_EQ(back->pixels, (std::vector<float>{0.25f, 8.0f}));
  EXPECT_EQ(kind, FileKind::exr) << "the container found is reported, whatever the extension";
  const std::string png = scratch.path() + "/actually_png.exr";
  ASSERT_TRUE(write_png(png, Image8{1, 1, 1, {7}}, diags)) << diags.format();
  ASSERT_TRUE(read_image(png, diags, &kind).has_value()) << diags.format();
  EXPECT_EQ(kind, FileKind::png);
}

TEST(IoRead, APixelLimitIsCheckedFromTheHeaderOfBothFormats) {
  // fg compare's limit (issue 32): a 20x10 image passes a limit of 200 pixels and fails one of 199,
  // naming the file, for a PNG and an EXR alike.
  const ScratchDir scratch;
  const std::string png = scratch.path() + "/a.png", exr = scratch.path() + "/a.exr";
  Diagnostics w;
  ASSERT_TRUE(write_png(png, Image8{20, 10, 1, std::vector<std::uint8_t>(200, 9)}, w)) << w.format();
  ASSERT_TRUE(write_exr(exr, Image{20, 10, 1, std::vector<float>(200, 0.5f)}, w)) << w.format();
  for (const std::string& path : {png, exr}) {
    SCOPED_TRACE(path);
    Diagnostics ok;
    ImageFileInfo info;
    EXPECT_TRUE(read_image(path, ok, ReadImageOptions{200}, &info).has_value()) << ok.format();
    EXPECT_EQ(info.kind, path == exr ? FileKind::exr : FileKind::png);
    EXPECT_FALSE(info.alpha_only);
    Diagnostics over;
    EXPECT_FALSE(read_image(path, over, ReadImageOptions{199}, nullptr).has_value());
    ASSERT_EQ(over.error_count(), 1) << over.format();
    EXPECT_EQ(over.items().front().loc.file, path);
    EXPECT_NE(over.items().front().message.find("the image is 20x10 (200 pixels), over the limit of 199 pixels"),
              std::string::npos)
        << over.format();
  }
}

TEST(IoRead, AFifoOrADeviceIsRefusedWithoutBlocking) {
  // Before: read_image read a FIFO (blocking until a writer came) and /dev/zero without bound.
  const ScratchDir scratch;
  const std::string fifo = scratch.path() + "/fifo.png", zero = scratch.path() + "/zero.exr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", zero);
  for (const std::string& path : {fifo, zero}) {
    Diagnostics d;
    EXPECT_FALSE(read_image(path, d).has_value());
    ASSERT_EQ(d.error_count(), 1) << d.format();
    EXPECT_NE(d.items().front().message.find("not a regular file"), std::string::npos) << d.format();
  }
}

// ---------------------------------------------------------------------------------------------
// Validation and atomic writes

TEST(IoValidate, RejectsBadDimensionsWithoutTouchingTheDisk) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const std::string png = dir + "/bad.png";
  const std::string exr = dir + "/bad.exr";
  const std::vector<Image8> bad8{{0, 4, 3, {}},
                                 {4, 0, 3, {}},
                                 {2, 2, 0, {}},
                                 {2, 2, 5, std::vector<std::uint8_t>(20)},
                                 {2, 2, 3, std::vector<std::uint8_t>(11)},
                                 {0x80000000u, 1, 1, {}},
                                 {0x7fffffffu, 0x7fffffffu, 4, {}}};
  for (const Image8& image : bad8) {
    Diagnostics diags;
    EXPECT_FALSE(write_png(png, image, diags)) << image.width << "x" << image.height << "x" << image.channels;
    EXPECT_TRUE(diags.has_errors());
    EXPECT_NE(diags.format().find(png), std::string::npos) << diags.format();
    Image as_float{image.width, image.height, image.channels, std::vector<float>(image.pixels.size())};
    Diagnostics exr_diags;
    EXPECT_FALSE(write_exr(exr, as_float, exr_diags));
    EXPECT_TRUE(exr_diags.has_errors());
  }
  EXPECT_TRUE(list_dir(dir).empty());
  Diagnostics diags;
  write_png(png, Image8{2, 2, 3, std::vector<std::uint8_t>(11)}, diags);
  EXPECT_NE(diags.format().find("11 values"), std::string::npos) << diags.format();
}

TEST(IoAtomicWrite, MissingDirectoryFailsNamingThePath) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const std::string path = dir + "/missing/out.png";
  Diagnostics diags;
  EXPECT_FALSE(write_png(path, noise8(4, 4, 3, 1), diags));
  const std::string text = diags.format();
  EXPECT_NE(text.find(path), std::string::npos) << text;
  EXPECT_NE(text.find("does not exist"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir + "/missing"));
}

TEST(IoAtomicWrite, ParentThatIsAFileFailsAndIsLeftAlone) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const std::string blocker = dir + "/blocker";
  write_bytes(blocker, {'k', 'e', 'e', 'p'}, 4);
  const std::string path = blocker + "/out.exr";
  Diagnostics diags;
  EXPECT_FALSE(write_exr(path, Image{1, 1, 1, {1.0f}}, diags));
  const std::string text = diags.format();
  EXPECT_NE(text.find(path), std::string::npos) << text;
  EXPECT_NE(text.find("not a directory"), std::string::npos) << text;
  EXPECT_EQ(read_bytes(blocker), (std::vector<std::uint8_t>{'k', 'e', 'e', 'p'}));
}

// Lowers the file-size limit for one scope. Unlike permission bits this binds root too, so it
// makes a write fail part-way through even when the tests run as root.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = signal(SIGXFSZ, SIG_IGN);  // so write() fails with EFBIG instead of killing us
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &lowered) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(IoAtomicWrite, FailedWriteLeavesExistingFileUntouched) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  for (const bool exr : {false, true}) {
    const std::string path = dir + (exr ? "/good.exr" : "/good.png");
    Diagnostics diags;
    ASSERT_TRUE(exr ? write_exr(path, Image{2, 2, 1, {1, 2, 3, 4}}, diags) : write_png(path, noise8(2, 2, 3, 5), diags))
        << diags.format();
    const auto good = read_bytes(path);
    bool written = true;
    {
      FileSizeLimit limit(4096);
      ASSERT_TRUE(limit.ok());
      // Noise does not compress, so each file is far over the limit.
      written = exr ? write_exr(path, noise_float(64, 64, 4, 1.0f, 3), diags, {ExrPixelType::float32})
                    : write_png(path, noise8(256, 256, 4, 9), diags);
    }
    EXPECT_FALSE(written);
    const std::string text = diags.format();
    EXPECT_NE(text.find(path), std::string::npos) << text;
    EXPECT_NE(text.find("not changed"), std::string::npos) << text;
    EXPECT_EQ(read_bytes(path), good) << "the existing file was modified";
  }
  EXPECT_EQ(list_dir(dir), (std::vector<std::string>{"good.exr", "good.png"})) << "a temporary file was left behind";
}

TEST(IoAtomicWrite, ReplacesAnExistingFileWhole) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const std::string path = dir + "/frame.png";
  Diagnostics diags;
  ASSERT_TRUE(write_png(path, noise8(64, 64, 4, 1), diags)) << diags.format();
  ASSERT_TRUE(write_png(path, noise8(3, 2, 1, 2), diags)) << diags.format();
  const auto back = read_image(path, diags);
  ASSERT_TRUE(back.has_value()) << diags.format();
  EXPECT_EQ(back->width, 3u);
  EXPECT_EQ(back->channels, 1u);
  EXPECT_EQ(list_dir(dir), std::vector<std::string>{"frame.png"});
}

TEST(IoAtomicWrite, DirectoryAtThePathFails) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  fs::create_directory(dir + "/taken.png");
  Diagnostics diags;
  EXPECT_FALSE(write_png(dir + "/taken.png", noise8(2, 2, 1, 1), diags));
  EXPECT_NE(diags.format().find("directory"), std::string::npos) << diags.format();
  EXPECT_EQ(list_dir(dir), std::vector<std::string>{"taken.png"});
}

// ---------------------------------------------------------------------------------------------
// Reading bad files

TEST(IoRead, MissingEmptyAndDirectoryPathsFailClearly) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics missing;
  EXPECT_FALSE(read_image(dir + "/nope.exr", missing).has_value());
  EXPECT_NE(missing.format().find("not found"), std::string::npos) << missing.format();
  EXPECT_NE(missing.format().find(dir + "/nope.exr"), std::string::npos) << missing.format();

  write_bytes(dir + "/empty.png", {}, 0);
  Diagnostics empty;
  EXPECT_FALSE(read_image(dir + "/empty.png", empty).has_value());
  EXPECT_NE(empty.format().find("empty"), std::string::npos) << empty.format();

  Diagnostics directory;
  EXPECT_FALSE(read_image(dir, directory).has_value());
  EXPECT_NE(directory.format().find("directory"), std::string::npos) << directory.format();
}

TEST(IoRead, GarbageIsRejectedByItsSignature) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  const std::vector<std::uint8_t> garbage{'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'};
  for (const char* name : {"/x.png", "/x.exr", "/x.jpg"}) {
    write_bytes(dir + name, garbage, garbage.size());
    Diagnostics diags;
    EXPECT_FALSE(read_image(dir + name, diags).has_value());
    EXPECT_TRUE(diags.has_errors());
  }
}

// Every truncation of a valid file must fail cleanly (and, run under ASan, without a bad access).
void expect_truncations_fail(const std::string& path, const std::string& cut_path) {
  const auto bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), 16u);
  for (std::size_t len = 0; len < bytes.size(); len += (len < 64 ? 1 : 7)) {
    write_bytes(cut_path, bytes, len);
    Diagnostics diags;
    const auto image = read_image(cut_path, diags);
    EXPECT_FALSE(image.has_value()) << "truncated to " << len << " of " << bytes.size() << " bytes";
    EXPECT_TRUE(diags.has_errors()) << len;
  }
}

TEST(IoRead, TruncatedPngFails) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics diags;
  ASSERT_TRUE(write_png(dir + "/full.png", noise8(16, 16, 3, 4), diags)) << diags.format();
  expect_truncations_fail(dir + "/full.png", dir + "/cut.png");
}

TEST(IoRead, TruncatedExrFails) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics diags;
  for (const ExrCompression compression : {ExrCompression::none, ExrCompression::zip}) {
    ASSERT_TRUE(
        write_exr(dir + "/full.exr", noise_float(16, 40, 4, 10.0f, 4), diags, {ExrPixelType::half, compression}))
        << diags.format();
    expect_truncations_fail(dir + "/full.exr", dir + "/cut.exr");
  }
}

// Position just past `marker` (an EXR attribute name and type) in `bytes`; the attribute's 4-byte
// size follows, then its value.
std::size_t after(const std::vector<std::uint8_t>& bytes, const std::string& marker) {
  const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  return at == bytes.end() ? 0 : static_cast<std::size_t>(at - bytes.begin()) + marker.size();
}

// A 4x4 one-channel EXR, its bytes changed by `edit`, read back: no image, and a diagnostic that
// contains `message`.
template <typename Edit>
void expect_edited_exr_rejected(Edit&& edit, const std::string& message) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics diags;
  ASSERT_TRUE(write_exr(dir + "/a.exr", Image{4, 4, 1, std::vector<float>(16, 1.0f)}, diags));
  auto bytes = read_bytes(dir + "/a.exr");
  edit(bytes);
  write_bytes(dir + "/edited.exr", bytes, bytes.size());
  const auto image = read_image(dir + "/edited.exr", diags);
  EXPECT_FALSE(image.has_value());
  EXPECT_NE(diags.format().find(message), std::string::npos) << diags.format();
}

TEST(IoRead, ImplausibleExrDataWindowIsRejectedBeforeAllocating) {
  expect_edited_exr_rejected(
      [](std::vector<std::uint8_t>& bytes) {
        const std::size_t window = after(bytes, std::string("dataWindow\0box2i\0", 17)) + 4;
        ASSERT_GT(window, 4u);
        // max_x and max_y become 65539: 2^32 samples, past our limit yet within what tinyexr
        // itself would try to allocate.
        bytes[window + 10] = 0x01;
        bytes[window + 14] = 0x01;
      },
      "data window 65540x65540 with 1 channels is too large");
}

// tinyexr would allocate the offset table a `chunkCount` attribute asks for: 2^31 chunks, 16 GiB.
TEST(IoRead, ImplausibleExrChunkCountIsRejectedBeforeAllocating) {
  expect_edited_exr_rejected(
      [](std::vector<std::uint8_t>& bytes) {
        // A first attribute, after the magic number and the version: chunkCount, an int.
        const std::string attribute("chunkCount\0int\0\x04\0\0\0\xff\xff\xff\x7f", 23);
        bytes.insert(bytes.begin() + 8, attribute.begin(), attribute.end());
      },
      "EXR header claims 2147483647 chunks for 4 lines");
}

TEST(IoRead, ExrChannelsArePickedByName) {
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics diags;
  ASSERT_TRUE(write_exr(dir + "/rgba.exr", Image{1, 1, 4, {0.25f, 0.5f, 0.75f, 1.0f}}, diags));
  ASSERT_TRUE(write_exr(dir + "/r.exr", Image{1, 1, 1, {3.0f}}, diags));
  const std::string chlist("chlist\0", 7);
  // Rename the stored A (first in sorted order) to Z: it is no longer alpha, so it is left out.
  auto rgba = read_bytes(dir + "/rgba.exr");
  const std::size_t first_name = after(rgba, chlist) + 4;
  ASSERT_EQ(rgba[first_name], 'A');
  rgba[first_name] = 'Z';
  write_bytes(dir + "/rgbz.exr", rgba, rgba.size());
  Diagnostics rgb_diags;
  const auto rgb = read_image(dir + "/rgbz.exr", rgb_diags);
  ASSERT_TRUE(rgb.has_value()) << rgb_diags.format();
  EXPECT_EQ(rgb->pixels, (std::vector<float>{0.25f, 0.5f, 0.75f}));
  EXPECT_NE(rgb_diags.format().find("ignored EXR channels: Z"), std::string::npos) << rgb_diags.format();
  // A luminance file (channel Y) reads as one channel.
  auto r = read_bytes(dir + "/r.exr");
  const std::size_t name = after(r, chlist) + 4;
  ASSERT_EQ(r[name], 'R');
  r[name] = 'Y';
  write_bytes(dir + "/y.exr", r, r.size());
  const auto y = read_image(dir + "/y.exr", diags);
  ASSERT_TRUE(y.has_value()) << diags.format();
  EXPECT_EQ(y->channels, 1u);
  EXPECT_EQ(y->pixels, std::vector<float>{3.0f});
}

TEST(IoRead, CorruptedBytesNeverCrash) {
  // Flipped bytes may or may not be detected (a flipped pixel is still a valid file), so this only
  // checks that decoding survives and that any result it returns is a consistent image.
  const ScratchDir scratch;
  const std::string& dir = scratch.path();
  Diagnostics diags;
  ASSERT_TRUE(write_png(dir + "/a.png", noise8(16, 16, 4, 5), diags));
  ASSERT_TRUE(write_exr(dir + "/a.exr", noise_float(16, 33, 3, 10.0f, 5), diags));
  std::mt19937 rng(11);
  for (const char* name : {"/a.png", "/a.exr"}) {
    const auto good = read_bytes(dir + name);
    for (int trial = 0; trial < 300; ++trial) {
      auto bytes = good;
      for (int k = 0; k < 3; ++k) bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1u + rng() % 255u);
      write_bytes(dir + "/bad", bytes, bytes.size());
      Diagnostics d;
      const auto image = read_image(dir + "/bad", d);
      if (image) {
        EXPECT_EQ(image->pixels.size(), std::size_t{image->width} * image->height * image->channels);
      } else {
        EXPECT_TRUE(d.has_errors());
      }
    }
  }
}

}  // namespace io_image_test
}  // namespace
}  // namespace fg::io

namespace fg::io {
namespace {
namespace io_image_test {

TEST(IoExr, AHeaderClaimingMoreThanTheFileCanHoldIsRefusedBeforeDecoding) {
  // Found by the image fuzzer: 593 bytes whose header claims a data window the decoder then
  // allocated and filled for 8 seconds. Refused now from the header alone.
  const std::string path = std::string(FG_SOURCE_DIR) + "/tests/fuzz/regressions/image/exr_window_beyond_file.exr";
  Diagnostics d;
  EXPECT_FALSE(read_image(path, d).has_value());
  EXPECT_NE(d.format().find("needs more pixel data than a file of 593 bytes can hold"), std::string::npos)
      << d.format();
}

}  // namespace io_image_test
}  // namespace
}  // namespace fg::io
