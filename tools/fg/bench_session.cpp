// The bench session's setup: the graph and its roles, the references it is scored against and
// their cache, the scene's camera paths, the device, the copy and the cost model; and what a
// measurement's rounds summarise to. The runs themselves are in bench_measure.cpp.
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
#include "framegraph/core/read.hpp"
#include "framegraph/cost/gpu_model.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/cost.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "framegraph/registry/roles.hpp"
#include "framegraph/truth/bench_util.hpp"
#include "tools/fg/bench_log.hpp"
#include "tools/fg/bench_stats.hpp"
#include "tools/fg/commands.hpp"
#include "tools/fg/detail/bench_camera.hpp"

namespace fg::cli::bench {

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

Session::Session(const Options& o, const Registry& reg, Diagnostics& diags, bool& usage) : reg_(reg), o_(o) {
  usage = false;
  if (!check_options(diags, usage) || !load_graph(diags, usage)) return;
  find_roles();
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
    refs_.insert(refs_.begin(), ReferenceSpec{has_lens_ ? ReferenceSpec::Kind::lens : ReferenceSpec::Kind::ssaa, 64});
    notes_.push_back(std::string("auto picked ") + (has_lens_ ? "lens:64 (the graph has depth of field)" : "ssaa:64") +
                     (has_temporal_ ? "; TAA is taken out of it" : ""));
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
  if (!check_references(*sc, is_auto, diags) || !load_cameras(*sc, diags, usage)) return;
  if (o_.camera_speed != 1.0)
    notes_.push_back("the camera paths run at " + std::to_string(o_.camera_speed).substr(0, 4) + "x their speed");
  if (has_composite_ && !normal_.empty())
    notes_.push_back("the output is scored where the composite adds no reflection (roughness >= " +
                     std::to_string(fade_end_).substr(0, 4) + "): the references have no screen-space reflections");
  if (!build_reference_graph(diags) || !make_identity(*sc, diags)) return;
  ok_ = open_device(diags);
}

bool Session::check_options(Diagnostics& diags, bool& usage) {
  if (!o_.size.empty() && !parse_size(o_.size, size_)) {
    diags.error({}, "--size takes WIDTHxHEIGHT, got '" + o_.size + "'", "for example --size 320x180");
    usage = true;
    return false;
  }
  if (size_.width < 16 || size_.height < 16 || size_.width > 8192 || size_.height > 8192) {
    diags.error({}, "--size must be 16x16 .. 8192x8192", "for example --size 320x180");
    usage = true;
    return false;
  }
  if (o_.frames < 1 || o_.frames > 10000 || o_.warmup < 0 || o_.warmup >= o_.frames) {
    diags.error({}, "--frames takes 2..10000 and must exceed the warm-up (" + std::to_string(o_.warmup) + ")",
                "for example --frames 16");
    usage = true;
    return false;
  }
  if (!(o_.camera_speed > 0) || o_.camera_speed > 100) {
    diags.error({}, "--camera-speed takes a factor in (0, 100]", "for example --camera-speed 4");
    usage = true;
    return false;
  }
  if (o_.time == TimeSource::model && !cost::find_gpu_model(o_.gpu)) {
    diags.error({}, "--gpu " + o_.gpu + " is not a GPU the cost model knows", "one of " + cost::gpu_model_ids());
    usage = true;
    return false;
  }
  return true;
}

bool Session::load_graph(Diagnostics& diags, bool& usage) {
  auto g = yaml::load_graph_file(o_.graph_path, reg_, diags);
  if (!g) return false;
  base_ = std::move(*g);
  for (const auto& s : o_.sets)
    if (!apply_set(s, base_, reg_, diags, usage)) return false;
  if (!o_.sets.empty()) resolve_slot_layers(base_, reg_, diags, true);
  if (diags.has_errors()) return false;
  output_ = o_.output;
  if (output_.empty()) {
    const std::string shown = graph_roles(base_, reg_).display;
    const bool output = std::find(base_.outputs.begin(), base_.outputs.end(), shown) != base_.outputs.end();
    output_ = !shown.empty() && output ? shown : base_.outputs.empty() ? "" : base_.outputs.front();
  }
  if (output_.empty() || !base_.find_resource(output_)) {
    diags.error({o_.graph_path, 0, 0}, "the resource to score ('" + output_ + "') is not in the graph",
                "name one with --output, or give the graph an output");
    return false;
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
      return false;
    }
    for (const auto& r : pre.graph.resources)
      if (r.name == output_) output_format_ = r.format;
  }
  if (output_format_ != Format::rgba8 && output_format_ != Format::rgba16f) {
    diags.error({o_.graph_path, 0, 0},
                "the scored resource '" + output_ + "' is " + std::string(to_string(output_format_)),
                "score an rgba8 (display) or rgba16f (linear) resource with --output");
    return false;
  }
  return true;
}

