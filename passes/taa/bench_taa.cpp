// The TAA speed/accuracy trade, against the plain aliased frame (one unjittered sample per pixel,
// no TAA) on three camera paths of the room. For each variant (a pass type and params over
// graphs/taa_only.yaml) it reports, per camera path: PSNR and FLIP of the last frame against a
// display-space supersampled reference (each of 64 samples tonemapped before the box filter),
// PSNR against the HDR-averaged one, the flicker against the reference's own frame-to-frame
// change over the last frames, and the pass's time against a same-bytes compute copy measured in
// the same run. Writes a table per camera to stdout, taa.csv, and a time-versus-error plot
// taa_tradeoff.png (moving camera) into the output directory.
//
//   ./build/tools/bench/fg_bench_taa [--size 1280x720] [--frames 32] [--only NAME,...] [--out bench_out]
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/reload/shader_watcher.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/shader_overrides.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/truth/reference.hpp"
#include "passes/taa/study.hpp"
#include "passes/vk_builtin.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "framegraph/truth/plot.hpp"

namespace {

using fg::passes::taa_study::display_png;

// A TAA setting: the pass type and the params that differ from graphs/taa_only.yaml's, with the
// depth disocclusion test (depth kept as history, motion carrying last frame's depth) or not.
struct Variant {
  std::string name;
  std::string type = "taa";
  std::map<std::string, fg::ParamValue> params;
  bool depth_test = false;
  bool replace_params = false;  // the type's defaults plus `params` (a different type)
};

fg::ParamValue v(const char* s) { return {std::string(s), {}}; }
fg::ParamValue v(double d) { return {d, {}}; }

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::map<std::string, fg::ParamValue> classic_with(std::map<std::string, fg::ParamValue> changes) {
  auto p = fg::passes::taa_study::classic_params();
  for (auto& [k, val] : changes) p[k] = val;
  return p;
}

// First the default `taa`, the classic setting (taa_study::classic_params), each knob alone on
// top of it and each left out of the default (what each pays, alone and together), then sweeps of
// the default's knobs, the classic (filter, rectification) pairs, taa.fast, and both
// types with the depth disocclusion test.
std::vector<Variant> variants() {
  std::vector<Variant> out;
  out.push_back({"taa (defaults)", "taa", {}});
  out.push_back({"classic", "taa", fg::passes::taa_study::classic_params()});
  out.push_back({"classic + variance_gamma 3", "taa", classic_with({{"variance_gamma", v(3.0)}})});
  out.push_back({"classic + history_sharpness 1", "taa", classic_with({{"history_sharpness", v(1.0)}})});
  out.push_back({"classic + reconstruction unjitter", "taa", classic_with({{"reconstruction", v("unjitter")}})});
  out.push_back({"classic + motion_blend 0.5", "taa", classic_with({{"motion_blend", v(0.5)}})});
  out.push_back({"taa without variance_gamma 3", "taa", {{"variance_gamma", v(1.25)}}});
  out.push_back({"taa without history_sharpness", "taa", {{"history_sharpness", v(0.0)}}});
  out.push_back({"taa without reconstruction unjitter", "taa", {{"reconstruction", v("centre")}}});
  out.push_back({"taa without motion_blend", "taa", {{"motion_blend", v(0.0)}}});
  for (const double mb : {0.3, 0.7})
    out.push_back({"taa, motion_blend " + fmt(mb), "taa", {{"motion_blend", v(mb)}}});
  for (const double gamma : {2.0})
    out.push_back({"taa, variance_gamma " + fmt(gamma), "taa", {{"variance_gamma", v(gamma)}}});
  for (const double blend : {0.05, 0.2})
    out.push_back({"taa, blend " + fmt(blend), "taa", {{"blend", v(blend)}}});
  for (const char* filter : {"bilinear", "catmull_rom"})
    for (const char* rect : {"none", "aabb_clamp", "aabb_clip", "variance_clip"})
      out.push_back({std::string("classic ") + filter + " " + rect, "taa",
                     classic_with({{"history_filter", v(filter)}, {"rectification", v(rect)}})});
  out.push_back({"taa.fast", "taa.fast", {}, false, true});
  out.push_back({"taa +depth test", "taa", {}, true});
  out.push_back({"taa.fast +depth test", "taa.fast", {}, true, true});
  return out;
}


std::string file_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

fg::GraphDesc apply(const fg::GraphDesc& base, const Variant& var) {
  fg::GraphDesc g = base;
  for (auto& p : g.passes) {
    if (p.type != "taa") continue;
    p.type = var.type;  // the same slots: only the type and its params change
    if (var.replace_params) p.params.clear();
    for (const auto& [k, val] : var.params) p.params[k] = val;
    if (var.depth_test) p.reads.push_back({"depth", fg::Access::sampled, true, -1, "depth_history", {}});
  }
  if (var.depth_test)
    for (auto& r : g.resources) {
      if (r.name == "depth") r.history = true;
      if (r.name == "motion") r.format = fg::Format::rgba16f;
    }
  return g;
}

struct Options {
  std::string out = "bench_out", only, baseline_shaders;
  bool images = false;
  int frames = 32;
  fg::Extent2D extent{1280, 720};
};

Options parse_options(int argc, char** argv) {
  Options o;
  fg::bench::Args("fg_bench_taa [options]")
      .option("--size", "WxH, default 1280x720", [&](const std::string& s) { return fg::parse_size(s, o.extent); })
      .option("--frames", "frames per camera path, 9..1000, default 32",
              [&](const std::string& s) { return fg::bench::parse_int(s, 9, 1000, o.frames); })
      .option("--only", "comma-separated variant names (see the table) to run, default all",
              [&](const std::string& s) { return !(o.only = s).empty(); })
      .option("--images", "on: write each variant's last displayed frame and the reference as PNGs",
              [&](const std::string& s) { return (o.images = s == "on") || s == "off"; })
      .option("--out", "output directory, default bench_out",
              [&](const std::string& s) { return !(o.out = s).empty(); })
      .option(
          "--baseline-shaders",
          "a shaders/ folder of another revision: each variant is also timed with its TAA shaders, "
          "alternating with this build's",
          [&](const std::string& s) { return std::filesystem::is_directory(s) && !(o.baseline_shaders = s).empty(); })
      .parse(argc, argv);
  return o;
}

// The variants --only names (comma-separated), or all of them.
std::vector<Variant> chosen_variants(const std::string& only) {
  std::vector<Variant> chosen;
  for (const auto& var : variants())
    if (only.empty() || ("," + only + ",").find("," + var.name + ",") != std::string::npos) chosen.push_back(var);
  return chosen;
}

struct Row {
  std::string name;
  double ms = 0;
  double baseline_ms = -1;  // with the baseline shaders; -1: not measured
  std::map<std::string, fg::passes::taa_study::Scores> at;
};

// The variant's last displayed frame on one camera, the reference, the aliased frame and the
// FLIP heat map between the first two, as PNGs.
void write_images(const std::string& out, const std::string& cam, const std::string& variant,
                  const fg::passes::taa_study::Camera& study, fg::Diagnostics& d) {
  fg::io::write_png(out + "/taa_" + cam + "_" + file_name(variant) + ".png", display_png(study.last_scored()), d);
  fg::io::write_png(out + "/taa_" + cam + "_reference.png", display_png(study.reference()), d);
  fg::io::write_png(out + "/taa_" + cam + "_aliased.png", display_png(study.aliased_image()), d);
  fg::io::Image map;
  fg::metrics::flip(study.reference(), study.last_scored(), 67.0, &map);
  fg::io::write_png(out + "/taa_" + cam + "_" + file_name(variant) + "_flip.png", fg::metrics::heat_map(map), d);
}

// The pass's cost: the frame with TAA minus the frame without it (TAA culled), alternated; with
// baseline shaders, also with theirs. False when those do not compile.
bool time_taa(fg::vk::Context& ctx, const fg::GraphDesc& g, const fg::vk::PassLibrary& lib, fg::scene::Runtime& rt,
              fg::Extent2D extent, const std::string& baseline_shaders, fg::Diagnostics& d, Row& row) {
  fg::vk::GpuGraphOptions opt;
  opt.compile.output_size = extent;
  opt.runtime = &rt;
  fg::GraphDesc no_taa = g, only_taa = g;
  no_taa.outputs = {"hdr"};
  only_taa.outputs = {"taa_out"};  // the tonemap culled from both
  fg::vk::GpuGraph without(ctx, no_taa, lib, opt, d), with(ctx, only_taa, lib, opt, d);
  if (baseline_shaders.empty()) {
    row.ms = fg::bench::paired_wall_ms(ctx, with, without, 15);
    return true;
  }
  // The same graph built with the baseline's TAA shaders, timed in turn with this build's.
  fg::reload::ShaderWatcher old_shaders({{}, {}, baseline_shaders});
  if (old_shaders.compile_all(d, [](const std::string& path) { return path.find("/taa/") != std::string::npos; }) !=
      fg::reload::ShaderWatcher::Result::recompiled) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return false;
  }
  fg::vk::GpuGraph with_baseline(ctx, only_taa, lib, opt, d);
  fg::vk::clear_shader_overrides();
  const auto ms = fg::bench::paired_wall_ms(ctx, {&with, &with_baseline}, without, 15);
  row.ms = ms[0];
  row.baseline_ms = ms[1];
  return true;
}

