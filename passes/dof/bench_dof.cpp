// The depth-of-field trade, in the room at 1280x720 by default, against the lens-accumulation
// ground truth (256 samples over the aperture) of each case:
//
//  0. timing (only when asked for): the trade's variants timed alone, with --frames pairs each;
//     a later trade run into the same directory takes its times from there;
//  1. trade: dof.gather at 2 to 6 rings, full and half resolution, median on and off, and
//     dof.naive at num_samples 2 to 8; GPU ms, the ratio to a same-bytes copy measured in the
//     same run, and PSNR / HDR-FLIP against the reference on the three cases (portrait,
//     foreground, and the focus pull's three focus distances averaged), whole image and in the
//     band around the near object's silhouette;
//  2. questions: the origin document's shader with one choice flipped at a time (normalisation
//     and the spread term; point or linear tiles, with and without dilation; abs or signed CoC),
//     with the guard counts, dark pixels and the tile-edge error ratio that answer them;
//  3. crops of the silhouettes: the reference, dof.gather and the document's variants.
//
// Writes dof_trade.csv, dof_questions.csv, dof_trade.png and crop_*.png into the output
// directory, and the tables to stdout.
//
//   ./build/tools/bench/fg_bench_dof [--size 1280x720] [--samples 256] [--frames 5] [--out bench_dof]
//                                     [--sections timing,trade,questions,crops]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "framegraph/metrics/metrics.hpp"
#include "passes/dof/study.hpp"
#include "passes/vk_builtin.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "framegraph/truth/plot.hpp"

namespace {

namespace study = fg::passes::dof_study;
using fg::ParamValue;

struct Options {
  fg::Extent2D size{1280, 720};
  int samples = 256;
  int frames = 5;
  std::string out = "bench_dof";
  std::string sections = "trade,questions,crops";
};

bool wants(const Options& o, const std::string& section) { return o.sections.find(section) != std::string::npos; }

// The references, rendered once per case.
class Truths {
 public:
  Truths(fg::vk::Context& ctx, const Options& o) : ctx_(ctx), o_(o) {}
  const fg::io::Image& get(const study::Case& c) {
    auto it = cache_.find(c.name);
    if (it != cache_.end()) return it->second;
    fg::Diagnostics d;
    auto img = study::reference(ctx_, c, o_.size, o_.samples, d);
    if (!img) std::fprintf(stderr, "%s", d.format().c_str());
    return cache_[c.name] = img ? *img : fg::io::Image{};
  }

 private:
  fg::vk::Context& ctx_;
  const Options& o_;
  std::map<std::string, fg::io::Image> cache_;
};

int band_radius(const study::Case& c, fg::Extent2D size) {
  return std::max(4, static_cast<int>(std::ceil(std::abs(c.lens(size.width).coc_px(c.near_object_m * 0.5, size.width)))));
}

// Wall time of the dof pass: the graph kept to its output, against the graph kept to the lit
// colour, frames alternated (bench::paired_wall_ms). The guard counters are left unbound.
double dof_ms(fg::vk::Context& ctx, const study::Case& c, const study::Variant& v, const Options& o,
              const fg::vk::PassLibrary& lib) {
  fg::Diagnostics d;
  auto rt = study::runtime(c, d);
  auto build = [&](const char* output) {
    fg::GraphDesc g = study::graph(c, v, o.size, d);
    for (auto& p : g.passes)
      std::erase_if(p.writes, [](const fg::PassAccess& a) { return a.resource == "guards"; });
    std::erase_if(g.resources, [](const fg::ResourceDesc& r) { return r.name == "guards"; });
    g.outputs = {output};
    fg::vk::GpuGraphOptions go;
    go.compile.output_size = o.size;
    go.runtime = rt.get();
    return std::make_unique<fg::vk::GpuGraph>(ctx, g, lib, go, d);
  };
  auto with = build("dof_out"), without = build("hdr");
  if (!with->ok() || !without->ok()) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return 0.0;
  }
  return fg::bench::paired_wall_ms(ctx, *with, *without, o.frames);
}

struct Scored {
  study::Error error;
  study::Render render;
};

Scored score(fg::vk::Context& ctx, Truths& truths, const study::Case& c, const study::Variant& v, const Options& o,
             const fg::vk::PassLibrary& lib) {
  fg::Diagnostics d;
  auto r = study::render(ctx, c, v, o.size, d, lib);
  if (!r) {
    std::fprintf(stderr, "%s", d.format().c_str());
    return {};
  }
  const auto band = study::silhouette_band(c, r->depth, o.size, band_radius(c, o.size));
  return {study::compare(truths.get(c), r->dof, band), std::move(*r)};
}

