#pragma once
// The measuring engine behind `fg bench` and `fg tune`: a graph as written, a scene and its camera
// paths on one device; any combination of param settings run frame after frame, timed per pass,
// and its output scored against the ground truths that fit the graph, rendered once per camera
// path and frame and cached on disk.
//
// Two time axes, never mixed in one run:
// - measured: each pass's GPU time by its timestamps (work serialised), the median over a
//   round's timed frames; a combination is timed in several rounds, each a fresh build,
//   interleaved with the other combinations' rounds by the caller, beside a same-bytes copy
//   timed in each round. On lavapipe these are a CPU's costs, and noisy.
// - model: each pass's time on a GPU model (framegraph/vk/cost.hpp): the frame is captured with
//   its loops' trips counted, its programs compiled by that GPU's compiler. The same every run.
//
// The ground truths (`--reference`):
// - ssaa:N  the graph's output with its estimators taken out (TAA, depth of field, the reflection
//           chain), supersampled on an N-sample grid over each pixel, averaged as the output is
//           stored (display space for rgba8, linear for rgba16f).
// - lens:N  the same, rendered through points of the aperture of the graph's depth-of-field
//           pass's lens with pixel jitter: the ground truth of depth of field and of anti-aliasing
//           at once.
// - mirror  the reflection term (the composite's reflection input) against the planar mirror on
//           the scene's mirror plane, over two masks: the present mask (the mirror pixels whose
//           reflected point is on screen and visible: what SSR can find) and the whole floor
//           (every mirror pixel in view, its reflection on screen, off it or the sky); each also
//           split into coverage (the share of its pixels the reflection is confident on) and
//           accuracy there (the reflection divided by its confidence).
// `auto` takes lens:64 when the graph has a depth-of-field pass, else ssaa:64, plus mirror when
// it has a composite of screen-space reflections and the scene a mirror plane. Screen-space
// reflections have no ground truth at the output (the references have no reflections), so on a
// graph with a reflection chain the output is scored over the pixels the composite adds no
// reflection to (roughness at or above its fade's end), and reflections by the mirror group.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/truth/reference.hpp"

namespace fg::vk {
class Context;
class CostModeller;
class GpuGraph;
class PassLibrary;
class PluginHost;
class Runner;
}  // namespace fg::vk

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

/// Where a measurement's times come from.
enum class TimeSource { measured, model };

/// The reflection's confidence from which a mirror pixel counts as covered.
inline constexpr double kCoveredConfidence = 0.5;

struct Options {
  std::string graph_path;
  std::string scene = "room";
  std::vector<std::string> scene_options;
  std::vector<std::string> cameras;  ///< empty: the scene's default path
  double camera_speed = 1.0;         ///< multiplies the paths' rates (orbit, pan, strafe and dolly frequency)
  std::string size;                  ///< WxH; empty: 320x180
  int frames = 16;                   ///< per run, warm-up included
  int warmup = 3;                    ///< frames not timed
  TimeSource time = TimeSource::measured;
  std::string gpu = "navi21";  ///< model: the GPU model
  std::vector<std::string> references{"auto"};
  /// The resource scored; empty: the displayed image (PassRoles::display) when the graph outputs
  /// it, else the graph's first output.
  std::string output;
  std::vector<std::string> sets;     ///< `pass.param=value` applied to the graph as written
  std::string device;
  bool validate = false;
  const vk::PluginHost* plugins = nullptr;  ///< loaded plugins, whose implementations join the pass library
  std::string cache_dir;             ///< references are cached here (DIR/references)
  std::string crops_dir;             ///< crops of each measurement go here (DIR/crops); empty: none
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal) to stop between frames and references
  /// Told before each reference is rendered (what, how many rendered so far of how many at most).
  std::function<void(const std::string& what, int done, int total)> on_reference;
};

/// One pass's time in one measurement.
struct PassTime {
  std::string pass, type;
  double ms = 0;          ///< the median over the rounds (measured), or the model's time
  double lo = 0, hi = 0;  ///< a 95 % interval of the median (the model's: ms, ms)
  double copy_ratio = 0;  ///< ms over the copy's
};

