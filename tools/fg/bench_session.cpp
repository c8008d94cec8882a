#include "tools/fg/bench_session.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/dof/dof_lens.hpp"
#include "passes/scene/reference.hpp"
#include "passes/vk_builtin.hpp"
#include "tools/bench/bench_util.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli::bench {

std::string Combination::label() const {
  if (settings.empty()) return "as written";
  std::string s;
  for (const auto& x : settings) s += (s.empty() ? "" : " ") + x.text();
  return s;
}

std::string ReferenceSpec::name() const {
  switch (kind) {
    case Kind::ssaa:
      return "ssaa:" + std::to_string(samples);
    case Kind::lens:
      return "lens:" + std::to_string(samples);
    case Kind::mirror:
      return "mirror";
  }
  return "";
}

bool parse_reference_arg(const std::string& text, std::vector<ReferenceSpec>& out, bool& is_auto, std::string& why) {
  if (text == "auto") {
    is_auto = true;
    return true;
  }
  if (text == "mirror") {
    out.push_back({ReferenceSpec::Kind::mirror, 1});
    return true;
  }
  const bool ssaa = text.rfind("ssaa:", 0) == 0, lens = text.rfind("lens:", 0) == 0;
  int n = 0;
  if (ssaa || lens) {
    const char* b = text.data() + 5;
    const char* e = text.data() + text.size();
    auto [p, ec] = std::from_chars(b, e, n);
    if (ec == std::errc() && p == e && n >= 1 && n <= 4096) {
      out.push_back({ssaa ? ReferenceSpec::Kind::ssaa : ReferenceSpec::Kind::lens, n});
      return true;
    }
    why = "--reference " + text.substr(0, 4) + ":N takes N in 1..4096, got '" + text + "'";
    return false;
  }
  why = "--reference takes auto, ssaa:N, lens:N or mirror, got '" + text + "'";
  return false;
}

struct Session::Camera {
  scene::Runtime rt;
  bool moving = false;
  std::optional<std::vector<std::uint8_t>> output_mask;  // pixels the output is scored over
  std::optional<std::vector<std::uint8_t>> mirror_mask;  // mirror pixels whose reflection is visible
  int crop_x = -1, crop_y = -1, crop_w = 0, crop_h = 0;
  bool ref_crop_written = false;
};

namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

const PassAccess* read_slot(const PassDesc& p, const std::string& slot) {
  for (const auto& a : p.reads)
    if (a.slot == slot) return &a;
  return nullptr;
}

const PassAccess* write_slot(const PassDesc& p, const std::string& slot) {
  for (const auto& a : p.writes)
    if (a.slot == slot) return &a;
  return nullptr;
}

// Takes `pass` out of `g`: what read its output reads its colour input instead. False when it
// has no colour input or output.
bool take_out(GraphDesc& g, const std::string& pass) {
  const auto it = std::find_if(g.passes.begin(), g.passes.end(), [&](const PassDesc& p) { return p.name == pass; });
  if (it == g.passes.end()) return false;
  const PassAccess* in = read_slot(*it, "color");
  const PassAccess* out = write_slot(*it, "color");
  if (!in || !out || in->prev) return false;
  const std::string from = out->resource, to = in->resource;
  g.passes.erase(it);
  for (auto& p : g.passes)
    for (auto& a : p.reads)
      if (a.resource == from) a.resource = to, a.prev = false;
  for (auto& o : g.outputs)
    if (o == from) o = to;
  if (auto* r = g.find_resource(from)) r->history = false;
  return true;
}

// An image's channels as display values for the LDR metrics: rgba8 outputs are display values
// already; linear ones are display-encoded.
io::Image display(const io::Image& img, bool linear) { return linear ? metrics::display_encode(img) : img; }

