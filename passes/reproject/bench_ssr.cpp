// The screen-space reflection trade, on the room's mirror floor at 1280x720 by default:
//
//  1. tracers: each tracer of graphs/studies/reflections*.yaml (linear, Hi-Z) at several max_steps
//     and, where it has one, strides; 1, 2 and 4 rays per pixel; GPU ms, the ratio to a same-bytes copy measured in the same run,
//     hit accuracy and coverage against the planar mirror, and the reflection's PSNR against it;
//  2. reprojection: every method x clamp x motion (camera rotation, translation, dolly, object
//     motion, all at once): the accumulated reflection against each frame's planar mirror
//     (ghosting), averaged over the frames after warm-up, and its GPU ms;
//  3. glossy floor (roughness 0.3): 1, 2 and 4 rays, their vectors averaged or the first taken,
//     against a converged 256-ray render of each frame;
//  4. crops of one frame under camera translation, one per method, beside the mirror's.
//
// Writes ssr_tracers.csv, ssr_reprojection.csv, ssr_glossy.csv, ssr_tracers.png,
// ssr_reprojection.png and crop_*.png into the output directory, and the tables to stdout.
//
//   ./build/tools/bench/fg_bench_ssr [--size 1280x720] [--frames 20] [--warmup 8] [--out bench_out]
//                                     [--sections tracers,reprojection,glossy,crops]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "framegraph/metrics/metrics.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/reproject/study.hpp"
#include "passes/study_graph.hpp"
#include "passes/vk_builtin.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "framegraph/truth/plot.hpp"

namespace {

namespace study = fg::passes::study;

struct Options {
  fg::Extent2D size{1280, 720};
  int frames = 20;
  int warmup = 8;
  std::string out = "bench_out";
  std::string sections = "tracers,reprojection,glossy,crops";
};

bool wants(const Options& o, const std::string& section) { return o.sections.find(section) != std::string::npos; }

// Wall time of the passes `with` adds over `without`: the study graph kept to two sets of
// outputs, their frames alternated (bench::paired_wall_ms).
double pass_ms(fg::vk::Context& ctx, const study::Settings& s, const std::vector<std::string>& with,
               const std::vector<std::string>& without, const fg::vk::PassLibrary& lib) {
  fg::Diagnostics d;
  fg::scene::Runtime rt = study::runtime(s, d);
  auto build = [&](const std::vector<std::string>& outputs) {
    fg::GraphDesc g = study::graph(s, d);
    g.outputs = outputs;
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = s.size;
    o.runtime = &rt;
    return std::make_unique<fg::vk::GpuGraph>(ctx, g, lib, o, d);
  };
  auto a = build(with), b = build(without);
  if (!a->ok() || !b->ok()) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return 0.0;
  }
  return fg::bench::paired_wall_ms(ctx, *a, *b, 9);
}

// The fraction of masked pixels whose rays (every layer) hit within 1 px of the mirror's
// reflected point, and the fraction with any hit.
struct Accuracy {
  double within = 0, found = 0;
};
Accuracy hit_accuracy(study::Pipeline& p, const study::MirrorTruth::Frame& truth) {
  const auto size = p.settings().size;
  const glm::vec2 px(static_cast<float>(size.width), static_cast<float>(size.height));
  std::size_t masked = 0, rays = 0, within = 0, found = 0;
  for (auto m : truth.mask) masked += m;
  for (std::uint32_t layer = 0; layer < static_cast<std::uint32_t>(p.settings().rays); ++layer) {
    const auto r = p.gpu().read("hit", p.last(), layer);
    if (!r) continue;
    const auto* hits = reinterpret_cast<const glm::vec4*>(r->bytes.data());
    for (std::size_t i = 0; i < truth.mask.size(); ++i) {
      if (!truth.mask[i]) continue;
      ++rays;
      if (!(hits[i].z > 0.0f)) continue;
      ++found;
      const glm::vec2 d = glm::abs(glm::vec2(hits[i]) * px - truth.reflected[i]);
      within += std::max(d.x, d.y) <= 1.0f;
    }
  }
  (void)masked;
  const auto r = static_cast<double>(rays);
  return {rays ? static_cast<double>(within) / r : 0.0, rays ? static_cast<double>(found) / r : 0.0};
}

