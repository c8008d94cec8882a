// fg: the framegraph command line. Exit codes: 0 success, 1 invalid input, 2 usage error.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "framegraph/core/compile.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "passes/builtin.hpp"
#include "tools/fg/commands.hpp"

namespace {

/// What the command line sets: the options every subcommand may take and each one's arguments.
struct CommandLine {
  bool verbose = false;
  std::vector<std::string> plugin_paths;
  bool allow_plugins = false;
  fg::cli::PlanArgs plan;
  fg::cli::ValidateArgs validate;
  fg::cli::RunArgs run;
  fg::cli::BenchArgs bench;
  bool grid = false;  // fg bench --grid only names the default, so nothing reads it
  fg::cli::TuneArgs tune;
  fg::cli::CostArgs cost;
  fg::cli::PassesArgs passes;
  fg::cli::CompareArgs compare;
};

/// The subcommands, each true after parsing when it is the one given.
struct Subcommands {
  CLI::App* plan = nullptr;
  CLI::App* validate = nullptr;
  CLI::App* run = nullptr;
  CLI::App* bench = nullptr;
  CLI::App* tune = nullptr;
  CLI::App* cost = nullptr;
  CLI::App* passes = nullptr;
  CLI::App* compare = nullptr;
};

void set_up_logging() {
  auto logger = spdlog::stderr_color_mt("fg");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(spdlog::level::warn);
}

// `--plugin ''` would have dlopen hand back the program itself.
std::string plugin_path_problem(const std::string& path) {
  return path.empty() ? "an empty path names no plugin; give a shared library's path (./NAME for one here)" : "";
}

// Plugins, on the subcommands that load graphs: code runs when one loads, so only on request.
void add_plugin_options(CLI::App* c, CommandLine& args) {
  c->add_option("--plugin", args.plugin_paths,
                "load a pass plugin (a shared library's path, never searched for: NAME is ./NAME; repeatable). "
                "Loading runs its code")
      ->check(plugin_path_problem, "PATH")
      ->allow_extra_args(false);
  c->add_flag("--allow-plugins", args.allow_plugins, "also load the plugins the graph's `plugins:` list names");
}

CLI::App* add_plan_command(CLI::App& app, CommandLine& args) {
  fg::cli::PlanArgs& plan = args.plan;
  auto* plan_cmd = app.add_subcommand("plan", "compile a graph and print its plan (text, JSON or DOT)");
  plan_cmd->add_option("graph", plan.graph, "pipeline YAML file")->required();
  auto* json_flag = plan_cmd->add_flag("--json", plan.json, "print the plan as JSON");
  auto* dot_flag = plan_cmd->add_flag("--dot", plan.dot, "print the graph as Graphviz DOT");
  json_flag->excludes(dot_flag);
  plan_cmd->add_option("--size", plan.size, "output size WxH, overriding the file's `size`");
  plan_cmd->add_flag("--no-alias", plan.no_alias, "give every transient its own memory (to compare)");
  plan_cmd
      ->add_option("--schedule", plan.schedule,
                   "order independent passes by declaration or to lower peak memory, overriding the file's `schedule:`")
      ->check(CLI::IsMember({"declaration", "memory"}));
  plan_cmd
      ->add_option("--expect", plan.expect,
                   "check the plan against an expectations file (runs_before, culled, share_memory, ...) "
                   "instead of printing it; exit 1 naming each that fails")
      ->check(CLI::Validator(
          [](std::string& s) { return s.empty() ? std::string("takes the path of an expectations file, not ''") : ""; },
          "FILE"));
  plan_cmd->add_option("--max-heap-bytes", plan.max_heap_bytes, "split heaps at this size, 65536..2^40 (default 2 GiB)")
      ->check(CLI::Range(std::uint64_t{65536}, fg::kMaxResourceBytes));
  add_plugin_options(plan_cmd, args);
  return plan_cmd;
}

CLI::App* add_validate_command(CLI::App& app, CommandLine& args) {
  fg::cli::ValidateArgs& val = args.validate;
  auto* validate_cmd = app.add_subcommand(
      "validate", "check a graph and report every error: its plan, then every pass created on the device");
  add_plugin_options(validate_cmd, args);
  validate_cmd->add_option("graph", val.graph, "pipeline YAML file")->required();
  validate_cmd->add_option("--size", val.size, "output size WxH");
  validate_cmd->add_option("--device", val.device, "create the passes on this device (default: the first)");
  validate_cmd->add_flag("--cpu-only", val.cpu_only, "check the graph and its plan alone, creating no pass");
  validate_cmd->add_flag("--allow-bypass", val.allow_bypass, "accept types without an implementation, as fg run does");
  return validate_cmd;
}

CLI::App* add_run_command(CLI::App& app, CommandLine& args) {
  fg::cli::RunArgs& run = args.run;
  auto* run_cmd =
      app.add_subcommand("run", "render frames of a graph on the GPU (or lavapipe), write images and a report");
  run_cmd->add_option("graph", run.graph, "pipeline YAML file")->required();
  add_plugin_options(run_cmd, args);
  run_cmd->add_option("--scene", run.scene, "built-in scene name (room, plane) or a .gltf/.glb file")
      ->capture_default_str();
  run_cmd->add_option("--camera", run.camera,
                      "camera path: static, rotating, translating, panning, dolly, combined, grazing, or one "
                      "of the scene's views (room: portrait, foreground) (default: the scene's)");
  run_cmd->add_option("--frames", run.frames, "frames to render, 1..100000")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  run_cmd->add_option("--size", run.size, "output size WxH, overriding the file's `size`");
  run_cmd->add_option("--out", run.out, "directory for images and report.json")->capture_default_str();
  run_cmd->add_option("--set", run.sets, "override a param: pass.param=value (repeatable)");
  run_cmd->add_option("--dump", run.dumps, "also write this resource as EXR (repeatable)");
  run_cmd->add_option(
      "--reference", run.reference,
      "also write reference.exr: ssaa:N averages N jittered renders of the scene passes; lens:N "
      "averages N renders through points of the aperture of the graph's depth-of-field pass's lens "
      "(the depth-of-field ground truth); mirror "
      "renders them reflected about the scene's mirror plane (the planar-reflection ground truth "
      "for SSR) and writes reference_mask.png, the pixels whose reflected point is on screen and visible, "
      "and reference_floor_mask.png, every mirror pixel in view: the pixels it is ground truth for "
      "(ssaa:N:RESOURCE, lens:N:RESOURCE or mirror:RESOURCE picks the resource; default: scene.lighting's "
      "output)");
  run_cmd->add_option("--scene-root", run.scene_root,
                      "the folder a glTF scene's buffer and image URIs must stay inside (default: the model's "
                      "folder)");
  run_cmd->add_option("--scene-option", run.scene_options,
                      "change the scene: floor_roughness=R, min_roughness=R (every material at least R), "
                      "moving_objects=false, scale=S (every length times S), mirror_floor=true (a glTF model on a "
                      "mirror floor) (repeatable)");
  run_cmd->add_flag("--watch", run.watch,
                    "re-read the graph file between frames and swap an edit in, history carried over where a "
                    "resource keeps its name, format and extent; a bad edit is reported and the last good graph "
                    "keeps rendering; an edited shader is compiled again and the graph rebuilt with it. Renders up "
                    "to --frames frames; Ctrl-C stops and writes the last one");
  run_cmd->add_option("--shader-source", run.shader_source,
                      "with --watch: read the shaders from this folder (a copy of shaders/) instead of the source "
                      "tree the program was built from");
  run_cmd->add_option("--render-scale-path", run.render_scale_path,
                      "change the render scale every frame without reallocating (dynamic resolution), for graphs "
                      "with render-size images: S1,S2,... cycles through the scales, sine:LO:HI[:PERIOD] goes from "
                      "LO to HI and back every PERIOD frames (default 60); render-size images are allocated for the "
                      "largest scale and report.json lists each frame's");
  run_cmd->add_flag("--validate", run.validate, "enable the Vulkan validation layer (synchronization included)");
  run_cmd->add_option("--device", run.device, "pick the device whose name contains this (or set FG_DEVICE)");
  run_cmd->add_flag("--no-skip", run.no_skip,
                    "run every pass, also those the scene does not need (by default they are skipped, with "
                    "everything only they need, and report.json says why)");
  run_cmd->add_flag("--allow-bypass", run.allow_bypass,
                    "run pass types that have no implementation yet as bypasses (input forwarded to output) "
                    "instead of refusing the graph");
  return run_cmd;
}

// The options fg bench and fg tune share.
void add_bench_options(CLI::App* c, fg::cli::BenchArgs& b) {
  c->add_option("graph", b.graph, "pipeline YAML file")->required();
  c->add_option("--scene", b.scene, "built-in scene name (room, plane) or a .gltf/.glb file")->capture_default_str();
  c->add_option("--scene-option", b.scene_options, "change the scene, as fg run takes it (repeatable)");
  c->add_option("--camera", b.cameras,
                "camera path (repeatable; default the scene's): static, rotating, translating, panning, dolly, "
                "combined, grazing or a view of the scene");
  c->add_option("--size", b.size, "render size WxH")->capture_default_str();
  c->add_option("--frames", b.frames, "frames per measurement, the first quarter (at most 3) not timed, 4..10000")
      ->check(CLI::Range(4, 10000))
      ->capture_default_str();
  c->add_option("--reference", b.references,
                "ground truth (repeatable): auto (default: lens:64 with depth of field, else ssaa:64, plus mirror "
                "with screen-space reflections on a scene with a mirror plane), ssaa:N, lens:N or mirror");
  c->add_option("--output", b.output, "the resource scored (default: the displayed image when the graph outputs it, else its first output)");
  c->add_option("--out", b.out, "directory for the results, plots, report and cached references")
      ->capture_default_str();
  c->add_flag("--fresh", b.fresh, "discard the results already in --out instead of resuming them");
  c->add_flag("--force", b.force,
              "write into an --out that is not empty and was not made by fg (only the files fg writes are replaced)");
  c->add_option("--repeat", b.repeat,
                "measured time: rounds, 1..20; each graph is built and timed once per round, the rounds "
                "interleaved across the combinations (A B C A B C ...), and a pass's time is the median over the "
                "rounds with a 95 % interval")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  c->add_option("--time", b.time,
                "measured (GPU timestamps on this device, noisy on a CPU driver) or model (each pass's modelled time "
                "on --gpu, the same on every run; see fg cost)")
      ->check(CLI::IsMember({"measured", "model"}))
      ->capture_default_str();
  c->add_option("--gpu", b.gpu, "with --time model: navi21, navi10, navi23, gfx1100, vega10 or polaris10")
      ->capture_default_str();
  c->add_option("--set", b.sets, "override a param of the graph as written: pass.param=value (repeatable)");
  c->add_option("--camera-speed", b.camera_speed, "run the camera paths this many times as fast, (0, 100]")
      ->capture_default_str();
  c->add_option("--device", b.device, "pick the device whose name contains this");
  c->add_flag("--validate", b.validate, "enable the Vulkan validation layer");
}

CLI::App* add_bench_command(CLI::App& app, CommandLine& args) {
  fg::cli::BenchArgs& bench = args.bench;
  auto* bench_cmd = app.add_subcommand(
      "bench",
      "measure what each setting of a graph costs (GPU ms per pass, against a copy) and what it gets right "
      "(PSNR, SSIM, FLIP, temporal error against a ground truth); writes report.html");
  add_bench_options(bench_cmd, bench);
  add_plugin_options(bench_cmd, args);
  bench_cmd->add_option("--sweep", bench.sweeps,
                        "PASS.PARAM=V1,V2,... (repeatable), or PASS.PARAM for the values the param's schema sweeps");
  auto* grid_flag = bench_cmd->add_flag("--grid", args.grid, "every combination of the swept values (the default)");
  auto* oat_flag =
      bench_cmd->add_flag("--one-at-a-time", bench.one_at_a_time, "each swept param alone, the others as written");
  grid_flag->excludes(oat_flag);
  return bench_cmd;
}

CLI::App* add_tune_command(CLI::App& app, CommandLine& args) {
  fg::cli::TuneArgs& tune = args.tune;
  auto* tune_cmd = app.add_subcommand(
      "tune",
      "pick the least-error settings of the graph's quality knobs whose frame fits a GPU time budget; "
      "writes tuned.yaml and report.html (exit 3 when the budget is not met)");
  add_bench_options(tune_cmd, tune);
  add_plugin_options(tune_cmd, args);
  tune_cmd->add_option("--budget-ms", tune.budget_ms, "frame time budget, GPU milliseconds on this device, > 0")
      ->required();  // fg tune says what it takes (CLI::PositiveNumber's message prints a 309-digit range)
  tune_cmd->add_option("--knob", tune.knobs, "tune only this PASS.PARAM (repeatable; default every quality knob)");
  tune_cmd->add_option("--rounds", tune.rounds, "coordinate-descent rounds at most, 1..10")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  return tune_cmd;
}

CLI::App* add_cost_command(CLI::App& app, CommandLine& args) {
  fg::cli::CostArgs& cost = args.cost;
  auto* cost_cmd = app.add_subcommand(
      "cost",
      "model each pass's GPU time on GPUs that are not here: one frame runs here to count its work and loop "
      "trips, then each GPU's own compiler (Mesa RADV, no hardware) reports its shaders' statistics");
  cost_cmd->add_option("graph", cost.graph, "pipeline YAML file")->required();
  add_plugin_options(cost_cmd, args);
  cost_cmd->add_option("--gpu", cost.gpus,
                       "GPU model (repeatable): navi21, navi10, navi23, gfx1100, vega10, polaris10 or all "
                       "(default navi21 and vega10)");
  cost_cmd->add_option("--size", cost.size, "output size WxH, overriding the file's `size`");
  cost_cmd->add_flag("--json", cost.json, "print the statistics and the model as JSON");
  cost_cmd->add_option("--scene", cost.scene, "built-in scene name (room, plane) or a .gltf/.glb file")
      ->capture_default_str();
  cost_cmd->add_option("--scene-option", cost.scene_options, "change the scene, as fg run takes it (repeatable)");
  cost_cmd->add_option("--camera", cost.camera, "camera path or view, as fg run takes it (default: the scene's)");
  cost_cmd->add_option("--frames", cost.frames, "frames to run, 1..1000; the last is costed")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cost_cmd->add_option("--set", cost.sets, "override a param: pass.param=value (repeatable)");
  cost_cmd->add_option("--device", cost.device, "the device the frame runs on to count its work (default: the best)");
  cost_cmd->add_flag("--validate", cost.validate, "enable the Vulkan validation layer on that device");
  cost_cmd->add_flag("--no-skip", cost.no_skip, "cost every pass, also those the scene does not need");
  cost_cmd->add_option("--measured", cost.measured,
                       "compare with measured times: an fg bench results.json or an fg run report.json; prints "
                       "each pass's measured and modelled ms and their rank correlation");
  return cost_cmd;
}

CLI::App* add_passes_command(CLI::App& app, CommandLine& args) {
  fg::cli::PassesArgs& passes = args.passes;
  auto* passes_cmd = app.add_subcommand("passes", "list pass types with their slots and params");
  passes_cmd->add_option("type", passes.type, "show one type only");
  passes_cmd->add_flag("--json", passes.json, "print as JSON");
  passes_cmd
      ->add_option("--plugin", args.plugin_paths,
                   "also list the types of this plugin (a path, never searched for: NAME is ./NAME; repeatable). "
                   "Loading runs its code")
      ->check(plugin_path_problem, "PATH")
      ->allow_extra_args(false);
  return passes_cmd;
}

CLI::App* add_compare_command(CLI::App& app, CommandLine& args) {
  fg::cli::CompareArgs& compare = args.compare;
  auto* compare_cmd = app.add_subcommand(
      "compare", "compare two images: PSNR, SSIM, FLIP (HDR-FLIP when an input is EXR) and non-finite pixels");
  compare_cmd->add_option("a", compare.a, "reference image (PNG or EXR, at most 8192x8192 pixels)")->required();
  compare_cmd->add_option("b", compare.b, "test image (PNG or EXR)")->required();
  compare_cmd->add_flag("--json", compare.json, "print the numbers as a JSON object");
  compare_cmd->add_flag("--alpha", compare.alpha,
                        "also compare alpha (both images need it; its PSNR is reported apart); by default only the "
                        "colour channels are compared and alpha is ignored");
  compare_cmd->add_option("--heatmap", compare.heatmap,
                          "write the FLIP (or HDR-FLIP) error map here: .png a colour ramp, .exr the error values "
                          "(one float channel); never one of the inputs");
  compare_cmd->add_option("--ppd", compare.ppd, "pixels per degree of visual angle for FLIP, 1..250")
      ->check(CLI::Range(1.0, 250.0))
      ->capture_default_str();
  compare_cmd
      ->add_option("--flip", compare.flip,
                   "which FLIP: hdr (HDR-FLIP of linear values over the reference's exposure range; PNG inputs "
                   "are sRGB-decoded first), ldr (LDR-FLIP of display values; EXR inputs are display-encoded "
                   "with Reinhard + sRGB first) or auto (hdr when either input is an EXR file, else ldr)")
      ->check(CLI::IsMember({"auto", "ldr", "hdr"}))
      ->capture_default_str();
  return compare_cmd;
}

/// Adds every subcommand with its options to `app`, in the order `fg --help` lists them.
Subcommands add_commands(CLI::App& app, CommandLine& args) {
  Subcommands cmds;
  cmds.plan = add_plan_command(app, args);
  cmds.validate = add_validate_command(app, args);
  cmds.run = add_run_command(app, args);
  cmds.bench = add_bench_command(app, args);
  cmds.tune = add_tune_command(app, args);
  cmds.cost = add_cost_command(app, args);
  cmds.passes = add_passes_command(app, args);
  cmds.compare = add_compare_command(app, args);
  return cmds;
}

/// Loads the plugins asked for and runs the subcommand given; returns its exit code.
int dispatch(const Subcommands& cmds, CommandLine& args, int argc, char** argv) {
  fg::Registry reg = fg::passes::builtin_registry();
  fg::vk::PluginHost plugins;  // outlives every graph built below
  const std::string graph = *cmds.plan       ? args.plan.graph
                            : *cmds.validate ? args.validate.graph
                            : *cmds.run      ? args.run.graph
                            : *cmds.cost     ? args.cost.graph
                            : *cmds.bench    ? args.bench.graph
                            : *cmds.tune     ? args.tune.graph
                                             : "";
  if (!fg::cli::load_plugins(plugins, reg, args.plugin_paths, graph, args.allow_plugins)) return fg::cli::kExitInvalid;
  args.run.plugins = &plugins;
  args.validate.plugins = &plugins;
  args.cost.plugins = &plugins;
  args.bench.plugins = &plugins;
  args.tune.plugins = &plugins;
  if (*cmds.plan) return fg::cli::run_plan(args.plan, reg);
  if (*cmds.validate) return fg::cli::run_validate(args.validate, reg);
  if (*cmds.passes) return fg::cli::run_passes(args.passes, reg);
  if (*cmds.run) return fg::cli::run_graph(args.run, reg);
  if (*cmds.cost) return fg::cli::run_cost(args.cost, reg);
  if (*cmds.compare) return fg::cli::run_compare(args.compare);
  if (*cmds.bench) return fg::cli::run_bench(args.bench, reg, argc, argv);
  if (*cmds.tune) return fg::cli::run_tune(args.tune, reg, argc, argv);
  return fg::cli::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  set_up_logging();

  CLI::App app{"framegraph: declare render graphs in YAML, compile them, run them"};
  app.require_subcommand(1);
  CommandLine args;
  app.add_flag("-v,--verbose", args.verbose, "log what happens to stderr");
  const Subcommands cmds = add_commands(app, args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return fg::cli::kExitUsage;
  }
  if (args.verbose) spdlog::set_level(spdlog::level::info);
  return dispatch(cmds, args, argc, argv);
}
