#pragma once
// Measuring depth of field in the room, for the quality tests and the DoF benchmark: the
// document's cases (an in-focus object over a blurred background, a blurred near object over an
// in-focus background, a focus pull), a graph of gbuffer -> lighting -> dof with any type and
// params, the lens-accumulation ground truth of the same lens, and errors over the whole image
// and over the band around the near object's silhouette.

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "passes/dof/dof_lens.hpp"

namespace fg::passes::dof_study {

/// One camera set-up with its lens. The lens is stated for a 1280-pixel-wide image; at other
/// widths the focal length scales by sqrt(1280 / width), so the CoC keeps the same share of the
/// image (it grows with f^2 and with the width) and a small test image shows the same blur.
struct Case {
  std::string name;
  std::string camera;  ///< a camera path or view of the room
  double focus_m = 5.0;
  double f_number = 2.0;
  double focal_mm_at_1280 = 50.0;
  /// The near object: silhouette pixels are depth edges whose nearer side is closer than this.
  double near_object_m = 0.0;
  ThinLens lens(std::uint32_t width) const;
};

/// portrait (the gold sphere in focus, the back wall blurred), foreground (the glossy sphere
/// blurred, the rough box in focus) and the focus pull over the camera home (near, mid, far).
std::vector<Case> cases();
/// The case called `name`; nullopt if none.
std::optional<Case> find_case(const std::string& name);

/// A depth-of-field pass to measure: its type and the params it gets beyond the lens.
struct Variant {
  std::string label;
  std::string type = "dof.gather";
  std::map<std::string, ParamValue> params;
};

/// graphs/studies/dof.yaml: gbuffer (no jitter) -> lighting -> dof; every resource an output. The lens params come from
/// `c` at `size`; max_coc is 64 unless the variant sets it (the reference does not clamp).
GraphDesc graph(const Case& c, const Variant& v, Extent2D size, Diagnostics& diags);

/// The room with the case's camera.
std::unique_ptr<scene::Runtime> runtime(const Case& c, Diagnostics& diags);

/// What one variant made of one case, and what the scene looked like without it.
struct Render {
  io::Image dof;             ///< the pass's output, linear HDR, 4 channels
  io::Image sharp;           ///< the lit colour it blurred
  std::vector<float> depth;  ///< reverse-Z
  std::uint32_t background_guards = 0, foreground_guards = 0;  ///< the pass's guard counters
};
std::optional<Render> render(vk::Context& ctx, const Case& c, const Variant& v, Extent2D size, Diagnostics& diags,
                             const vk::PassLibrary& lib);

/// The lens-accumulation ground truth of the case at `size` with `samples` samples.
std::optional<io::Image> reference(vk::Context& ctx, const Case& c, Extent2D size, int samples, Diagnostics& diags);

/// Pixels within `radius` pixels of a silhouette of the case's near object: a depth edge
/// between 4-neighbours (view depths differing by more than 30 %) whose nearer side is closer
/// than near_object_m.
std::vector<std::uint8_t> silhouette_band(const Case& c, const std::vector<float>& depth, Extent2D size, int radius);

/// The errors of `test` against `truth` (linear HDR): PSNR of display-encoded colours and mean
/// HDR-FLIP, over the whole image and over `band`.
struct Error {
  double psnr = 0, psnr_band = 0;
  double flip = 0, flip_band = 0;
  std::size_t band_pixels = 0;
};
Error compare(const io::Image& truth, const io::Image& test, const std::vector<std::uint8_t>& band);

}  // namespace fg::passes::dof_study