std::string tracer_name(const study::Settings& s) {
  char buf[128];
  if (study::declares(s.tracer, "stride"))
    std::snprintf(buf, sizeof buf, "%s %d steps x%g", s.tracer.c_str(), s.max_steps, s.stride);
  else
    std::snprintf(buf, sizeof buf, "%s %d steps", s.tracer.c_str(), s.max_steps);
  return std::string(buf) + (s.rays > 1 ? " " + std::to_string(s.rays) + " rays" : "");
}

// 1. The tracers on a static camera: every tracer the study graphs have (graphs/studies/
// reflections*.yaml) at several max_steps, and strides where the tracer has one; then 2 and 4 rays.
void tracers(fg::vk::Context& ctx, const Options& o, const fg::vk::PassLibrary& lib) {
  fg::Diagnostics td;
  const std::vector<std::string> names = study::tracers(td);
  if (names.empty()) {
    std::fprintf(stderr, "%s", td.format().c_str());
    return;
  }
  std::vector<study::Settings> configs;
  study::Settings base;
  base.size = o.size;
  for (const auto& tracer : names)
    for (int steps : {16, 32, 64, 128, 256}) {
      study::Settings s = base;
      s.tracer = tracer;
      s.max_steps = steps;
      if (!study::declares(tracer, "stride")) {
        configs.push_back(s);
        continue;
      }
      for (double stride : {1.0, 2.0, 4.0}) {
        s.stride = stride;
        configs.push_back(s);
      }
    }
  for (const auto& tracer : names)
    for (int rays : {2, 4}) {
      study::Settings s = base;
      s.tracer = tracer;
      s.max_steps = 64;
      s.stride = 2.0;
      s.rays = rays;
      configs.push_back(s);
    }
  std::printf("1. tracers, static camera, %ux%u\n\n", o.size.width, o.size.height);
  const double copy1 = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba32f, o.size, 30));
  std::printf("same-bytes compute copy (one rgba32f layer): %.3f ms\n\n", copy1);
  std::printf(
      "| tracer | ms | / copy | hits within 1 px | coverage | PSNR where found, dB | PSNR, misses black, dB |\n"
      "|---|---|---|---|---|---|---|\n");
  std::ofstream csv(o.out + "/ssr_tracers.csv");
  csv << "tracer,max_steps,stride,rays,ms,ms_per_copy,within_1px,coverage,psnr_found_db,psnr_all_db\n";
  std::vector<fg::bench::PlotPoint> pts;
  std::unique_ptr<study::MirrorTruth::Frame> truth;
  for (const auto& s : configs) {
    fg::Diagnostics d;
    study::Pipeline p(ctx, s, d, lib);
    if (!p.ok()) {
      std::fprintf(stderr, "%s", d.format().c_str());
      continue;
    }
    for (int f = 0; f < o.warmup; ++f) p.frame();
    if (!truth) {
      study::MirrorTruth mt(ctx, p, d);
      truth = std::make_unique<study::MirrorTruth::Frame>(mt.render(d));
    }
    const auto acc = hit_accuracy(p, *truth);
    // This frame's resolve of every ray against the mirror.
    std::vector<glm::vec4> hdr = p.rgba("hdr"), sum;
    for (std::uint32_t layer = 0; layer < static_cast<std::uint32_t>(s.rays); ++layer) {
      const auto r = p.gpu().read("hit", p.last(), layer);
      std::vector<glm::vec4> hits(hdr.size());
      std::memcpy(hits.data(), r->bytes.data(), hits.size() * sizeof(glm::vec4));
      const auto one = study::resolve(hits, hdr, s.size);
      if (sum.empty()) sum.assign(one.size(), glm::vec4(0.0f));
      for (std::size_t i = 0; i < one.size(); ++i) sum[i] += one[i] / static_cast<float>(s.rays);
    }
    const auto err = study::compare(sum, truth->color, truth->mask, s.size);
    const double all = study::compare_all(sum, truth->color, truth->mask, s.size);
    const double ms = pass_ms(ctx, s, {"hit"}, {"depth", "normal"}, lib);
    const double copy = copy1 * s.rays;
    std::printf("| %s | %.3f | %.2f | %.1f%% | %.1f%% | %.2f | %.2f |\n", tracer_name(s).c_str(), ms, ms / copy,
                100 * acc.within, 100 * acc.found, err.psnr, all);
    std::fflush(stdout);
    csv << s.tracer << ',' << s.max_steps << ',' << (study::declares(s.tracer, "stride") ? s.stride : 0.0) << ',' << s.rays << ','
        << ms << ',' << ms / copy << ',' << acc.within << ',' << acc.found << ',' << err.psnr << ',' << all << '\n';
    const std::uint8_t shade = static_cast<std::uint8_t>(40 + 40 * std::log2(std::max(1, s.max_steps / 16)));
    pts.push_back({ms, 100 * acc.within, tracer_name(s),
                   s.tracer == names.front() ? std::array<std::uint8_t, 3>{60, 60, shade}
                                             : std::array<std::uint8_t, 3>{shade, 60, 60}});
  }
  fg::bench::scatter_plot(o.out + "/ssr_tracers.png", pts,
                          {"tracer ms", "% of mirror hits within 1 px", false, true, 1});
  std::printf("\n");
}

