#include "framegraph/truth/reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <random>

#include "framegraph/registry/roles.hpp"
#include "framegraph/vk/runner.hpp"

namespace fg::truth {

io::Image hdr_image(const vk::Readback& r) {
  return io::from_rgba16f(r.bytes.data(), r.extent.width, r.extent.height, std::size_t{r.extent.width} * 8, 4);
}

io::Image display_image(const vk::Readback& r) {
  const io::Image8 bytes =
      io::from_rgba8(r.bytes.data(), r.extent.width, r.extent.height, std::size_t{r.extent.width} * 4, 4);
  io::Image out{bytes.width, bytes.height, 4, std::vector<float>(bytes.pixels.size())};
  for (std::size_t i = 0; i < bytes.pixels.size(); ++i) out.pixels[i] = static_cast<float>(bytes.pixels[i]) / 255.0f;
  return out;
}

namespace {

// `graph` culled to `outputs` (no pass a side effect of its own) on the device, or nullptr with
// an error when it does not build or what produces the outputs reads history: a reference renders
// one frame afresh, many times.
std::unique_ptr<vk::GpuGraph> history_free_graph(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                                 const std::vector<std::string>& outputs, scene::Runtime& rt,
                                                 Extent2D size, Diagnostics& diags) {
  GraphDesc g = graph;
  g.outputs = outputs;
  g.output_locs.clear();
  for (auto& p : g.passes) p.side_effect = false;
  vk::GpuGraphOptions o;
  o.compile.output_size = size;
  o.runtime = &rt;
  auto gpu = std::make_unique<vk::GpuGraph>(ctx, g, lib, o, diags);
  if (!gpu->ok()) return nullptr;
  for (const auto& p : gpu->plan().order) {
    const auto& rp = gpu->plan().graph.passes[static_cast<std::size_t>(p)];
    for (const auto& a : rp.reads)
      if (a.prev) {
        diags.error({g.source, 0, 0},
                    "the reference for '" + outputs.front() + "' depends on history (pass '" + rp.name + "')",
                    "render a resource the scene passes produce, such as the lit colour");
        return nullptr;
      }
  }
  return gpu;
}

// Renders `resource` of `graph`, culled to what produces it, `count` times at `frame` with
// `setup(i)` placing sample i (it sets rt's overrides), and returns the mean.
std::optional<io::Image> accumulate(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                    const std::string& resource, scene::Runtime& rt, std::uint64_t frame, int count,
                                    Extent2D size, Diagnostics& diags, const std::function<void(int)>& setup) {
  if (!graph.find_resource(resource)) {
    diags.error({graph.source, 0, 0}, "the reference asks for unknown resource '" + resource + "'",
                "name a resource of the graph");
    return std::nullopt;
  }
  auto owned = history_free_graph(ctx, lib, graph, {resource}, rt, size, diags);
  if (!owned) return std::nullopt;
  vk::GpuGraph& gpu = *owned;
  vk::Runner run(ctx);
  std::vector<double> sum;
  io::Image out;
  const auto saved_jitter = rt.jitter_override;
  const auto saved_lens = rt.lens;
  const auto saved_bias = rt.lod_bias_override;
  const auto restore = [&] {
    rt.jitter_override = saved_jitter;
    rt.lens = saved_lens;
    rt.lod_bias_override = saved_bias;
  };
  // Textures at the mip level of this image's pixels whatever the graph's lod_bias: the reference
  // shows display-resolution texture detail, the target of the bias, so tuning the bias cannot
  // move the reference it is scored against.
  rt.lod_bias_override = 0.0f;
  for (int i = 0; i < count; ++i) {
    setup(i);
    run.run_frame(gpu, frame);
    const auto r = gpu.read(resource, frame);
    if (!r || (r->format != Format::rgba16f && r->format != Format::rgba8)) {
      restore();
      diags.error({graph.source, 0, 0}, "the reference resource '" + resource + "' must be an rgba16f or rgba8 texture",
                  "");
      return std::nullopt;
    }
    const io::Image img = r->format == Format::rgba8 ? display_image(*r) : hdr_image(*r);
    if (sum.empty()) {
      sum.assign(img.pixels.size(), 0.0);
      out = {img.width, img.height, img.channels, {}};
    }
    for (std::size_t k = 0; k < img.pixels.size(); ++k) sum[k] += img.pixels[k];
  }
  restore();
  out.pixels.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) out.pixels[k] = static_cast<float>(sum[k] / count);
  return out;
}

}  // namespace

std::optional<io::Image> render_reference(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                          const std::string& resource, scene::Runtime& rt, std::uint64_t frame,
                                          int samples, Extent2D size, Diagnostics& diags) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(samples, 1))))));
  return accumulate(ctx, lib, graph, resource, rt, frame, n * n, size, diags, [&](int i) {
    // Offsets in (-0.5, 0.5): sample centres of an n x n grid over the pixel.
    const int sx = i % n, sy = i / n;
    rt.jitter_override = glm::vec2((static_cast<float>(sx) + 0.5f) / static_cast<float>(n) - 0.5f,
                                   (static_cast<float>(sy) + 0.5f) / static_cast<float>(n) - 0.5f);
  });
}

