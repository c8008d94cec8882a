#include "passes/reproject/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "framegraph/core/text.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/scene/raycast.hpp"
#include "passes/builtin.hpp"
#include "passes/study_graph.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes::study {

namespace {

const Registry& registry() {
  static const Registry reg = builtin_registry();
  return reg;
}

// graphs/studies/reflections*.yaml in name order: the pipeline once per tracer.
std::vector<GraphDesc> study_graphs(Extent2D size, Diagnostics& diags) {
  std::vector<GraphDesc> out;
  for (const auto& file : study_graph_files("reflections")) {
    GraphDesc g = load_study_graph(file, size, diags);
    if (g.passes.empty()) return {};
    out.push_back(std::move(g));
  }
  if (out.empty()) diags.error({}, "the reflection study found no graphs/studies/reflections*.yaml");
  return out;
}

}  // namespace

std::vector<std::string> tracers(Diagnostics& diags) {
  std::vector<std::string> out;
  for (auto& g : study_graphs({16, 16}, diags)) out.push_back(study_pass(g, "ssr").type);
  return out;
}

GraphDesc graph(const Settings& s, Diagnostics& diags) {
  auto graphs = study_graphs(s.size, diags);
  const auto it = std::find_if(graphs.begin(), graphs.end(), [&](GraphDesc& g) {
    return s.tracer.empty() || study_pass(g, "ssr").type == s.tracer;
  });
  if (it == graphs.end()) {
    if (!graphs.empty())
      diags.error({}, "no reflection study graph traces with " + quote(s.tracer),
                  suggest(s.tracer, tracers(diags), "tracer"));
    return {};
  }
  GraphDesc g = std::move(*it);
  const Registry& reg = registry();
  study_pass(g, "gbuffer").params["jitter"] = {s.gbuffer_jitter, {}};
  PassDesc& ssr = study_pass(g, "ssr");
  const std::pair<const char*, ParamValue> tracing[] = {
      {"rays_per_pixel", {std::int64_t{s.rays}, {}}}, {"jitter", {s.ssr_jitter, {}}},
      {"seed", {std::int64_t{s.seed}, {}}},           {"max_steps", {std::int64_t{s.max_steps}, {}}},
      {"thickness", {s.thickness, {}}},               {"edge_fade", {s.edge_fade, {}}},
      {"max_roughness", {s.max_roughness, {}}},       {"stride", {s.stride, {}}},
  };
  for (const auto& [name, value] : tracing) set_declared_param(ssr, reg, name, value);
  PassDesc& r = study_pass(g, "reflections");
  r.params["method"] = {s.method, {}};
  r.params["clamp"] = {s.clamp, {}};
  r.params["ray_vectors"] = {s.ray_vectors, {}};
  r.params["blend"] = {s.blend, {}};
  r.params["parallax_k"] = {s.parallax_k, {}};
  if (s.method != "depth_history") unbind_slot(r, "depth_history");
  if (!s.reflection_vector) {
    unbind_slot(r, "vector");
    drop_output(g, "vector");
  }
  // `hit` gets a layer per ray (rays_per_pixel), as the loader would give it.
  resolve_slot_layers(g, reg, diags, true);
  return g;
}

bool declares(const std::string& tracer, const std::string& param) {
  const PassType* t = registry().find(tracer);
  return t && t->param(param);
}

scene::Runtime runtime(const Settings& s, Diagnostics& diags) {
  scene::Runtime rt;
  auto sc = scene::make_builtin_scene("room", diags);
  if (!sc) return rt;
  rt.scene = std::move(*sc);
  scene::apply_scene_options(rt.scene, s.scene, diags);
  if (auto path = scene::camera_path(s.camera, rt.scene, diags)) rt.path = path->at_speed(s.camera_speed);
  return rt;
}

Pipeline::Pipeline(vk::Context& ctx, const Settings& s, Diagnostics& diags, const vk::PassLibrary& lib)
    : settings_(s), graph_(study::graph(s, diags)), rt_(std::make_unique<scene::Runtime>(runtime(s, diags))) {
  if (diags.has_errors()) return;
  vk::GpuGraphOptions o;
  o.compile.output_size = s.size;
  o.runtime = rt_.get();
  gpu_ = std::make_unique<vk::GpuGraph>(ctx, graph_, lib, o, diags);
  runner_ = std::make_unique<vk::Runner>(ctx);
}