study::Variant gather(int rings, bool half, bool median) {
  char label[64];
  std::snprintf(label, sizeof label, "gather %d rings%s%s", rings, half ? " half" : "", median ? "" : " no median");
  return {label,
          "dof.gather",
          {{"rings", {std::int64_t{rings}, {}}}, {"half_resolution", {half, {}}}, {"median", {median, {}}}}};
}

study::Variant naive(int samples) {
  return {"naive " + std::to_string(samples) + " samples", "dof.naive", {{"num_samples", {std::int64_t{samples}, {}}}}};
}

// 1. The speed/accuracy trade.
std::vector<study::Variant> trade_variants() {
  std::vector<study::Variant> variants;
  for (int rings = 2; rings <= 6; ++rings)
    for (bool half : {false, true})
      for (bool median : {true, false}) variants.push_back(gather(rings, half, median));
  for (int n = 2; n <= 8; ++n) variants.push_back(naive(n));
  return variants;
}

// 0. Time only: every trade variant timed with --frames pairs (more than the trade's default
// buys a steadier median where quality is not needed).
void timing(fg::vk::Context& ctx, const Options& o, const fg::vk::PassLibrary& lib) {
  const auto portrait = *study::find_case("portrait");
  const double copy = std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba16f, o.size, o.frames));
  std::printf("0. GPU time at %ux%u, portrait case, median of %d alternated frame pairs\n\n"
              "same-bytes compute copy (one rgba16f image): %.3f ms\n\n| variant | ms | / copy |\n|---|---|---|\n",
              o.size.width, o.size.height, o.frames, copy);
  std::ofstream csv(o.out + "/dof_timing.csv");
  csv << "variant,type,ms,ms_per_copy\n";
  for (const auto& v : trade_variants()) {
    const double ms = dof_ms(ctx, portrait, v, o, lib);
    csv << v.label << ',' << v.type << ',' << ms << ',' << ms / copy << '\n';
    std::printf("| %s | %.3f | %.2f |\n", v.label.c_str(), ms, ms / copy);
    std::fflush(stdout);
  }
  std::printf("\n");
}

// The times of a timing run in the same output directory, by variant label; empty when there is
// none, or when it does not cover every variant.
std::map<std::string, std::pair<double, double>> timed(const Options& o, const std::vector<study::Variant>& variants) {
  std::map<std::string, std::pair<double, double>> t;  // label -> (ms, ms per copy)
  std::ifstream in(o.out + "/dof_timing.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    if (a == std::string::npos || b == std::string::npos || c == std::string::npos) return {};
    t[line.substr(0, a)] = {std::atof(line.substr(b + 1, c - b - 1).c_str()), std::atof(line.substr(c + 1).c_str())};
  }
  for (const auto& v : variants)
    if (!t.count(v.label)) return {};
  return t;
}