void print_baseline_table(const std::vector<Row>& rows, double copy_ms, const std::string& baseline_shaders) {
  std::printf("\nTAA shaders of this build against those of %s, timed alternately\n\n", baseline_shaders.c_str());
  std::printf("| variant | ms | / copy | baseline ms | baseline / copy | speed-up |\n|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    if (r.baseline_ms >= 0)
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2fx |\n", r.name.c_str(), r.ms, r.ms / copy_ms, r.baseline_ms,
                  r.baseline_ms / copy_ms, r.baseline_ms / std::max(r.ms, 1e-6));
}

// A table per camera to stdout, and all of them in taa.csv.
void write_score_tables(std::vector<Row>& rows, const std::vector<std::string>& cameras, double copy_ms, int frames,
                        const std::string& out) {
  std::ofstream csv(out + "/taa.csv");
  csv << "variant,ms,ratio_to_copy,camera,psnr_display,flip_display,psnr_hdr,temporal_error,instability\n";
  for (const auto& cam : cameras) {
    std::printf("\n%s camera, frame %d (PSNR/FLIP against the display-space reference; HDR PSNR against the "
                "HDR-averaged one; temporal error over the last 8 frames)\n\n",
                cam.c_str(), frames - 1);
    std::printf("| variant | ms | / copy | PSNR dB | vs aliased dB | FLIP | HDR-ref PSNR dB | temporal error | "
                "instability |\n|---|---|---|---|---|---|---|---|---|\n");
    const auto& base_row = rows.front().at[cam];
    for (const auto& r : rows) {
      const auto& s = r.at.at(cam);
      std::printf("| %s | %.2f | %.2f | %.2f | %+.2f | %.4f | %.2f | %.5f | %.5f |\n", r.name.c_str(), r.ms,
                  r.ms / copy_ms, s.psnr, s.psnr - base_row.psnr, s.flip, s.psnr_hdr, s.temporal_error,
                  s.instability);
      csv << '"' << r.name << "\"," << r.ms << ',' << r.ms / copy_ms << ',' << cam << ',' << s.psnr << ','
          << s.flip << ',' << s.psnr_hdr << ',' << s.temporal_error << ',' << s.instability << '\n';
    }
  }
}

