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
#include "tools/bench/plot_font.hpp"
#include "tools/fg/commands.hpp"

namespace {

// A scatter plot: x = milliseconds, y = FLIP; one colour per point, labelled axes and a legend.
void write_plot(const std::string& path, const std::vector<std::array<double, 2>>& pts,
                const std::vector<std::array<std::uint8_t, 3>>& colours, const std::vector<std::string>& names) {
  // The plot takes the left `pw` pixels, the legend the panel to its right.
  const std::uint32_t pw = 640, w = pw + 260, h = 400, m = 40;
  fg::io::Image8 img{w, h, 3, std::vector<std::uint8_t>(std::size_t{w} * h * 3, 255)};
  auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= static_cast<int>(w) || y >= static_cast<int>(h)) return;
    for (int k = 0; k < 3; ++k)
      img.pixels[(static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)) * 3 + static_cast<std::size_t>(k)] =
          c[static_cast<std::size_t>(k)];
  };
  auto text = [&](int x, int y, const std::string& s, int scale = 1) {
    for (char ch : s) {
      if (const auto* g = fg::bench::glyph(ch))
        for (int r = 0; r < 7; ++r)
          for (int c = 0; c < 5; ++c)
            if ((*g)[static_cast<std::size_t>(r)] & (0x10 >> c))
              for (int sy = 0; sy < scale; ++sy)
                for (int sx = 0; sx < scale; ++sx) put(x + c * scale + sx, y + r * scale + sy, {40, 40, 40});
      x += 6 * scale;
    }
  };
  double xmax = 0, ymax = 0;
  for (const auto& p : pts) xmax = std::max(xmax, p[0]), ymax = std::max(ymax, p[1]);
  xmax *= 1.15;
  ymax *= 1.15;
  for (std::uint32_t x = m; x < pw - m / 2; ++x) put(static_cast<int>(x), static_cast<int>(h - m), {0, 0, 0});
  for (std::uint32_t y = m / 2; y < h - m; ++y) put(static_cast<int>(m), static_cast<int>(y), {0, 0, 0});
  for (int t = 1; t <= 4; ++t) {  // ticks at quarters of the range, with their values
    const int x = static_cast<int>(m + (pw - 1.5 * m) * t / 4), y = static_cast<int>((h - m) - (h - 1.5 * m) * t / 4);
    for (int k = -4; k <= 4; ++k)
      put(x, static_cast<int>(h - m) + k, {0, 0, 0}), put(static_cast<int>(m) + k, y, {0, 0, 0});
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", xmax * t / 4);
    text(x - 10, static_cast<int>(h - m) + 8, buf);
    std::snprintf(buf, sizeof buf, "%.3f", ymax * t / 4);
    text(2, y - 3, buf);
  }
  text(static_cast<int>(pw / 2) - 20, static_cast<int>(h) - 14, "taa ms");
  text(static_cast<int>(m) + 6, 4, "flip (moving camera)");
  for (std::size_t i = 0; i < names.size(); ++i) {  // legend
    const int ly = 24 + static_cast<int>(i) * 12;
    for (int dy = 0; dy < 7; ++dy)
      for (int dx = 0; dx < 7; ++dx) put(static_cast<int>(pw) + dx, ly + dy, colours[i % colours.size()]);
    text(static_cast<int>(pw) + 12, ly, names[i]);
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int cx = static_cast<int>(m + (pw - 1.5 * m) * pts[i][0] / std::max(xmax, 1e-9));
    const int cy = static_cast<int>((h - m) - (h - 1.5 * m) * pts[i][1] / std::max(ymax, 1e-9));
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx)
        if (dx * dx + dy * dy <= 25) put(cx + dx, cy + dy, colours[i % colours.size()]);
  }
  fg::Diagnostics d;
  if (!fg::io::write_png(path, img, d)) std::fprintf(stderr, "%s", d.format().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string size = "1280x720", out = "bench_out";
  int frames = 24;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--size")
      size = argv[i + 1];
    else if (a == "--frames")
      frames = std::max(4, std::atoi(argv[i + 1]));
    else if (a == "--out")
      out = argv[i + 1];
  }
  fg::Extent2D extent;
  if (!fg::cli::parse_size(size, extent)) return 2;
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
  write_plot(out + "/taa_tradeoff.png", pts,
             {{{158, 202, 225}},
              {{107, 174, 214}},
              {{49, 130, 189}},
              {{8, 81, 156}},
              {{253, 174, 107}},
              {{253, 141, 60}},
              {{230, 85, 13}},
              {{166, 54, 3}},
              {{49, 163, 84}},
              {{117, 107, 177}},
              {{0, 109, 44}}},
             names);
  std::printf("\nwrote %s/taa.csv and %s/taa_tradeoff.png (x: TAA ms, y: FLIP on the moving camera)\n", out.c_str(),
              out.c_str());
  return 0;
}
