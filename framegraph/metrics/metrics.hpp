#pragma once
// Image-quality metrics for comparing captures against references: PSNR, SSIM, FLIP, temporal
// instability and a heat map for error maps.
//
// Design for bad input: call `comparable` first; it is the one place that reports a size or
// channel mismatch as a diagnostic. The metric functions themselves do not report: given images
// that `comparable` would reject they return NaN (never read out of bounds, never throw), so a
// caller that skipped the check sees an obviously invalid number rather than a plausible one.
//
// Channels: "RGB" means the first three channels; 1- and 2-channel images are treated as grey
// (channel 0 as R = G = B). Alpha is ignored everywhere except psnr of 1- and 2-channel images,
// which uses all channels.

#include <cstddef>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/io/image.hpp"

namespace fg::metrics {

/// True when `image` is well formed: non-empty, 1..4 channels, pixels.size() == w * h * channels.
/// Otherwise false with an error in `diags` prefixed by `what` (e.g. the file name).
bool well_formed(const io::Image& image, const std::string& what, Diagnostics& diags);

/// True when both images are well formed and share width, height and channel count; otherwise
/// false with an error naming `a_name` / `b_name` in `diags`. Call this before the metrics below.
bool comparable(const io::Image& a, const io::Image& b, Diagnostics& diags, const std::string& a_name = "a",
                const std::string& b_name = "b");

/// Peak signal-to-noise ratio in dB over the first 3 channels (all channels if fewer):
/// 10 log10(peak^2 / MSE). +infinity for identical images; NaN when not comparable or the
/// images hold non-finite values.
double psnr(const io::Image& a, const io::Image& b, double peak = 1.0);

/// Mean SSIM (Wang et al. 2004: Gaussian window 11x11, sigma 1.5, K1 0.01, K2 0.03, L 1) of the
/// Rec. 709 luminance of values clamped to [0, 1], over window positions fully inside the image.
/// An image smaller than 11 pixels in a dimension uses the largest odd window that fits both
/// dimensions (sigma stays 1.5, weights renormalised). NaN when not comparable.
double ssim(const io::Image& a, const io::Image& b);

/// LDR FLIP (Andersson et al. 2020) of `test` against `reference`, both sRGB-encoded display
/// values (as PNGs store them; values are clamped to [0, 1]). Returns the mean per-pixel error in
/// [0, 1]; when `error_map` is given it receives the per-pixel error (1 channel). NaN when not
/// comparable or `pixels_per_degree` is not positive and finite. 67 ppd is the paper's default
/// (a 0.7 m wide 4K monitor at 0.7 m).
double flip(const io::Image& reference, const io::Image& test, double pixels_per_degree = 67.0,
            io::Image* error_map = nullptr);

/// Mean absolute difference of Rec. 709 luminance between consecutive frames, averaged over the
/// pairs: a flicker measure. 0 for fewer than two frames; NaN when consecutive frames are not
/// comparable.
double temporal_instability(const std::vector<io::Image>& frames);

/// How many pixels hold at least one NaN or infinity in any channel.
std::size_t non_finite(const io::Image& image);

/// Colours a 1-channel error map (channel 0 of a wider one) with a magma-like, perceptually
/// ordered ramp (dark purple at 0 to pale yellow at 1) of values clamped to [0, 1]; NaN maps to 0.
/// Returns 3-channel 8-bit sRGB ready for write_png; empty for a malformed map.
io::Image8 heat_map(const io::Image& error_map);

/// Linear HDR as a viewer would see it, for comparing HDR images with the LDR metrics: Reinhard
/// x / (1 + x) per colour channel (negatives and NaN to 0), then the sRGB transfer curve. A
/// fourth channel is kept as is.
io::Image display_encode(const io::Image& hdr);

}  // namespace fg::metrics