void Pipeline::frame() { runner_->run_frame(*gpu_, next_++); }

std::vector<glm::vec4> Pipeline::rgba(const std::string& name) const {
  const auto r = gpu_->read(name, last());
  std::vector<glm::vec4> out;
  if (!r) return out;
  const std::size_t n = std::size_t{r->extent.width} * r->extent.height;
  out.resize(n);
  if (r->format == Format::rgba32f) {
    std::memcpy(out.data(), r->bytes.data(), n * sizeof(glm::vec4));
  } else {
    const auto img = truth::hdr_image(*r);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = {img.pixels[4 * i], img.pixels[4 * i + 1], img.pixels[4 * i + 2], img.pixels[4 * i + 3]};
  }
  return out;
}

std::vector<float> Pipeline::depth() const {
  const auto r = gpu_->read("depth", last());
  std::vector<float> out(r ? r->bytes.size() / 4 : 0);
  if (r) std::memcpy(out.data(), r->bytes.data(), r->bytes.size());
  return out;
}

MirrorTruth::MirrorTruth(vk::Context& ctx, Pipeline& p, Diagnostics& diags)
    : p_(p), renderer_(ctx, builtin_pass_library(), p.graph(), "hdr", p.rt(), p.settings().size, diags) {}

MirrorTruth::Frame MirrorTruth::render(Diagnostics& diags) {
  Frame f;
  const Extent2D size = p_.settings().size;
  const scene::FrameCamera main = p_.rt().drawn.cur;
  const auto m = renderer_.render(p_.last(), diags);
  if (!m) return f;
  const auto depth = p_.depth();
  const glm::vec4 plane = *p_.rt().scene.mirror_plane;
  f.mask = scene::mirror_mask(depth, main, m->depth, m->camera, plane, size);
  const std::size_t n = std::size_t{size.width} * size.height;
  f.color.resize(n);
  f.reflected.assign(n, glm::vec2(-1.0f));
  const glm::mat4 inv_mirror = glm::inverse(m->camera.view_proj_jittered);
  for (std::size_t i = 0; i < n; ++i) {
    f.color[i] = {m->color.pixels[4 * i], m->color.pixels[4 * i + 1], m->color.pixels[4 * i + 2], 1.0f};
    if (!f.mask[i]) continue;
    const glm::ivec2 px(static_cast<int>(i % size.width), static_cast<int>(i / size.width));
    const glm::vec3 x = scene::unproject(inv_mirror, px, m->depth[i], size);
    f.reflected[i] = glm::vec2(scene::project_to_pixel(main.view_proj_jittered, x, size));
  }
  return f;
}

std::vector<glm::vec4> converged_reflection(vk::Context& ctx, const Settings& s, std::uint64_t frame, int renders,
                                            Diagnostics& diags, const vk::PassLibrary& lib) {
  // Each render is frame `frame` alone (the first a graph records has no history, so it is this
  // frame's resolve), with 16 rays and its own seed.
  Settings c = s;
  c.rays = 16;
  c.blend = 0.0;
  c.ssr_jitter = false;  // the seed alone draws the rays, so every render differs
  scene::Runtime rt = runtime(c, diags);
  std::vector<glm::vec4> sum;
  for (int k = 0; k < renders; ++k) {
    c.seed = 7919 * (k + 1);
    GraphDesc g = graph(c, diags);
    if (g.passes.empty()) return {};
    g.outputs = {"reflection"};
    vk::GpuGraphOptions o;
    o.compile.output_size = c.size;
    o.runtime = &rt;
    vk::GpuGraph gpu(ctx, g, lib, o, diags);
    if (!gpu.ok()) return {};
    vk::Runner run(ctx);
    run.run_frame(gpu, frame);
    const auto r = gpu.read("reflection", frame);
    if (!r) return {};
    if (sum.empty()) sum.assign(std::size_t{c.size.width} * c.size.height, glm::vec4(0.0f));
    const auto* v = reinterpret_cast<const glm::vec4*>(r->bytes.data());
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += v[i];
  }
  for (auto& v : sum) v /= static_cast<float>(std::max(renders, 1));
  return sum;
}

