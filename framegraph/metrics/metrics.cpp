#include "framegraph/metrics/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "framegraph/metrics/detail/common.hpp"

namespace fg::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string shape_text(const io::Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height) + " with " + std::to_string(image.channels) +
         " channel(s)";
}

// A normalised 1-D Gaussian of `size` taps (odd); SSIM's 2-D window is its outer product.
std::vector<double> gaussian_window(int size, double sigma) {
  std::vector<double> w(static_cast<std::size_t>(size));
  const int r = size / 2;
  double sum = 0.0;
  for (int i = 0; i < size; ++i) {
    const double x = i - r;
    w[static_cast<std::size_t>(i)] = std::exp(-x * x / (2.0 * sigma * sigma));
    sum += w[static_cast<std::size_t>(i)];
  }
  for (double& v : w) v /= sum;
  return w;
}

// "Valid" separable filtering: output is (w - n + 1) x (h - n + 1), windows fully inside.
std::vector<double> filter_valid(const std::vector<double>& src, int w, int h, const std::vector<double>& k) {
  const int n = static_cast<int>(k.size());
  const int ow = w - n + 1, oh = h - n + 1;
  std::vector<double> rows(static_cast<std::size_t>(ow) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += k[static_cast<std::size_t>(i)] * src[static_cast<std::size_t>(y) * w + x + i];
      rows[static_cast<std::size_t>(y) * ow + x] = s;
    }
  std::vector<double> out(static_cast<std::size_t>(ow) * oh);
  for (int y = 0; y < oh; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += k[static_cast<std::size_t>(i)] * rows[static_cast<std::size_t>(y + i) * ow + x];
      out[static_cast<std::size_t>(y) * ow + x] = s;
    }
  return out;
}

// Rows [first, last) of the image's luminance.
std::vector<double> clamped_luminance(const io::Image& image, std::uint32_t first, std::uint32_t last) {
  const std::size_t begin = static_cast<std::size_t>(image.width) * first;
  std::vector<double> out(static_cast<std::size_t>(image.width) * (last - first));
  for (std::size_t i = 0; i < out.size(); ++i) {
    auto c = detail::rgb_at(image, begin + i);
    // NaN clamps to 0, like to_srgb8, so one bad pixel does not poison the whole mean.
    for (double& v : c) v = std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
    out[i] = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  }
  return out;
}

// Adds SSIM over every window inside the w x h luminance planes `x` and `y` to `sum`.
void add_ssim(const std::vector<double>& x, const std::vector<double>& y, int w, int h, const std::vector<double>& k,
              double& sum) {
  constexpr double kC1 = (0.01 * 1.0) * (0.01 * 1.0);
  constexpr double kC2 = (0.03 * 1.0) * (0.03 * 1.0);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const auto mx = filter_valid(x, w, h, k), my = filter_valid(y, w, h, k);
  const auto exx = filter_valid(xx, w, h, k), eyy = filter_valid(yy, w, h, k), exy = filter_valid(xy, w, h, k);
  for (std::size_t i = 0; i < mx.size(); ++i) {
    const double vx = exx[i] - mx[i] * mx[i];
    const double vy = eyy[i] - my[i] * my[i];
    const double cxy = exy[i] - mx[i] * my[i];
    sum +=
        ((2.0 * mx[i] * my[i] + kC1) * (2.0 * cxy + kC2)) / ((mx[i] * mx[i] + my[i] * my[i] + kC1) * (vx + vy + kC2));
  }
}

}  // namespace

bool well_formed(const io::Image& image, const std::string& what, Diagnostics& diags) {
  if (detail::shape_ok(image)) return true;
  diags.error({what, 0, 0},
              "malformed image: " + shape_text(image) + " and " + std::to_string(image.pixels.size()) + " samples",
              "an image needs a non-zero size, 1..4 channels and width*height*channels samples");
  return false;
}

