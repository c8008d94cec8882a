// HDR-FLIP, implemented from Andersson, Nilsson, Shirley and Akenine-Möller, "Visualizing Errors in
// Rendered High Dynamic Range Images", Eurographics 2021 short paper.
//
// Both images are shown at a range of exposures c, each tone mapped and compared with LDR FLIP;
// the per-pixel error is the largest over the exposures:
// - tone mapper: Narkowicz's ACES fit with its 0.6 pre-exposure folded into the coefficients,
//   t(x) = (k0 x^2 + k1 x + k2) / (k3 x^2 + k4 x + k5) of x = 2^c v per colour channel, clamped to
//   [0, 1] and sRGB-encoded, which is what LDR FLIP takes;
// - range: from c_start = log2(x_max / max Y) (the brightest reference pixel just reaches
//   t = 0.85) to c_stop = log2(x_max / median Y), Y the Rec. 709 luminance of the reference and
//   x_max the positive root of t(x) = 0.85; N = max(2, ceil(c_stop - c_start)) exposures evenly
//   spaced from c_start to c_stop inclusive.
//
// Choices where the definition leaves room (documented in metrics.hpp too):
// - Samples are clamped below at 0; NaN counts as 0 and +infinity as the brightest value (it tone
//   maps to 1). Pixels with a non-finite colour channel do not take part in max Y and median Y.
// - The median of an even count is the mean of the two middle values.
// - A zero median with a positive maximum (more than half the reference black) is replaced by the
//   smallest positive luminance, so the darkest lit pixels are still brought into view.
// - max Y = 0 (or no finite pixel) gives c_start = c_stop = 0.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "framegraph/metrics/detail/common.hpp"
#include "framegraph/metrics/metrics.hpp"

namespace fg::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr double kK0 = 0.6 * 0.6 * 2.51;
constexpr double kK1 = 0.6 * 0.03;
constexpr double kK2 = 0.0;
constexpr double kK3 = 0.6 * 0.6 * 2.43;
constexpr double kK4 = 0.6 * 0.59;
constexpr double kK5 = 0.14;
constexpr double kTargetDisplayValue = 0.85;  // t(x_max)

// NaN and negatives to 0; +infinity stays (tone_map sends it to 1).
double sanitize(double v) { return std::isnan(v) ? 0.0 : std::max(v, 0.0); }

// The tone curve of a sanitized linear value, clamped to [0, 1].
double tone_map(double x) {
  if (std::isinf(x)) return 1.0;
  const double t = (kK0 * x * x + kK1 * x + kK2) / (kK3 * x * x + kK4 * x + kK5);
  return std::clamp(t, 0.0, 1.0);
}

// Positive root of t(x) = d: (k0 - d k3) x^2 + (k1 - d k4) x + (k2 - d k5) = 0.
double x_max() {
  const double a = kK0 - kTargetDisplayValue * kK3;
  const double b = kK1 - kTargetDisplayValue * kK4;
  const double c = kK2 - kTargetDisplayValue * kK5;
  return (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

// `image` (colour channels as RGB; grey repeats channel 0) at exposure c, tone mapped and
// sRGB-encoded into a 3-channel image for LDR FLIP.
io::Image exposed(const io::Image& image, double c) {
  const double scale = std::exp2(c);
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  io::Image out{image.width, image.height, 3, std::vector<float>(n * 3)};
  for (std::size_t i = 0; i < n; ++i) {
    const auto rgb = detail::rgb_at(image, i);
    for (std::size_t k = 0; k < 3; ++k)
      out.pixels[i * 3 + k] = static_cast<float>(io::srgb_encode(tone_map(scale * sanitize(rgb[k]))));
  }
  return out;
}

}  // namespace

HdrFlipExposures hdr_flip_exposures(const io::Image& reference) {
  if (!detail::shape_ok(reference)) return {kNaN, kNaN, 0};
  const std::size_t n = static_cast<std::size_t>(reference.width) * reference.height;
  std::vector<double> lum;
  lum.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto rgb = detail::rgb_at(reference, i);
    if (!std::isfinite(rgb[0]) || !std::isfinite(rgb[1]) || !std::isfinite(rgb[2])) continue;
    for (double& v : rgb) v = std::max(v, 0.0);
    lum.push_back(0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]);
  }
  if (lum.empty()) return {0.0, 0.0, 2};
  const double max_y = *std::max_element(lum.begin(), lum.end());
  if (!(max_y > 0.0)) return {0.0, 0.0, 2};

  const std::size_t mid = lum.size() / 2;
  std::nth_element(lum.begin(), lum.begin() + static_cast<std::ptrdiff_t>(mid), lum.end());
  double median = lum[mid];
  if (lum.size() % 2 == 0)  // the lower middle value is the largest of those nth_element put before
    median = 0.5 * (median + *std::max_element(lum.begin(), lum.begin() + static_cast<std::ptrdiff_t>(mid)));
  if (!(median > 0.0)) {
    median = max_y;
    for (double y : lum)
      if (y > 0.0) median = std::min(median, y);
  }

  const double xm = x_max();
  HdrFlipExposures e;
  e.start = std::log2(xm / max_y);
  e.stop = std::log2(xm / median);
  e.count = std::max(2, static_cast<int>(std::ceil(e.stop - e.start)));
  return e;
}

double hdr_flip(const io::Image& reference, const io::Image& test, double pixels_per_degree, io::Image* error_map,
                HdrFlipExposures* used) {
  const HdrFlipExposures range = hdr_flip_exposures(reference);
  if (used != nullptr) *used = range;
  if (!detail::same_shape(reference, test) ||
      !(pixels_per_degree >= kMinPixelsPerDegree && pixels_per_degree <= kMaxPixelsPerDegree))
    return kNaN;

  const std::size_t w = reference.width, n = w * reference.height;
  std::vector<float> worst(n, 0.0f);
  // When start == stop every exposure is the same image pair: one LDR FLIP gives the maximum.
  const int evaluated = range.start == range.stop ? 1 : range.count;
  // Band by band, so only a band's exposed copies and FLIP planes are held at once.
  detail::for_each_band(
      reference.width, reference.height, detail::flip_halo(pixels_per_degree), [&](const detail::Band& band) {
        const io::Image ref = detail::rows_of(reference, band.first, band.last);
        const io::Image tst = detail::rows_of(test, band.first, band.last);
        for (int i = 0; i < evaluated; ++i) {
          const double c = i == range.count - 1
                               ? range.stop
                               : range.start + (range.stop - range.start) * static_cast<double>(i) / (range.count - 1);
          const auto e = detail::flip_errors(exposed(ref, c), exposed(tst, c), pixels_per_degree);
          for (std::size_t p = band.core_offset() * w; p < band.core_end() * w; ++p)
            worst[band.first * w + p] = std::max(worst[band.first * w + p], static_cast<float>(e[p]));
        }
      });

  double sum = 0.0;
  for (float v : worst) sum += v;
  if (error_map != nullptr) {
    error_map->width = reference.width;
    error_map->height = reference.height;
    error_map->channels = 1;
    error_map->pixels = std::move(worst);
  }
  return sum / static_cast<double>(n);
}

}  // namespace fg::metrics