/// One round of timing: each pass's median over the round's timed frames, in schedule order, and
/// the copy timed in the same round.
struct Round {
  std::vector<double> pass_ms;
  double copy_ms = 0;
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
  /// mirror: the share of the scored pixels whose confidence is at least kCoveredConfidence, and
  /// PSNR and FLIP on those of the reflection divided by its confidence. NaN otherwise.
  double coverage = NAN, covered_psnr = NAN, covered_flip = NAN;
  /// mirror: the scores above over the whole floor (every mirror pixel in view, whether its
  /// reflected point is on screen or not), where psnr ... covered_flip are over the present mask
  /// (the pixels whose reflected point is on screen and visible). NaN otherwise.
  double floor_share = NAN, floor_psnr = NAN, floor_flip = NAN, floor_coverage = NAN, floor_covered_psnr = NAN,
         floor_covered_flip = NAN;
};

/// The mirror's whole-floor scores under the names results.json gives them (results.csv with
/// `mirror_` before each).
inline constexpr std::array<std::pair<const char*, double Score::*>, 6> kWholeFloorFields{
    {{"whole_floor_pixel_share", &Score::floor_share},
     {"whole_floor_psnr_db", &Score::floor_psnr},
     {"whole_floor_flip", &Score::floor_flip},
     {"whole_floor_coverage", &Score::floor_coverage},
     {"whole_floor_covered_psnr_db", &Score::floor_covered_psnr},
     {"whole_floor_covered_flip", &Score::floor_covered_flip}}};

/// What one combination gave on one camera path.
struct Measurement {
  std::string camera;
  std::string time;                   ///< "measured", or "model GPU"
  std::vector<PassTime> passes;       ///< in schedule order
  std::vector<Round> rounds;          ///< measured: one per round so far; model: one
  double frame_ms = 0;                ///< the median over the rounds of the sum of the passes
  double frame_lo = 0, frame_hi = 0;  ///< its 95 % interval
  double copy_ms = 0;                 ///< the copy: the median over the rounds
  std::uint64_t memory_bytes = 0;     ///< device memory the plan places (transients aliased, history copies)
  std::vector<Score> scores;
  std::vector<std::string> crops;  ///< files written under crops_dir: output, reference, error map
  /// The passes' and the frame's medians, intervals and ratios from `rounds`.
  void summarise();
};

/// The engine: the graph, the scene, the device, the copy and the references.
class Session {
 public:
  /// Errors (graph, scene, camera, size, references that do not fit the graph) go to `diags` and
  /// leave ok() false; `usage` is set when it was the command line's fault.
  Session(const Options& o, const Registry& reg, Diagnostics& diags, bool& usage);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool ok() const { return ok_; }
  bool model() const { return o_.time == TimeSource::model; }

  /// The graph `c` makes, as text: combinations with the same signature are the same graph.
  /// nullopt with an error in `diags` when a setting does not apply.
  std::optional<std::string> signature(const Combination& c, Diagnostics& diags) const;
  /// Runs `c` on camera `camera_index` through every frame, scores its output and times it: the
  /// first round (measured) or the model. nullopt with an error in `diags` when the graph does
  /// not build, or when stopped. `crop_stem` names its crop files (empty: no crops).
  std::optional<Measurement> measure(const Combination& c, std::size_t camera_index, const std::string& crop_stem,
                                     Diagnostics& diags);
  /// Another round of measured timing of `c` on camera `camera_index`, a fresh build.
  std::optional<Round> time_round(const Combination& c, std::size_t camera_index, Diagnostics& diags);
  /// Times the copy now (measured); the rounds that follow carry it. The model's copy otherwise.
  double time_copy();