bool comparable(const io::Image& a, const io::Image& b, Diagnostics& diags, const std::string& a_name,
                const std::string& b_name) {
  const bool a_ok = well_formed(a, a_name, diags);
  const bool b_ok = well_formed(b, b_name, diags);
  if (!a_ok || !b_ok) return false;
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    diags.error({b_name, 0, 0}, "image is " + shape_text(b) + " but " + a_name + " is " + shape_text(a),
                "compare images of the same size and channel count");
    return false;
  }
  return true;
}

namespace {

// The mean squared error over the first 3 channels of the pixels `keep` accepts (all when it is
// null); NaN when not comparable or no pixel is kept.
double mse_where(const io::Image& a, const io::Image& b, const std::vector<std::uint8_t>* keep) {
  if (!detail::same_shape(a, b)) return kNaN;
  const std::size_t used = std::min<std::size_t>(a.channels, 3);
  const std::size_t count = static_cast<std::size_t>(a.width) * a.height;
  if (keep && keep->size() != count) return kNaN;
  double sum = 0.0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (keep && !(*keep)[i]) continue;
    ++kept;
    for (std::size_t c = 0; c < used; ++c) {
      const double d = static_cast<double>(a.pixels[i * a.channels + c]) - b.pixels[i * b.channels + c];
      sum += d * d;
    }
  }
  if (kept == 0) return kNaN;
  return sum / static_cast<double>(kept * used);
}

double db_of(double mse, double peak) {
  if (std::isnan(mse)) return kNaN;
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

double psnr_where(const io::Image& a, const io::Image& b, double peak, const std::vector<std::uint8_t>* keep) {
  return db_of(mse_where(a, b, keep), peak);
}

// psnr_over(_masked): the PSNR of the frames' mean MSE.
double psnr_over_where(const std::vector<io::Image>& test, const std::vector<io::Image>& reference, double peak,
                       const std::vector<std::uint8_t>* keep) {
  if (test.empty() || test.size() != reference.size()) return kNaN;
  double sum = 0.0;
  for (std::size_t f = 0; f < test.size(); ++f) sum += mse_where(test[f], reference[f], keep);
  return db_of(sum / static_cast<double>(test.size()), peak);
}

}  // namespace

double psnr(const io::Image& a, const io::Image& b, double peak) { return psnr_where(a, b, peak, nullptr); }

double psnr_masked(const io::Image& a, const io::Image& b, const std::vector<std::uint8_t>& mask, double peak) {
  return psnr_where(a, b, peak, &mask);
}

double psnr_over(const std::vector<io::Image>& test, const std::vector<io::Image>& reference, double peak) {
  return psnr_over_where(test, reference, peak, nullptr);
}

double psnr_over_masked(const std::vector<io::Image>& test, const std::vector<io::Image>& reference,
                        const std::vector<std::uint8_t>& mask, double peak) {
  return psnr_over_where(test, reference, peak, &mask);
}

double ssim(const io::Image& a, const io::Image& b) {
  if (!detail::same_shape(a, b)) return kNaN;
  const int w = static_cast<int>(a.width), h = static_cast<int>(a.height);
  int n = std::min({11, w, h});
  if (n % 2 == 0) --n;  // largest odd window that fits
  const auto k = gaussian_window(n, 1.5);

  // Band by band of output rows, each from the n - 1 input rows below it as well: the same
  // windows, in the same order, as over the whole image, with a bounded working set.
  const auto rows = static_cast<int>(detail::band_rows(a.width, n));
  const int out_h = h - n + 1;
  double sum = 0.0;
  for (int o0 = 0; o0 < out_h; o0 += rows) {
    const int o1 = std::min(out_h, o0 + rows);
    const auto first = static_cast<std::uint32_t>(o0), last = static_cast<std::uint32_t>(o1 + n - 1);
    add_ssim(clamped_luminance(a, first, last), clamped_luminance(b, first, last), w, static_cast<int>(last - first), k,
             sum);
  }
  return sum / (static_cast<double>(w - n + 1) * out_h);
}

