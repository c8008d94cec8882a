#pragma once
// Image-quality metrics for comparing captures against references: PSNR, SSIM, FLIP (LDR and
// HDR), temporal instability and a heat map for error maps.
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
#include <cstdint>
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
/// psnr over the pixels where `mask` (one byte per pixel) is not zero; NaN when no pixel is
/// masked in or the mask's size is not the images'.
double psnr_masked(const io::Image& a, const io::Image& b, const std::vector<std::uint8_t>& mask, double peak = 1.0);
/// psnr of a sequence against its reference: 10 log10(peak^2 / the mean over the frames of each
/// frame's MSE), so each frame counts by its squared error. Unlike one frame's PSNR it does not
/// hang on where that frame's jitter fell. +infinity when every frame matches; NaN when the
/// sequences are empty or differ in length, or any frame's psnr is NaN.
double psnr_over(const std::vector<io::Image>& test, const std::vector<io::Image>& reference, double peak = 1.0);
/// psnr_over with each frame's squared error taken over the pixels where `mask` is not zero (one
/// mask for every frame, as psnr_masked).
double psnr_over_masked(const std::vector<io::Image>& test, const std::vector<io::Image>& reference,
                        const std::vector<std::uint8_t>& mask, double peak = 1.0);

/// Mean SSIM (Wang et al. 2004: Gaussian window 11x11, sigma 1.5, K1 0.01, K2 0.03, L 1) of the
/// Rec. 709 luminance of values clamped to [0, 1], over window positions fully inside the image.
/// An image smaller than 11 pixels in a dimension uses the largest odd window that fits both
/// dimensions (sigma stays 1.5, weights renormalised). NaN when not comparable.
double ssim(const io::Image& a, const io::Image& b);

/// The range of pixels per degree FLIP accepts: its filters grow with the square of it, and 250
/// is beyond any display a person looks at (an 8K monitor 0.7 m wide at 1.5 m is about 210).
inline constexpr double kMinPixelsPerDegree = 1.0;
inline constexpr double kMaxPixelsPerDegree = 250.0;

/// LDR FLIP (Andersson et al. 2020) of `test` against `reference`, both sRGB-encoded display
/// values (as PNGs store them; values are clamped to [0, 1]). Returns the mean per-pixel error in
/// [0, 1]; when `error_map` is given it receives the per-pixel error (1 channel). NaN when not
/// comparable or `pixels_per_degree` is outside [kMinPixelsPerDegree, kMaxPixelsPerDegree]. 67 ppd
/// is the paper's default (a 0.7 m wide 4K monitor at 0.7 m).
double flip(const io::Image& reference, const io::Image& test, double pixels_per_degree = 67.0,
            io::Image* error_map = nullptr);

/// The exposures HDR-FLIP shows an image at: `count` stops evenly spaced from `start` to `stop`
/// inclusive (in log2 units: a linear value v is seen as 2^c v).
struct HdrFlipExposures {
  double start = 0.0;
  double stop = 0.0;
  int count = 0;
};

/// HDR-FLIP's exposure range for `reference` (linear values), from Andersson et al. 2021: with Y
/// the Rec. 709 luminance and x_max ~ 2.119 the value the tone curve (see hdr_flip) maps to 0.85,
/// start = log2(x_max / max Y), stop = log2(x_max / median Y), count = max(2, ceil(stop - start)).
/// Negative samples count as 0 and pixels with a non-finite colour channel are left out; the
/// median of an even count is the mean of the two middle values; a zero median (more than half the
/// pixels black) is replaced by the smallest positive luminance; max Y = 0 gives start = stop = 0.
/// {NaN, NaN, 0} for a malformed image.
HdrFlipExposures hdr_flip_exposures(const io::Image& reference);

/// HDR-FLIP (Andersson, Nilsson, Shirley and Akenine-Möller, EG 2021) of `test` against
/// `reference`, both linear HDR (as EXRs store them). At each exposure c of
/// hdr_flip_exposures(reference) both images are tone mapped per colour channel with Narkowicz's
/// ACES fit, pre-exposure 0.6 folded in, t(x) = (0.6^2 2.51 x^2 + 0.6 0.03 x) / (0.6^2 2.43 x^2 +
/// 0.6 0.59 x + 0.14) of x = 2^c v, clamped to [0, 1], sRGB-encoded and compared with `flip`. The
/// per-pixel error is the maximum over the exposures, in [0, 1]; the result is its mean, and
/// `error_map` (when given) receives it (1 channel). Negatives and NaN count as 0, +infinity as
/// the brightest value. `used` (when given) receives the exposures, even when the result is NaN:
/// NaN when not comparable or `pixels_per_degree` is not positive and finite. One LDR FLIP per
/// exposure, so it costs `count` times `flip`.
double hdr_flip(const io::Image& reference, const io::Image& test, double pixels_per_degree = 67.0,
                io::Image* error_map = nullptr, HdrFlipExposures* used = nullptr);

/// Mean absolute difference of Rec. 709 luminance between consecutive frames, averaged over the
/// pairs: a flicker measure. 0 for fewer than two frames; NaN when consecutive frames are not
/// comparable.
double temporal_instability(const std::vector<io::Image>& frames);

/// Flicker against a reference sequence: for each pair of consecutive frames, the mean absolute
/// difference between the test's change of Rec. 709 luminance and the reference's own change at
/// the same pixel, averaged over the pairs. Motion the reference has is not counted against the
/// test, only what the test adds or misses (aliasing crawl, ghosting, lag). 0 for fewer than two
/// frames; NaN when the sequences differ in length or any frame is not comparable.
double temporal_error(const std::vector<io::Image>& test, const std::vector<io::Image>& reference);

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

/// display_encode applied to `image` itself, so no second copy is held.
void display_encode_in_place(io::Image& image);

}  // namespace fg::metrics