  const std::vector<std::string>& cameras() const { return camera_names_; }
  const std::vector<ReferenceSpec>& references() const { return refs_; }
  const GraphDesc& graph() const { return base_; }
  const Registry& registry() const { return reg_; }
  Extent2D size() const { return size_; }
  double copy_ms() const { return copy_ms_; }
  /// The device that ran the frames, and for the model the GPU it stands for.
  std::string device_name() const;
  /// "measured" or "model GPU".
  std::string time_name() const;
  const std::string& output() const { return output_; }
  /// A text describing the run's configuration (graph contents, scene, size, frames, references,
  /// time): results of a run with another identity are not resumed.
  const std::string& identity() const { return identity_; }
  /// Notes on what was scored, for the report.
  const std::vector<std::string>& notes() const { return notes_; }
  /// Validation errors reported so far (0 unless --validate).
  std::uint64_t validation_errors() const;
  /// References rendered in this run, and read back from the cache.
  int references_rendered() const { return rendered_; }
  int references_cached() const { return cached_hits_; }
  /// Renders every reference the measurements will score against, ahead (so they are cached and
  /// their progress shown apart). False when stopped or a reference fails.
  bool prepare_references(Diagnostics& diags);

 private:
  struct Camera;
  struct Run;
  std::optional<GraphDesc> graph_for(const Combination& c, bool keep_scored, Diagnostics& diags) const;
  std::optional<Round> run(const GraphDesc& g, Camera& cam, bool score, Run* out, Diagnostics& diags);
  std::string ref_key(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame) const;
  const io::Image* reference(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame, Diagnostics& diags);
  /// The mirror's colour and its two masks: the present mask and the whole floor.
  struct MirrorTruth {
    io::Image color;
    std::vector<std::uint8_t> present, floor;
  };
  const MirrorTruth* mirror(std::size_t camera, std::uint64_t frame, const std::vector<float>& depth,
                            Diagnostics& diags);
  // The constructor's steps.
  bool check_options(Diagnostics& diags, bool& usage);
  bool load_graph(Diagnostics& diags, bool& usage);
  void find_roles();
  bool check_references(const scene::Scene& sc, bool is_auto, Diagnostics& diags);
  bool load_cameras(const scene::Scene& sc, Diagnostics& diags, bool& usage);
  bool make_identity(const scene::Scene& sc, Diagnostics& diags);
  bool open_device(Diagnostics& diags);
  bool build_reference_graph(Diagnostics& diags);
  void choose_crop(const io::Image& err, std::size_t camera);
  bool stopped() const { return o_.stop && o_.stop->load(); }
  int window(const Camera& cam) const;

  const Registry& reg_;
  Options o_;
  bool ok_ = false;
  GraphDesc base_;      ///< the graph as written, --set applied
  GraphDesc ref_graph_; ///< estimators taken out
  std::string output_, ref_output_, reflection_, normal_, depth_, lit_, lens_pass_;
  bool has_composite_ = false;  ///< a reflection composite (PassRoles::reflection)
  bool has_lens_ = false;       ///< a pass with a lens
  bool has_temporal_ = false;   ///< a pass that accumulates over frames
  Format output_format_ = Format::rgba8;
  double fade_end_ = 0.6;  ///< where the composite's roughness fade ends
  Extent2D size_{320, 180};
  double copy_ms_ = 0;
  std::vector<ReferenceSpec> refs_;
  std::vector<std::string> camera_names_;
  std::vector<std::unique_ptr<Camera>> cams_;
  std::unique_ptr<vk::Context> ctx_;
  std::unique_ptr<vk::PassLibrary> lib_;
  std::unique_ptr<vk::CostModeller> modeller_;
  std::unique_ptr<vk::GpuGraph> copy_graph_;
  std::unique_ptr<vk::PassLibrary> copy_lib_;
  std::string identity_, identity_graph_;
  std::vector<std::string> notes_;
  std::map<std::string, io::Image> cache_;
  std::map<std::string, truth::MirrorReference> mirror_refs_;                           // rendered, mask not yet made
  std::map<std::string, MirrorTruth> mirror_cache_;                                     // truth and masks
  int rendered_ = 0, cached_hits_ = 0;
};

}  // namespace fg::cli::bench
