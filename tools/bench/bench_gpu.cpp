// GPU cost of the built-in pipeline: per-pass GPU milliseconds (timestamps, median over frames),
// each pass against a compute copy of the same bytes measured in the same run, CPU time to record
// a frame, and transient memory with and without aliasing.
//
//   ./build/tools/bench/fg_bench_gpu [graph.yaml] [--size 1280x720] [--frames 20] [--scene room]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <tuple>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "tools/fg/commands.hpp"

using fg::bench::copy_ms;
using fg::bench::frame_wall_ms;
using fg::bench::median;

namespace {

struct Options {
  std::string graph_path = std::string(FG_SOURCE_DIR) + "/graphs/default.yaml";
  std::string size = "1280x720", scene_name = "room";
  int frames = 20;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc)
      o.size = argv[++i];
    else if (a == "--frames" && i + 1 < argc)
      o.frames = std::max(1, std::atoi(argv[++i]));
    else if (a == "--scene" && i + 1 < argc)
      o.scene_name = argv[++i];
    else
      o.graph_path = a;
  }
  return o;
}

// The graph built without and with aliasing: the memory each plans and allocates, and with
// aliasing its timestamps per pass over `frames` frames and the CPU time to record a frame.
struct AliasRuns {
  std::map<bool, std::uint64_t> allocated, planned, unaliased, peak;
  std::vector<std::vector<double>> per_pass;
  std::vector<double> record_ms;
  std::vector<std::string> bypassed;
  fg::CompiledGraph plan;
};

// CPU cost of recording alone: record into a command buffer many times, never submitted.
std::vector<double> record_cpu_ms(fg::vk::Context& ctx, fg::vk::GpuGraph& g, int first_frame) {
  std::vector<double> record_ms;
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, ctx.command_pool(),
                                 VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  vkAllocateCommandBuffers(ctx.device(), &ai, &cmd);
  for (int r = 0; r < 50; ++r) {
    vkResetCommandBuffer(cmd, 0);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cmd, &bi);
    const auto t0 = std::chrono::steady_clock::now();
    g.record(cmd, static_cast<std::uint64_t>(first_frame + r));
    record_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    vkEndCommandBuffer(cmd);
  }
  vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd);
  return record_ms;
}

// False, having printed the diagnostics, when the graph does not build.
bool run_with_and_without_aliasing(fg::vk::Context& ctx, const fg::GraphDesc& graph, const fg::vk::PassLibrary& lib,
                                   fg::scene::Runtime& rt, fg::Extent2D extent, int frames, fg::Diagnostics& diags,
                                   AliasRuns& out) {
  for (bool alias : {false, true}) {
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = extent;
    o.compile.alias = alias;
    o.runtime = &rt;
    o.serialize_for_timing = true;
    o.allow_bypass = true;  // graphs being authored are measured too; the table marks bypassed passes
    fg::vk::GpuGraph g(ctx, graph, lib, o, diags);
    if (!g.ok()) {
      std::cerr << diags.format();
      return false;
    }
    out.allocated[alias] = g.allocated_bytes();
    out.planned[alias] = g.plan().memory.aliased_bytes;
    out.unaliased[alias] = g.plan().memory.unaliased_bytes;
    out.peak[alias] = g.plan().memory.peak_live_bytes;
    if (!alias) continue;
    out.plan = g.plan();
    out.per_pass.assign(g.plan().order.size(), {});
    fg::vk::Runner run(ctx);
    for (int f = 0; f < frames + 3; ++f) {
      run.run_frame(g, static_cast<std::uint64_t>(f));
      if (f < 3) continue;
      const auto ms = g.pass_milliseconds();
      for (std::size_t i = 0; i < ms.size(); ++i) out.per_pass[i].push_back(ms[i]);
    }
    out.record_ms = record_cpu_ms(ctx, g, frames + 3);
    for (const auto& n : g.bypassed()) out.bypassed.push_back(n);
  }
  return true;
}

// A resize: the whole GpuGraph built again at another size (compile, images, memory, descriptor
// sets; its pipelines from the context's program cache), as an engine does when its window
// changes; and the CPU compile alone. Build -1 starts from an empty cache, compiling every
// pipeline, as the first build of a program does.
struct Rebuilds {
  std::vector<double> rebuild_ms, compile_ms;
  double cold_ms = 0;
  std::size_t cold_programs = 0;
};