struct Motion {
  std::string name, camera;
  bool moving_objects;
  float speed;
};
const std::vector<Motion> kMotions{{"rotation", "panning", false, 4.0f},
                                   {"translation", "translating", false, 4.0f},
                                   {"dolly", "dolly", false, 4.0f},
                                   {"object", "static", true, 1.0f},
                                   {"all", "combined", true, 4.0f}};

// The tracer of graphs/default.yaml's `ssr` pass, which the motion sections measure.
std::string default_tracer() {
  static const std::string tracer = [] {
    fg::Diagnostics d;
    fg::GraphDesc g = fg::passes::load_source_graph("graphs/default.yaml", {16, 16}, d);
    if (g.passes.empty()) std::fprintf(stderr, "%s", d.format().c_str());
    for (const auto& p : g.passes)
      if (p.name == "ssr") return std::string(p.type.str());
    return std::string();
  }();
  return tracer;
}

study::Settings motion_settings(const Options& o, const Motion& m) {
  study::Settings s;
  s.size = o.size;
  s.camera = m.camera;
  s.camera_speed = m.speed;
  s.scene.moving_objects = m.moving_objects;
  // The default pipeline's tracer (Hi-Z) at 128 steps: 95 % of the mirror's hits within a pixel
  // at 1280x720 (section 1).
  s.tracer = default_tracer();
  s.max_steps = 128;
  return s;
}

