#include "passes/taa/study.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "framegraph/metrics/metrics.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/truth/reference.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes::taa_study {

std::map<std::string, ParamValue> classic_params() {
  return {{"reconstruction", {std::string("centre"), {}}},
          {"history_sharpness", {0.0, {}}},
          {"motion_blend", {0.0, {}}},
          {"variance_gamma", {1.25, {}}}};
}

GraphDesc with_classic_taa(GraphDesc graph) {
  for (auto& p : graph.passes)
    if (p.type == "taa")
      for (const auto& [name, value] : classic_params()) p.params[name] = value;
  return graph;
}

GraphDesc without_taa(const GraphDesc& graph, const std::string& taa_output, const std::string& scene_color) {
  GraphDesc g = graph;
  const auto writer = std::find_if(g.passes.begin(), g.passes.end(), [&](const PassDesc& p) {
    return std::any_of(p.writes.begin(), p.writes.end(), [&](const PassAccess& a) { return a.resource == taa_output; });
  });
  if (writer == g.passes.end()) throw std::invalid_argument("no pass writes '" + taa_output + "'");
  g.passes.erase(writer);
  for (auto& p : g.passes)
    for (auto& a : p.reads)
      if (a.resource == taa_output) {
        a.resource = scene_color;
        a.prev = false;
      }
  std::erase(g.outputs, taa_output);
  for (auto& r : g.resources)
    if (r.name == taa_output) r.history = false;
  return g;
}

Camera::Camera(vk::Context& ctx, const GraphDesc& graph, scene::Runtime& rt, const Options& o, Diagnostics& diags)
    : ctx_(ctx), rt_(rt), o_(o) {
  o_.frames = std::max<std::uint64_t>(o_.frames, 1);
  o_.window = std::clamp(o_.window, 1, static_cast<int>(o_.frames));
  const std::uint64_t last = o_.frames - 1;
  GraphDesc plain_graph;
  try {
    plain_graph = without_taa(graph, o_.output, o_.scene_color);
  } catch (const std::invalid_argument& e) {
    diags.error({graph.source, 0, 0}, std::string("the TAA study: ") + e.what(), "score a graph with a TAA pass");
    return;
  }
  const vk::PassLibrary lib = builtin_pass_library();
  std::vector<io::Image> aliased;
  for (std::uint64_t f = last + 1 - static_cast<std::uint64_t>(o_.window); f <= last; ++f) {
    auto ref = truth::render_reference(ctx, lib, plain_graph, o_.display, rt, f, o_.samples, o_.size, diags);
    // One sample at the pixel's centre: the unjittered frame without TAA.
    auto plain = truth::render_reference(ctx, lib, plain_graph, o_.display, rt, f, 1, o_.size, diags);
    if (!ref || !plain) return;
    display_.push_back(std::move(*ref));
    aliased.push_back(std::move(*plain));
  }
  auto hdr = truth::render_reference(ctx, lib, graph, o_.scene_color, rt, last, o_.samples, o_.size, diags);
  auto plain_hdr = truth::render_reference(ctx, lib, graph, o_.scene_color, rt, last, 1, o_.size, diags);
  if (!hdr || !plain_hdr) return;
  hdr_ = metrics::display_encode(*hdr);
  aliased_ = scores(aliased, metrics::display_encode(*plain_hdr));
  aliased_last_ = aliased.back();
  ok_ = true;
}

Scores Camera::scores(const std::vector<io::Image>& window, const io::Image& hdr_last) const {
  Scores s;
  const io::Image& test = window.back();
  s.psnr = metrics::psnr(test, display_.back());
  s.psnr_window = metrics::psnr_over(window, display_);
  s.flip = metrics::flip(display_.back(), test);
  s.psnr_hdr = metrics::psnr(hdr_last, hdr_);
  s.temporal_error = metrics::temporal_error(window, display_);
  s.instability = metrics::temporal_instability(window);
  return s;
}

