#pragma once
// The `fg` subcommands, one function each.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg::vk {
class PassLibrary;
class PluginHost;
}
namespace fg::scene {
struct Runtime;
}

namespace fg::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;
inline constexpr int kExitUsage = 2;

struct PlanArgs {
  std::string graph;
  bool json = false;
  bool dot = false;
  std::string size;
  bool no_alias = false;
  std::uint64_t max_heap_bytes = 0;
  std::string schedule;  ///< `declaration` or `memory`, overriding the file's `schedule:`; empty: the file's
  std::string expect;  ///< an expectations file (framegraph/yaml/expect_rules.hpp): check it instead of printing
};

struct ValidateArgs {
  std::string graph;
  std::string size;
  std::string device;
  bool cpu_only = false;      ///< the graph and its plan alone: no pass implementation is created
  bool allow_bypass = false;  ///< types without an implementation are accepted, as `fg run --allow-bypass` does
  const vk::PluginHost* plugins = nullptr;
};

struct RunArgs {
  std::string graph;
  std::string scene = "room";
  std::string camera;
  int frames = 1;
  std::string size;
  std::string out = "out";
  std::vector<std::string> sets;
  std::vector<std::string> dumps;
  bool validate = false;
  std::string device;
  std::string reference;  ///< `ssaa:N[:resource]` or `mirror[:resource]`: also write a reference
  std::vector<std::string> scene_options;  ///< `key=value` changes to the scene (scene::SceneOptions)
  std::string scene_root;                  ///< where a glTF scene's URIs may lead (default: its folder)
  bool allow_bypass = false;  ///< run pass types without an implementation as bypasses
  bool no_skip = false;       ///< run every pass, also those the scene does not need
  const vk::PluginHost* plugins = nullptr;  ///< loaded plugins, whose implementations join the pass library
  bool watch = false;  ///< re-read the graph between frames and swap edits in (reload::LiveGraph)
  std::string shader_source;  ///< --watch: read the shaders from this copy of shaders/ (default: as built)
  std::string render_scale_path;  ///< the render scale frame by frame (RenderScalePath), dynamic resolution
};

/// `fg run --render-scale-path`: the render scale of each frame. `S1,S2,...` cycles through the
/// scales, one a frame; `sine:LO:HI[:PERIOD]` runs from LO up to HI and back every PERIOD frames
/// (default 60), starting at LO.
struct RenderScalePath {
  std::vector<float> scales;  ///< the cycle; empty for a sine
  float lo = 0, hi = 0;
  int period = 60;
  bool empty() const { return scales.empty() && hi <= 0; }
  float at(int frame) const;
  float largest() const;
};
/// Parses `text` into `out`; false with the reason in `why`. Every scale is in (0, kMaxRenderScale].
bool parse_render_scale_path(const std::string& text, RenderScalePath& out, std::string& why);

struct CompareArgs {
  std::string a;
  std::string b;
  bool json = false;
  std::string heatmap;
  double ppd = 67.0;
  std::string flip = "auto";  ///< auto (hdr when either input is an EXR file), ldr or hdr
  bool alpha = false;         ///< also compare alpha (both inputs must have it); else alpha is ignored
};

/// `fg bench`: the options `fg tune` shares.
struct BenchArgs {
  std::string graph;
  std::vector<std::string> sweeps;  ///< PASS.PARAM=V1,V2,... or PASS.PARAM (its declared sweep)
  bool one_at_a_time = false;       ///< each swept param alone instead of every combination
  std::string scene = "room";
  std::vector<std::string> scene_options;
  std::vector<std::string> cameras;
  double camera_speed = 1.0;  ///< multiplies the camera paths' rates
  std::string size = "320x180";
  int frames = 16;
  std::vector<std::string> references;  ///< auto (default), ssaa:N, lens:N, mirror
  std::string output;                   ///< the resource scored (default: as bench::Options::output)
  std::vector<std::string> sets;        ///< `pass.param=value` applied to the graph as written
  std::string out = "bench";
  bool fresh = false;  ///< discard the results in `out` instead of resuming them
  bool force = false;  ///< write into an `out` that holds files fg did not write (only fg's are replaced)
  int repeat = 3;      ///< measured time: rounds, each graph built and timed once per round, interleaved
  std::string time = "measured";  ///< measured (timestamps on this device) or model (the cost model)
  std::string gpu = "navi21";     ///< the GPU model for --time model
  std::string device;
  bool validate = false;
  const vk::PluginHost* plugins = nullptr;  ///< loaded plugins, whose implementations join the pass library
};

/// `fg tune`.
struct TuneArgs : BenchArgs {
  double budget_ms = 0;
  std::vector<std::string> knobs;  ///< PASS.PARAM: tune only these (default: every knob)
  int rounds = 3;                  ///< coordinate-descent rounds at most
};