void trade(fg::vk::Context& ctx, Truths& truths, const Options& o, const fg::vk::PassLibrary& lib) {
  const auto variants = trade_variants();
  const auto all = study::cases();
  const auto times = timed(o, variants);
  const double copy = times.empty() ? std::max(1e-3, fg::bench::copy_ms(ctx, fg::Format::rgba16f, o.size, 20))
                                    : times.begin()->second.first / times.begin()->second.second;
  if (!times.empty()) std::printf("(times from %s/dof_timing.csv)\n", o.out.c_str());
  std::printf("1. trade at %ux%u against the lens reference (%d samples); PSNR dB (silhouette band) and HDR-FLIP "
              "(band)\n\nsame-bytes compute copy (one rgba16f image): %.3f ms\n\n",
              o.size.width, o.size.height, o.samples, copy);
  std::printf("| variant | ms | / copy | portrait | foreground | focus pull (mean of 3) |\n|---|---|---|---|---|---|\n");
  std::ofstream csv(o.out + "/dof_trade.csv");
  csv << "variant,type,ms,ms_per_copy,case,psnr_db,psnr_band_db,flip,flip_band\n";
  std::vector<fg::bench::PlotPoint> pts;
  for (const auto& v : variants) {
    const double ms = times.empty() ? dof_ms(ctx, all.front(), v, o, lib) : times.at(v.label).first;
    std::map<std::string, study::Error> e;
    study::Error pull{};
    int pulls = 0;
    for (const auto& c : all) {
      const auto s = score(ctx, truths, c, v, o, lib);
      csv << v.label << ',' << v.type << ',' << ms << ',' << ms / copy << ',' << c.name << ',' << s.error.psnr << ','
          << s.error.psnr_band << ',' << s.error.flip << ',' << s.error.flip_band << '\n';
      if (c.name.rfind("pull", 0) == 0) {
        pull.psnr += s.error.psnr;
        pull.psnr_band += s.error.psnr_band;
        pull.flip += s.error.flip;
        pull.flip_band += s.error.flip_band;
        ++pulls;
      } else {
        e[c.name] = s.error;
      }
    }
    pull.psnr /= pulls;
    pull.psnr_band /= pulls;
    pull.flip /= pulls;
    pull.flip_band /= pulls;
    auto cell = [](const study::Error& x) {
      char b[96];
      std::snprintf(b, sizeof b, "%.2f (%.2f) / %.4f (%.4f)", x.psnr, x.psnr_band, x.flip, x.flip_band);
      return std::string(b);
    };
    std::printf("| %s | %.3f | %.2f | %s | %s | %s |\n", v.label.c_str(), ms, ms / copy, cell(e["portrait"]).c_str(),
                cell(e["foreground"]).c_str(), cell(pull).c_str());
    std::fflush(stdout);
    const double band_flip = (e["portrait"].flip_band + e["foreground"].flip_band) / 2;
    pts.push_back({ms, band_flip, v.label,
                   v.type == "dof.naive" ? std::array<std::uint8_t, 3>{170, 60, 40}
                   : v.label.find("half") != std::string::npos ? std::array<std::uint8_t, 3>{40, 120, 60}
                                                               : std::array<std::uint8_t, 3>{40, 60, 170}});
  }
  fg::bench::scatter_plot(o.out + "/dof_trade.png", pts,
                          {"dof ms", "HDR-FLIP in the silhouette bands (portrait, foreground)", true, true, 4});
  std::printf("\n");
}

// The document's questions: its own shader (NUM_SAMPLES 5, COC_SIZE_IN_PIXELS 10,
// BACKGROUND_RANGE 2.5, 20-pixel tiles sampled linearly) with one choice flipped at a time.
struct Question {
  std::string label;
  study::Variant variant;
  std::vector<std::string> cases;
};

std::vector<Question> questions() {
  auto n = [](const std::string& label, std::map<std::string, ParamValue> p) {
    return study::Variant{label, "dof.naive", std::move(p)};
  };
  const std::vector<std::string> both{"portrait", "foreground"};
  return {
      {"Q1 foreground/foreground.a (as written)", n("as written", {}), both},
      {"Q1 /SAMPLE_COUNT", n("sample_count", {{"normalization", {std::string("sample_count"), {}}}}), both},
      {"Q1 as written + spread", n("spread", {{"spread", {true, {}}}}), both},
      {"Q1 /SAMPLE_COUNT + spread",
       n("sample_count spread", {{"normalization", {std::string("sample_count"), {}}}, {"spread", {true, {}}}}), both},
      {"Q2 linear tiles (as written)", n("linear", {}), both},
      {"Q2 point tiles", n("point", {{"tile_sampling", {std::string("point"), {}}}}), both},
      {"Q2 linear, dilated", n("linear dilated", {{"dilate_tiles", {true, {}}}}), both},
      {"Q2 point, dilated", n("point dilated", {{"tile_sampling", {std::string("point"), {}}}, {"dilate_tiles", {true, {}}}}),
       both},
      {"Q2 point, dilated, COC_SIZE 20",
       n("point dilated coc20", {{"tile_sampling", {std::string("point"), {}}},
                                 {"dilate_tiles", {true, {}}},
                                 {"coc_size_in_pixels", {20.0, {}}}}),
       both},
      {"Q3 abs(coc) (as written)", n("abs", {}), both},
      {"Q3 signed CoC", n("signed", {{"coc_sign", {std::string("signed"), {}}}}), both},
      {"Q3 signed CoC + spread, point, dilated",
       n("signed spread point dilated", {{"coc_sign", {std::string("signed"), {}}},
                                         {"spread", {true, {}}},
                                         {"tile_sampling", {std::string("point"), {}}},
                                         {"dilate_tiles", {true, {}}}}),
       both},
      {"dof.gather (defaults)", {"gather", "dof.gather", {}}, both},
  };
}

