#pragma once
// Ground truths by accumulation: the scene part of a graph rendered many times, with the camera's
// sub-pixel offset spread over the pixel (supersampling) or its centre of projection over a
// lens's aperture (depth of field), averaged in linear HDR; and the planar mirror for SSR. The
// bench-and-test library's (fg_truth): fg run --reference, fg bench and the quality tests use it;
// the shipped passes do not. It finds the scene's passes by their roles (PassRoles) and builds
// them from the library the caller runs the graph with, plugins included.

#include <memory>
#include <string>

#include "framegraph/core/builder.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/thin_lens.hpp"
#include "framegraph/vk/gpu_graph.hpp"

namespace fg::truth {

/// An rgba16f readback as a linear float image (4 channels).
io::Image hdr_image(const vk::Readback& r);

/// An rgba8 readback (display-encoded, as a tonemap pass writes it) as floats in [0, 1], 4 channels.
io::Image display_image(const vk::Readback& r);

/// Renders `resource` of `graph` (culled down to what produces it) at `frame` for `samples`
/// sub-pixel offsets on a stratified sqrt(samples) x sqrt(samples) grid over the pixel (a box
/// filter one pixel wide; samples is rounded up to a square) and returns their mean. The camera
/// path, time and scene are `rt`'s. An rgba16f resource is averaged in linear HDR; an rgba8 one
/// (a tonemapped display image) in display space, as a reference rendered at sqrt(samples) times
/// the size and box-filtered down after tonemapping is, but for the scene's textures: every sample
/// takes them at the mip level of this image's pixels (a LOD bias of 0 through
/// Runtime::lod_bias_override, whatever the graph's lod_bias), display-resolution texture detail,
/// where a render sqrt(samples) times larger would pick finer levels. Errors go to `diags`;
/// returns nullopt then.
std::optional<io::Image> render_reference(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                          const std::string& resource, scene::Runtime& rt, std::uint64_t frame,
                                          int samples, Extent2D size, Diagnostics& diags);

/// The depth-of-field ground truth: `resource` (the lit colour) of `graph`, culled to what
/// produces it, rendered `samples` times (rounded up to a square) through a pinhole placed on
/// the aperture of `lens` (stratified over the disc by the concentric map, the strata in a fixed
/// shuffled order) with the frustum sheared so the focal plane stays put, each with its own
/// sub-pixel jitter (a Halton sequence), averaged in linear HDR. The aperture's radius is the one
/// whose blur matches the lens's CoC on this image (scene::ThinLens::aperture_radius_m); the CoC is not
/// clamped to max_coc. The textures are sampled as render_reference samples them.
/// Errors go to `diags`; returns nullopt then.
std::optional<io::Image> render_lens_reference(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                               const std::string& resource, scene::Runtime& rt, std::uint64_t frame,
                                               int samples, Extent2D size, const scene::ThinLens& lens,
                                               Diagnostics& diags);

/// The planar-reflection ground truth for SSR on a scene's mirror plane (Scene::mirror_plane).
struct MirrorReference {
  io::Image color;            ///< what a perfect mirror in the plane shows at each pixel (4 channels, linear HDR)
  std::vector<float> depth;   ///< the mirrored render's reverse-Z depth (0: the mirror shows the sky)
  scene::FrameCamera camera;  ///< the mirrored camera it was drawn with (view = view * R)
};

/// Renders `resource` (the lit colour) of `graph`, culled to what produces it, with the camera
/// reflected about the scene's mirror plane and the same jitter as the graph's G-buffer: the
/// G-buffer drops what lies on or behind the plane, so each pixel shows the reflected scene with
/// the same lighting. Built once, rendered for any frame.
class MirrorReferenceRenderer {
 public:
  /// Errors (no mirror plane, no pass making the scene's depth, history in what produces `resource`) go to `diags`
  /// and leave ok() false.
  MirrorReferenceRenderer(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                          const std::string& resource, scene::Runtime& rt, Extent2D size, Diagnostics& diags);
  ~MirrorReferenceRenderer();
  bool ok() const { return gpu_ != nullptr; }
  /// The mirror reference of `frame`; rt.mirror and rt.drawn are as they were afterwards.
  std::optional<MirrorReference> render(std::uint64_t frame, Diagnostics& diags);

 private:
  vk::Context& ctx_;
  scene::Runtime& rt_;
  std::string resource_, depth_;
  std::unique_ptr<vk::GpuGraph> gpu_;
};

/// One mirror reference of `frame` (a MirrorReferenceRenderer used once).
std::optional<MirrorReference> render_mirror_reference(vk::Context& ctx, const vk::PassLibrary& lib,
                                                       const GraphDesc& graph, const std::string& resource,
                                                       scene::Runtime& rt, std::uint64_t frame, Extent2D size,
                                                       Diagnostics& diags);

}  // namespace fg::truth
