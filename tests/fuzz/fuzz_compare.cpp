// libFuzzer target: what `fg compare` computes (PSNR, SSIM, LDR and HDR FLIP, the non-finite
// count) on two images whose shape, pixels per degree and samples (NaN, infinities, huge values
// included) come from the input. Nothing may crash or throw, and the scores are NaN or in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "framegraph/metrics/metrics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  // Small images keep each run fast; shapes may disagree on purpose.
  const std::uint32_t wa = 1 + data[0] % 24, ha = 1 + data[1] % 24, ch = 1 + data[2] % 4;
  const bool same = (data[3] & 1) != 0;
  const std::uint32_t wb = same ? wa : 1 + data[3] % 24, hb = same ? ha : 1 + data[4] % 24;
  // 0.5 (refused) to 62.5, and one value in 64 beyond the top (refused): FLIP's filters grow with
  // the square of it, and small images keep each run fast.
  const double ppd = data[4] % 64 == 63 ? 260.0 : 0.5 + data[4] % 64;
  data += 5;
  size -= 5;
  auto image = [&](std::uint32_t w, std::uint32_t h) {
    fg::io::Image img{w, h, ch, std::vector<float>(std::size_t{w} * h * ch, 0.0f)};
    for (std::size_t i = 0; i < img.pixels.size() && size >= 4; ++i, data += 4, size -= 4)
      std::memcpy(&img.pixels[i], data, 4);
    return img;
  };
  const auto a = image(wa, ha), b = image(wb, hb);
  const double psnr = fg::metrics::psnr(a, b);
  const double ssim = fg::metrics::ssim(a, b);
  const double flip = fg::metrics::flip(a, b, ppd);
  const double hdr = fg::metrics::hdr_flip(a, b, ppd);
  (void)fg::metrics::non_finite(a);
  if (!std::isnan(flip) && (flip < 0.0 || flip > 1.0)) __builtin_trap();
  if (!std::isnan(hdr) && (hdr < 0.0 || hdr > 1.0)) __builtin_trap();
  (void)psnr;
  (void)ssim;
  return 0;
}