Rebuilds time_rebuilds(fg::vk::Context& ctx, const fg::GraphDesc& graph, const fg::vk::PassLibrary& lib,
                       fg::scene::Runtime& rt, fg::Extent2D extent, fg::Extent2D resized, fg::Diagnostics& diags) {
  Rebuilds out;
  for (int r = -1; r < 5; ++r) {
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = r % 2 ? extent : resized;
    o.runtime = &rt;
    o.allow_bypass = true;
    const std::size_t made = ctx.programs().stats().made;
    if (r < 0) ctx.programs().clear();  // no graph holds a program now: every one goes
    const auto t0 = std::chrono::steady_clock::now();
    fg::vk::GpuGraph rebuilt(ctx, graph, lib, o, diags);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r < 0) {
      out.cold_ms = ms;
      out.cold_programs = ctx.programs().stats().made - made;
      continue;
    }
    out.rebuild_ms.push_back(ms);
    fg::Diagnostics scratch;
    const auto t1 = std::chrono::steady_clock::now();
    const auto compiled = fg::compile(graph, o.compile, scratch);
    out.compile_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    (void)compiled;
  }
  return out;
}

// Per-pass wall time: frames of growing prefixes of the schedule (passes up to i kept as side
// effects, everything after culled; conditional passes as they are), each minus the one before. Timestamps are reported too, but
// lavapipe runs work behind them, so on it the prefix differences are the numbers to trust.
std::vector<double> prefix_wall_ms(fg::vk::Context& ctx, const fg::GraphDesc& graph, const fg::vk::PassLibrary& lib,
                                   fg::scene::Runtime& rt, const fg::CompiledGraph& plan, fg::Extent2D extent,
                                   int frames, fg::Diagnostics& diags) {
  std::vector<double> prefix_ms;
  for (std::size_t i = 0; i < plan.order.size(); ++i) {
    fg::GraphDesc g = graph;
    g.outputs.clear();
    g.output_locs.clear();
    // A conditional pass (a cached resource's writer) stays conditional: kept alive by its readers
    // in the prefix, it runs on the first frame only, in the warm-up, and costs the timed frames
    // nothing, as in the whole graph. Made a side effect, it would have to run every frame.
    for (std::size_t j = 0; j <= i; ++j)
      if (!plan.conditional.conditional(plan.order[j]))
        g.passes[static_cast<std::size_t>(plan.order[j])].side_effect = true;
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = extent;
    o.runtime = &rt;
    o.allow_bypass = true;
    fg::vk::GpuGraph pg(ctx, g, lib, o, diags);
    prefix_ms.push_back(pg.ok() ? frame_wall_ms(ctx, pg, frames) : 0.0);
  }
  return prefix_ms;
}

