#include "framegraph/metrics/reflection_score.hpp"

#include <algorithm>
#include <cmath>

#include "framegraph/metrics/metrics.hpp"

namespace fg::metrics {

namespace {

// The mean of `map`'s channel 0 over the pixels `mask` keeps, its non-finite values left out.
double masked_mean(const io::Image& map, const std::vector<std::uint8_t>& mask) {
  double sum = 0;
  std::size_t n = 0;
  const std::size_t px = std::size_t{map.width} * map.height;
  if (map.channels == 0 || map.pixels.size() < px * map.channels || mask.size() != px) return NAN;
  for (std::size_t i = 0; i < px; ++i) {
    if (!mask[i]) continue;
    const double v = map.pixels[i * map.channels];
    if (!std::isfinite(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : NAN;
}

ReflectionScore invalid() { return {NAN, NAN, NAN, NAN, NAN, NAN}; }

}  // namespace

std::vector<ReflectionScore> reflection_scores(const io::Image& truth, const io::Image& test,
                                               const std::vector<std::vector<std::uint8_t>>& masks, double covered) {
  const std::size_t n = std::size_t{test.width} * test.height;
  if (truth.width != test.width || truth.height != test.height || test.channels == 0 ||
      test.pixels.size() != n * test.channels)
    return std::vector<ReflectionScore>(masks.size(), invalid());
  // The confidence of each pixel, and the colour divided by it (where it is not 0).
  std::vector<float> alpha(n, 1.0f);
  io::Image resolved = test;
  for (std::size_t i = 0; i < n; ++i) {
    if (test.channels >= 4) alpha[i] = test.pixels[i * test.channels + 3];
    if (alpha[i] > 0.0f)
      for (std::uint32_t c = 0; c < 3 && c < test.channels; ++c) resolved.pixels[i * test.channels + c] /= alpha[i];
  }
  const io::Image shown = display_encode(truth), shown_test = display_encode(test),
                  shown_resolved = display_encode(resolved);
  io::Image map, covered_map;
  hdr_flip(truth, test, 67.0, &map);
  hdr_flip(truth, resolved, 67.0, &covered_map);
  std::vector<ReflectionScore> out;
  for (const auto& mask : masks) {
    if (mask.size() != n) {
      out.push_back(invalid());
      continue;
    }
    ReflectionScore s{};
    s.coverage = s.covered_psnr = s.covered_flip = NAN;
    std::vector<std::uint8_t> kept(n);
    std::size_t in_mask = 0, confident = 0;
    for (std::size_t i = 0; i < n; ++i) {
      kept[i] = mask[i] && alpha[i] >= covered;
      in_mask += mask[i] != 0;
      confident += kept[i];
    }
    s.pixel_share = static_cast<double>(in_mask) / static_cast<double>(std::max<std::size_t>(n, 1));
    s.psnr = psnr_masked(shown, shown_test, mask);
    s.flip = masked_mean(map, mask);
    if (in_mask > 0) s.coverage = static_cast<double>(confident) / static_cast<double>(in_mask);
    if (confident > 0) {
      s.covered_psnr = psnr_masked(shown, shown_resolved, kept);
      s.covered_flip = masked_mean(covered_map, kept);
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace fg::metrics
