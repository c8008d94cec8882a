#pragma once
// Measuring the room's reflections, for the quality tests and the reflection benchmark: the
// reflection pipeline declared in code with the knobs a study turns, run frame by frame on the
// device, and compared with its ground truths: the planar mirror (a perfect mirror floor's exact
// reflection) and a converged many-ray render of the same frame (a glossy floor's).

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/truth/reference.hpp"

namespace fg::passes::study {

/// The knobs of the room's reflection pipeline.
struct Settings {
  Extent2D size{160, 90};
  std::string camera = "static";  ///< a camera path name
  float camera_speed = 1.0f;      ///< multiplies the path's rates (scene::CameraPath::at_speed)
  scene::SceneOptions scene;
  bool gbuffer_jitter = true;
  /// The `ssr` pass's type: that of one of graphs/studies/reflections*.yaml (tracers()); empty
  /// for reflections.yaml's, the linear tracer.
  std::string tracer;
  int rays = 1;
  bool ssr_jitter = true;
  int seed = 0;
  int max_steps = 256;  ///< max_steps
  double stride = 1.0;
  double thickness = 0.1;
  double edge_fade = 0.1;
  double max_roughness = 0.6;
  std::string method = "surface";
  std::string clamp = "none";
  std::string ray_vectors = "average";
  double blend = 0.9;
  double parallax_k = 0.02;
  bool reflection_vector = false;  ///< also write reflect.reproject's `vector` output
};

/// The study graph of the settings' tracer (graphs/studies/reflections*.yaml) with the settings'
/// knobs: gbuffer -> lighting -> [hiz] -> ssr -> reflections -> composite. Every resource is an
/// output, so any can be read after a frame (this costs aliasing, which a study does not
/// measure). Empty, with errors in `diags`, when no study graph has that tracer.
GraphDesc graph(const Settings& s, Diagnostics& diags);

/// The tracers the study can measure: the `ssr` pass's type in each study graph, in file order.
std::vector<std::string> tracers(Diagnostics& diags);

/// Whether the tracer type has the param (a linear tracer's `stride`).
bool declares(const std::string& tracer, const std::string& param);

/// The room with the settings' scene options and camera path (faster or slower by camera_speed).
scene::Runtime runtime(const Settings& s, Diagnostics& diags);

/// The pipeline on the device with its scene, run frame after frame.
class Pipeline {
 public:
  Pipeline(vk::Context& ctx, const Settings& s, Diagnostics& diags, const vk::PassLibrary& lib);
  bool ok() const { return gpu_ && gpu_->ok(); }
  void frame();
  std::uint64_t last() const { return next_ - 1; }
  /// Layer 0 of a colour resource as 4 floats per texel, after the last frame.
  std::vector<glm::vec4> rgba(const std::string& name) const;
  /// The depth after the last frame.
  std::vector<float> depth() const;
  const Settings& settings() const { return settings_; }
  const GraphDesc& graph() const { return graph_; }
  scene::Runtime& rt() { return *rt_; }
  const scene::Runtime& rt() const { return *rt_; }
  vk::GpuGraph& gpu() { return *gpu_; }

 private:
  Settings settings_;
  GraphDesc graph_;
  std::unique_ptr<scene::Runtime> rt_;  // passes hold its address
  std::unique_ptr<vk::GpuGraph> gpu_;
  std::unique_ptr<vk::Runner> runner_;
  std::uint64_t next_ = 0;
};

/// The planar mirror ground truth of a pipeline's frames.
class MirrorTruth {
 public:
  MirrorTruth(vk::Context& ctx, Pipeline& p, Diagnostics& diags);
  bool ok() const { return renderer_.ok(); }
  struct Frame {
    std::vector<glm::vec4> color;      ///< what a perfect mirror floor shows at each pixel
    std::vector<std::uint8_t> mask;    ///< floor pixels whose reflected point is on screen and visible
    std::vector<glm::vec2> reflected;  ///< where the reflected point is in this frame (pixels; masked pixels)
  };
  /// The truth of the pipeline's last frame.
  Frame render(Diagnostics& diags);

 private:
  Pipeline& p_;
  truth::MirrorReferenceRenderer renderer_;
};

/// A converged reflection of frame `frame`: `renders` renders of it with the settings' pipeline at
/// 16 rays per pixel, a new seed each and no history, averaged (premultiplied, like the pass):
/// 16 x renders rays per pixel, no temporal accumulation.
std::vector<glm::vec4> converged_reflection(vk::Context& ctx, const Settings& s, std::uint64_t frame, int renders,
                                            Diagnostics& diags, const vk::PassLibrary& lib);

/// converged_reflection as a truth: divided by its confidence where that exceeds 0.5, and the
/// mask of those pixels (the rest are not truth for anything).
struct ConvergedTruth {
  std::vector<glm::vec4> color;
  std::vector<std::uint8_t> mask;
};
ConvergedTruth converged_truth(vk::Context& ctx, const Settings& s, std::uint64_t frame, int renders,
                               Diagnostics& diags, const vk::PassLibrary& lib);

/// This frame's reflection without history, from its hits and lit colour (reflect.reproject's
/// resolve): the mean over rays of confidence x colour at the hit. Layer 0 only (one ray).
std::vector<glm::vec4> resolve(const std::vector<glm::vec4>& hits, const std::vector<glm::vec4>& color, Extent2D size);

/// How far a premultiplied reflection is from a truth (full confidence) on `mask`.
struct Error {
  double psnr = 0;      ///< of display-encoded colours, where the reflection has confidence
  double coverage = 0;  ///< the fraction of masked pixels with confidence above one half
  std::size_t pixels = 0;
};
Error compare(const std::vector<glm::vec4>& reflection, const std::vector<glm::vec4>& truth,
              const std::vector<std::uint8_t>& mask, Extent2D size);

/// The premultiplied reflection as the composite adds it (misses add nothing) against the truth
/// at full confidence, over all of `mask`: PSNR of display-encoded colours. Counts coverage and
/// accuracy together.
double compare_all(const std::vector<glm::vec4>& reflection, const std::vector<glm::vec4>& truth,
                   const std::vector<std::uint8_t>& mask, Extent2D size);

/// Floor pixels: where the depth shows the scene's mirror plane.
std::vector<std::uint8_t> floor_mask(const Pipeline& p, const std::vector<float>& depth);

}  // namespace fg::passes::study