// Pixels at least 5x darker than the sharp frame there (where it is not dark itself): the
// "low-weight black pixels" the document asks about.
double dark_fraction(const study::Render& r) {
  std::size_t dark = 0, lit = 0;
  for (std::size_t i = 0; i + 3 < r.sharp.pixels.size(); i += 4) {
    auto lum = [](const float* p) { return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]; };
    const float s = lum(&r.sharp.pixels[i]), o = lum(&r.dof.pixels[i]);
    if (s < 0.05f) continue;
    ++lit;
    dark += o < 0.2f * s;
  }
  return lit ? static_cast<double>(dark) / static_cast<double>(lit) : 0.0;
}

// The mean error (display-encoded, against the truth) on pixels within a pixel of a 20-pixel
// tile's edge, over the mean error elsewhere: above 1, the tiles show.
double tile_edge_ratio(const fg::io::Image& truth, const fg::io::Image& test, int tile) {
  const auto a = fg::metrics::display_encode(truth), b = fg::metrics::display_encode(test);
  double edge = 0, inside = 0;
  std::size_t ne = 0, ni = 0;
  for (std::uint32_t y = 0; y < a.height; ++y)
    for (std::uint32_t x = 0; x < a.width; ++x) {
      const std::size_t i = (std::size_t{y} * a.width + x) * a.channels;
      double e = 0;
      for (int c = 0; c < 3; ++c) e += std::abs(a.pixels[i + static_cast<std::size_t>(c)] - b.pixels[i + static_cast<std::size_t>(c)]);
      const auto mx = static_cast<int>(x) % tile, my = static_cast<int>(y) % tile;
      const bool on_edge = mx == 0 || mx == tile - 1 || my == 0 || my == tile - 1;
      (on_edge ? edge : inside) += e;
      ++(on_edge ? ne : ni);
    }
  return ne && ni && inside > 0 ? (edge / static_cast<double>(ne)) / (inside / static_cast<double>(ni)) : std::nan("");
}

// 2. The document's three questions.
void answer(fg::vk::Context& ctx, Truths& truths, const Options& o, const fg::vk::PassLibrary& lib) {
  std::printf("2. the document's questions on its own shader (dof.naive: 5 samples, COC_SIZE 10, range 2.5 m, "
              "20-px tiles), one choice flipped at a time; PSNR dB (band) / HDR-FLIP (band)\n\n");
  std::printf("| variant | portrait | foreground | guarded (bg, fg) px | dark px | tile-edge error ratio |\n"
              "|---|---|---|---|---|---|\n");
  std::ofstream csv(o.out + "/dof_questions.csv");
  csv << "question,case,psnr_db,psnr_band_db,flip,flip_band,background_guards,foreground_guards,dark_fraction,"
         "tile_edge_ratio\n";
  for (const auto& q : questions()) {
    std::string cells;
    std::uint64_t bg = 0, fgd = 0;
    double dark = 0, edges = 0;
    for (const auto& name : q.cases) {
      const auto c = *study::find_case(name);
      const auto s = score(ctx, truths, c, q.variant, o, lib);
      const double ratio = tile_edge_ratio(truths.get(c), s.render.dof, 20);
      const double dk = dark_fraction(s.render);
      char b[96];
      std::snprintf(b, sizeof b, " %.2f (%.2f) / %.4f (%.4f) |", s.error.psnr, s.error.psnr_band, s.error.flip,
                    s.error.flip_band);
      cells += b;
      bg += s.render.background_guards;
      fgd += s.render.foreground_guards;
      dark += dk / static_cast<double>(q.cases.size());
      edges += ratio / static_cast<double>(q.cases.size());
      csv << '"' << q.label << "\"," << name << ',' << s.error.psnr << ',' << s.error.psnr_band << ',' << s.error.flip
          << ',' << s.error.flip_band << ',' << s.render.background_guards << ',' << s.render.foreground_guards << ','
          << dk << ',' << ratio << '\n';
    }
    std::printf("| %s |%s %llu, %llu | %.3f%% | %.3f |\n", q.label.c_str(), cells.c_str(),
                static_cast<unsigned long long>(bg), static_cast<unsigned long long>(fgd), 100 * dark, edges);
    std::fflush(stdout);
  }
  std::printf("\n");
}

