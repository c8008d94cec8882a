#pragma once
// A reflection term against its ground truth over a mask of pixels: as it is (a miss, at
// confidence 0, is black), and split into coverage (the share of the mask it is confident on)
// and accuracy there (its premultiplied colour divided by its confidence). What `fg bench
// --reference mirror` reports, once over the present mask and once over the whole floor.

#include <cstdint>
#include <vector>

#include "framegraph/io/image.hpp"

namespace fg::metrics {

/// The scores of a reflection over one mask. NaN where a score has no pixel to be taken over.
struct ReflectionScore {
  double pixel_share = 0;   ///< the mask's pixels over the image's
  double psnr = 0;          ///< dB, display-encoded (display_encode), over the mask, misses black
  double flip = 0;          ///< mean HDR-FLIP over the mask
  double coverage = 0;      ///< the share of the mask's pixels whose confidence (alpha) is at least `covered`
  double covered_psnr = 0;  ///< PSNR over those pixels of the colour divided by its confidence
  double covered_flip = 0;  ///< mean HDR-FLIP there of the same
};

/// Scores `test` (linear HDR, its confidence in channel 3, its colour premultiplied by it; no
/// channel 3: confidence 1) against `truth` (linear HDR) over the pixels each of `masks` (one
/// byte a pixel) keeps, one score a mask, in order; a pixel counts as covered where its
/// confidence is at least `covered`. The error maps are made once for all the masks. Images of
/// different sizes, or a mask of the wrong size, give NaN throughout (for that mask).
std::vector<ReflectionScore> reflection_scores(const io::Image& truth, const io::Image& test,
                                               const std::vector<std::vector<std::uint8_t>>& masks, double covered);

}  // namespace fg::metrics
