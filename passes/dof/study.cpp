#include "passes/dof/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "framegraph/core/text.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/projection.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/truth/reference.hpp"
#include "passes/builtin.hpp"
#include "passes/study_graph.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes::dof_study {

ThinLens Case::lens(std::uint32_t width) const {
  ThinLens l;
  l.focal_m = focal_mm_at_1280 / 1000.0 * std::sqrt(1280.0 / std::max(1u, width));
  l.f_number = f_number;
  l.focus_m = focus_m;
  l.sensor_m = 0.036;
  l.max_coc_px = 64.0;
  return l;
}

std::vector<Case> cases() {
  return {
      // Focused on the gold sphere's silhouette, 3.4 m away; the back wall behind it 9-10 m: a
      // CoC of about +6 px there at 1280 wide, -12 px on the floor nearest the camera.
      {"portrait", "portrait", 3.4, 1.4, 50.0, 3.9},
      // The glossy sphere's front is 1.35 m away (CoC about -9 px), the rough box 6 m (in focus).
      {"foreground", "foreground", 6.0, 2.8, 50.0, 2.2},
      // A focus pull over the camera home's view: near, middle, far.
      {"pull_near", "static", 2.5, 2.0, 50.0, 3.0},
      {"pull_mid", "static", 4.5, 2.0, 50.0, 3.0},
      {"pull_far", "static", 8.0, 2.0, 50.0, 3.0},
  };
}

std::optional<Case> find_case(const std::string& name) {
  for (const auto& c : cases())
    if (c.name == name) return c;
  return std::nullopt;
}

GraphDesc graph(const Case& c, const Variant& v, Extent2D size, Diagnostics& diags) {
  GraphDesc g = load_study_graph("dof.yaml", size, diags);
  if (g.passes.empty()) return g;
  static const Registry reg = builtin_registry();
  if (!swap_pass_type(g, "dof", reg, v.type, diags)) return {};
  PassDesc& p = study_pass(g, "dof");
  const ThinLens lens = c.lens(size.width);
  p.params["focus_distance"] = {lens.focus_m, {}};
  p.params["f_number"] = {lens.f_number, {}};
  p.params["focal_length"] = {lens.focal_m * 1000.0, {}};
  p.params["sensor_width"] = {lens.sensor_m * 1000.0, {}};
  p.params["max_coc"] = {lens.max_coc_px, {}};
  for (const auto& [k, val] : v.params) p.params[k] = val;
  return g;
}

std::unique_ptr<scene::Runtime> runtime(const Case& c, Diagnostics& diags) {
  auto rt = std::make_unique<scene::Runtime>();
  auto sc = scene::make_builtin_scene("room", diags);
  if (!sc) return rt;
  rt->scene = std::move(*sc);
  if (auto path = scene::camera_path(c.camera, rt->scene, diags)) rt->path = *path;
  return rt;
}

std::optional<Render> render(vk::Context& ctx, const Case& c, const Variant& v, Extent2D size, Diagnostics& diags,
                             const vk::PassLibrary& lib) {
  auto rt = runtime(c, diags);
  if (diags.has_errors()) return std::nullopt;
  vk::GpuGraphOptions o;
  o.compile.output_size = size;
  o.runtime = rt.get();
  const GraphDesc desc = graph(c, v, size, diags);
  if (desc.passes.empty()) return std::nullopt;
  vk::GpuGraph gpu(ctx, desc, lib, o, diags);
  if (!gpu.ok()) return std::nullopt;
  vk::Runner run(ctx);
  run.run_frame(gpu, 0);
  const auto d = gpu.read("dof_out", 0), h = gpu.read("hdr", 0), z = gpu.read("depth", 0);
  const auto g = gpu.read_buffer("guards", 0);
  if (!d || !h || !z || !g || g->size() < 8) {
    diags.error({}, "the depth-of-field study could not read its results back", "");
    return std::nullopt;
  }
  Render r;
  r.dof = truth::hdr_image(*d);
  r.sharp = truth::hdr_image(*h);
  r.depth.resize(z->bytes.size() / 4);
  std::memcpy(r.depth.data(), z->bytes.data(), z->bytes.size());
  std::memcpy(&r.background_guards, g->data(), 4);
  std::memcpy(&r.foreground_guards, g->data() + 4, 4);
  return r;
}

std::optional<io::Image> reference(vk::Context& ctx, const Case& c, Extent2D size, int samples, Diagnostics& diags) {
  auto rt = runtime(c, diags);
  if (diags.has_errors()) return std::nullopt;
  return truth::render_lens_reference(ctx, builtin_pass_library(), graph(c, Variant{}, size, diags), "hdr", *rt, 0, samples, size, c.lens(size.width), diags);
}

std::vector<std::uint8_t> silhouette_band(const Case& c, const std::vector<float>& depth, Extent2D size, int radius) {
  const int w = static_cast<int>(size.width), h = static_cast<int>(size.height);
  const scene::Runtime planes;  // the planes runtime() draws with
  auto z = [&](int x, int y) {
    return scene::linearize_depth(depth[static_cast<std::size_t>(y * w + x)], planes.near, planes.far);
  };
  std::vector<std::uint8_t> edge(depth.size(), 0), band(depth.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = z(x, y);
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + dx >= w || y + dy >= h) continue;
        const float b = z(x + dx, y + dy);
        const float lo = std::min(a, b), hi = std::max(a, b);
        if (hi > 1.3f * lo && lo < c.near_object_m) {
          edge[static_cast<std::size_t>(y * w + x)] = 1;
          edge[static_cast<std::size_t>((y + dy) * w + x + dx)] = 1;
        }
      }
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!edge[static_cast<std::size_t>(y * w + x)]) continue;
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h || dx * dx + dy * dy > radius * radius) continue;
          band[static_cast<std::size_t>(qy * w + qx)] = 1;
        }
    }
  return band;
}

Error compare(const io::Image& truth, const io::Image& test, const std::vector<std::uint8_t>& band) {
  Error e;
  const io::Image a = metrics::display_encode(truth), b = metrics::display_encode(test);
  e.psnr = metrics::psnr(a, b);
  e.psnr_band = metrics::psnr_masked(a, b, band);
  io::Image map;
  e.flip = metrics::hdr_flip(truth, test, 67.0, &map);
  double sum = 0;
  for (std::size_t i = 0; i < band.size() && i < map.pixels.size(); ++i)
    if (band[i]) sum += map.pixels[i], ++e.band_pixels;
  e.flip_band = e.band_pixels ? sum / static_cast<double>(e.band_pixels) : std::nan("");
  return e;
}

}  // namespace fg::passes::dof_study