void Session::find_roles() {
  const GraphRoles roles = graph_roles(base_, reg_);
  lit_ = roles.scene_color;
  depth_ = roles.scene_depth;
  normal_ = roles.reflection_normal.empty() ? roles.scene_normal : roles.reflection_normal;
  has_lens_ = roles.lens_pass != nullptr;
  if (roles.lens_pass) lens_pass_ = roles.lens_pass->name;
  has_temporal_ = roles.temporal;
  has_composite_ = roles.reflection_pass != nullptr;
  reflection_ = roles.reflection;
  if (roles.fade_end) fade_end_ = *roles.fade_end;
}

bool Session::check_references(const scene::Scene& sc, bool is_auto, Diagnostics& diags) {
  if (is_auto && has_composite_ && sc.mirror_plane && !reflection_.empty() && !depth_.empty() && !lit_.empty()) {
    refs_.push_back({ReferenceSpec::Kind::mirror, 1});
    notes_.push_back("auto added mirror: the reflection term '" + reflection_ + "' against the planar mirror");
  }
  for (const auto& r : refs_) {
    if (r.kind == ReferenceSpec::Kind::lens && !has_lens_) {
      diags.error({o_.graph_path, 0, 0}, "--reference lens:N takes its lens from a depth-of-field pass, and the graph "
                                         "has none", "use ssaa:N");
      return false;
    }
    if (r.kind == ReferenceSpec::Kind::mirror &&
        (reflection_.empty() || depth_.empty() || lit_.empty() || !sc.mirror_plane)) {
      diags.error({o_.graph_path, 0, 0},
                  "--reference mirror needs a reflection composite with a reflection input, a pass making the "
                  "scene's depth and lit colour, and a scene with a mirror plane",
                  "the room has one (its floor)");
      return false;
    }
    if (r.kind == ReferenceSpec::Kind::ssaa && has_lens_)
      notes_.push_back("ssaa on a graph with depth of field: the reference is a pinhole, so the blur counts as "
                       "error; lens:N is the ground truth of both");
    if (r.kind == ReferenceSpec::Kind::mirror)
      notes_.push_back(
          "mirror: scored over the present mask (the mirror's pixels whose reflected point is on screen and "
          "visible) and over the whole floor (every mirror pixel in view); coverage: the share of a mask's "
          "pixels where the reflection's confidence is at least " +
          std::to_string(kCoveredConfidence).substr(0, 3) +
          "; covered PSNR and FLIP: the reflection divided by its confidence on those pixels");
  }
  return true;
}

bool Session::load_cameras(const scene::Scene& sc, Diagnostics& diags, bool& usage) {
  std::vector<std::string> cams = o_.cameras;
  if (cams.empty()) cams.push_back(sc.default_camera_path);
  for (const auto& name : cams) {
    auto path = scene::camera_path(name, sc, diags);
    if (!path) {
      usage = true;
      return false;
    }
    auto c = std::make_unique<Camera>();
    c->rt.scene = sc;
    c->rt.path = path->at_speed(static_cast<float>(o_.camera_speed));
    c->moving = path->kind != scene::CameraPath::Kind::fixed;
    cams_.push_back(std::move(c));
    camera_names_.push_back(name);
  }
  return true;
}