// The mean of `map`'s channel 0 over the pixels `mask` keeps (all when empty).
double masked_mean(const io::Image& map, const std::vector<std::uint8_t>* mask) {
  double sum = 0;
  std::size_t n = 0;
  const std::size_t px = std::size_t{map.width} * map.height;
  for (std::size_t i = 0; i < px; ++i) {
    if (mask && !(*mask)[i]) continue;
    const double v = map.pixels[i * map.channels];
    if (!std::isfinite(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : NAN;
}

}  // namespace

Session::Session(const Options& o, const Registry& reg, Diagnostics& diags, bool& usage) : reg_(reg), o_(o) {
  usage = false;
  if (!o_.size.empty() && !parse_size(o_.size, size_)) {
    diags.error({}, "--size takes WIDTHxHEIGHT, got '" + o_.size + "'", "for example --size 320x180");
    usage = true;
    return;
  }
  if (size_.width < 16 || size_.height < 16 || size_.width > 8192 || size_.height > 8192) {
    diags.error({}, "--size must be 16x16 .. 8192x8192", "for example --size 320x180");
    usage = true;
    return;
  }
  if (o_.frames < 1 || o_.frames > 10000 || o_.warmup < 0 || o_.warmup >= o_.frames) {
    diags.error({}, "--frames takes 2..10000 and must exceed the warm-up (" + std::to_string(o_.warmup) + ")",
                "for example --frames 16");
    usage = true;
    return;
  }
  auto g = yaml::load_graph_file(o_.graph_path, reg, diags);
  if (!g) return;
  base_ = std::move(*g);
  output_ = o_.output.empty() ? (base_.outputs.empty() ? "" : base_.outputs.front()) : o_.output;
  if (output_.empty() || !base_.find_resource(output_)) {
    diags.error({o_.graph_path, 0, 0}, "the resource to score ('" + output_ + "') is not in the graph",
                "name one with --output, or give the graph an output");
    return;
  }
  if (std::find(base_.outputs.begin(), base_.outputs.end(), output_) == base_.outputs.end())
    base_.outputs.push_back(output_);
  {
    CompileOptions co;
    co.output_size = size_;
    Diagnostics scratch;
    const CompiledGraph pre = compile(base_, co, scratch);
    if (scratch.has_errors()) {
      diags.error({o_.graph_path, 0, 0}, "the graph does not compile:\n" + scratch.format(), "fix it with fg validate");
      return;
    }
    for (const auto& r : pre.graph.resources)
      if (r.name == output_) output_format_ = r.format;
  }
  if (output_format_ != Format::rgba8 && output_format_ != Format::rgba16f) {
    diags.error({o_.graph_path, 0, 0},
                "the scored resource '" + output_ + "' is " + std::string(to_string(output_format_)),
                "score an rgba8 (display) or rgba16f (linear) resource with --output");
    return;
  }

  // What the references need from the graph.
  bool has_dof = false, has_taa = false, has_composite = false;
  for (const auto& p : base_.passes) {
    const PassType* t = reg.find(p.type);
    const std::string family = t ? t->family : "";
    if (p.type == "scene.lighting" && lit_.empty())
      if (const auto* a = write_slot(p, "color")) lit_ = a->resource;
    if (p.type == "scene.gbuffer") {
      if (const auto* a = write_slot(p, "depth")) depth_ = a->resource;
      if (const auto* a = write_slot(p, "normal")) normal_ = a->resource;
    }
    if (family == "dof" && lens_pass_.empty()) {
      has_dof = true;
      lens_pass_ = p.name;
    }
    if (family == "taa") has_taa = true;
    if (family == "composite") {
      has_composite = has_composite_ = true;
      if (const auto* a = read_slot(p, "reflection")) reflection_ = a->resource;
      if (const auto* a = read_slot(p, "normal")) normal_ = a->resource;
      if (t)
        if (const auto it = p.params.find("roughness_fade"); it != p.params.end())
          if (const auto* v = std::get_if<ParamValue::Vec>(&it->second.value); v && v->size() == 2)
            fade_end_ = (*v)[1];
    }
  }
  bool is_auto = false;
  for (const auto& r : o_.references) {
    std::string why;
    if (!parse_reference_arg(r, refs_, is_auto, why)) {
      diags.error({}, why, "");
      usage = true;
      return;
    }
  }
  if (is_auto) {
    refs_.insert(refs_.begin(), ReferenceSpec{has_dof ? ReferenceSpec::Kind::lens : ReferenceSpec::Kind::ssaa, 64});
    notes_.push_back(std::string("auto picked ") + (has_dof ? "lens:64 (the graph has depth of field)" : "ssaa:64") +
                     (has_taa ? "; TAA is taken out of it" : ""));
  }

  // The scene and its camera paths.
  const bool is_file = o_.scene.ends_with(".gltf") || o_.scene.ends_with(".glb");
  auto sc = is_file ? scene::load_gltf(o_.scene, diags, {}) : scene::make_builtin_scene(o_.scene, diags);
  if (!sc) {
    usage = !is_file;
    return;
  }
  scene::SceneOptions so;
  for (const auto& x : o_.scene_options)
    if (!scene::parse_scene_option(x, so, diags)) usage = true;
  if (diags.has_errors() || !scene::apply_scene_options(*sc, so, diags)) return;
  if (is_auto && has_composite && sc->mirror_plane && !reflection_.empty() && !depth_.empty() && !lit_.empty()) {
    refs_.push_back({ReferenceSpec::Kind::mirror, 1});
    notes_.push_back("auto added mirror: the reflection term '" + reflection_ + "' against the planar mirror");
  }
  for (const auto& r : refs_) {
    if (r.kind == ReferenceSpec::Kind::lens && !has_dof) {
      diags.error({o_.graph_path, 0, 0}, "--reference lens:N takes its lens from a depth-of-field pass, and the graph "
                                         "has none", "use ssaa:N");
      return;
    }
    if (r.kind == ReferenceSpec::Kind::mirror &&
        (reflection_.empty() || depth_.empty() || lit_.empty() || !sc->mirror_plane)) {
      diags.error({o_.graph_path, 0, 0},
                  "--reference mirror needs a composite pass with a reflection input, a scene.gbuffer pass and a "
                  "scene with a mirror plane",
                  "the room has one (its floor)");
      return;
    }
    if (r.kind == ReferenceSpec::Kind::ssaa && has_dof)
      notes_.push_back("ssaa on a graph with depth of field: the reference is a pinhole, so the blur counts as "
                       "error; lens:N is the ground truth of both");
  }
  std::vector<std::string> cams = o_.cameras;
  if (cams.empty()) cams.push_back(sc->default_camera_path);
  for (const auto& name : cams) {
    auto path = scene::camera_path(name, *sc, diags);
    if (!path) {
      usage = true;
      return;
    }
    auto c = std::make_unique<Camera>();
    c->rt.scene = *sc;
    c->rt.path = *path;
    c->moving = path->kind != scene::CameraPath::Kind::fixed;
    cams_.push_back(std::move(c));
    camera_names_.push_back(name);
  }
  if (has_composite && !normal_.empty())
    notes_.push_back("the output is scored where the composite adds no reflection (roughness >= " +
                     std::to_string(fade_end_).substr(0, 4) + "): the references have no screen-space reflections");
  if (!build_reference_graph(diags)) return;

  std::string graph_text;
  {
    std::ifstream in(o_.graph_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    graph_text = ss.str();
  }
  std::ostringstream id;
  id << "graph " << hex(fnv1a(graph_text)) << "\nscene " << o_.scene;
  for (const auto& x : o_.scene_options) id << " " << x;
  id << "\nsize " << size_.width << "x" << size_.height << "\noutput " << output_;
  identity_graph_ = id.str();  // what a reference depends on, besides its kind, camera and frame
  id << "\ncameras";
  for (const auto& c : camera_names_) id << " " << c;
  id << "\nframes " << o_.frames << " warmup " << o_.warmup << " instances " << o_.instances << "\nreferences";
  for (const auto& r : refs_) id << " " << r.name();
  identity_ = id.str();

  try {
    vk::ContextOptions vo;
    vo.validation = o_.validate;
    vo.device = o_.device;
    ctx_ = std::make_unique<vk::Context>(vo);
    // The same-bytes copy: an rgba16f image of the output's size, timed by its pass's timestamps
    // like the passes it is compared with.
    copy_ms_ = fg::bench::copy_timestamp_ms(*ctx_, Format::rgba16f, size_, std::max(30, o_.frames));
  } catch (const vk::Error& e) {
    diags.error({}, std::string("the device: ") + e.what(), "check `vulkaninfo --summary`");
    return;
  }
  ok_ = true;
  // The first graph measured on a fresh device is slower (shader compiles, first touches of
  // memory, caches): measure the graph as written once and drop it, so the first measurement is
  // not penalised against the others. Its references are rendered and cached on the way.
  if (!measure(Combination{}, 0, "", diags)) ok_ = false;
}

Session::~Session() {
  cache_.clear();
  cams_.clear();
}

std::string Session::device_name() const { return ctx_ ? ctx_->device_name() : std::string(); }

std::uint64_t Session::validation_errors() const { return ctx_ ? ctx_->validation_counts().errors : 0; }

bool Session::build_reference_graph(Diagnostics& diags) {
  ref_graph_ = base_;
  ref_output_ = output_;
  // Estimators out: TAA (supersampling replaces it), depth of field (the lens), and the composite
  // of reflections (its reflection chain is culled with it).
  for (bool again = true; again;) {
    again = false;
    for (const auto& p : ref_graph_.passes) {
      const PassType* t = reg_.find(p.type);
      const std::string family = t ? t->family : "";
      if (family != "taa" && family != "dof" && family != "composite") continue;
      const PassAccess* out = write_slot(p, "color");
      const PassAccess* in = read_slot(p, "color");
      const std::string from = out ? out->resource : "", to = in ? in->resource : "";
      const std::string name = p.name;
      const SourceLoc loc = p.loc;
      if (!take_out(ref_graph_, name)) {
        diags.error(loc, "the reference cannot take pass '" + name + "' out: it has no colour input to forward",
                    "score a resource before it with --output");
        return false;
      }
      if (ref_output_ == from) ref_output_ = to;
      again = true;
      break;
    }
  }
  return true;
}

bool check_setting(const GraphDesc& graph, const Registry& reg, const Setting& s, Diagnostics& diags) {
  GraphDesc g = graph;
  bool usage = false;
  return apply_set(s.text(), g, reg, diags, usage, "--sweep");
}

std::string Session::ref_key(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame) const {
  return identity_graph_ + "\n" + spec.name() + "\n" + camera_names_[camera] + "\nframe " + std::to_string(frame);
}

const io::Image* Session::reference(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame,
                                    Diagnostics& diags) {
  const std::string key = ref_key(spec, camera, frame);
  if (auto it = cache_.find(key); it != cache_.end()) return &it->second;
  const std::string file = o_.cache_dir.empty() ? "" : o_.cache_dir + "/" + hex(fnv1a(key)) + ".exr";
  std::error_code ec;
  if (!file.empty() && std::filesystem::is_regular_file(file, ec)) {
    Diagnostics scratch;
    if (auto img = io::read_image(file, scratch); img && img->width == size_.width && img->height == size_.height) {
      ++cached_hits_;
      return &(cache_[key] = std::move(*img));
    }
  }
  auto& rt = cams_[camera]->rt;
  std::optional<io::Image> img;
  if (spec.kind == ReferenceSpec::Kind::ssaa) {
    img = passes::render_reference(*ctx_, ref_graph_, ref_output_, rt, frame, spec.samples, size_, diags);
  } else if (spec.kind == ReferenceSpec::Kind::lens) {
    const PassDesc* dof = nullptr;
    for (const auto& p : base_.passes)
      if (p.name == lens_pass_) dof = &p;
    const PassType* t = dof ? reg_.find(dof->type) : nullptr;
    if (!t) return nullptr;
    passes::ThinLens lens;
    try {
      lens = passes::thin_lens(Params(*t, dof->name, dof->params));
    } catch (const SchemaError& e) {
      diags.error(dof->loc, std::string("the lens reference: ") + e.what(), "");
      return nullptr;
    }
    img = passes::render_lens_reference(*ctx_, ref_graph_, ref_output_, rt, frame, spec.samples, size_, lens, diags);
  }
  if (!img) return nullptr;
  ++rendered_;
  if (!file.empty()) {
    Diagnostics scratch;
    io::ExrWriteOptions wo;
    wo.pixel_type = io::ExrPixelType::float32;
    std::filesystem::create_directories(o_.cache_dir, ec);
    io::write_exr(file, *img, scratch, wo);  // a cache: a failed write only costs a re-render
  }
  return &(cache_[key] = std::move(*img));
}

void Session::choose_crop(const io::Image& err, std::size_t camera) {
  Camera& c = *cams_[camera];
  c.crop_w = static_cast<int>(std::min<std::uint32_t>(size_.width, std::max<std::uint32_t>(64, size_.width / 3)));
  c.crop_h = static_cast<int>(std::min<std::uint32_t>(size_.height, std::max<std::uint32_t>(48, size_.height / 3)));
  // The window with the most error, on a grid of quarter-crop steps.
  double best = -1;
  const int sw = std::max(1, c.crop_w / 4), sh = std::max(1, c.crop_h / 4);
  for (int y = 0; y + c.crop_h <= static_cast<int>(err.height); y += sh)
    for (int x = 0; x + c.crop_w <= static_cast<int>(err.width); x += sw) {
      double sum = 0;
      for (int j = y; j < y + c.crop_h; j += 2)
        for (int i = x; i < x + c.crop_w; i += 2) {
          const double v = err.pixels[(static_cast<std::size_t>(j) * err.width + static_cast<std::size_t>(i)) *
                                      err.channels];
          if (std::isfinite(v)) sum += v;
        }
      if (sum > best) best = sum, c.crop_x = x, c.crop_y = y;
    }
  if (c.crop_x < 0) c.crop_x = c.crop_y = 0;
}

namespace {

io::Image8 crop8(const io::Image& img, int x0, int y0, int w, int h, bool linear) {
  const io::Image d = display(img, linear);
  io::Image8 out{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), 3,
                 std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) {
        const std::size_t src = (static_cast<std::size_t>(y0 + y) * d.width + static_cast<std::size_t>(x0 + x)) *
                                    d.channels +
                                static_cast<std::size_t>(std::min<std::uint32_t>(static_cast<std::uint32_t>(k),
                                                                                 d.channels - 1));
        const float v = d.pixels[src];
        out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
                   static_cast<std::size_t>(k)] =
            static_cast<std::uint8_t>(std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 255.0f));
      }
  return out;
}

io::Image8 crop_heat(const io::Image& map, int x0, int y0, int w, int h) {
  io::Image sub{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), 1,
                std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      sub.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          map.pixels[(static_cast<std::size_t>(y0 + y) * map.width + static_cast<std::size_t>(x0 + x)) * map.channels];
  return metrics::heat_map(sub);
}

io::Image readback_image(const vk::Readback& r) {
  return r.format == Format::rgba8 ? passes::display_image(r) : passes::hdr_image(r);
}

}  // namespace