// 2. Reprojection: every method x clamp x motion.
void reprojection(fg::vk::Context& ctx, const Options& o, const fg::vk::PassLibrary& lib) {
  const std::vector<std::string> methods{"surface", "depth_history", "candidates", "parallax_candidates"};
  const std::vector<std::string> clamps{"none", "aabb", "variance"};
  std::printf(
      "2. reprojection (%s, 128 steps): the accumulated reflection against each frame's planar "
      "mirror, frames %d..%d (PSNR, dB; higher ghosts less)\n\n",
      default_tracer().c_str(), o.warmup, o.frames - 1);
  // Each motion's truths, rendered once for every method and clamp.
  std::map<std::string, std::vector<study::MirrorTruth::Frame>> truths;
  for (const auto& m : kMotions) {
    fg::Diagnostics d;
    study::Pipeline p(ctx, motion_settings(o, m), d, lib);
    study::MirrorTruth mt(ctx, p, d);
    for (int f = 0; f < o.frames; ++f) {
      p.frame();
      if (f >= o.warmup) truths[m.name].push_back(mt.render(d));
    }
  }
  const double copy = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba32f, o.size, 30));
  std::ofstream csv(o.out + "/ssr_reprojection.csv");
  csv << "method,clamp,ms,ms_per_copy";
  for (const auto& m : kMotions) csv << ',' << m.name << "_psnr_db," << m.name << "_temporal_psnr_db";
  csv << '\n';
  std::printf("| method | clamp | ms | / copy |");
  for (const auto& m : kMotions) std::printf(" %s |", m.name.c_str());
  std::printf("\n|---|---|---|---|");
  for (std::size_t i = 0; i < kMotions.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::vector<fg::bench::PlotPoint> pts;
  const std::array<std::uint8_t, 3> colours[4] = {{200, 60, 60}, {60, 140, 60}, {60, 60, 200}, {200, 140, 0}};
  for (std::size_t mi = 0; mi < methods.size(); ++mi)
    for (std::size_t ci = 0; ci < clamps.size(); ++ci) {
      study::Settings timing = motion_settings(o, kMotions[0]);
      timing.method = methods[mi];
      timing.clamp = clamps[ci];
      const double ms = pass_ms(ctx, timing, {"reflection"}, {"hit", "hdr"}, lib);
      std::printf("| %s | %s | %.3f | %.2f |", methods[mi].c_str(), clamps[ci].c_str(), ms, ms / copy);
      csv << methods[mi] << ',' << clamps[ci] << ',' << ms << ',' << ms / copy;
      double mean = 0;
      for (const auto& m : kMotions) {
        study::Settings s = motion_settings(o, m);
        s.method = methods[mi];
        s.clamp = clamps[ci];
        fg::Diagnostics d;
        study::Pipeline p(ctx, s, d, lib);
        double psnr = 0, temporal = 0;
        int n = 0;
        for (int f = 0; f < o.frames; ++f) {
          p.frame();
          if (f < o.warmup) continue;
          const auto refl = p.rgba("reflection");
          const auto& t = truths[m.name][static_cast<std::size_t>(f - o.warmup)];
          psnr += study::compare(refl, t.color, t.mask, s.size).psnr;
          // Against this frame's own resolve: the temporal error alone, without SSR's own.
          const auto fresh = study::resolve(p.rgba("hit"), p.rgba("hdr"), s.size);
          std::vector<glm::vec4> fresh_un(fresh.size());
          std::vector<std::uint8_t> mask = t.mask;
          for (std::size_t i = 0; i < fresh.size(); ++i) {
            mask[i] = mask[i] && fresh[i].w > 0.5f;
            fresh_un[i] = fresh[i].w > 0 ? fresh[i] / fresh[i].w : glm::vec4(0.0f);
          }
          temporal += study::compare(refl, fresh_un, mask, s.size).psnr;
          ++n;
        }
        psnr /= std::max(n, 1);
        temporal /= std::max(n, 1);
        mean += psnr / static_cast<double>(kMotions.size());
        std::printf(" %.2f (%.2f) |", psnr, temporal);
        std::fflush(stdout);
        csv << ',' << psnr << ',' << temporal;
      }
      std::printf("\n");
      csv << '\n';
      pts.push_back({ms,
                     mean,
                     methods[mi] + " " + clamps[ci],
                     {static_cast<std::uint8_t>(colours[mi][0] * (0.5 + 0.25 * static_cast<double>(ci))),
                      static_cast<std::uint8_t>(colours[mi][1] * (0.5 + 0.25 * static_cast<double>(ci))),
                      static_cast<std::uint8_t>(colours[mi][2] * (0.5 + 0.25 * static_cast<double>(ci)))}});
    }
  // The published method's hand-tuned k, without clamping.
  for (const double k : {0.02, 0.05, 0.1, 0.25}) {
    std::printf("| parallax_candidates k=%.2f | none | | |", k);
    csv << "parallax_candidates k=" << k << ",none,,";
    for (const auto& m : kMotions) {
      study::Settings s = motion_settings(o, m);
      s.method = "parallax_candidates";
      s.parallax_k = k;
      fg::Diagnostics d;
      study::Pipeline p(ctx, s, d, lib);
      double psnr = 0;
      int n = 0;
      for (int f = 0; f < o.frames; ++f) {
        p.frame();
        if (f < o.warmup) continue;
        const auto& t = truths[m.name][static_cast<std::size_t>(f - o.warmup)];
        psnr += study::compare(p.rgba("reflection"), t.color, t.mask, s.size).psnr;
        ++n;
      }
      std::printf(" %.2f |", psnr / std::max(n, 1));
      std::fflush(stdout);
      csv << ',' << psnr / std::max(n, 1) << ',';
    }
    std::printf("\n");
    csv << '\n';
  }
  std::printf("\n(in parentheses: against the same frame's own resolve, the temporal error alone)\n\n");
  fg::bench::scatter_plot(o.out + "/ssr_reprojection.png", pts,
                          {"reflect.reproject ms", "mean ghosting psnr db over the motions", false, true, 1});
}