// Time against FLIP on the translating camera, the aliased frame at 0 ms.
void plot_tradeoff(std::vector<Row>& rows, const std::string& out) {
  const std::vector<std::array<std::uint8_t, 3>> colours{
      {0, 0, 0},       {158, 202, 225}, {107, 174, 214}, {49, 130, 189}, {8, 81, 156},  {253, 174, 107},
      {253, 141, 60},  {230, 85, 13},   {166, 54, 3},    {49, 163, 84},  {117, 107, 177}, {0, 109, 44},
      {203, 24, 29},   {251, 106, 74},  {122, 1, 119},   {247, 104, 161}};
  std::vector<fg::bench::PlotPoint> points;
  for (std::size_t i = 0; i < rows.size(); ++i)
    points.push_back({std::max(rows[i].ms, 1e-3), rows[i].at["translating"].flip, rows[i].name,
                      colours[i % colours.size()]});
  fg::bench::scatter_plot(out + "/taa_tradeoff.png", points, {"taa ms", "flip (translating camera)", true, true, 3});
}

}  // namespace

int main(int argc, char** argv) {
  const Options opts = parse_options(argc, argv);
  const std::string& out = opts.out;
  const fg::Extent2D extent = opts.extent;
  const int frames = opts.frames;
  std::filesystem::create_directories(out);
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics d;
  auto base = fg::yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
  if (!base) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return 1;
  }
  base->outputs = {"ldr", "taa_out"};
  const std::vector<Variant> chosen = chosen_variants(opts.only);
  if (chosen.empty()) {
    std::fprintf(stderr, "fg_bench_taa: --only matches no variant\n");
    return 2;
  }
  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s, %ux%u, room scene, %d frames, references of 64 samples per pixel\n\n",
              ctx.device_name().c_str(), extent.width, extent.height, frames);
  // The copy is timed before and after the variants; their mean is the ratios' denominator.
  const double copy_before = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba16f, extent, 30));

  fg::passes::taa_study::Options o;
  o.size = extent;
  o.frames = static_cast<std::uint64_t>(frames);
  const std::vector<std::string> cameras{"static", "translating", "rotating"};
  std::map<std::string, fg::scene::Runtime> runtimes;
  std::map<std::string, std::unique_ptr<fg::passes::taa_study::Camera>> studies;
  for (const auto& cam : cameras) {
    auto& rt = runtimes[cam];
    rt.scene = *fg::scene::make_builtin_scene("room", d);
    rt.path = *fg::scene::camera_path(cam, rt.scene, d);
    studies[cam] = std::make_unique<fg::passes::taa_study::Camera>(ctx, *base, rt, o, d);
    if (!studies[cam]->ok()) {
      std::fprintf(stderr, "%s", d.format().c_str());
      return 1;
    }
  }

  std::vector<Row> rows;
  Row aliased{"aliased frame (no jitter, no TAA)", 0, {}};
  for (const auto& cam : cameras) aliased.at[cam] = studies[cam]->aliased();
  rows.push_back(aliased);
  for (const auto& var : chosen) {
    Row row{var.name, 0, {}};
    const fg::GraphDesc g = apply(*base, var);
    for (const auto& cam : cameras) {
      const auto s = studies[cam]->score(g, lib, d);
      if (!s) {
        std::fprintf(stderr, "%s", d.format().c_str());
        return 1;
      }
      row.at[cam] = *s;
      if (opts.images) write_images(out, cam, var.name, *studies[cam], d);
    }
    if (!time_taa(ctx, g, lib, runtimes["static"], extent, opts.baseline_shaders, d, row)) return 1;
    rows.push_back(row);
    std::fprintf(stderr, "  %s done\n", var.name.c_str());
  }

  const double copy_after = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba16f, extent, 30));
  const double copy_ms = 0.5 * (copy_before + copy_after);
  std::printf("same-bytes compute copy (rgba16f): %.3f ms (%.3f before the variants, %.3f after)\n", copy_ms,
              copy_before, copy_after);
  if (!opts.baseline_shaders.empty()) print_baseline_table(rows, copy_ms, opts.baseline_shaders);
  write_score_tables(rows, cameras, copy_ms, frames, out);
  plot_tradeoff(rows, out);
  std::printf("\nwrote %s/taa.csv and %s/taa_tradeoff.png (x: TAA ms, y: FLIP on the translating camera)\n",
              out.c_str(), out.c_str());
  return 0;
}