std::optional<Measurement> Session::measure(const Combination& combo, std::size_t camera, const std::string& crop_stem,
                                            Diagnostics& diags) {
  GraphDesc g = base_;
  bool usage = false;
  for (const auto& s : combo.settings)
    if (!apply_set(s.text(), g, reg_, diags, usage)) return std::nullopt;
  if (!combo.settings.empty()) resolve_slot_layers(g, reg_, diags, true);
  if (diags.has_errors()) return std::nullopt;
  Measurement m;
  m.camera = camera_names_[camera];
  m.copy_ms = copy_ms_;
  {
    CompileOptions co;
    co.output_size = size_;
    Diagnostics scratch;
    const CompiledGraph plan = compile(g, co, scratch);
    m.memory_bytes = plan.memory.aliased_bytes;
  }
  // What the scores read must survive the frame.
  const bool mirror = std::any_of(refs_.begin(), refs_.end(),
                                  [](const ReferenceSpec& r) { return r.kind == ReferenceSpec::Kind::mirror; });
  const bool masked = has_composite_ && !normal_.empty();
  for (const std::string& r : {mirror ? reflection_ : std::string(), mirror ? depth_ : std::string(),
                               masked ? normal_ : std::string()})
    if (!r.empty() && std::find(g.outputs.begin(), g.outputs.end(), r) == g.outputs.end()) g.outputs.push_back(r);

  Camera& cam = *cams_[camera];
  vk::GpuGraphOptions go;
  go.compile.output_size = size_;
  go.user = &cam.rt;
  go.serialize_for_timing = true;
  go.scene_facts = SceneFacts{scene::smoothest_roughness(cam.rt.scene)};
  const auto lib = passes::builtin_pass_library();
  const int frames = o_.frames;
  const int window = cam.moving ? std::min(8, frames) : 1;
  std::vector<io::Image> tests;
  std::optional<vk::Readback> reflection, depth, normal;
  // The graph is built and run `instances` times: on lavapipe one instance of a graph can run a
  // pass several times slower than the next one for its whole life (rasteriser threads, memory
  // placement), so each pass keeps the lowest of the instances' medians. The last instance's
  // frames are the ones scored (the output does not depend on the instance).
  std::vector<double> best;  // per pass, in schedule order
  std::vector<double> frame_sums;
  std::vector<std::string> names, types, bypassed;
  const int instances = std::max(1, o_.instances);
  for (int inst = 0; inst < instances; ++inst) {
    const bool scored = inst == instances - 1;
    vk::GpuGraph gpu(*ctx_, g, lib, go, diags);
    if (!gpu.ok()) return std::nullopt;
    const auto& plan = gpu.plan();
    vk::Runner run(*ctx_);
    std::vector<std::vector<double>> per_pass(plan.order.size());
    std::vector<double> sums;
    for (int f = 0; f < frames; ++f) {
      if (o_.stop && o_.stop->load()) {
        diags.error({}, "interrupted", "");
        return std::nullopt;
      }
      run.run_frame(gpu, static_cast<std::uint64_t>(f));
      if (f >= o_.warmup) {
        const auto ms = gpu.pass_milliseconds();
        double sum = 0;
        for (std::size_t i = 0; i < ms.size() && i < per_pass.size(); ++i) per_pass[i].push_back(ms[i]), sum += ms[i];
        sums.push_back(sum);
      }
      if (!scored) continue;
      if (f >= frames - window) {
        auto r = gpu.read(output_, static_cast<std::uint64_t>(f));
        if (!r) {
          diags.error({}, "cannot read back '" + output_ + "'", "");
          return std::nullopt;
        }
        tests.push_back(readback_image(*r));
      }
      if (f == frames - 1) {
        if (mirror) {
          reflection = gpu.read(reflection_, static_cast<std::uint64_t>(f));
          depth = gpu.read(depth_, static_cast<std::uint64_t>(f));
        }
        if (masked) normal = gpu.read(normal_, static_cast<std::uint64_t>(f));
      }
    }
    if (inst == 0) {
      for (const int p : plan.order) {
        names.push_back(plan.graph.passes[static_cast<std::size_t>(p)].name);
        types.push_back(plan.graph.passes[static_cast<std::size_t>(p)].type);
      }
      best.assign(per_pass.size(), INFINITY);
    }
    for (std::size_t i = 0; i < per_pass.size() && i < best.size(); ++i)
      best[i] = std::min(best[i], fg::bench::median(per_pass[i]));
    // The noise of the instance whose frames were fastest.
    if (frame_sums.empty() || fg::bench::median(sums) < fg::bench::median(frame_sums)) frame_sums = sums;
    if (scored) bypassed = gpu.bypassed();
  }
  const std::uint64_t last = static_cast<std::uint64_t>(frames - 1);
  // The frame: the sum of the passes' times (a spike in one pass of one frame does not move it,
  // as it moves the median of the frames' sums); its noise: a robust sigma of those sums.
  {
    const double sums = fg::bench::median(frame_sums);
    std::vector<double> dev;
    for (double x : frame_sums) dev.push_back(std::abs(x - sums));
    m.frame_noise_ms = 1.4826 * fg::bench::median(dev);
  }
  for (std::size_t i = 0; i < best.size(); ++i) {
    PassTime t{names[i], types[i], best[i], 0};
    t.copy_ratio = copy_ms_ > 0 ? t.ms / copy_ms_ : NAN;
    m.frame_ms += t.ms;
    m.passes.push_back(t);
  }

  // Where the output is scored: away from the reflections the references lack.
  if (masked && !cam.output_mask && normal && normal->format == Format::rgba16f) {
    const io::Image n = passes::hdr_image(*normal);
    std::vector<std::uint8_t> keep(std::size_t{n.width} * n.height);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const float* px = &n.pixels[i * 4];
      const bool surface = px[0] * px[0] + px[1] * px[1] + px[2] * px[2] > 0.0f;
      keep[i] = !surface || px[3] >= static_cast<float>(fade_end_);
    }
    cam.output_mask = std::move(keep);
  }
  const std::vector<std::uint8_t>* mask = cam.output_mask ? &*cam.output_mask : nullptr;
  const bool linear = output_format_ == Format::rgba16f;
  io::Image last_map;
  const io::Image* last_ref = nullptr;
  for (const auto& spec : refs_) {
    Score s;
    s.reference = spec.name();
    if (spec.kind == ReferenceSpec::Kind::mirror) {
      s.resource = reflection_;
      s.ssim = s.temporal = NAN;
      if (!reflection || !depth || reflection->format != Format::rgba16f || depth->format != Format::d32f) {
        diags.error({}, "cannot read back '" + reflection_ + "' (rgba16f) and '" + depth_ + "' (d32f)", "");
        return std::nullopt;
      }
      const std::string key = ref_key(spec, camera, last);
      if (!mirror_cache_.count(key)) {
        const scene::FrameCamera main = cam.rt.drawn.cur;
        auto mr = passes::render_mirror_reference(*ctx_, base_, lit_, cam.rt, last, size_, diags);
        if (!mr) return std::nullopt;
        std::vector<float> z(depth->bytes.size() / 4);
        std::memcpy(z.data(), depth->bytes.data(), depth->bytes.size());
        auto mm = scene::mirror_mask(z, main, mr->depth, mr->camera, *cam.rt.scene.mirror_plane, depth->extent);
        mirror_cache_[key] = {std::move(mr->color), std::move(mm)};
        ++rendered_;
      }
      const auto& [truth, mm] = mirror_cache_[key];
      const io::Image test = passes::hdr_image(*reflection);
      std::size_t count = 0;
      for (auto v : mm) count += v != 0;
      s.pixel_share = static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(mm.size(), 1));
      s.psnr = metrics::psnr_masked(metrics::display_encode(truth), metrics::display_encode(test), mm);
      io::Image map;
      metrics::hdr_flip(truth, test, 67.0, &map);
      s.flip = masked_mean(map, &mm);
      m.scores.push_back(s);
      continue;
    }
    s.resource = output_;
    std::vector<io::Image> refs, scored;
    for (int k = 0; k < window; ++k) {
      const std::uint64_t f = last + 1 - static_cast<std::uint64_t>(window) + static_cast<std::uint64_t>(k);
      const io::Image* r = reference(spec, camera, f, diags);
      if (!r) return std::nullopt;
      if (r->width != tests[static_cast<std::size_t>(k)].width || r->height != tests[static_cast<std::size_t>(k)].height) {
        diags.error({}, "the reference and the output differ in size", "");
        return std::nullopt;
      }
      io::Image t = tests[static_cast<std::size_t>(k)];
      if (mask)  // pixels not scored take the reference's values
        for (std::size_t i = 0; i < mask->size(); ++i)
          if (!(*mask)[i])
            for (std::uint32_t ch = 0; ch < t.channels && ch < r->channels; ++ch)
              t.pixels[i * t.channels + ch] = r->pixels[i * r->channels + ch];
      refs.push_back(display(*r, linear));
      scored.push_back(display(t, linear));
      if (k == window - 1) {
        io::Image map;
        if (linear)
          metrics::hdr_flip(*r, t, 67.0, &map);
        else
          metrics::flip(*r, t, 67.0, &map);
        s.flip = masked_mean(map, mask);
        last_map = std::move(map);
        last_ref = r;
      }
    }
    if (mask) {
      std::size_t count = 0;
      for (auto v : *mask) count += v != 0;
      s.pixel_share = static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(mask->size(), 1));
      s.psnr = metrics::psnr_masked(refs.back(), scored.back(), *mask);
    } else {
      s.psnr = metrics::psnr(refs.back(), scored.back());
    }
    s.ssim = metrics::ssim(refs.back(), scored.back());
    s.temporal = cam.moving && window >= 2 ? metrics::temporal_error(scored, refs) : NAN;
    m.scores.push_back(s);
  }

  // Crops of the last frame: output, the first reference, the error map, from the same window.
  if (!crop_stem.empty() && !o_.crops_dir.empty() && last_ref) {
    if (cam.crop_x < 0) choose_crop(last_map, camera);
    std::error_code ec;
    std::filesystem::create_directories(o_.crops_dir, ec);
    Diagnostics scratch;
    const std::string out = crop_stem + "_out.png", err = crop_stem + "_err.png";
    const std::string ref = "ref_" + std::to_string(camera) + ".png";
    io::write_png(o_.crops_dir + "/" + out, crop8(tests.back(), cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h, linear),
                  scratch);
    io::write_png(o_.crops_dir + "/" + err, crop_heat(last_map, cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h),
                  scratch);
    if (!std::filesystem::exists(o_.crops_dir + "/" + ref, ec) || !cam.ref_crop_written)
      io::write_png(o_.crops_dir + "/" + ref, crop8(*last_ref, cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h, linear),
                    scratch);
    cam.ref_crop_written = true;
    if (!scratch.has_errors()) m.crops = {out, ref, err};
  }
  for (const auto& b : bypassed) diags.warning({}, "pass '" + b + "' ran as a bypass", "");
  return m;
}

}  // namespace fg::cli::bench