ConvergedTruth converged_truth(vk::Context& ctx, const Settings& s, std::uint64_t frame, int renders,
                               Diagnostics& diags, const vk::PassLibrary& lib) {
  ConvergedTruth t{converged_reflection(ctx, s, frame, renders, diags, lib), {}};
  t.mask.assign(t.color.size(), 0);
  for (std::size_t i = 0; i < t.color.size(); ++i)
    if (t.color[i].w > 0.5f) {
      t.mask[i] = 1;
      t.color[i] /= t.color[i].w;
    }
  return t;
}

std::vector<glm::vec4> resolve(const std::vector<glm::vec4>& hits, const std::vector<glm::vec4>& color, Extent2D size) {
  std::vector<glm::vec4> out(hits.size(), glm::vec4(0.0f));
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const glm::vec4 h = hits[i];
    if (!(h.z > 0.0f)) continue;
    const glm::ivec2 at = glm::clamp(glm::ivec2(glm::floor(glm::vec2(h) * glm::vec2(size.width, size.height))),
                                     glm::ivec2(0), glm::ivec2(size.width - 1, size.height - 1));
    const float w = std::min(h.z, 1.0f);
    out[i] = glm::vec4(glm::vec3(color[static_cast<std::size_t>(at.y) * size.width + at.x]) * w, w);
  }
  return out;
}

Error compare(const std::vector<glm::vec4>& reflection, const std::vector<glm::vec4>& truth,
              const std::vector<std::uint8_t>& mask, Extent2D size) {
  Error e;
  const std::size_t n = std::size_t{size.width} * size.height;
  io::Image a{size.width, size.height, 3, std::vector<float>(n * 3, 0.0f)}, b = a;
  std::vector<std::uint8_t> used(n, 0);
  std::size_t masked = 0;
  for (std::size_t i = 0; i < n && i < reflection.size() && i < truth.size() && i < mask.size(); ++i) {
    if (!mask[i]) continue;
    ++masked;
    if (!(reflection[i].w > 0.5f)) continue;
    used[i] = 1;
    for (int k = 0; k < 3; ++k) {
      a.pixels[3 * i + static_cast<std::size_t>(k)] = reflection[i][k] / reflection[i].w;
      b.pixels[3 * i + static_cast<std::size_t>(k)] = truth[i][k];
    }
  }
  for (auto u : used) e.pixels += u;
  e.coverage = masked ? static_cast<double>(e.pixels) / static_cast<double>(masked) : 0.0;
  e.psnr = metrics::psnr_masked(metrics::display_encode(a), metrics::display_encode(b), used);
  return e;
}

double compare_all(const std::vector<glm::vec4>& reflection, const std::vector<glm::vec4>& truth,
                   const std::vector<std::uint8_t>& mask, Extent2D size) {
  const std::size_t n = std::size_t{size.width} * size.height;
  io::Image a{size.width, size.height, 3, std::vector<float>(n * 3, 0.0f)}, b = a;
  for (std::size_t i = 0; i < n && i < reflection.size() && i < truth.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      a.pixels[3 * i + static_cast<std::size_t>(k)] = reflection[i][k];
      b.pixels[3 * i + static_cast<std::size_t>(k)] = truth[i][k];
    }
  return metrics::psnr_masked(metrics::display_encode(a), metrics::display_encode(b), mask);
}

std::vector<std::uint8_t> floor_mask(const Pipeline& p, const std::vector<float>& depth) {
  const Extent2D size = p.settings().size;
  const glm::mat4 inv = glm::inverse(p.rt().drawn.cur.view_proj_jittered);
  const glm::vec4 plane = p.rt().scene.mirror_plane.value_or(glm::vec4(0, 1, 0, 0));
  std::vector<std::uint8_t> mask(depth.size(), 0);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (!(depth[i] > 0.0f)) continue;
    const glm::ivec2 px(static_cast<int>(i % size.width), static_cast<int>(i / size.width));
    const glm::vec3 x = scene::unproject(inv, px, depth[i], size);
    mask[i] = std::abs(glm::dot(glm::vec3(plane), x) + plane.w) < 0.01f;
  }
  return mask;
}

}  // namespace fg::passes::study