std::optional<io::Image> render_lens_reference(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                               const std::string& resource, scene::Runtime& rt, std::uint64_t frame,
                                               int samples, Extent2D size, const scene::ThinLens& lens,
                                               Diagnostics& diags) {
  if (!lens.valid()) {
    diags.error({graph.source, 0, 0},
                "the lens reference's lens cannot focus at " + std::to_string(lens.focus_m) + " m",
                "focus beyond the focal length");
    return std::nullopt;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(samples, 1))))));
  const double aspect = size.height > 0 ? static_cast<double>(size.width) / size.height : 1.0;
  const double tan_half_x = std::tan(0.5 * static_cast<double>(rt.fov_y_radians)) * aspect;
  const double radius = lens.aperture_radius_m(tan_half_x);
  // The strata of the aperture in a fixed shuffled order, so the pixel jitter (a Halton
  // sequence in sample order) is not correlated with the position on the lens.
  std::vector<int> order(static_cast<std::size_t>(n * n));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::mt19937 rng(0x1e45u);
  std::shuffle(order.begin(), order.end(), rng);
  return accumulate(ctx, lib, graph, resource, rt, frame, n * n, size, diags, [&](int i) {
    const int cell = order[static_cast<std::size_t>(i)];
    const double u = (static_cast<double>(cell % n) + scene::halton(i + 1, 5)) / n;
    const double v = (static_cast<double>(cell / n) + scene::halton(i + 1, 7)) / n;
    const auto d = scene::concentric_disc(u, v);
    rt.lens =
        scene::Runtime::LensSample{glm::vec2(static_cast<float>(d[0] * radius), static_cast<float>(d[1] * radius)),
                                   static_cast<float>(lens.focus_m)};
    rt.jitter_override = glm::vec2(scene::halton(i + 1, 2) - 0.5f, scene::halton(i + 1, 3) - 0.5f);
  });
}

MirrorReferenceRenderer::MirrorReferenceRenderer(vk::Context& ctx, const vk::PassLibrary& lib, const GraphDesc& graph,
                                                 const std::string& resource, scene::Runtime& rt, Extent2D size,
                                                 Diagnostics& diags)
    : ctx_(ctx), rt_(rt), resource_(resource) {
  if (!rt.scene.mirror_plane) {
    diags.error({graph.source, 0, 0}, "scene '" + rt.scene.name + "' has no mirror plane for the mirror reference",
                "the room has one (its floor)");
    return;
  }
  depth_ = graph_roles(graph, lib.schemas()).scene_depth;
  if (depth_.empty() || !graph.find_resource(resource)) {
    diags.error({graph.source, 0, 0},
                "the mirror reference needs a pass making the scene's depth (its type's roles.scene_depth) and "
                "the resource '" +
                    resource + "'",
                "name the lit colour (the output of the pass whose roles.scene_color it is)");
    return;
  }
  auto gpu = history_free_graph(ctx, lib, graph, {resource, depth_}, rt, size, diags);
  if (!gpu) return;
  gpu_ = std::move(gpu);
}

MirrorReferenceRenderer::~MirrorReferenceRenderer() = default;

std::optional<MirrorReference> MirrorReferenceRenderer::render(std::uint64_t frame, Diagnostics& diags) {
  if (!gpu_) return std::nullopt;
  const auto saved_mirror = rt_.mirror;
  const auto saved_drawn = rt_.drawn;
  rt_.mirror = rt_.scene.mirror_plane;
  vk::Runner run(ctx_);
  run.run_frame(*gpu_, frame);
  std::optional<MirrorReference> out;
  const auto c = gpu_->read(resource_, frame);
  const auto z = gpu_->read(depth_, frame);
  if (!c || c->format != Format::rgba16f || !z || z->format != Format::d32f) {
    diags.error({}, "the mirror reference needs an rgba16f colour and a d32f depth", "");
  } else {
    out = MirrorReference{hdr_image(*c), std::vector<float>(z->bytes.size() / 4), rt_.drawn.cur};
    std::memcpy(out->depth.data(), z->bytes.data(), z->bytes.size());
  }
  rt_.mirror = saved_mirror;
  rt_.drawn = saved_drawn;
  return out;
}

std::optional<MirrorReference> render_mirror_reference(vk::Context& ctx, const vk::PassLibrary& lib,
                                                       const GraphDesc& graph, const std::string& resource,
                                                       scene::Runtime& rt, std::uint64_t frame, Extent2D size,
                                                       Diagnostics& diags) {
  MirrorReferenceRenderer r(ctx, lib, graph, resource, rt, size, diags);
  return r.render(frame, diags);
}

}  // namespace fg::truth
