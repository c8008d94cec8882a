// LDR FLIP, implemented from Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström and Fairchild,
// "FLIP: A Difference Evaluator for Alternating Images", HPG 2020.
//
// Pipeline per pixel: sRGB -> linear RGB -> XYZ (D65) -> YCxCz; spatial CSF filter per opponent
// channel; back to linear RGB, clamp to [0, 1]; CIELab; Hunt adjustment; HyAB distance; the
// paper's compression to [0, 1]. In parallel, edge and point features of the unfiltered
// achromatic channel; the final error is colour_error ^ (1 - feature_error).
//
// Deliberate choices (none changes the paper's numbers beyond rounding):
// - Computed in double; convolutions replicate the border (clamp to edge), as the authors' code
//   does. Every kernel here is a sum of separable terms, so the 2-D filters run as 1-D passes.
// - Inputs are clamped to [0, 1] (NaN to 0) before sRGB decoding: LDR FLIP is defined there.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "framegraph/metrics/detail/common.hpp"
#include "framegraph/metrics/metrics.hpp"

namespace fg::metrics {

namespace {

using Vec3 = std::array<double, 3>;

constexpr double kQc = 0.7;    // colour-error exponent
constexpr double kPc = 0.4;    // compression breakpoint, as a fraction of the maximum error
constexpr double kPt = 0.95;   // compressed value at the breakpoint
constexpr double kQf = 0.5;    // feature-error exponent
constexpr double kGw = 0.082;  // feature detector width in degrees

// sRGB primaries, D65 white.
constexpr double kRgbToXyz[3][3] = {
    {0.4124564, 0.3575761, 0.1804375}, {0.2126729, 0.7151522, 0.0721750}, {0.0193339, 0.1191920, 0.9503041}};
constexpr double kXyzToRgb[3][3] = {
    {3.2404542, -1.5371385, -0.4985314}, {-0.9692660, 1.8760108, 0.0415560}, {0.0556434, -0.2040259, 1.0572252}};

Vec3 mul(const double m[3][3], const Vec3& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// The reference white is the XYZ of linear RGB (1, 1, 1), so white maps exactly to L* = 100.
Vec3 white() { return mul(kRgbToXyz, {1.0, 1.0, 1.0}); }

double srgb_to_linear(double c) {
  c = std::isnan(c) ? 0.0 : std::clamp(c, 0.0, 1.0);
  return io::srgb_decode(c);
}

Vec3 xyz_to_ycxcz(const Vec3& xyz, const Vec3& wp) {
  const double x = xyz[0] / wp[0], y = xyz[1] / wp[1], z = xyz[2] / wp[2];
  return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Vec3 ycxcz_to_xyz(const Vec3& v, const Vec3& wp) {
  const double y = (v[0] + 16.0) / 116.0;
  return {(y + v[1] / 500.0) * wp[0], y * wp[1], (y - v[2] / 200.0) * wp[2]};
}

double lab_f(double t) {
  constexpr double kDelta = 6.0 / 29.0;
  return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3.0 * kDelta * kDelta) + 4.0 / 29.0;
}

// CIELab followed by the Hunt adjustment (chroma scaled by 0.01 L*).
Vec3 xyz_to_lab_hunt(const Vec3& xyz, const Vec3& wp) {
  const double fx = lab_f(xyz[0] / wp[0]), fy = lab_f(xyz[1] / wp[1]), fz = lab_f(xyz[2] / wp[2]);
  const double l = 116.0 * fy - 16.0;
  return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

double hyab(const Vec3& a, const Vec3& b) { return std::abs(a[0] - b[0]) + std::hypot(a[1] - b[1], a[2] - b[2]); }

// Maps HyAB^qc into [0, 1]: linear up to pc * cmax (reaching pt), then linear to 1 at cmax, where
// cmax is the Hunt-adjusted HyAB distance between linear green and blue raised to qc.
double compress_colour_error(double distance) {
  const Vec3 wp = white();
  const double cmax = std::pow(
      hyab(xyz_to_lab_hunt(mul(kRgbToXyz, {0, 1, 0}), wp), xyz_to_lab_hunt(mul(kRgbToXyz, {0, 0, 1}), wp)), kQc);
  const double pccmax = kPc * cmax;
  const double e = std::pow(distance, kQc);
  return e < pccmax ? e * kPt / pccmax : kPt + (e - pccmax) / (cmax - pccmax) * (1.0 - kPt);
}

struct Plane {
  int w = 0, h = 0;
  std::vector<double> v;
};

// Correlates `src` with the separable kernel kx(x) * ky(y), replicating the border.
Plane convolve(const Plane& src, const std::vector<double>& kx, const std::vector<double>& ky) {
  const int rx = static_cast<int>(kx.size()) / 2, ry = static_cast<int>(ky.size()) / 2;
  Plane tmp{src.w, src.h, std::vector<double>(src.v.size())};
  for (int y = 0; y < src.h; ++y)
    for (int x = 0; x < src.w; ++x) {
      double s = 0.0;
      for (int i = -rx; i <= rx; ++i) {
        const int xx = std::clamp(x + i, 0, src.w - 1);
        s += kx[static_cast<std::size_t>(i + rx)] * src.v[static_cast<std::size_t>(y) * src.w + xx];
      }
      tmp.v[static_cast<std::size_t>(y) * src.w + x] = s;
    }
  Plane out{src.w, src.h, std::vector<double>(src.v.size())};
  for (int y = 0; y < src.h; ++y)
    for (int x = 0; x < src.w; ++x) {
      double s = 0.0;
      for (int i = -ry; i <= ry; ++i) {
        const int yy = std::clamp(y + i, 0, src.h - 1);
        s += ky[static_cast<std::size_t>(i + ry)] * tmp.v[static_cast<std::size_t>(yy) * src.w + x];
      }
      out.v[static_cast<std::size_t>(y) * src.w + x] = s;
    }
  return out;
}

// One channel's CSF as a sum of two Gaussians in the frequency domain, a * exp(-b f^2), whose
// spatial form is a * sqrt(pi / b) * exp(-pi^2 r^2 / b) with r in degrees.
struct Csf {
  double a1, b1, a2, b2;
};
constexpr std::array<Csf, 3> kCsf{{
    {1.0, 0.0047, 0.0, 1.0e-5},  // achromatic
    {1.0, 0.0053, 0.0, 1.0e-5},  // red-green
    {34.1, 0.04, 13.5, 0.025},   // blue-yellow
}};

// The paper's radius: three standard deviations of the widest spatial Gaussian (b = 0.04).
int csf_radius(double ppd) {
  double b_max = 0.0;
  for (const Csf& c : kCsf) b_max = std::max({b_max, c.b1, c.b2});
  return static_cast<int>(std::ceil(3.0 * std::sqrt(b_max / (2.0 * std::numbers::pi * std::numbers::pi)) * ppd));
}

std::vector<double> csf_gaussian(double b, int radius, double ppd) {
  std::vector<double> g(static_cast<std::size_t>(2 * radius + 1));
  for (int i = -radius; i <= radius; ++i) {
    const double x = i / ppd;
    g[static_cast<std::size_t>(i + radius)] = std::exp(-std::numbers::pi * std::numbers::pi * x * x / b);
  }
  return g;
}

// The 2-D CSF kernel c1 g1(x) g1(y) + c2 g2(x) g2(y), normalised to sum 1, applied as two
// separable passes.
Plane csf_filter(const Plane& src, const Csf& csf, int radius, double ppd) {
  const auto g1 = csf_gaussian(csf.b1, radius, ppd);
  const auto g2 = csf_gaussian(csf.b2, radius, ppd);
  double s1 = 0.0, s2 = 0.0;
  for (double v : g1) s1 += v;
  for (double v : g2) s2 += v;
  const double c1 = csf.a1 * std::sqrt(std::numbers::pi / csf.b1);
  const double c2 = csf.a2 * std::sqrt(std::numbers::pi / csf.b2);
  const double total = c1 * s1 * s1 + c2 * s2 * s2;
  Plane out = convolve(src, g1, g1);
  for (double& v : out.v) v *= c1 / total;
  if (c2 != 0.0) {
    const Plane second = convolve(src, g2, g2);
    for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] += second.v[i] * c2 / total;
  }
  return out;
}

// The feature detectors' 1-D factors: the derivative part d(x) normalised so its positive taps sum
// to 1 and its negative taps to -1, and the Gaussian part normalised to sum 1. Their outer product
// equals the paper's 2-D kernel normalised the same way, since the sign depends on x alone.
struct Detector {
  std::vector<double> derivative, gaussian;
};

Detector make_detector(double ppd, bool point) {
  const double sigma = 0.5 * kGw * ppd;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  Detector d;
  double pos = 0.0, neg = 0.0, gsum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double x = i;
    const double g = std::exp(-x * x / (2.0 * sigma * sigma));
    const double w = point ? (x * x / (sigma * sigma) - 1.0) * g : -x * g;
    d.derivative.push_back(w);
    d.gaussian.push_back(g);
    gsum += g;
    (w > 0.0 ? pos : neg) += std::abs(w);
  }
  for (double& w : d.derivative) w /= (w > 0.0 ? pos : neg);
  for (double& g : d.gaussian) g /= gsum;
  return d;
}

// Magnitude of the detector response: sqrt(response_x^2 + response_y^2).
Plane feature_magnitude(const Plane& luminance, const Detector& d) {
  Plane gx = convolve(luminance, d.derivative, d.gaussian);
  const Plane gy = convolve(luminance, d.gaussian, d.derivative);
  for (std::size_t i = 0; i < gx.v.size(); ++i) gx.v[i] = std::hypot(gx.v[i], gy.v[i]);
  return gx;
}

// The image in YCxCz, one plane per channel, plus its normalised achromatic channel Y / Yn.
struct Opponent {
  std::array<Plane, 3> ycxcz;
  Plane achromatic;
};

Opponent to_opponent(const io::Image& image, const Vec3& wp) {
  const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  Opponent o;
  for (Plane& p : o.ycxcz) p = {w, h, std::vector<double>(n)};
  o.achromatic = {w, h, std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 rgb = detail::rgb_at(image, i);
    for (double& c : rgb) c = srgb_to_linear(c);
    const Vec3 xyz = mul(kRgbToXyz, rgb);
    const Vec3 v = xyz_to_ycxcz(xyz, wp);
    for (std::size_t c = 0; c < 3; ++c) o.ycxcz[c].v[i] = v[c];
    o.achromatic.v[i] = (v[0] + 16.0) / 116.0;
  }
  return o;
}

// CSF-filtered, clamped and Hunt-adjusted CIELab per pixel.
std::vector<Vec3> perceived_lab(const Opponent& o, double ppd, const Vec3& wp) {
  const int radius = csf_radius(ppd);
  std::array<Plane, 3> f;
  for (std::size_t c = 0; c < 3; ++c) f[c] = csf_filter(o.ycxcz[c], kCsf[c], radius, ppd);
  std::vector<Vec3> lab(f[0].v.size());
  for (std::size_t i = 0; i < lab.size(); ++i) {
    Vec3 rgb = mul(kXyzToRgb, ycxcz_to_xyz({f[0].v[i], f[1].v[i], f[2].v[i]}, wp));
    for (double& c : rgb) c = std::clamp(c, 0.0, 1.0);
    lab[i] = xyz_to_lab_hunt(mul(kRgbToXyz, rgb), wp);
  }
  return lab;
}

}  // namespace

namespace detail {

int flip_halo(double ppd) { return std::max(csf_radius(ppd), static_cast<int>(std::ceil(3.0 * 0.5 * kGw * ppd))); }

std::uint32_t band_rows(std::uint32_t width, int halo) {
  const std::uint64_t rows = kBandPixels / std::max<std::uint32_t>(width, 1);
  return static_cast<std::uint32_t>(
      std::clamp<std::uint64_t>(rows, 4 * static_cast<std::uint64_t>(halo) + 1, 1u << 30));
}

io::Image rows_of(const io::Image& image, std::uint32_t first, std::uint32_t last) {
  const std::size_t row = static_cast<std::size_t>(image.width) * image.channels;
  io::Image out{image.width, last - first, image.channels, {}};
  out.pixels.assign(image.pixels.begin() + static_cast<std::ptrdiff_t>(first * row),
                    image.pixels.begin() + static_cast<std::ptrdiff_t>(last * row));
  return out;
}

std::vector<double> flip_errors(const io::Image& reference, const io::Image& test, double ppd) {
  const Vec3 wp = white();
  std::vector<Vec3> ref_lab, tst_lab;
  Plane ref_edges, tst_edges, ref_points, tst_points;
  const Detector edge = make_detector(ppd, false);
  const Detector point = make_detector(ppd, true);
  {
    const Opponent ref = to_opponent(reference, wp);
    ref_lab = perceived_lab(ref, ppd, wp);
    ref_edges = feature_magnitude(ref.achromatic, edge);
    ref_points = feature_magnitude(ref.achromatic, point);
  }
  {
    const Opponent tst = to_opponent(test, wp);
    tst_lab = perceived_lab(tst, ppd, wp);
    tst_edges = feature_magnitude(tst.achromatic, edge);
    tst_points = feature_magnitude(tst.achromatic, point);
  }
  std::vector<double> out(ref_lab.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double colour = compress_colour_error(hyab(ref_lab[i], tst_lab[i]));
    const double edge_diff = std::abs(ref_edges.v[i] - tst_edges.v[i]);
    const double point_diff = std::abs(ref_points.v[i] - tst_points.v[i]);
    const double feature = std::clamp(std::pow(std::max(edge_diff, point_diff) / std::numbers::sqrt2, kQf), 0.0, 1.0);
    out[i] = std::pow(colour, 1.0 - feature);
  }
  return out;
}

}  // namespace detail

double flip(const io::Image& reference, const io::Image& test, double pixels_per_degree, io::Image* error_map) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!detail::same_shape(reference, test) ||
      !(pixels_per_degree >= kMinPixelsPerDegree && pixels_per_degree <= kMaxPixelsPerDegree))
    return nan;
  const std::size_t w = reference.width, n = w * reference.height;
  if (error_map != nullptr) {
    error_map->width = reference.width;
    error_map->height = reference.height;
    error_map->channels = 1;
    error_map->pixels.assign(n, 0.0f);
  }
  double sum = 0.0;
  detail::for_each_band(
      reference.width, reference.height, detail::flip_halo(pixels_per_degree), [&](const detail::Band& band) {
        const auto e = band.whole(reference.height)
                           ? detail::flip_errors(reference, test, pixels_per_degree)
                           : detail::flip_errors(detail::rows_of(reference, band.first, band.last),
                                                 detail::rows_of(test, band.first, band.last), pixels_per_degree);
        for (std::size_t i = band.core_offset() * w; i < band.core_end() * w; ++i) {
          sum += e[i];
          if (error_map != nullptr) error_map->pixels[band.first * w + i] = static_cast<float>(e[i]);
        }
      });
  return sum / static_cast<double>(n);
}

}  // namespace fg::metrics