// 3. Crops around each case's near object: the reference and the variants, display-encoded.
void crops(fg::vk::Context& ctx, Truths& truths, const Options& o, const fg::vk::PassLibrary& lib) {
  const std::vector<study::Variant> variants{
      {"gather", "dof.gather", {}},
      {"naive", "dof.naive", {}},
      {"naive_signed", "dof.naive", {{"coc_sign", {std::string("signed"), {}}}}},
      {"naive_sample_count", "dof.naive", {{"normalization", {std::string("sample_count"), {}}}}},
      {"naive_point", "dof.naive", {{"tile_sampling", {std::string("point"), {}}}}},
      {"none", "dof.gather", {{"max_coc", {0.0, {}}}}},
  };
  for (const char* name : {"portrait", "foreground"}) {
    const auto c = *study::find_case(name);
    const auto base = score(ctx, truths, c, variants.front(), o, lib);
    // The band's bounding box, at most 320x200 around its centre.
    const auto band = study::silhouette_band(c, base.render.depth, o.size, band_radius(c, o.size));
    double cx = 0, cy = 0, n = 0;
    for (std::uint32_t y = 0; y < o.size.height; ++y)
      for (std::uint32_t x = 0; x < o.size.width; ++x)
        if (band[std::size_t{y} * o.size.width + x]) cx += x, cy += y, ++n;
    const std::uint32_t w = std::min(320u, o.size.width), h = std::min(200u, o.size.height);
    const auto x0 = static_cast<std::uint32_t>(std::clamp(n ? cx / n - w / 2.0 : 0.0, 0.0, double(o.size.width - w)));
    const auto y0 = static_cast<std::uint32_t>(std::clamp(n ? cy / n - h / 2.0 : 0.0, 0.0, double(o.size.height - h)));
    auto write = [&](const std::string& file, const fg::io::Image& img) {
      const auto enc = fg::metrics::display_encode(img);
      fg::io::Image8 out{w, h, 3, std::vector<std::uint8_t>(std::size_t{w} * h * 3)};
      for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
          for (std::uint32_t k = 0; k < 3; ++k)
            out.pixels[(std::size_t{y} * w + x) * 3 + k] = static_cast<std::uint8_t>(std::lround(
                std::clamp(enc.pixels[(std::size_t{y0 + y} * img.width + x0 + x) * img.channels + k], 0.0f, 1.0f) * 255.0f));
      fg::Diagnostics d;
      fg::io::write_png(o.out + "/crop_" + std::string(name) + "_" + file + ".png", out, d);
    };
    write("reference", truths.get(c));
    for (const auto& v : variants) write(v.label, score(ctx, truths, c, v, o, lib).render.dof);
    std::printf("3. wrote crop_%s_{reference,gather,naive,naive_signed,naive_sample_count,naive_point,none}.png "
                "(%ux%u at %u,%u)\n",
                name, w, h, x0, y0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  using fg::bench::parse_int;
  fg::bench::Args("fg_bench_dof [options]")
      .option("--size", "WxH, default 1280x720", [&](const std::string& v) { return fg::parse_size(v, o.size); })
      .option("--samples", "lens samples of the reference, 1..4096, default 256",
              [&](const std::string& v) { return parse_int(v, 1, 4096, o.samples); })
      .option("--frames", "timed frame pairs per variant, 2..1000, default 5",
              [&](const std::string& v) { return parse_int(v, 2, 1000, o.frames); })
      .option("--out", "output directory, default bench_dof",
              [&](const std::string& v) { return !(o.out = v).empty(); })
      .option("--sections", "comma-separated subset of timing,trade,questions,crops (default: all but timing)",
              [&](const std::string& v) { return !(o.sections = v).empty(); })
      .parse(argc, argv);
  std::filesystem::create_directories(o.out);
  fg::vk::Context ctx;
  const auto lib = fg::passes::builtin_pass_library();
  std::printf("device: %s, %ux%u, room scene, lens reference of %d samples\n\n", ctx.device_name().c_str(),
              o.size.width, o.size.height, o.samples);
  Truths truths(ctx, o);
  if (wants(o, "timing")) timing(ctx, o, lib);
  if (wants(o, "trade")) trade(ctx, truths, o, lib);
  if (wants(o, "questions")) answer(ctx, truths, o, lib);
  if (wants(o, "crops")) crops(ctx, truths, o, lib);
  return 0;
}
