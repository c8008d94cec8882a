#pragma once
// The measuring engine behind `fg bench` and `fg tune`: a graph as written, a scene and its camera
// paths on one device; any combination of param settings run frame after frame, timed per pass
// against a same-bytes copy measured in the same run, and its output scored against the ground
// truths that fit the graph, rendered once per camera path and frame and cached on disk.
//
// The ground truths (`--reference`):
// - ssaa:N  the graph's output with its estimators taken out (TAA, depth of field, the reflection
//           chain), supersampled on an N-sample grid over each pixel, averaged as the output is
//           stored (display space for rgba8, linear for rgba16f).
// - lens:N  the same, rendered through points of the aperture of the graph's depth-of-field
//           pass's lens with pixel jitter: the ground truth of depth of field and of anti-aliasing
//           at once.
// - mirror  the reflection term (the composite's reflection input) against the planar mirror on
//           the scene's mirror plane, over the mirror pixels whose reflected point is visible.
// `auto` takes lens:64 when the graph has a depth-of-field pass, else ssaa:64, plus mirror when
// it has a composite of screen-space reflections and the scene a mirror plane. Screen-space
// reflections have no ground truth at the output (the references have no reflections), so on a
// graph with a reflection chain the output is scored over the pixels the composite adds no
// reflection to (roughness at or above its fade's end), and reflections by the mirror group.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/scene/runtime.hpp"

namespace fg::vk {
class Context;
}

namespace fg::cli::bench {

/// One param set to one value, as `--set` takes it (`pass.param=value`).
struct Setting {
  std::string pass, param, value;
  std::string text() const { return pass + "." + param + "=" + value; }
};

/// A point of a sweep: the settings applied over the graph as written (none: the graph itself).
struct Combination {
  std::vector<Setting> settings;
  /// `pass.param=value` joined by spaces, or "as written".
  std::string label() const;
};

/// A ground truth to score against.
struct ReferenceSpec {
  enum class Kind { ssaa, lens, mirror } kind = Kind::ssaa;
  int samples = 64;
  std::string name() const;  ///< ssaa:64, lens:64, mirror
};

/// Checks a setting against `graph` and the param's schema; false with an error in `diags`.
bool check_setting(const GraphDesc& graph, const Registry& reg, const Setting& s, Diagnostics& diags);

/// Parses one `--reference` value (auto, ssaa:N, lens:N, mirror); false with a message in `why`.
bool parse_reference_arg(const std::string& text, std::vector<ReferenceSpec>& out, bool& is_auto, std::string& why);

struct Options {
  std::string graph_path;
  std::string scene = "room";
  std::vector<std::string> scene_options;
  std::vector<std::string> cameras;  ///< empty: the scene's default path
  std::string size;                  ///< WxH; empty: 320x180
  int frames = 16;                   ///< per measurement, warm-up included
  int warmup = 3;                    ///< frames not timed
  int instances = 2;                 ///< times each graph is built and run; each pass keeps the lowest median
  std::vector<std::string> references{"auto"};
  std::string output;                ///< the resource scored; empty: the graph's first output
  std::string device;
  bool validate = false;
  std::string cache_dir;             ///< references are cached here (DIR/references)
  std::string crops_dir;             ///< crops of each measurement go here (DIR/crops); empty: none
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal) to stop a measurement between frames
};

/// One pass's time in one measurement.
struct PassTime {
  std::string pass, type;
  double ms = 0;          ///< median GPU time (timestamps, work serialised) over the timed frames, lowest of the instances
  double copy_ratio = 0;  ///< ms over the same-bytes copy's
};

/// The output's (or the reflection's) error against one ground truth.
struct Score {
  std::string reference;  ///< ssaa:64, lens:64, mirror
  std::string resource;   ///< what was scored
  double psnr = 0;        ///< dB, display-encoded, over `pixels`
  double ssim = 0;        ///< over the whole image (NaN for the mirror group)
  double flip = 0;        ///< mean LDR FLIP (rgba8) or HDR-FLIP (rgba16f) over `pixels`
  double temporal = 0;    ///< metrics::temporal_error over the last frames on moving paths; NaN on a still one
  double pixel_share = 1; ///< share of the image scored
};

/// What one combination gave on one camera path.
struct Measurement {
  std::string camera;
  double frame_ms = 0;        ///< the sum of the passes' medians
  double frame_noise_ms = 0;  ///< 1.4826 x the median absolute deviation of the timed frames' sums (a robust sigma)
  std::vector<PassTime> passes;
  std::uint64_t memory_bytes = 0;  ///< device memory the plan places (transients aliased, history copies)
  double copy_ms = 0;              ///< the same-bytes copy of the run that measured it
  std::vector<Score> scores;
  std::vector<std::string> crops;  ///< files written under crops_dir: output, reference, error map
};

/// The engine: the graph, the scene, the device, the copy baseline and the references.
class Session {
 public:
  /// Errors (graph, scene, camera, size, references that do not fit the graph) go to `diags` and
  /// leave ok() false; `usage` is set when it was the command line's fault.
  Session(const Options& o, const Registry& reg, Diagnostics& diags, bool& usage);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool ok() const { return ok_; }

  /// Runs `c` on camera `camera_index`; nullopt with an error in `diags` when the graph does not
  /// build with those settings. `crop_stem` names its crop files (empty: no crops).
  std::optional<Measurement> measure(const Combination& c, std::size_t camera_index, const std::string& crop_stem,
                                     Diagnostics& diags);

  const std::vector<std::string>& cameras() const { return camera_names_; }
  const std::vector<ReferenceSpec>& references() const { return refs_; }
  const GraphDesc& graph() const { return base_; }
  const Registry& registry() const { return reg_; }
  Extent2D size() const { return size_; }
  double copy_ms() const { return copy_ms_; }
  std::string device_name() const;
  const std::string& output() const { return output_; }
  /// A text describing the run's configuration (graph contents, scene, size, frames, references):
  /// results of a run with another identity are not resumed.
  const std::string& identity() const { return identity_; }
  /// Notes on what was scored, for the report.
  const std::vector<std::string>& notes() const { return notes_; }
  /// Validation errors reported so far (0 unless --validate).
  std::uint64_t validation_errors() const;
  /// References rendered in this run, and read back from the cache.
  int references_rendered() const { return rendered_; }
  int references_cached() const { return cached_hits_; }

 private:
  struct Camera;
  std::string ref_key(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame) const;
  const io::Image* reference(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame, Diagnostics& diags);
  bool build_reference_graph(Diagnostics& diags);
  void choose_crop(const io::Image& err, std::size_t camera);

  const Registry& reg_;
  Options o_;
  bool ok_ = false;
  GraphDesc base_;      ///< the graph as written
  GraphDesc ref_graph_; ///< estimators taken out
  std::string output_, ref_output_, reflection_, normal_, depth_, lit_, lens_pass_;
  bool has_composite_ = false;
  Format output_format_ = Format::rgba8;
  double fade_end_ = 0.6;  ///< the composite's roughness_fade end
  Extent2D size_{320, 180};
  double copy_ms_ = 0;
  std::vector<ReferenceSpec> refs_;
  std::vector<std::string> camera_names_;
  std::vector<std::unique_ptr<Camera>> cams_;
  std::unique_ptr<vk::Context> ctx_;
  std::string identity_, identity_graph_;
  std::vector<std::string> notes_;
  std::map<std::string, io::Image> cache_;
  std::map<std::string, std::pair<io::Image, std::vector<std::uint8_t>>> mirror_cache_;
  int rendered_ = 0, cached_hits_ = 0;
};

}  // namespace fg::cli::bench
