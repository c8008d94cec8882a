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
#include "tools/bench/bench_util.hpp"
#include "tools/fg/commands.hpp"

using fg::bench::copy_ms;
using fg::bench::frame_wall_ms;
using fg::bench::median;

int main(int argc, char** argv) {
  std::string graph_path = std::string(FG_SOURCE_DIR) + "/graphs/default.yaml";
  std::string size = "1280x720", scene_name = "room";
  int frames = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc)
      size = argv[++i];
    else if (a == "--frames" && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else if (a == "--scene" && i + 1 < argc)
      scene_name = argv[++i];
    else
      graph_path = a;
  }
  fg::Extent2D extent;
  if (!fg::cli::parse_size(size, extent)) {
    std::cerr << "bad --size\n";
    return 2;
  }
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics diags;
  auto graph = fg::yaml::load_graph_file(graph_path, reg, diags);
  fg::scene::Runtime rt;
  auto sc = fg::scene::make_builtin_scene(scene_name, diags);
  if (!graph || !sc) {
    std::cerr << diags.format();
    return 1;
  }
  rt.scene = std::move(*sc);
  rt.path = *fg::scene::camera_path("rotating", rt.scene, diags);

  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s\ngraph: %s at %ux%u, scene %s, %d frames after 3 warm-up frames\n\n",
              ctx.device_name().c_str(), graph_path.c_str(), extent.width, extent.height, scene_name.c_str(), frames);

  std::map<bool, std::uint64_t> allocated, planned, unaliased, peak;
  std::vector<std::vector<double>> per_pass;
  std::vector<double> record_ms;
  std::vector<std::string> names;
  std::vector<const fg::ResolvedPass*> passes;
  fg::CompiledGraph plan_copy;
  for (bool alias : {false, true}) {
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = extent;
    o.compile.alias = alias;
    o.user = &rt;
    o.serialize_for_timing = true;
    o.allow_bypass = true;  // graphs being authored are measured too; the table marks bypassed passes
    fg::vk::GpuGraph g(ctx, *graph, lib, o, diags);
    if (!g.ok()) {
      std::cerr << diags.format();
      return 1;
    }
    allocated[alias] = g.allocated_bytes();
    planned[alias] = g.plan().memory.aliased_bytes;
    unaliased[alias] = g.plan().memory.unaliased_bytes;
    peak[alias] = g.plan().memory.peak_live_bytes;
    if (!alias) continue;
    plan_copy = g.plan();
    per_pass.assign(g.plan().order.size(), {});
    fg::vk::Runner run(ctx);
    for (int f = 0; f < frames + 3; ++f) {
      run.run_frame(g, static_cast<std::uint64_t>(f));
      if (f < 3) continue;
      const auto ms = g.pass_milliseconds();
      for (std::size_t i = 0; i < ms.size(); ++i) per_pass[i].push_back(ms[i]);
    }
    // CPU cost of recording alone: record into a command buffer many times, never submitted.
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, ctx.command_pool(),
                                   VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    vkAllocateCommandBuffers(ctx.device(), &ai, &cmd);
    for (int r = 0; r < 50; ++r) {
      vkResetCommandBuffer(cmd, 0);
      VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      vkBeginCommandBuffer(cmd, &bi);
      const auto t0 = std::chrono::steady_clock::now();
      g.record(cmd, static_cast<std::uint64_t>(frames + 3 + r));
      record_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      vkEndCommandBuffer(cmd);
    }
    vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd);
    for (const auto& n : g.bypassed()) names.push_back(n);
  }

  // A resize: the whole GpuGraph built again at another size (compile, images, memory, descriptor
  // sets; its pipelines from the context's program cache), as an engine does when its window
  // changes; and the CPU compile alone. Build -1 starts from an empty cache, compiling every
  // pipeline, as the first build of a program does.
  std::vector<double> rebuild_ms, compile_ms;
  double cold_ms = 0;
  std::size_t cold_programs = 0;
  const fg::Extent2D resized{extent.width + 16, extent.height + 8};
  for (int r = -1; r < 5; ++r) {
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = r % 2 ? extent : resized;
    o.user = &rt;
    o.allow_bypass = true;
    const std::size_t made = ctx.programs().stats().made;
    if (r < 0) ctx.programs().clear();  // no graph holds a program now: every one goes
    const auto t0 = std::chrono::steady_clock::now();
    fg::vk::GpuGraph rebuilt(ctx, *graph, lib, o, diags);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r < 0) {
      cold_ms = ms;
      cold_programs = ctx.programs().stats().made - made;
      continue;
    }
    rebuild_ms.push_back(ms);
    fg::Diagnostics scratch;
    const auto t1 = std::chrono::steady_clock::now();
    const auto compiled = fg::compile(*graph, o.compile, scratch);
    compile_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    (void)compiled;
  }

  // Per-pass wall time: frames of growing prefixes of the schedule (passes up to i kept as side
  // effects, everything after culled), each minus the one before. Timestamps are reported too, but
  // lavapipe runs work behind them, so on it the prefix differences are the numbers to trust.
  std::vector<double> prefix_ms;
  for (std::size_t i = 0; i < plan_copy.order.size(); ++i) {
    fg::GraphDesc g = *graph;
    g.outputs.clear();
    g.output_locs.clear();
    for (std::size_t j = 0; j <= i; ++j) g.passes[static_cast<std::size_t>(plan_copy.order[j])].side_effect = true;
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = extent;
    o.user = &rt;
    o.allow_bypass = true;
    fg::vk::GpuGraph pg(ctx, g, lib, o, diags);
    prefix_ms.push_back(pg.ok() ? frame_wall_ms(ctx, pg, frames) : 0.0);
  }
  // The frame's split by pass: each pass's share of the whole frame, and the whole frame as the
  // table's last row (its copy: the output's bytes), so a change shows where the time went.
  struct Row {
    std::string name, type, note;
    double ms, stamp, copy;
  };
  std::vector<Row> rows;
  double total = 0, stamps = 0, output_copy = 0;
  std::map<std::tuple<fg::Format, std::uint32_t, std::uint32_t>, double> copies;  // one baseline per format and size
  for (std::size_t i = 0; i < plan_copy.order.size(); ++i) {
    const auto& p = plan_copy.graph.passes[static_cast<std::size_t>(plan_copy.order[i])];
    const double stamp = median(per_pass[i]);
    const double ms = std::max(0.0, prefix_ms[i] - (i > 0 ? prefix_ms[i - 1] : 0.0));
    total += ms;
    stamps += stamp;
    // The copy moves the bytes of the pass's first output.
    double copy = 0;
    if (!p.writes.empty()) {
      const auto& r = plan_copy.graph.resources[static_cast<std::size_t>(p.writes.front().resource)];
      const fg::Format f = fg::is_depth(r.format) ? fg::Format::r32f : r.format;
      const auto key = std::make_tuple(f, r.extent.width, r.extent.height);
      if (!copies.count(key)) copies[key] = copy_ms(ctx, f, r.extent, std::max(frames, 30));
      copy = copies[key];
      if (r.output) output_copy = copy;
    }
    const bool bypass = std::find(names.begin(), names.end(), p.name) != names.end();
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
  std::printf("\nwhole frame, submitted and waited: median %.3f ms (sum of the prefix differences %.3f ms)\n",
              frame_ms, total);
  std::printf("CPU time to record a frame: median %.4f ms over %zu recordings\n", median(record_ms), record_ms.size());
  std::printf(
      "GpuGraph rebuilt after a resize (%ux%u and back): median %.1f ms over %zu builds, of which the CPU compile "
      "%.3f ms; its pipelines from the context's cache (built with an empty cache, compiling %zu programs: %.1f ms)\n",
      resized.width, resized.height, median(rebuild_ms), rebuild_ms.size(), median(compile_ms), cold_programs, cold_ms);
  auto mib = [](std::uint64_t b) { return static_cast<double>(b) / (1024.0 * 1024.0); };
  std::printf(
      "\ntransient memory: unaliased %.2f MiB, aliased %.2f MiB (peak live %.2f MiB); allocated on the device: "
      "%.2f MiB without aliasing, %.2f MiB with (ratio %.3f)\n",
      mib(unaliased[true]), mib(planned[true]), mib(peak[true]), mib(allocated[false]), mib(allocated[true]),
      static_cast<double>(allocated[true]) / static_cast<double>(std::max<std::uint64_t>(allocated[false], 1)));
  return 0;
}