double temporal_instability(const std::vector<io::Image>& frames) {
  if (frames.size() < 2) return 0.0;
  double total = 0.0;
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const io::Image& p = frames[f - 1];
    const io::Image& q = frames[f];
    if (!detail::same_shape(p, q)) return kNaN;
    const std::size_t count = static_cast<std::size_t>(p.width) * p.height;
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) sum += std::abs(detail::luminance_at(p, i) - detail::luminance_at(q, i));
    total += sum / static_cast<double>(count);
  }
  return total / static_cast<double>(frames.size() - 1);
}

double temporal_error(const std::vector<io::Image>& test, const std::vector<io::Image>& reference) {
  if (test.size() != reference.size()) return kNaN;
  if (test.size() < 2) return 0.0;
  double total = 0.0;
  for (std::size_t f = 1; f < test.size(); ++f) {
    const io::Image &p = test[f - 1], &q = test[f], &rp = reference[f - 1], &rq = reference[f];
    if (!detail::same_shape(p, q) || !detail::same_shape(p, rp) || !detail::same_shape(p, rq)) return kNaN;
    const std::size_t count = static_cast<std::size_t>(p.width) * p.height;
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i)
      sum += std::abs((detail::luminance_at(q, i) - detail::luminance_at(p, i)) -
                      (detail::luminance_at(rq, i) - detail::luminance_at(rp, i)));
    total += sum / static_cast<double>(count);
  }
  return total / static_cast<double>(test.size() - 1);
}

std::size_t non_finite(const io::Image& image) {
  const std::size_t ch = image.channels;
  if (ch == 0) return 0;
  const std::size_t count = std::min(static_cast<std::size_t>(image.width) * image.height, image.pixels.size() / ch);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t c = 0; c < ch; ++c)
      if (!std::isfinite(image.pixels[i * ch + c])) {
        ++bad;
        break;
      }
  return bad;
}

io::Image8 heat_map(const io::Image& error_map) {
  if (!detail::shape_ok(error_map)) return {};
  // Samples of matplotlib's magma (display sRGB values) at evenly spaced t; linear interpolation
  // between them keeps the ramp's luminance monotonic.
  static constexpr std::array<std::array<double, 3>, 9> kRamp{{
      {0.001462, 0.000466, 0.013866},
      {0.078815, 0.054184, 0.211667},
      {0.232077, 0.059889, 0.437695},
      {0.390384, 0.100379, 0.501864},
      {0.550287, 0.161158, 0.505719},
      {0.716387, 0.214982, 0.475290},
      {0.868793, 0.287728, 0.409303},
      {0.967671, 0.439703, 0.359810},
      {0.987053, 0.991438, 0.749504},
  }};
  io::Image8 out;
  out.width = error_map.width;
  out.height = error_map.height;
  out.channels = 3;
  const std::size_t count = static_cast<std::size_t>(error_map.width) * error_map.height;
  out.pixels.resize(count * 3);
  for (std::size_t i = 0; i < count; ++i) {
    double v = error_map.pixels[i * error_map.channels];
    v = std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
    const double pos = v * static_cast<double>(kRamp.size() - 1);
    const std::size_t lo = std::min(static_cast<std::size_t>(pos), kRamp.size() - 2);
    const double t = pos - static_cast<double>(lo);
    for (std::size_t c = 0; c < 3; ++c) {
      const double value = kRamp[lo][c] + t * (kRamp[lo + 1][c] - kRamp[lo][c]);
      out.pixels[i * 3 + c] = static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
    }
  }
  return out;
}

io::Image display_encode(const io::Image& hdr) {
  io::Image out = hdr;
  display_encode_in_place(out);
  return out;
}

void display_encode_in_place(io::Image& out) {
  const std::size_t ch = std::max<std::size_t>(out.channels, 1);
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    if (ch == 4 && i % 4 == 3) continue;
    const float x = std::isfinite(out.pixels[i]) ? std::max(out.pixels[i], 0.0f) : 0.0f;
    const float t = x / (1.0f + x);
    out.pixels[i] = static_cast<float>(io::srgb_encode(t));
  }
}

}  // namespace fg::metrics