// The frame's split by pass: each pass's share of the whole frame, and the whole frame as the
// table's last row (its copy: the output's bytes), so a change shows where the time went. Returns
// the sum of the prefix differences.
double print_pass_table(fg::vk::Context& ctx, const AliasRuns& runs, const std::vector<double>& prefix_ms, int frames) {
  const fg::CompiledGraph& plan = runs.plan;
  struct Row {
    std::string name, type, note;
    double ms, stamp, copy;
  };
  std::vector<Row> rows;
  double total = 0, stamps = 0, output_copy = 0;
  std::map<std::tuple<fg::Format, std::uint32_t, std::uint32_t>, double> copies;  // one baseline per format and size
  for (std::size_t i = 0; i < plan.order.size(); ++i) {
    const auto& p = plan.graph.passes[static_cast<std::size_t>(plan.order[i])];
    const double stamp = median(runs.per_pass[i]);
    const double ms = std::max(0.0, prefix_ms[i] - (i > 0 ? prefix_ms[i - 1] : 0.0));
    total += ms;
    stamps += stamp;
    // The copy moves the bytes of the pass's first output.
    double copy = 0;
    if (!p.writes.empty()) {
      const auto& r = plan.graph.resources[static_cast<std::size_t>(p.writes.front().resource)];
      const fg::Format f = fg::is_depth(r.format) ? fg::Format::r32f : r.format;
      const auto key = std::make_tuple(f, r.extent.width, r.extent.height);
      if (!copies.count(key)) copies[key] = copy_ms(ctx, f, r.extent, std::max(frames, 30));
      copy = copies[key];
      if (r.output) output_copy = copy;
    }
    const bool bypass = std::find(runs.bypassed.begin(), runs.bypassed.end(), p.name) != runs.bypassed.end();
    rows.push_back({p.name, p.type, bypass ? "bypass (not implemented yet)" : "", ms, stamp, copy});
  }
  const double frame_ms = prefix_ms.empty() ? 0.0 : prefix_ms.back();
  rows.push_back({"**whole frame**", "", "", frame_ms, stamps, output_copy});
  std::printf(
      "| pass | type | wall ms (prefix difference) | share of the frame | timestamp ms | same-bytes copy ms | ratio | "
      "note |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %s | %s | %.3f | %.1f %% | %.3f | %.3f | %.2f | %s |\n", r.name.c_str(), r.type.c_str(), r.ms,
                frame_ms > 0 ? 100.0 * r.ms / frame_ms : 0.0, r.stamp, r.copy, r.copy > 0 ? r.ms / r.copy : 0.0,
                r.note.c_str());
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_options(argc, argv);
  const int frames = opt.frames;
  fg::Extent2D extent;
  if (!fg::parse_size(opt.size, extent)) {
    std::cerr << "bad --size\n";
    return 2;
  }
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics diags;
  auto graph = fg::yaml::load_graph_file(opt.graph_path, reg, diags);
  fg::scene::Runtime rt;
  auto sc = fg::scene::make_builtin_scene(opt.scene_name, diags);
  if (!graph || !sc) {
    std::cerr << diags.format();
    return 1;
  }
  rt.scene = std::move(*sc);
  rt.path = *fg::scene::camera_path("rotating", rt.scene, diags);

  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s\ngraph: %s at %ux%u, scene %s, %d frames after 3 warm-up frames\n\n",
              ctx.device_name().c_str(), opt.graph_path.c_str(), extent.width, extent.height, opt.scene_name.c_str(),
              frames);

  AliasRuns runs;
  if (!run_with_and_without_aliasing(ctx, *graph, lib, rt, extent, frames, diags, runs)) return 1;
  const fg::Extent2D resized{extent.width + 16, extent.height + 8};
  const Rebuilds rebuilds = time_rebuilds(ctx, *graph, lib, rt, extent, resized, diags);
  const std::vector<double> prefix_ms = prefix_wall_ms(ctx, *graph, lib, rt, runs.plan, extent, frames, diags);
  const double total = print_pass_table(ctx, runs, prefix_ms, frames);
  const double frame_ms = prefix_ms.empty() ? 0.0 : prefix_ms.back();
  std::printf("\nwhole frame, submitted and waited: median %.3f ms (sum of the prefix differences %.3f ms)\n",
              frame_ms, total);
  std::printf("CPU time to record a frame: median %.4f ms over %zu recordings\n", median(runs.record_ms),
              runs.record_ms.size());
  std::printf(
      "GpuGraph rebuilt after a resize (%ux%u and back): median %.1f ms over %zu builds, of which the CPU compile "
      "%.3f ms; its pipelines from the context's cache (built with an empty cache, compiling %zu programs: %.1f ms)\n",
      resized.width, resized.height, median(rebuilds.rebuild_ms), rebuilds.rebuild_ms.size(),
      median(rebuilds.compile_ms), rebuilds.cold_programs, rebuilds.cold_ms);
  auto mib = [](std::uint64_t b) { return static_cast<double>(b) / (1024.0 * 1024.0); };
  std::printf(
      "\ntransient memory: unaliased %.2f MiB, aliased %.2f MiB (peak live %.2f MiB); allocated on the device: "
      "%.2f MiB without aliasing, %.2f MiB with (ratio %.3f)\n",
      mib(runs.unaliased[true]), mib(runs.planned[true]), mib(runs.peak[true]), mib(runs.allocated[false]),
      mib(runs.allocated[true]),
      static_cast<double>(runs.allocated[true]) /
          static_cast<double>(std::max<std::uint64_t>(runs.allocated[false], 1)));
  return 0;
}
