#pragma once
// Measuring TAA on the room, for the quality tests and the TAA benchmark: a graph whose output is
// TAA's, run frame after frame on one camera path, against two ground truths of the same frames
// and against the plain aliased frame (one unjittered sample per pixel, no TAA), which is what a
// user gets without TAA and so the baseline TAA must beat.
//
// The ground truths are the scene supersampled on an 8x8 grid over each pixel (64 samples) and
// box-filtered, at the same frame time:
// - in display space: the graph's displayed image (its tonemap's output) rendered with TAA taken
//   out (its readers read the scene colour), each sample tonemapped before the mean, as a
//   reference rendered at 8x the size and filtered down after tonemapping is. The test is the
//   graph's displayed image. This is the one no TAA setting can tune to.
// - in linear HDR: the scene colour's mean, compared with TAA's HDR output, both through
//   metrics::display_encode (the project's earlier measure, kept beside it).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::passes::taa_study {

struct Options {
  Extent2D size{320, 180};
  std::uint64_t frames = 32;  ///< frames run; the scores are of the last one
  int window = 8;             ///< the last `window` frames give the temporal scores
  int samples = 64;           ///< per pixel in each reference
  std::string output = "taa_out";   ///< TAA's output
  std::string scene_color = "hdr";  ///< the jittered scene colour TAA reads
  std::string display = "ldr";      ///< the displayed image (rgba8, tonemapped from `output`)
};

/// A sequence's scores at one camera.
struct Scores {
  double psnr = 0;            ///< dB, last displayed frame against the display-space reference
  double psnr_window = 0;     ///< dB, metrics::psnr_over the window's displayed frames, same references
  double flip = 0;            ///< LDR FLIP, same pair
  double psnr_hdr = 0;        ///< dB, last frame's HDR output against the HDR-averaged reference
  double temporal_error = 0;  ///< metrics::temporal_error over the window, against the display-space references
  double instability = 0;     ///< metrics::temporal_instability over the window (the test alone)
};

/// `taa`'s params with its motion-adaptive knobs off (reconstruction centre, history_sharpness 0,
/// motion_blend 0) and the usual 1.25-sigma variance box: the TAA this project had before them,
/// which the quality tests and the benchmark compare against.
std::map<std::string, ParamValue> classic_params();
/// A displayed image (floats in [0, 1], already encoded) as 8-bit RGB, for a PNG.
io::Image8 display_png(const io::Image& shown);
/// `image` resized to `size` by bilinear interpolation between texel centres (edges clamped).
io::Image resize_bilinear(const io::Image& image, Extent2D size);
/// `graph` with every `taa` pass given classic_params().
GraphDesc with_classic_taa(GraphDesc graph);

/// `graph` with the pass that writes `taa_output` taken out and its readers reading `scene_color`
/// instead: what the display shows without TAA. Throws std::invalid_argument when no pass writes
/// `taa_output`.
GraphDesc without_taa(const GraphDesc& graph, const std::string& taa_output, const std::string& scene_color);

/// The references and the aliased frames of one camera path, rendered once; then any graph with
/// the same scene passes scored against them.
class Camera {
 public:
  /// `graph` is the TAA graph: its scene passes, TAA writing `o.output` and the display chain
  /// after it; `rt` the scene and camera path. Errors go to `diags` and leave ok() false.
  Camera(vk::Context& ctx, const GraphDesc& graph, scene::Runtime& rt, const Options& o, Diagnostics& diags);
  bool ok() const { return ok_; }
  /// The plain aliased frame's scores.
  const Scores& aliased() const { return aliased_; }
  /// `graph` (the same resources, any TAA) run from frame 0 to the last with `lib`; nullopt with
  /// an error in `diags` when it does not build.
  std::optional<Scores> score(const GraphDesc& graph, const vk::PassLibrary& lib, Diagnostics& diags);
  /// `graph` run at `size` instead (a render size below the display's), each displayed frame and
  /// its HDR output resized bilinearly to the display size before they are scored: what a plain
  /// upscale of a lower-resolution TAA gives.
  std::optional<Scores> score_resized(const GraphDesc& graph, Extent2D size, const vk::PassLibrary& lib,
                                      Diagnostics& diags);
  /// The last frame's display-space reference and the displayed image `score` saw last.
  const io::Image& reference() const { return display_.back(); }
  const io::Image& last_scored() const { return last_; }
  /// The last frame's plain aliased frame as displayed.
  const io::Image& aliased_image() const { return aliased_last_; }

 private:
  Scores scores(const std::vector<io::Image>& window, const io::Image& hdr_last) const;
  vk::Context& ctx_;
  scene::Runtime& rt_;
  Options o_;
  bool ok_ = false;
  std::vector<io::Image> display_;  // display-space references of the window's frames
  io::Image hdr_;                   // the HDR-averaged reference of the last frame, display-encoded
  Scores aliased_;
  io::Image last_;
  io::Image aliased_last_;
};

}  // namespace fg::passes::taa_study
