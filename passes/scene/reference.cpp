#include "passes/scene/reference.hpp"

#include <cmath>
#include <cstring>

#include "framegraph/vk/runner.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes {

io::Image hdr_image(const vk::Readback& r) {
  return io::from_rgba16f(r.bytes.data(), r.extent.width, r.extent.height, std::size_t{r.extent.width} * 8, 4);
}

std::optional<io::Image> render_reference(vk::Context& ctx, const GraphDesc& graph, const std::string& resource,
                                          scene::Runtime& rt, std::uint64_t frame, int samples, Extent2D size,
                                          Diagnostics& diags) {
  GraphDesc g = graph;
  if (!g.find_resource(resource)) {
    diags.error({g.source, 0, 0}, "the reference asks for unknown resource '" + resource + "'",
                "name a resource of the graph");
    return std::nullopt;
  }
  // Only what produces the resource runs; no pass is a side effect of its own.
  g.outputs = {resource};
  g.output_locs.clear();
  for (auto& p : g.passes) p.side_effect = false;
  vk::GpuGraphOptions o;
  o.compile.output_size = size;
  o.user = &rt;
  const auto lib = builtin_pass_library();
  vk::GpuGraph gpu(ctx, g, lib, o, diags);
  if (!gpu.ok()) return std::nullopt;
  for (const auto& p : gpu.plan().order) {
    const auto& rp = gpu.plan().graph.passes[static_cast<std::size_t>(p)];
    for (const auto& a : rp.reads)
      if (a.prev) {
        diags.error({g.source, 0, 0},
                    "the reference for '" + resource + "' depends on history (pass '" + rp.name + "')",
                    "supersample a resource the scene passes produce, such as the lit colour");
        return std::nullopt;
      }
  }
  const int n = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(samples, 1))))));
  vk::Runner run(ctx);
  io::Image sum;
  const auto saved = rt.jitter_override;
  for (int sy = 0; sy < n; ++sy)
    for (int sx = 0; sx < n; ++sx) {
      // Offsets in (-0.5, 0.5): sample centres of an n x n grid over the pixel.
      rt.jitter_override = glm::vec2((static_cast<float>(sx) + 0.5f) / static_cast<float>(n) - 0.5f,
                                     (static_cast<float>(sy) + 0.5f) / static_cast<float>(n) - 0.5f);
      run.run_frame(gpu, frame);
      const auto r = gpu.read(resource, frame);
      if (!r || r->format != Format::rgba16f) {
        rt.jitter_override = saved;
        diags.error({g.source, 0, 0}, "the reference resource '" + resource + "' must be an rgba16f texture", "");
        return std::nullopt;
      }
      const io::Image img = hdr_image(*r);
      if (sum.pixels.empty()) sum = {img.width, img.height, img.channels, std::vector<float>(img.pixels.size(), 0.0f)};
      for (std::size_t i = 0; i < img.pixels.size(); ++i) sum.pixels[i] += img.pixels[i];
    }
  rt.jitter_override = saved;
  for (auto& v : sum.pixels) v /= static_cast<float>(n * n);
  return sum;
}

MirrorReferenceRenderer::MirrorReferenceRenderer(vk::Context& ctx, const GraphDesc& graph,
                                                 const std::string& resource, scene::Runtime& rt, Extent2D size,
                                                 Diagnostics& diags)
    : ctx_(ctx), rt_(rt), resource_(resource) {
  if (!rt.scene.mirror_plane) {
    diags.error({graph.source, 0, 0}, "scene '" + rt.scene.name + "' has no mirror plane for the mirror reference",
                "the room has one (its floor)");
    return;
  }
  for (const auto& p : graph.passes)
    if (p.type == "scene.gbuffer")
      for (const auto& a : p.writes)
        if (a.slot == "depth") depth_ = a.resource;
  if (depth_.empty() || !graph.find_resource(resource)) {
    diags.error({graph.source, 0, 0},
                "the mirror reference needs a scene.gbuffer pass and the resource '" + resource + "'",
                "name the lit colour (scene.lighting's output)");
    return;
  }
  GraphDesc g = graph;
  g.outputs = {resource, depth_};
  g.output_locs.clear();
  for (auto& p : g.passes) p.side_effect = false;
  vk::GpuGraphOptions o;
  o.compile.output_size = size;
  o.user = &rt;
  const auto lib = builtin_pass_library();
  auto gpu = std::make_unique<vk::GpuGraph>(ctx, g, lib, o, diags);
  if (!gpu->ok()) return;
  for (const auto& p : gpu->plan().order)
    for (const auto& a : gpu->plan().graph.passes[static_cast<std::size_t>(p)].reads)
      if (a.prev) {
        diags.error({g.source, 0, 0}, "the mirror reference for '" + resource + "' depends on history",
                    "name a resource the scene passes produce, such as the lit colour");
        return;
      }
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

std::optional<MirrorReference> render_mirror_reference(vk::Context& ctx, const GraphDesc& graph,
                                                       const std::string& resource, scene::Runtime& rt,
                                                       std::uint64_t frame, Extent2D size, Diagnostics& diags) {
  MirrorReferenceRenderer r(ctx, graph, resource, rt, size, diags);
  return r.render(frame, diags);
}

}  // namespace fg::passes
