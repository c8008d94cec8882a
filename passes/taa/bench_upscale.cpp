// Temporal upscaling against native TAA on three camera paths of the room. For each render scale,
// per camera path: PSNR (of the last frame, and of the last 8 frames' mean squared error), FLIP
// and temporal error of the last frames against the display-space 64-sample reference (the TAA
// study's), for
// - native TAA at the display size (graphs/taa_only.yaml),
// - taa.upscale at the scale (graphs/taa_upscale.yaml with its render_scale set),
// - native TAA at the render size, its displayed frames resized bilinearly to the display size.
// Writes the table to stdout and upscale.csv, and with --images the last frames as PNGs.
//
//   ./build/tools/bench/fg_bench_upscale [--size 1280x720] [--frames 32] [--scales 0.5,0.667,1]
//       [--param NAME=VALUE ...] [--cameras static,translating,rotating] [--images on] [--out bench_out]
//   ./build/tools/bench/fg_bench_upscale --crops bench_out --out passes/taa/images
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framegraph/core/compile.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "framegraph/truth/reference.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/taa/study.hpp"
#include "passes/vk_builtin.hpp"

namespace {

using fg::passes::taa_study::display_png;

struct Options {
  std::string out = "bench_out";
  bool images = false;
  int frames = 32;
  fg::Extent2D extent{1280, 720};
  std::vector<double> scales{0.5, 0.667, 1.0};
  std::vector<std::string> cameras{"static", "translating", "rotating"};
  std::map<std::string, fg::ParamValue> params;  // taa.upscale's, over the graph's
  std::string crops;  // a folder of --images PNGs to cut crops from, instead of measuring
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

Options parse_options(int argc, char** argv) {
  Options o;
  fg::bench::Args("fg_bench_upscale [options]")
      .option("--size", "WxH display size, default 1280x720", [&](const std::string& s) { return fg::parse_size(s, o.extent); })
      .option("--frames", "frames per camera path, 9..1000, default 32",
              [&](const std::string& s) { return fg::bench::parse_int(s, 9, 1000, o.frames); })
      .option("--scales", "comma-separated render scales in (0, 1], default 0.5,0.667,1",
              [&](const std::string& s) {
                o.scales.clear();
                for (const auto& x : split(s)) {
                  char* end = nullptr;
                  const double v = std::strtod(x.c_str(), &end);
                  if (end == x.c_str() || *end != '\0' || !(v > 0 && v <= 1)) return false;
                  o.scales.push_back(v);
                }
                return !o.scales.empty();
              })
      .option("--cameras", "comma-separated camera paths, default static,translating,rotating",
              [&](const std::string& s) { return !(o.cameras = split(s)).empty(); })
      .option("--param", "NAME=VALUE: a param of taa.upscale, PASS.NAME=VALUE another pass's (repeatable)",
              [&](const std::string& s) {
                const auto eq = s.find('=');
                if (eq == std::string::npos || eq == 0) return false;
                o.params[s.substr(0, eq)] = fg::param_from_text(s.substr(eq + 1), false);
                return true;
              })
      .option("--images", "on: write the last displayed frames and the reference as PNGs",
              [&](const std::string& s) { return (o.images = s == "on") || s == "off"; })
      .option("--out", "output directory, default bench_out", [&](const std::string& s) { return !(o.out = s).empty(); })
      .option("--crops", "DIR: from the PNGs --images wrote there, per camera a strip of 2x crops (reference, native, "
              "each scale, bilinear at 0.667) into --out; nothing is measured",
              [&](const std::string& s) { return !(o.crops = s).empty(); })
      .parse(argc, argv);
  return o;
}

std::optional<fg::GraphDesc> load(const std::string& name, const fg::Registry& reg, fg::Diagnostics& d) {
  auto g = fg::yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/" + name, reg, d);
  if (!g) std::fprintf(stderr, "%s", d.format().c_str());
  return g;
}


// A strip of the same region of each image, magnified 2x (nearest), 4 white pixels apart.
int write_crops(const Options& o) {
  constexpr std::uint32_t kX = 820, kY = 250, kW = 160, kH = 120, kZoom = 2, kGap = 4;
  fg::Diagnostics d;
  for (const auto& cam : o.cameras) {
    std::vector<std::string> names{"reference", "native"};
    for (const double s : o.scales) {
      char tag[32];
      std::snprintf(tag, sizeof tag, "%.3g", s);
      names.push_back(tag);
    }
    names.push_back("0.667_bilinear");
    std::vector<fg::io::Image> images;
    for (const auto& n : names) {
      auto img = fg::io::read_image(o.crops + "/upscale_" + cam + "_" + n + ".png", d);
      if (!img || img->width < kX + kW || img->height < kY + kH) {
        std::fprintf(stderr, "%sfg_bench_upscale: no %s image of 1280x720 or more for %s\n", d.format().c_str(),
                     n.c_str(), cam.c_str());
        return 1;
      }
      images.push_back(std::move(*img));
    }
    const std::uint32_t panel = kW * kZoom;
    fg::io::Image8 out{static_cast<std::uint32_t>(images.size()) * (panel + kGap) - kGap, kH * kZoom, 3, {}};
    out.pixels.assign(std::size_t{out.width} * out.height * 3, 255);
    for (std::size_t k = 0; k < images.size(); ++k)
      for (std::uint32_t y = 0; y < kH * kZoom; ++y)
        for (std::uint32_t x = 0; x < panel; ++x)
          for (std::uint32_t c = 0; c < 3; ++c) {
            const auto& img = images[k];
            const float v = img.pixels[(std::size_t{kY + y / kZoom} * img.width + kX + x / kZoom) * img.channels +
                                       std::min(c, img.channels - 1)];
            out.pixels[(std::size_t{y} * out.width + k * (panel + kGap) + x) * 3 + c] =
                static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
          }
    std::string legend;
    for (const auto& n : names) legend += (legend.empty() ? "" : ", ") + n;
    const std::string path = o.out + "/upscale_" + cam + "_crops.png";
    if (!fg::io::write_png(path, out, d)) {
      std::fprintf(stderr, "%s", d.format().c_str());
      return 1;
    }
    std::printf("%s: %s (x %u..%u, y %u..%u, 2x)\n", path.c_str(), legend.c_str(), kX, kX + kW, kY, kY + kH);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  std::filesystem::create_directories(o.out);
  if (!o.crops.empty()) return write_crops(o);
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics d;
  auto native = load("taa_only.yaml", reg, d);
  auto upscale = load("taa_upscale.yaml", reg, d);
  if (!native || !upscale) return 1;
  // NAME=VALUE sets taa.upscale's param; PASS.NAME=VALUE another pass's of the upscaled graph.
  for (auto& p : upscale->passes)
    for (const auto& [k, v] : o.params) {
      const auto dot = k.find('.');
      if (dot == std::string::npos ? p.type == "taa.upscale" : k.substr(0, dot) == p.name)
        p.params[dot == std::string::npos ? k : k.substr(dot + 1)] = v;
    }
  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s, display %ux%u, room scene, %d frames, references of 64 samples per pixel\n",
              ctx.device_name().c_str(), o.extent.width, o.extent.height, o.frames);

  fg::passes::taa_study::Options so;
  so.size = o.extent;
  so.frames = static_cast<std::uint64_t>(o.frames);
  std::ofstream csv(o.out + "/upscale.csv");
  csv << "camera,scale,render_w,render_h,method,psnr,flip,temporal_error,psnr_window\n";
  std::printf("\n| camera | scale | render | native PSNR / window / FLIP / temporal | upscaled PSNR / window / FLIP / "
              "temporal | bilinear PSNR / window / FLIP / temporal | upscaled - native dB (last / window) | upscaled - "
              "bilinear dB (last / window) | temporal / native |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& cam : o.cameras) {
    fg::scene::Runtime rt;
    rt.scene = *fg::scene::make_builtin_scene("room", d);
    const auto path = fg::scene::camera_path(cam, rt.scene, d);
    if (!path) {
      std::fprintf(stderr, "%s", d.format().c_str());
      return 2;
    }
    rt.path = *path;
    fg::passes::taa_study::Camera study(ctx, *native, rt, so, d);
    const auto base = study.ok() ? study.score(*native, lib, d) : std::nullopt;
    if (!base) {
      std::fprintf(stderr, "%s", d.format().c_str());
      return 1;
    }
    if (o.images) {
      fg::io::write_png(o.out + "/upscale_" + cam + "_reference.png", display_png(study.reference()), d);
      fg::io::write_png(o.out + "/upscale_" + cam + "_native.png", display_png(study.last_scored()), d);
    }
    csv << cam << ",1,," << ",native," << base->psnr << ',' << base->flip << ',' << base->temporal_error << ','
        << base->psnr_window << '\n';
    for (const double s : o.scales) {
      fg::GraphDesc g = *upscale;
      g.render_scale = static_cast<float>(s);
      g.max_render_scale = 0;
      const auto up = study.score(g, lib, d);
      if (!up) {
        std::fprintf(stderr, "%s", d.format().c_str());
        return 1;
      }
      char tag[32];
      std::snprintf(tag, sizeof tag, "%.3g", s);
      if (o.images) fg::io::write_png(o.out + "/upscale_" + cam + "_" + tag + ".png", display_png(study.last_scored()), d);
      const fg::Extent2D render = fg::render_size_of(o.extent, static_cast<float>(s));
      const auto bil = study.score_resized(*native, render, lib, d);
      if (!bil) {
        std::fprintf(stderr, "%s", d.format().c_str());
        return 1;
      }
      if (o.images)
        fg::io::write_png(o.out + "/upscale_" + cam + "_" + tag + "_bilinear.png", display_png(study.last_scored()), d);
      std::printf("| %s | %s | %ux%u | %.2f / %.2f / %.4f / %.5f | %.2f / %.2f / %.4f / %.5f | %.2f / %.2f / %.4f / "
                  "%.5f | %+.2f / %+.2f | %+.2f / %+.2f | %.2f |\n",
                  cam.c_str(), tag, render.width, render.height, base->psnr, base->psnr_window, base->flip,
                  base->temporal_error, up->psnr, up->psnr_window, up->flip, up->temporal_error, bil->psnr,
                  bil->psnr_window, bil->flip, bil->temporal_error, up->psnr - base->psnr,
                  up->psnr_window - base->psnr_window, up->psnr - bil->psnr, up->psnr_window - bil->psnr_window,
                  up->temporal_error / std::max(base->temporal_error, 1e-9));
      std::fflush(stdout);
      csv << cam << ',' << tag << ',' << render.width << ',' << render.height << ",upscaled," << up->psnr << ','
          << up->flip << ',' << up->temporal_error << ',' << up->psnr_window << '\n';
      csv << cam << ',' << tag << ',' << render.width << ',' << render.height << ",bilinear," << bil->psnr << ','
          << bil->flip << ',' << bil->temporal_error << ',' << bil->psnr_window << '\n';
    }
  }
  std::printf("\nwrote %s/upscale.csv\n", o.out.c_str());
  return 0;
}