// 3. The glossy floor: rays per pixel, their vectors averaged or one taken.
void glossy(fg::vk::Context& ctx, const Options& o, const fg::vk::PassLibrary& lib) {
  std::printf(
      "3. glossy floor (roughness 0.3), camera translation, method candidates, no clamp: against a converged "
      "256-ray render of each frame (PSNR, dB); ms: SSR and reflect.reproject together\n\n"
      "| rays | ray vectors | ms | PSNR dB |\n|---|---|---|---|\n");
  const Motion m{"translation", "translating", false, 4.0f};
  std::ofstream csv(o.out + "/ssr_glossy.csv");
  csv << "rays,ray_vectors,ms,psnr_db\n";
  const int measured = std::min(4, o.frames - o.warmup);
  std::vector<std::vector<glm::vec4>> refs;
  std::vector<std::vector<std::uint8_t>> masks;
  for (const int rays : {1, 2, 4})
    for (const std::string rv : {"average", "first"}) {
      if (rays == 1 && rv == "first") continue;
      study::Settings s = motion_settings(o, m);
      s.scene.floor_roughness = 0.3f;
      s.method = "candidates";
      s.rays = rays;
      s.ray_vectors = rv;
      fg::Diagnostics d;
      if (refs.empty())
        for (int k = 0; k < measured; ++k) {
          const auto frame = static_cast<std::uint64_t>(o.frames - measured + k);
          auto t = study::converged_truth(ctx, s, frame, 16, d, lib);
          refs.push_back(std::move(t.color));
          masks.push_back(std::move(t.mask));
        }
      study::Pipeline p(ctx, s, d, lib);
      double psnr = 0;
      for (int f = 0; f < o.frames; ++f) {
        p.frame();
        const int k = f - (o.frames - measured);
        if (k < 0) continue;
        const auto floor = study::floor_mask(p, p.depth());
        std::vector<std::uint8_t> mask = masks[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = mask[i] && floor[i];
        psnr += study::compare(p.rgba("reflection"), refs[static_cast<std::size_t>(k)], mask, s.size).psnr / measured;
      }
      const double ms = pass_ms(ctx, s, {"reflection"}, {"hdr"}, lib);
      std::printf("| %d | %s | %.3f | %.2f |\n", rays, rv.c_str(), ms, psnr);
      std::fflush(stdout);
      csv << rays << ',' << rv << ',' << ms << ',' << psnr << '\n';
    }
  std::printf("\n");
}

// 4. Crops of the same frame under camera translation: the reflection of each method (no clamp)
// beside the mirror's, display-encoded.
void crops(fg::vk::Context& ctx, const Options& o, const fg::vk::PassLibrary& lib) {
  const Motion m{"translation", "translating", false, 4.0f};
  const fg::Extent2D size = o.size;
  const std::uint32_t x0 = size.width / 4, y0 = size.height / 2, w = size.width / 2, h = size.height / 2;
  auto write = [&](const std::string& name, const std::vector<glm::vec4>& premultiplied, bool divide) {
    fg::io::Image img{w, h, 3, std::vector<float>(std::size_t{w} * h * 3)};
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x) {
        const glm::vec4 v = premultiplied[std::size_t{y0 + y} * size.width + x0 + x];
        const glm::vec3 c = divide ? (v.w > 1e-3f ? glm::vec3(v) / v.w : glm::vec3(0.0f)) : glm::vec3(v);
        for (int k = 0; k < 3; ++k) img.pixels[(std::size_t{y} * w + x) * 3 + static_cast<std::size_t>(k)] = c[k];
      }
    fg::Diagnostics d;
    auto enc = fg::metrics::display_encode(img);
    fg::io::Image8 out{w, h, 3, std::vector<std::uint8_t>(enc.pixels.size())};
    for (std::size_t i = 0; i < enc.pixels.size(); ++i)
      out.pixels[i] = static_cast<std::uint8_t>(std::lround(std::clamp(enc.pixels[i], 0.0f, 1.0f) * 255.0f));
    fg::io::write_png(o.out + "/crop_" + name + ".png", out, d);
  };
  for (const std::string method : {"surface", "depth_history", "candidates", "parallax_candidates"}) {
    study::Settings s = motion_settings(o, m);
    s.method = method;
    fg::Diagnostics d;
    study::Pipeline p(ctx, s, d, lib);
    for (int f = 0; f < o.frames; ++f) p.frame();
    write(method, p.rgba("reflection"), true);
    if (method == "surface") {
      study::MirrorTruth mt(ctx, p, d);
      write("mirror", mt.render(d).color, false);
    }
  }
  std::printf(
      "4. wrote crop_{mirror,surface,depth_history,candidates,parallax_candidates}.png (frame %d, camera "
      "translation, no clamp; the lower middle of the frame)\n",
      o.frames - 1);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  using fg::bench::parse_int;
  fg::bench::Args("fg_bench_ssr [options]")
      .option("--size", "WxH, default 1280x720", [&](const std::string& v) { return fg::parse_size(v, o.size); })
      .option("--frames", "frames per run, 4..1000, default 20",
              [&](const std::string& v) { return parse_int(v, 4, 1000, o.frames); })
      .option("--warmup", "frames before the reprojection is measured, 1..1000, default 8",
              [&](const std::string& v) { return parse_int(v, 1, 1000, o.warmup); })
      .option("--out", "output directory, default bench_out",
              [&](const std::string& v) { return !(o.out = v).empty(); })
      .option("--sections", "comma-separated subset of tracers,reprojection,glossy,crops",
              [&](const std::string& v) { return !(o.sections = v).empty(); })
      .parse(argc, argv);
  o.warmup = std::min(o.warmup, o.frames - 1);
  std::filesystem::create_directories(o.out);
  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s, %ux%u, room scene, %d frames (%d of warm-up)\n\n", ctx.device_name().c_str(), o.size.width,
              o.size.height, o.frames, o.warmup);
  if (wants(o, "tracers")) tracers(ctx, o, lib);
  if (wants(o, "reprojection")) reprojection(ctx, o, lib);
  if (wants(o, "glossy")) glossy(ctx, o, lib);
  if (wants(o, "crops")) crops(ctx, o, lib);
  return 0;
}