/// `fg cost`.
struct CostArgs {
  std::string graph;
  std::vector<std::string> gpus;  ///< GPU model ids (framegraph/cost/gpu_model.hpp); empty: navi21 and vega10
  std::string size;
  bool json = false;
  std::string scene = "room";
  std::vector<std::string> scene_options;
  std::string camera;
  int frames = 3;  ///< frames run; the last one is costed
  std::vector<std::string> sets;
  std::string device;  ///< the device the frame runs on to count loop trips (default: the best, lavapipe here)
  bool validate = false;
  bool no_skip = false;
  /// Measured times to compare the model with: an `fg bench` results.json (its first result) or an
  /// `fg run` report.json (the median of its frames after the third).
  std::string measured;
  const vk::PluginHost* plugins = nullptr;
};

struct PassesArgs {
  std::string type;
  bool json = false;
};

/// `fg plan`.
int run_plan(const PlanArgs& args, const Registry& reg);
/// Loads the graph at `path` and compiles it with `opts`; a graph with load errors is compiled
/// too, so one run reports its cycles and undefined resources as well. `loaded` gets the graph
/// when it loaded without errors.
CompiledGraph load_and_compile(const std::string& path, const Registry& reg, const CompileOptions& opts,
                               Diagnostics& diags, std::optional<GraphDesc>* loaded = nullptr);
/// `fg run`: renders frames on the device, writes images and report.json.
int run_graph(const RunArgs& args, const Registry& reg);
/// `fg bench`: results.csv, results.json, plots and report.html in args.out (resumable).
int run_bench(const BenchArgs& args, const Registry& reg, int argc, char** argv);
/// `fg tune`: tuned.yaml and the report in args.out. Exit 3 when the budget is not met.
int run_tune(const TuneArgs& args, const Registry& reg, int argc, char** argv);
/// `fg cost`: every pass's modelled GPU time on GPUs that are not here (framegraph/vk/cost.hpp).
int run_cost(const CostArgs& args, const Registry& reg);
/// `fg passes [TYPE]`.
int run_passes(const PassesArgs& args, const Registry& reg);
/// `fg compare A B`: PSNR, SSIM, FLIP (LDR or HDR) and non-finite pixel counts of two images.
int run_compare(const CompareArgs& args);
/// The knobs of the graph itself go by this pass name (unless a pass has it): `graph.render_scale`.
inline constexpr const char* kGraphKnobs = "graph";
inline constexpr const char* kRenderScaleKnob = "render_scale";
/// The render scales `fg bench --sweep graph.render_scale` and `fg tune` try.
inline const std::vector<std::string> kRenderScaleSweep{"0.5", "0.667", "0.75", "1"};
/// Whether `pass` names the graph's own knobs in `g` (`graph`, when no pass is called that).
bool is_graph_knob(const GraphDesc& g, const std::string& pass);
/// Whether any resource of `g` follows the render size (the graph renders below its display size).
bool has_render_size(const GraphDesc& g);
/// Applies `pass.param=value` (the value typed like YAML: bool, int, float, [x, y], else a string)
/// to `g`, checked against the param's schema and the type's checks across params; or
/// `graph.render_scale=S`, the render scale (render-size images allocated for it). False with an
/// error in `diags` naming `flag`; `usage` set when the text is not of that shape.
bool apply_set(const std::string& text, GraphDesc& g, const Registry& reg, Diagnostics& diags, bool& usage,
               const std::string& flag = "--set");
/// Loads the plugins named by `--plugin` (`paths`) and, when `allow_yaml`, those `graph`'s
/// `plugins:` list names, into `host`, adding their types to `reg`. A graph asking for plugins
/// without `allow_yaml` is refused (loading a plugin runs its code). False with the errors on
/// stderr.
bool load_plugins(vk::PluginHost& host, Registry& reg, const std::vector<std::string>& paths, const std::string& graph,
                  bool allow_yaml);
/// `fg validate`: the checks `fg plan` makes, then every pass's implementation created on the
/// device as `fg run` creates it (params read, slots resolved, shaders checked against their
/// layouts), without recording a frame. Exit 0 when nothing is wrong.
int run_validate(const ValidateArgs& args, const Registry& reg);
/// The pass library a command builds its graphs from: the built-in types' implementations and
/// those of the loaded `plugins` (none when null).
vk::PassLibrary pass_library(const vk::PluginHost* plugins);
/// The scene and camera path a command renders: a built-in scene by name or a glTF file (its URIs
/// kept inside `scene_root`, default its folder), changed by `options` (`key=value`), on `camera`
/// (empty: the scene's default path). False with errors in `diags`; `usage` set when an option
/// was not of the form `key=value`.
bool load_runtime(const std::string& scene, const std::string& scene_root, const std::vector<std::string>& options,
                  const std::string& camera, scene::Runtime& rt, Diagnostics& diags, bool& usage);
/// A command's --size: parses `text` into `out`, or says on stderr what it takes (with `example`,
/// say "1280x720") and returns false.
bool size_option(const std::string& text, Extent2D& out, const char* example);

}  // namespace fg::cli
