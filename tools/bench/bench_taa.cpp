// The TAA speed/accuracy trade: for every (history filter, rectification) pair of `taa`, for
// taa.fast, and for both with the depth disocclusion test, the pass's time
// against a same-bytes compute copy measured in the same run, and its error against a
// supersampled reference on a static and a moving camera. Writes a table to stdout, taa.csv and a
// time-versus-error scatter plot taa_tradeoff.png into the output directory.
//
//   ./build/tools/bench/fg_bench_taa [--size 1280x720] [--frames 24] [--out bench_out]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "passes/scene/reference.hpp"
#include "passes/vk_builtin.hpp"
#include "tools/bench/bench_util.hpp"
#include "tools/bench/plot.hpp"
#include "tools/fg/commands.hpp"

namespace {

}  // namespace

int main(int argc, char** argv) {
  std::string out = "bench_out";
  int frames = 24;
  fg::Extent2D extent{1280, 720};
  fg::bench::Args("fg_bench_taa [options]")
      .option("--size", "WxH, default 1280x720", [&](const std::string& v) { return fg::cli::parse_size(v, extent); })
      .option("--frames", "frames per camera path, 4..1000, default 24",
              [&](const std::string& v) { return fg::bench::parse_int(v, 4, 1000, frames); })
      .option("--out", "output directory, default bench_out", [&](const std::string& v) { return !(out = v).empty(); })
      .parse(argc, argv);
  std::filesystem::create_directories(out);
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics d;
  auto base = fg::yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
  if (!base) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return 1;
  }
  base->outputs = {"taa_out", "hdr"};
  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s, %ux%u, room scene, %d frames\n\n", ctx.device_name().c_str(), extent.width, extent.height,
              frames);

  const double copy_ms = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba16f, extent, 30));

  struct Row {
    std::string type, filter, rect;
    bool depth_test;
    double ms, psnr_static, flip_static, psnr_moving, flip_moving;
  };
  std::vector<Row> rows;
  std::map<std::string, fg::io::Image> references;
  for (const std::string camera : {"static", "translating"}) {
    fg::scene::Runtime rt;
    rt.scene = *fg::scene::make_builtin_scene("room", d);
    rt.path = *fg::scene::camera_path(camera, rt.scene, d);
    if (camera == "translating") rt.path.angular_frequency *= 8.0f, rt.path.amplitude *= 2.0f;
    references[camera] =
        *fg::passes::render_reference(ctx, *base, "hdr", rt, static_cast<std::uint64_t>(frames - 1), 64, extent, d);
  }
  // Every (filter, rectification) pair of `taa`, then taa.fast, then the best `taa` setting and
  // taa.fast with the depth disocclusion test (depth kept as history, motion carrying last
  // frame's depth).
  struct Variant {
    std::string type, filter, rect;
    bool depth_test = false;
  };
  std::vector<Variant> variants;
  for (const std::string filter : {"bilinear", "catmull_rom"})
    for (const std::string rect : {"none", "aabb_clamp", "aabb_clip", "variance_clip"})
      variants.push_back({"taa", filter, rect});
  variants.push_back({"taa.fast", "bilinear", "cross_clamp"});
  variants.push_back({"taa", "catmull_rom", "variance_clip", true});
  variants.push_back({"taa.fast", "bilinear", "cross_clamp", true});
  for (const auto& v : variants) {
    Row row{v.type, v.filter, v.rect, v.depth_test, 0, 0, 0, 0, 0};
    for (const std::string camera : {"static", "translating"}) {
      fg::scene::Runtime rt;
      rt.scene = *fg::scene::make_builtin_scene("room", d);
      rt.path = *fg::scene::camera_path(camera, rt.scene, d);
      if (camera == "translating") rt.path.angular_frequency *= 8.0f, rt.path.amplitude *= 2.0f;
      fg::GraphDesc g = *base;
      for (auto& p : g.passes) {
        if (p.type != "taa") continue;
        if (v.type == "taa") {
          p.params["history_filter"] = {v.filter, {}}, p.params["rectification"] = {v.rect, {}};
        } else {
          p.type = v.type;  // the same slots: only the type and its params change
          p.params.clear();
        }
        if (v.depth_test) p.reads.push_back({"depth", fg::Access::sampled, true, "depth_history", {}});
      }
      if (v.depth_test)
        for (auto& r : g.resources) {
          if (r.name == "depth") r.history = true;
          if (r.name == "motion") r.format = fg::Format::rgba16f;
        }
      fg::vk::GpuGraphOptions o;
      o.compile.output_size = extent;
      o.user = &rt;
      fg::vk::GpuGraph gpu(ctx, g, lib, o, d);
      fg::vk::Runner run(ctx);
      for (int f = 0; f < frames; ++f) run.run_frame(gpu, static_cast<std::uint64_t>(f));
      const auto test = fg::metrics::display_encode(
          fg::passes::hdr_image(*gpu.read("taa_out", static_cast<std::uint64_t>(frames - 1))));
      const auto ref = fg::metrics::display_encode(references[camera]);
      const double p = fg::metrics::psnr(test, ref), fl = fg::metrics::flip(ref, test);
      if (camera == "static") {
        row.psnr_static = p, row.flip_static = fl;
        // The pass's cost: the frame with TAA minus the frame without it (taa culled).
        fg::GraphDesc no_taa = g;
        no_taa.outputs = {"hdr"};
        fg::vk::GpuGraph without(ctx, no_taa, lib, o, d);
        fg::GraphDesc only_taa = g;
        only_taa.outputs = {"taa_out"};
        fg::vk::GpuGraph with(ctx, only_taa, lib, o, d);
        row.ms = std::max(0.0, fg::bench::frame_wall_ms(ctx, with, 15) - fg::bench::frame_wall_ms(ctx, without, 15));
      } else {
        row.psnr_moving = p, row.flip_moving = fl;
      }
    }
    rows.push_back(row);
  }
  std::printf("same-bytes compute copy (rgba16f): %.3f ms\n\n", copy_ms);
  std::printf(
      "| type | history filter | rectification | TAA ms | / copy | static PSNR dB | static FLIP | moving PSNR dB | "
      "moving FLIP |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::ofstream csv(out + "/taa.csv");
  csv << "type,history_filter,rectification,ms,ratio_to_copy,static_psnr,static_flip,moving_psnr,moving_flip\n";
  std::vector<std::array<double, 2>> pts;
  std::vector<std::string> names;
  for (const auto& r : rows) {
    const std::string type = r.type + (r.depth_test ? " +depth test" : "");
    std::printf("| %s | %s | %s | %.3f | %.2f | %.2f | %.4f | %.2f | %.4f |\n", type.c_str(), r.filter.c_str(),
                r.rect.c_str(), r.ms, r.ms / copy_ms, r.psnr_static, r.flip_static, r.psnr_moving, r.flip_moving);
    csv << type << ',' << r.filter << ',' << r.rect << ',' << r.ms << ',' << r.ms / copy_ms << ',' << r.psnr_static
        << ',' << r.flip_static << ',' << r.psnr_moving << ',' << r.flip_moving << '\n';
    pts.push_back({r.ms, r.flip_moving});
    // "bilinear none", ..., "catmull_rom variance_clip with depth test", "taa.fast", ...
    names.push_back((r.type == "taa" ? r.filter + " " + r.rect : r.type) + (r.depth_test ? " with depth test" : ""));
  }
  // Colours: bilinear in blues, Catmull-Rom in oranges, darker for stronger rectification;
  // taa.fast in greens (darker with the depth test), taa with the depth test in purple.
  const std::vector<std::array<std::uint8_t, 3>> colours{
      {158, 202, 225}, {107, 174, 214}, {49, 130, 189}, {8, 81, 156},   {253, 174, 107}, {253, 141, 60},
      {230, 85, 13},   {166, 54, 3},    {49, 163, 84},  {117, 107, 177}, {0, 109, 44}};
  std::vector<fg::bench::PlotPoint> points;
  for (std::size_t i = 0; i < pts.size(); ++i) points.push_back({pts[i][0], pts[i][1], names[i], colours[i % colours.size()]});
  fg::bench::scatter_plot(out + "/taa_tradeoff.png", points, {"taa ms", "flip (moving camera)", true, true, 3});
  std::printf("\nwrote %s/taa.csv and %s/taa_tradeoff.png (x: TAA ms, y: FLIP on the moving camera)\n", out.c_str(),
              out.c_str());
  return 0;
}