io::Image8 display_png(const io::Image& shown) {
  io::Image8 out{shown.width, shown.height, 3, {}};
  out.pixels.resize(std::size_t{shown.width} * shown.height * 3);
  for (std::size_t i = 0; i < std::size_t{shown.width} * shown.height; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      out.pixels[i * 3 + c] = static_cast<std::uint8_t>(
          std::lround(std::clamp(shown.pixels[i * shown.channels + c], 0.0f, 1.0f) * 255.0f));
  return out;
}

io::Image resize_bilinear(const io::Image& image, Extent2D size) {
  io::Image out{size.width, size.height, image.channels, {}};
  out.pixels.resize(std::size_t{size.width} * size.height * image.channels);
  if (image.width == 0 || image.height == 0) return out;
  const auto at = [&](std::uint32_t x, std::uint32_t y, std::uint32_t c) {
    return image.pixels[(std::size_t{y} * image.width + x) * image.channels + c];
  };
  for (std::uint32_t y = 0; y < size.height; ++y) {
    const double sy = std::clamp((y + 0.5) * image.height / size.height - 0.5, 0.0, image.height - 1.0);
    const auto y0 = static_cast<std::uint32_t>(sy);
    const std::uint32_t y1 = std::min(y0 + 1, image.height - 1);
    const double fy = sy - y0;
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const double sx = std::clamp((x + 0.5) * image.width / size.width - 0.5, 0.0, image.width - 1.0);
      const auto x0 = static_cast<std::uint32_t>(sx);
      const std::uint32_t x1 = std::min(x0 + 1, image.width - 1);
      const double fx = sx - x0;
      for (std::uint32_t c = 0; c < image.channels; ++c) {
        const double top = at(x0, y0, c) * (1 - fx) + at(x1, y0, c) * fx;
        const double bottom = at(x0, y1, c) * (1 - fx) + at(x1, y1, c) * fx;
        out.pixels[(std::size_t{y} * size.width + x) * image.channels + c] = static_cast<float>(top * (1 - fy) + bottom * fy);
      }
    }
  }
  return out;
}

std::optional<Scores> Camera::score(const GraphDesc& graph, const vk::PassLibrary& lib, Diagnostics& diags) {
  return score_resized(graph, o_.size, lib, diags);
}

std::optional<Scores> Camera::score_resized(const GraphDesc& graph, Extent2D size, const vk::PassLibrary& lib,
                                            Diagnostics& diags) {
  if (!ok_) return std::nullopt;
  const bool resized = !(size == o_.size);
  GraphDesc g = graph;
  g.outputs = {o_.display, o_.output};
  g.output_locs.clear();
  vk::GpuGraphOptions opt;
  opt.compile.output_size = size;
  opt.runtime = &rt_;
  vk::GpuGraph gpu(ctx_, g, lib, opt, diags);
  if (!gpu.ok()) return std::nullopt;
  vk::Runner run(ctx_);
  std::vector<io::Image> window;
  const std::uint64_t first_scored = o_.frames - static_cast<std::uint64_t>(o_.window);
  const auto unreadable = [&] {
    diags.error({graph.source, 0, 0}, "the TAA study reads '" + o_.display + "' (rgba8) and '" + o_.output + "' (rgba16f)",
                "score a graph that tonemaps TAA's output");
    return std::nullopt;
  };
  for (std::uint64_t f = 0; f < o_.frames; ++f) {
    run.run_frame(gpu, f);
    if (f < first_scored) continue;
    const auto shown = gpu.read(o_.display, f);
    if (!shown || shown->format != Format::rgba8) return unreadable();
    window.push_back(resized ? resize_bilinear(truth::display_image(*shown), o_.size) : truth::display_image(*shown));
  }
  const auto hdr = gpu.read(o_.output, o_.frames - 1);
  if (!hdr || hdr->format != Format::rgba16f) return unreadable();
  const io::Image hdr_last = metrics::display_encode(
      resized ? resize_bilinear(truth::hdr_image(*hdr), o_.size) : truth::hdr_image(*hdr));
  last_ = window.back();
  return scores(window, hdr_last);
}

}  // namespace fg::passes::taa_study