namespace {

// The scene as loaded (after its options): what the glTF file, its buffers and its images come
// to, so an edit to any of them is another scene, whatever its path.
std::string scene_digest(const scene::Scene& sc) {
  Digest d;
  auto add_f = [&](const float* f, std::size_t n) { d.add(f, n * sizeof(float)); };
  auto add_n = [&](std::uint64_t n) { d.add(&n, sizeof n); };
  add_n(sc.meshes.size());
  for (const auto& m : sc.meshes) {
    add_n(m.vertices.size());
    for (const auto& v : m.vertices) add_f(&v.position.x, 3), add_f(&v.normal.x, 3), add_f(&v.uv.x, 2);
    add_n(m.indices.size());
    d.add(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
    add_n(static_cast<std::uint64_t>(m.material));
  }
  add_n(sc.materials.size());
  for (const auto& m : sc.materials) {
    add_f(&m.base_color.x, 4), add_f(&m.roughness, 1), add_f(&m.metalness, 1);
    add_n(static_cast<std::uint64_t>(m.base_color_texture)), add_n(static_cast<std::uint64_t>(m.metal_rough_texture));
  }
  add_n(sc.textures.size());
  for (const auto& t : sc.textures) {
    add_n(t.width), add_n(t.height);
    d.add(t.rgba8.data(), t.rgba8.size());
  }
  add_n(sc.objects.size());
  for (const auto& o : sc.objects) {
    add_n(static_cast<std::uint64_t>(o.mesh));
    add_f(&o.transform[0][0], 16);
    add_n(static_cast<std::uint64_t>(o.motion.kind));
    add_f(&o.motion.axis.x, 3), add_f(&o.motion.angular_speed, 1), add_f(&o.motion.amplitude.x, 3);
    add_f(&o.motion.angular_frequency, 1), add_f(&o.motion.phase, 1);
  }
  add_f(&sc.sun_direction.x, 3);
  add_f(&sc.camera_home.eye.x, 3), add_f(&sc.camera_home.target.x, 3);
  for (const auto& [name, home] : sc.views) d.add(name), add_f(&home.eye.x, 3), add_f(&home.target.x, 3);
  if (sc.mirror_plane) add_f(&sc.mirror_plane->x, 4);
  for (const auto& p : sc.probes) d.add(p.name), add_f(&p.position.x, 3), add_f(&p.box.min.x, 3), add_f(&p.box.max.x, 3);
  return d.hex();
}

}  // namespace

bool Session::make_identity(const scene::Scene& sc, Diagnostics& diags) {
  const yaml::LoadLimits lo;
  const auto graph_text = read_bounded(o_.graph_path, {lo.max_file_bytes, "pipeline file", ""}, diags);
  if (!graph_text) return false;
  std::ostringstream id;
  id << "graph " << digest(*graph_text) << "\nscene " << o_.scene << " content " << scene_digest(sc);
  for (const auto& x : o_.scene_options) id << " " << x;
  for (const auto& x : o_.sets) id << "\nset " << x;
  id << "\nsize " << size_.width << "x" << size_.height << "\noutput " << output_;
  identity_graph_ = id.str();  // what a reference depends on, besides its kind, camera and frame
  id << "\ncameras";
  for (const auto& c : camera_names_) id << " " << c;
  id << " speed " << o_.camera_speed;
  id << "\nframes " << o_.frames << " warmup " << o_.warmup << "\ntime " << time_name() << "\nreferences";
  for (const auto& r : refs_) id << " " << r.name();
  // How a moving path's PSNR is scored: a log scored otherwise (of the last frame alone) is not resumed.
  id << "\npsnr over the window";
  identity_ = id.str();
  return true;
}

bool Session::open_device(Diagnostics& diags) {
  try {
    vk::ContextOptions vo;
    vo.validation = o_.validate;
    vo.device = o_.device;
    ctx_ = std::make_unique<vk::Context>(vo);
    lib_ = std::make_unique<vk::PassLibrary>(pass_library(o_.plugins));
    if (model()) {
      modeller_ = std::make_unique<vk::CostModeller>(*cost::find_gpu_model(o_.gpu));
    } else {
      // The same-bytes copy: an rgba16f image of the output's size, timed by its pass's
      // timestamps like the passes it is compared with, again in every round.
      copy_lib_ = std::make_unique<vk::PassLibrary>();
      Diagnostics cd;
      vk::GpuGraphOptions go;
      go.serialize_for_timing = true;
      copy_graph_ = std::make_unique<vk::GpuGraph>(
          *ctx_, fg::bench::copy_graph(true, Format::rgba16f, size_, *copy_lib_), *copy_lib_, go, cd);
      if (!copy_graph_->ok()) {
        diags.error({}, "the copy does not build: " + cd.format(), "");
        return false;
      }
    }
  } catch (const vk::Error& e) {
    diags.error({}, std::string("the device: ") + e.what(), "check `vulkaninfo --summary`");
    return false;
  }
  return true;
}

Session::~Session() {
  cache_.clear();
  copy_graph_.reset();
  cams_.clear();
}

std::string Session::device_name() const {
  if (!ctx_) return {};
  if (!model()) return ctx_->device_name();
  const cost::GpuModel* g = cost::find_gpu_model(o_.gpu);
  return g->product + " (" + g->id + ", modelled; work counted on " + ctx_->device_name() + ")";
}

std::string Session::time_name() const { return model() ? "model " + o_.gpu : "measured"; }

std::uint64_t Session::validation_errors() const { return ctx_ ? ctx_->validation_counts().errors : 0; }

int Session::window(const Camera& cam) const { return cam.moving ? std::min(8, o_.frames) : 1; }

double Session::time_copy() {
  if (model()) {
    if (copy_ms_ <= 0) copy_ms_ = modeller_->model({}, size_).copy_ms;
    return copy_ms_;
  }
  vk::Runner run(*ctx_);
  const auto& order = copy_graph_->plan().order;
  std::size_t at = 0;
  for (std::size_t i = 0; i < order.size(); ++i)
    if (copy_graph_->plan().graph.passes[static_cast<std::size_t>(order[i])].name == "copy") at = i;
  std::vector<double> ms;
  const int frames = std::max(12, o_.frames);
  for (int f = 0; f < frames + 3; ++f) {
    run.run_frame(*copy_graph_, static_cast<std::uint64_t>(f));
    if (f >= 3) ms.push_back(copy_graph_->pass_milliseconds()[at]);
  }
  return copy_ms_ = median_of(ms);
}

bool Session::build_reference_graph(Diagnostics& diags) {
  // Estimators out (their types' roles say what replaces them): TAA (supersampling), depth of
  // field (the lens) and the reflection composite (its reflection chain is culled with it).
  ref_graph_ = base_;
  ref_output_ = output_;
  return take_out_estimators(ref_graph_, reg_, ref_output_, diags);
}

bool check_setting(const GraphDesc& graph, const Registry& reg, const Setting& s, Diagnostics& diags) {
  GraphDesc g = graph;
  bool usage = false;
  return apply_set(s.text(), g, reg, diags, usage, "--sweep");
}

std::optional<GraphDesc> Session::graph_for(const Combination& c, bool keep_scored, Diagnostics& diags) const {
  GraphDesc g = base_;
  bool usage = false;
  for (const auto& s : c.settings)
    if (!apply_set(s.text(), g, reg_, diags, usage)) return std::nullopt;
  if (!c.settings.empty()) resolve_slot_layers(g, reg_, diags, true);
  if (diags.has_errors()) return std::nullopt;
  if (keep_scored) {
    // What the scores read must survive the frame.
    const bool mirror = std::any_of(refs_.begin(), refs_.end(),
                                    [](const ReferenceSpec& r) { return r.kind == ReferenceSpec::Kind::mirror; });
    const bool masked = has_composite_ && !normal_.empty();
    for (const std::string& r :
         {mirror ? reflection_ : std::string(), mirror ? depth_ : std::string(), masked ? normal_ : std::string()})
      if (!r.empty() && std::find(g.outputs.begin(), g.outputs.end(), r) == g.outputs.end()) g.outputs.push_back(r);
  }
  return g;
}

std::optional<std::string> Session::signature(const Combination& c, Diagnostics& diags) const {
  auto g = graph_for(c, false, diags);
  if (!g) return std::nullopt;
  std::ostringstream s;
  Diagnostics scratch;
  s << "render_scale " << g->render_scale << " " << g->allocated_render_scale() << "\n";
  for (const auto& p : g->passes) {
    s << p.name << " " << p.type.str() << ":";
    if (const PassType* t = reg_.find(p.type))
      for (const auto& [k, v] : bind_params(*t, p.name, p.params, p.loc, scratch))
        s << " " << k << "=" << param_to_string(v);
    s << "\n";
  }
  for (const auto& r : g->resources)
    s << r.name.str() << " " << to_string(r.format) << " " << r.layers << " " << r.mips << "\n";
  return s.str();
}

std::string Session::ref_key(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame) const {
  return identity_graph_ + "\n" + spec.name() + "\n" + camera_names_[camera] + " speed " +
         std::to_string(o_.camera_speed) + "\nframe " + std::to_string(frame);
}

const io::Image* Session::reference(const ReferenceSpec& spec, std::size_t camera, std::uint64_t frame,
                                    Diagnostics& diags) {
  const std::string key = ref_key(spec, camera, frame);
  if (auto it = cache_.find(key); it != cache_.end()) return &it->second;
  const std::string file = o_.cache_dir.empty() ? "" : o_.cache_dir + "/" + digest(key) + ".exr";
  std::error_code ec;
  // A cached reference is an uncompressed float EXR of this size: a file much larger, or one that
  // is no regular file, is no reference of ours and is rendered again instead of read.
  std::uint64_t bytes = 0;
  const std::uint64_t most = std::uint64_t{size_.width} * size_.height * 4 * 4 + (std::uint64_t{1} << 20);
  if (!file.empty() && regular_file_problem(file, &bytes).empty() && bytes <= most) {
    Diagnostics scratch;
    if (auto img = io::read_image(file, scratch); img && img->width == size_.width && img->height == size_.height) {
      ++cached_hits_;
      return &(cache_[key] = std::move(*img));
    }
  }
  if (stopped()) return nullptr;
  auto& rt = cams_[camera]->rt;
  std::optional<io::Image> img;
  if (spec.kind == ReferenceSpec::Kind::ssaa) {
    img = truth::render_reference(*ctx_, *lib_, ref_graph_, ref_output_, rt, frame, spec.samples, size_, diags);
  } else if (spec.kind == ReferenceSpec::Kind::lens) {
    const auto lens = graph_lens(graph_roles(base_, reg_), diags);
    if (!lens) return nullptr;
    img = truth::render_lens_reference(*ctx_, *lib_, ref_graph_, ref_output_, rt, frame, spec.samples, size_, *lens,
                                       diags);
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

const Session::MirrorTruth* Session::mirror(std::size_t camera, std::uint64_t frame, const std::vector<float>& depth,
                                            Diagnostics& diags) {
  const std::string key = ref_key({ReferenceSpec::Kind::mirror, 1}, camera, frame);
  if (const auto it = mirror_cache_.find(key); it != mirror_cache_.end()) return &it->second;
  Camera& cam = *cams_[camera];
  const scene::FrameCamera main = cam.rt.drawn.cur;  // the frame just measured
  auto it = mirror_refs_.find(key);
  if (it == mirror_refs_.end()) {
    if (stopped()) return nullptr;
    auto mr = truth::render_mirror_reference(*ctx_, *lib_, base_, lit_, cam.rt, frame, size_, diags);
    if (!mr) return nullptr;
    ++rendered_;
    it = mirror_refs_.emplace(key, std::move(*mr)).first;
  }
  const glm::vec4 plane = *cam.rt.scene.mirror_plane;
  auto& entry = mirror_cache_[key];
  entry.present = scene::mirror_mask(depth, main, it->second.depth, it->second.camera, plane, size_);
  entry.floor = scene::mirror_floor_mask(depth, main, plane, size_);
  entry.color = std::move(it->second.color);
  mirror_refs_.erase(it);
  return &entry;
}

bool Session::prepare_references(Diagnostics& diags) {
  int total = 0, done = 0;
  for (std::size_t c = 0; c < cams_.size(); ++c)
    for (const auto& spec : refs_) total += spec.kind == ReferenceSpec::Kind::mirror ? 1 : window(*cams_[c]);
  const std::uint64_t last = static_cast<std::uint64_t>(o_.frames - 1);
  for (std::size_t c = 0; c < cams_.size(); ++c)
    for (const auto& spec : refs_) {
      const int n = spec.kind == ReferenceSpec::Kind::mirror ? 1 : window(*cams_[c]);
      for (int k = 0; k < n; ++k) {
        const std::uint64_t f = last + 1 - static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(k);
        if (stopped()) return false;
        if (o_.on_reference)
          o_.on_reference(spec.name() + " " + camera_names_[c] + " frame " + std::to_string(f), done, total);
        if (spec.kind == ReferenceSpec::Kind::mirror) {
          const std::string key = ref_key(spec, c, f);
          if (!mirror_refs_.count(key) && !mirror_cache_.count(key)) {
            auto mr = truth::render_mirror_reference(*ctx_, *lib_, base_, lit_, cams_[c]->rt, f, size_, diags);
            if (!mr) return false;
            ++rendered_;
            mirror_refs_.emplace(key, std::move(*mr));
          }
        } else if (!reference(spec, c, f, diags)) {
          return false;
        }
        ++done;
      }
    }
  if (o_.on_reference && total > 0) o_.on_reference("", done, total);
  return true;
}

}  // namespace fg::cli::bench
