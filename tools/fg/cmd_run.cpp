// `fg run`: renders frames of a graph on the device and writes images and a JSON report.
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "framegraph/core/text.hpp"
#include "framegraph/io/file.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/registry/roles.hpp"
#include "framegraph/reload/live_graph.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/raycast.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/truth/reference.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/vk_builtin.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {
namespace {

// A run's files are written into a staging folder inside the output directory and moved into
// place together only once every one of them was written, so a run that fails leaves the previous
// outputs (or nothing), never some new files beside old ones.
class Staging {
 public:
  explicit Staging(std::string out) : out_(std::move(out)) {
    dir_ = out_ + "/.fg-staging-" + std::to_string(::getpid());
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    std::filesystem::create_directories(dir_, ec);
  }
  ~Staging() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const std::string& dir() const { return dir_; }
  /// Where a staged file ends up.
  std::string final_path(const std::string& staged) const {
    return out_ + "/" + std::filesystem::path(staged).filename().string();
  }
  /// Moves every staged file into the output directory (`last` after the others). Refuses before
  /// moving anything when a target cannot be replaced.
  bool commit(const std::vector<std::string>& staged, const std::string& last, Diagnostics& diags) {
    std::vector<std::string> all = staged;
    all.push_back(last);
    for (const auto& f : all) {
      std::error_code ec;
      if (std::filesystem::is_directory(final_path(f), ec)) {
        diags.error({final_path(f), 0, 0}, "cannot replace it: it is a directory", "remove it or pick another --out");
        return false;
      }
    }
    for (const auto& f : all) {
      std::error_code ec;
      std::filesystem::rename(f, final_path(f), ec);
      if (ec) {
        diags.error({final_path(f), 0, 0}, "cannot write the file: " + ec.message(), "check the directory is writable");
        return false;
      }
    }
    return true;
  }

 private:
  std::string out_, dir_;
};

bool is_ldr(Format f) {
  return f == Format::rgba8 || f == Format::rgba8_srgb || f == Format::bgra8 || f == Format::bgra8_srgb;
}

// A readback as an image file: LDR formats as PNG (already display-encoded), the rest as EXR.
bool write_resource(const vk::Readback& r, const std::string& dir, const std::string& name, bool force_exr,
                    std::vector<std::string>& written, Diagnostics& diags) {
  std::string file = name;
  for (auto& c : file)
    if (c == '@' || c == '/' || c == '\\') c = '_';
  const auto w = r.extent.width, h = r.extent.height;
  if (is_ldr(r.format) && !force_exr) {
    io::Image8 img = io::from_rgba8(r.bytes.data(), w, h, std::size_t{w} * 4, 4);
    if (r.format == Format::bgra8 || r.format == Format::bgra8_srgb)
      for (std::size_t i = 0; i + 3 < img.pixels.size(); i += 4) std::swap(img.pixels[i], img.pixels[i + 2]);
    const std::string path = dir + "/" + file + ".png";
    if (!io::write_png(path, img, diags)) return false;
    written.push_back(path);
    return true;
  }
  io::Image img;
  const std::uint32_t channels = std::max(
      1u, texel_bytes(r.format) /
              (r.format == Format::rgba16f || r.format == Format::rg16f || r.format == Format::r16f ? 2u : 4u));
  switch (r.format) {
    case Format::rgba16f:
    case Format::rg16f:
    case Format::r16f:
      img = io::from_rgba16f(r.bytes.data(), w, h, std::size_t{w} * texel_bytes(r.format), channels);
      break;
    case Format::rgba32f:
    case Format::rg32f:
    case Format::r32f:
    case Format::d32f:
      img = io::from_rgba32f(r.bytes.data(), w, h, std::size_t{w} * texel_bytes(r.format), channels);
      break;
    case Format::rgba8:
    case Format::rgba8_srgb: {
      auto i8 = io::from_rgba8(r.bytes.data(), w, h, std::size_t{w} * 4, 4);
      img = {w, h, 4, std::vector<float>(i8.pixels.begin(), i8.pixels.end())};
      for (auto& x : img.pixels) x /= 255.0f;
      break;
    }
    default:
      diags.warning({}, "cannot write '" + name + "' (" + std::string(to_string(r.format)) + ") as an image", "");
      return true;
  }
  const std::string path = dir + "/" + file + ".exr";
  if (!io::write_exr(path, img, diags)) return false;
  written.push_back(path);
  return true;
}

// `--reference ssaa:N[:RESOURCE]`, `lens:N[:RESOURCE]` or `mirror[:RESOURCE]`; RESOURCE defaults
// to the scene's lit colour (the pass whose type's roles.scene_color it is).
struct Reference {
  enum class Kind { none, ssaa, lens, mirror } kind = Kind::none;
  int samples = 0;
  std::string resource;
  std::string depth;     ///< mirror: the scene's depth resource
  scene::ThinLens lens;  ///< lens: the lens of the graph's pass with a lens role
  std::string lens_pass;
};

int parse_reference(const std::string& r, const GraphDesc& g, const Registry& reg, Reference& out) {
  const bool ssaa = r.rfind("ssaa:", 0) == 0, lens = r.rfind("lens:", 0) == 0;
  if (ssaa || lens) {
    out.kind = ssaa ? Reference::Kind::ssaa : Reference::Kind::lens;
    const auto colon = r.find(':', 5);
    const std::string count = r.substr(5, colon == std::string::npos ? std::string::npos : colon - 5);
    if (std::from_chars(count.data(), count.data() + count.size(), out.samples).ec != std::errc() || out.samples < 1 ||
        out.samples > 4096) {
      std::cerr << "fg: --reference " << r.substr(0, 4) << ":N takes N in 1..4096, got '" << r << "'\n";
      return kExitUsage;
    }
    if (colon != std::string::npos) out.resource = r.substr(colon + 1);
  } else if (r == "mirror" || r.rfind("mirror:", 0) == 0) {
    out.kind = Reference::Kind::mirror;
    if (r.size() > 7) out.resource = r.substr(7);
  } else {
    std::cerr << "fg: --reference takes ssaa:N[:RESOURCE], lens:N[:RESOURCE] or mirror[:RESOURCE], got '" << r << "'\n";
    return kExitUsage;
  }
  const GraphRoles roles = graph_roles(g, reg);
  if (out.kind == Reference::Kind::lens) {
    // The lens is the graph's depth-of-field pass's, so the reference and the pass agree.
    if (!roles.lens_pass) {
      std::cerr << "fg: --reference lens:N takes its lens from the graph's depth-of-field pass (a type with a lens "
                   "role), and the graph has none\n";
      return kExitInvalid;
    }
    Diagnostics d;
    const auto l = graph_lens(roles, d);
    if (!l) {
      std::cerr << "fg: --reference lens:\n" << d.format();
      return kExitInvalid;
    }
    out.lens = *l;
    out.lens_pass = roles.lens_pass->name;
  }
  if (out.resource.empty()) out.resource = roles.scene_color;
  out.depth = roles.scene_depth;
  if (out.resource.empty() || !g.find_resource(out.resource)) {
    std::cerr << "fg: --reference needs a resource to render: no pass of the graph makes the scene's lit colour, or '"
              << out.resource << "' is not a resource; name one after a colon\n";
    return kExitInvalid;
  }
  return kExitOk;
}

}  // namespace

vk::PassLibrary pass_library(const vk::PluginHost* plugins) {
  auto lib = passes::builtin_pass_library();
  if (plugins) plugins->add_to(lib);
  return lib;
}

bool load_plugins(vk::PluginHost& host, Registry& reg, const std::vector<std::string>& paths, const std::string& graph,
                  bool allow_yaml) {
  Diagnostics diags;
  std::vector<std::string> all = paths;
  if (!graph.empty()) {
    const auto asked = yaml::plugin_requests_file(graph, diags);
    if (!asked.empty() && !allow_yaml) {
      diags.error(asked.front().loc,
                  "the pipeline asks to load " + std::to_string(asked.size()) +
                      " plugin(s), and loading a plugin runs its code",
                  "pass --allow-plugins to load the ones it lists, or name each with --plugin PATH");
      std::cerr << diags.format();
      return false;
    }
    for (const auto& r : asked) {
      // The graph's folder, never a search: say so where the file names one that is not there.
      std::error_code ec;
      if (std::filesystem::symlink_status(r.path, ec).type() == std::filesystem::file_type::not_found) {
        diags.error(r.loc, "plugin " + quote(r.written) + " is not found beside the graph: there is no " + r.path,
                    "a plugin path in a graph is relative to the graph file's folder, and is never looked for in "
                    "LD_LIBRARY_PATH or the system's folders; give its path from there, or an absolute one");
        std::cerr << diags.format();
        return false;
      }
      all.push_back(r.path);
    }
  }
  std::vector<std::string> loaded;
  for (const auto& p : all) {
    std::error_code ec;
    const std::string key = std::filesystem::weakly_canonical(p, ec).string();
    if (std::find(loaded.begin(), loaded.end(), key) != loaded.end()) continue;  // named twice
    if (!host.load(p, reg, diags)) {
      std::cerr << diags.format();
      return false;
    }
    loaded.push_back(key);
    for (const auto& t : host.type_names()) spdlog::info("plugin {}: type {}", p, t);
  }
  return true;
}

namespace {

// The graph as the run renders it: loaded, `--set` applied, `--dump`ed resources and what the
// reference compares with made outputs, so their memory survives the frame.
struct RunGraph {
  CompileOptions copts;
  GraphDesc graph;
  Reference ref;
  std::vector<std::string> kept_only;  ///< outputs added for the reference, not written as images
  RenderScalePath scale_path;          ///< --render-scale-path; empty without it
  bool usage = false;                  ///< an error in the options' form (exit 2), not in the graph
};

// Under --render-scale-path the graph starts at the path's first scale and its render-size
// images are allocated for the path's largest, so that every frame's scale is a viewport change.
void apply_scale_path(const RenderScalePath& path, GraphDesc& g) {
  if (path.empty()) return;
  g.render_scale = path.at(0);
  g.max_render_scale = path.largest();
}

// Reads the options and the graph into `out`; kExitOk, or the exit code with the errors on stderr.
int prepare_graph(const RunArgs& args, const Registry& reg, RunGraph& out, Diagnostics& diags) {
  if (!args.size.empty()) {
    Extent2D e;
    if (!size_option(args.size, e, "1280x720")) return kExitUsage;
    out.copts.output_size = e;
  }
  if (args.frames < 1 || args.frames > 100000) {
    std::cerr << "fg: --frames takes 1..100000 (got " << args.frames << ")\n";
    return kExitUsage;
  }
  if (!args.shader_source.empty()) {  // before the device, and before a watch renders on without it
    reload::ShaderWatcher::Options so;
    so.to = args.shader_source;
    if (const auto why = reload::ShaderWatcher(so).source_problem(); !why.empty()) {
      diags.error({args.shader_source, 0, 0}, "--shader-source: " + why,
                  "give a copy of the shaders/ folder (cp -r shaders my_shaders), or leave the option out to read "
                  "the shaders the program was built from");
      std::cerr << diags.format();
      return kExitInvalid;
    }
  }
  auto graph = yaml::load_graph_file(args.graph, reg, diags);
  if (!graph) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  out.graph = std::move(*graph);
  GraphDesc& g = out.graph;
  for (const auto& s : args.sets) apply_set(s, g, reg, diags, out.usage);
  if (!args.sets.empty()) resolve_slot_layers(g, reg, diags, true);  // a layer count may follow a param set here
  if (!args.render_scale_path.empty()) {
    std::string why;
    if (!parse_render_scale_path(args.render_scale_path, out.scale_path, why)) {
      std::cerr << "fg: --render-scale-path " << args.render_scale_path << ": " << why << "\n";
      return kExitUsage;
    }
    if (!has_render_size(g)) {
      diags.error({args.graph, 0, 0}, "--render-scale-path: the graph has no render-size images, so its render scale changes nothing",
                  "give the scene's images `resolution: render` and an upscaler (graphs/upscale.yaml), or leave the option out");
      std::cerr << diags.format();
      return kExitInvalid;
    }
    apply_scale_path(out.scale_path, g);
  }
  for (const auto& d : args.dumps) {
    if (!g.find_resource(d)) {
      std::vector<std::string> names;
      for (const auto& r : g.resources) names.push_back(r.name);
      diags.error({}, "--dump names unknown resource '" + d + "'", suggest(d, names, "resources"));
    } else if (std::find(g.outputs.begin(), g.outputs.end(), d) == g.outputs.end()) {
      g.outputs.push_back(d);
    }
  }
  if (!args.reference.empty())
    if (const int rc = parse_reference(args.reference, g, reg, out.ref); rc != kExitOk) return rc;
  // The mirror reference's mask compares with this frame's depth: keep it alive to the end.
  if (out.ref.kind == Reference::Kind::mirror && !out.ref.depth.empty() &&
      std::find(g.outputs.begin(), g.outputs.end(), out.ref.depth) == g.outputs.end()) {
    g.outputs.push_back(out.ref.depth);
    out.kept_only.push_back(out.ref.depth);
  }
  return kExitOk;
}

// Refuses what could not be written before any device work, not after the frames: the CPU
// compile gives every output's extent (its errors, if any, GpuGraph reports later).
bool outputs_writable(const RunArgs& args, const RunGraph& rg) {
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec || !std::filesystem::is_directory(args.out)) {
    std::cerr << "fg: cannot create the output directory '" << args.out << "': " << ec.message() << "\n";
    return false;
  }
  Diagnostics scratch, unwritable;
  const CompiledGraph pre = compile(rg.graph, rg.copts, scratch);
  for (const auto& r : pre.graph.resources) {
    if (scratch.has_errors() || !r.output || !is_ldr(r.format)) continue;
    if (std::find(rg.kept_only.begin(), rg.kept_only.end(), r.name) != rg.kept_only.end()) continue;
    if (const auto why = io::png_shape_problem(r.extent.width, r.extent.height, 4); !why.empty())
      unwritable.error({args.out + "/" + r.name + ".png", 0, 0}, "output '" + r.name + "': " + why,
                       "render it smaller with --size, or make the output a floating-point format (written as EXR)");
  }
  std::cerr << unwritable.format();
  return !unwritable.has_errors();
}

// The graph on the device: fixed, or live under --watch (between frames an edit is loaded and
// swapped in, history carried over; a bad one is reported while the last good graph renders).
struct DeviceGraph {
  std::unique_ptr<reload::LiveGraph> live;
  std::unique_ptr<vk::GpuGraph> fixed;
  vk::GpuGraph& get() { return live ? live->graph() : *fixed; }
  bool ok() const { return live ? live->ok() : fixed->ok(); }
};

DeviceGraph build_device_graph(vk::Context& ctx, const RunArgs& args, const Registry& reg, const vk::PassLibrary& lib,
                               const vk::GpuGraphOptions& go, const RunGraph& rg, Diagnostics& diags) {
  DeviceGraph dg;
  if (!args.watch) {
    dg.fixed = std::make_unique<vk::GpuGraph>(ctx, rg.graph, lib, go, diags);
    return dg;
  }
  auto edit = [&args, &reg, kept = rg.kept_only, path = rg.scale_path](GraphDesc& g, Diagnostics& d) {
    bool u = false;
    for (const auto& s : args.sets)
      if (!apply_set(s, g, reg, d, u)) return false;
    if (!args.sets.empty()) resolve_slot_layers(g, reg, d, true);
    apply_scale_path(path, g);
    for (const auto* extras : {&args.dumps, &kept})
      for (const auto& extra : *extras)
        if (g.find_resource(extra) && std::find(g.outputs.begin(), g.outputs.end(), extra) == g.outputs.end())
          g.outputs.push_back(extra);
    return !d.has_errors();
  };
  dg.live = std::make_unique<reload::LiveGraph>(ctx, args.graph, reg, lib, go, diags, edit);
  reload::ShaderWatcher::Options so;
  so.to = args.shader_source;
  dg.live->watch_shaders(so);
  return dg;
}

// Between frames under --watch: an edit of the graph or a shader is swapped in, at most every
// 100 ms (not a stat of every shader per frame).
void poll_edits(const RunArgs& args, reload::LiveGraph& live, int frame,
                std::chrono::steady_clock::time_point& last_poll) {
  if (frame == 0 || std::chrono::steady_clock::now() - last_poll < std::chrono::milliseconds(100)) return;
  last_poll = std::chrono::steady_clock::now();
  Diagnostics rd;
  std::vector<std::string> carried;
  const auto r = live.poll(rd, &carried);
  if (r == reload::LiveGraph::Result::reloaded) {
    std::string names;
    for (const auto& c : carried) names += (names.empty() ? "" : ", ") + c;
    std::cerr << "\nreloaded " << args.graph << " at frame " << frame
              << " (history carried: " << (names.empty() ? std::string("none") : names) << ")\n"
              << std::flush;
  } else if (r == reload::LiveGraph::Result::failed) {
    std::cerr << "\n"
              << rd.format() << "fg: the edit does not build; keeping the last good graph (fix the file to reload)\n"
              << std::flush;
  }
}

// Renders the frames (until Ctrl-C under --watch); each frame's per-pass GPU milliseconds. Under
// --render-scale-path each frame first takes its scale (`scales` lists them); a scale the graph
// refuses stops the frames with the reason in `failure`.
nlohmann::ordered_json render_frames(vk::Runner& runner, const RunArgs& args, const RenderScalePath& path,
                                     DeviceGraph& dg, int& rendered, nlohmann::ordered_json& conditional,
                                     std::vector<float>& scales, std::string& failure) {
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  conditional = nlohmann::ordered_json::array();
  static std::atomic<bool> stop{false};
  if (args.watch) {
    std::signal(SIGINT, [](int) { stop.store(true); });
    std::cerr << "watching " << args.graph << " for changes; Ctrl-C stops and writes the last frame\n";
  }
  rendered = 0;
  auto last_poll = std::chrono::steady_clock::now();
  for (int f = 0; f < args.frames && !stop.load(); ++f) {
    if (dg.live) poll_edits(args, *dg.live, f, last_poll);
    vk::GpuGraph& gpu = dg.get();
    const auto& plan = gpu.plan();
    if (!path.empty()) {
      if (std::string why; !gpu.set_render_scale(path.at(f), &why)) {
        failure = "frame " + std::to_string(f) + ": render scale " + std::to_string(path.at(f)) + ": " + why;
        break;
      }
      scales.push_back(gpu.render_scale());
    }
    runner.run_frame(gpu, static_cast<std::uint64_t>(f));
    ++rendered;
    const auto ms = gpu.pass_milliseconds();
    const auto& runs = gpu.last_frame_runs();
    nlohmann::ordered_json per;
    // A conditional pass's time is reported on the frames it runs; on the others `cached` says
    // it was skipped, and why, as it says why on the frames it runs.
    nlohmann::ordered_json cached = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const auto& name = plan.graph.passes[static_cast<std::size_t>(plan.order[i])].name;
      const bool ran = i >= runs.size() || runs[i].ran;
      if (ran) per[name] = ms[i];
      if (i < runs.size() && !runs[i].reason.empty())
        cached.push_back({{"pass", name}, {"ran", ran}, {"reason", runs[i].reason}});
    }
    if (!cached.empty()) conditional.push_back({{"frame", f}, {"passes", cached}});
    frames.push_back(per);
    if (!args.watch && args.frames >= 8 && ((f + 1) % std::max(1, args.frames / 8) == 0 || f + 1 == args.frames))
      std::cerr << "\rframe " << (f + 1) << "/" << args.frames << std::flush;
  }
  if (!args.watch && args.frames >= 8) std::cerr << "\n";
  return frames;
}

// A mask as a greyscale PNG (255 where it keeps a pixel) into the staging folder; its pixel count.
std::optional<std::size_t> write_mask(const std::vector<std::uint8_t>& mask, Extent2D size, const std::string& path,
                                      std::vector<std::string>& written, Diagnostics& diags) {
  io::Image8 img{size.width, size.height, 1, std::vector<std::uint8_t>(mask.size())};
  std::size_t count = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) count += mask[i], img.pixels[i] = mask[i] ? 255 : 0;
  if (!io::write_png(path, img, diags)) return std::nullopt;
  written.push_back(path);
  return count;
}

// The mirror reference and its masks (the present mask: the plane's pixels whose reflected point
// is on screen and visible; the whole floor: every plane pixel in view) into the staging folder.
bool write_mirror_reference(vk::Context& ctx, const vk::PassLibrary& lib, const RunGraph& rg, scene::Runtime& rt,
                            vk::GpuGraph& gpu, std::uint64_t last, const std::string& path, const Staging& stage,
                            std::vector<std::string>& written, nlohmann::ordered_json& report, Diagnostics& diags) {
  const scene::FrameCamera main = rt.drawn.cur;
  const Extent2D size = gpu.plan().graph.output_size;
  auto m = truth::render_mirror_reference(ctx, lib, rg.graph, rg.ref.resource, rt, last, size, diags);
  const auto depth = m ? gpu.read(rg.ref.depth, last) : std::nullopt;
  if (!m || !depth) return false;
  std::vector<float> z(depth->bytes.size() / 4);
  std::memcpy(z.data(), depth->bytes.data(), depth->bytes.size());
  const glm::vec4 plane = *rt.scene.mirror_plane;
  const auto present = scene::mirror_mask(z, main, m->depth, m->camera, plane, depth->extent);
  const auto floor = scene::mirror_floor_mask(z, main, plane, depth->extent);
  if (!io::write_exr(path, m->color, diags)) return false;
  const auto count = write_mask(present, depth->extent, stage.dir() + "/reference_mask.png", written, diags);
  const auto floor_count =
      count ? write_mask(floor, depth->extent, stage.dir() + "/reference_floor_mask.png", written, diags)
            : std::nullopt;
  if (!floor_count) return false;
  report = {{"method", "mirror"},
            {"resource", rg.ref.resource},
            {"masked_pixels", *count},
            {"mask", "mirror-plane pixels whose reflected point is on screen and visible"},
            {"floor_pixels", *floor_count},
            {"floor_mask", "every mirror-plane pixel in view (reference_floor_mask.png)"}};
  return true;
}

// `--reference`'s image into the staging folder, and its entry of the report.
bool write_reference(vk::Context& ctx, const vk::PassLibrary& lib, const RunGraph& rg, scene::Runtime& rt,
                     vk::GpuGraph& gpu, std::uint64_t last, const Staging& stage, std::vector<std::string>& written,
                     nlohmann::ordered_json& report, Diagnostics& diags) {
  const Reference& ref = rg.ref;
  const std::string path = stage.dir() + "/reference.exr";
  const Extent2D size = gpu.plan().graph.output_size;
  bool ok = true;
  if (ref.kind == Reference::Kind::ssaa) {
    auto img = truth::render_reference(ctx, lib, rg.graph, ref.resource, rt, last, ref.samples, size, diags);
    ok = img && io::write_exr(path, *img, diags);
    report = {{"method", "ssaa"},
              {"samples", ref.samples},
              {"resource", ref.resource},
              {"filter", "box, stratified grid over the pixel"}};
  } else if (ref.kind == Reference::Kind::lens) {
    auto img =
        truth::render_lens_reference(ctx, lib, rg.graph, ref.resource, rt, last, ref.samples, size, ref.lens, diags);
    ok = img && io::write_exr(path, *img, diags);
    const int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(ref.samples))));
    report = {{"method", "lens"},
              {"samples", n * n},
              {"resource", ref.resource},
              {"lens_of_pass", ref.lens_pass},
              {"focus_distance_m", ref.lens.focus_m},
              {"f_number", ref.lens.f_number},
              {"focal_length_mm", ref.lens.focal_m * 1000.0},
              {"sensor_width_mm", ref.lens.sensor_m * 1000.0},
              {"coc_at_infinity_px", ref.lens.coc_scale_px(size.width)},
              {"sampling", "aperture disc stratified (concentric map), Halton pixel jitter; CoC not clamped"}};
  } else {
    ok = write_mirror_reference(ctx, lib, rg, rt, gpu, last, path, stage, written, report, diags);
  }
  if (ok) written.push_back(path);
  return ok;
}

// Below the largest render scale a render-size image is written only in part (the texels beyond
// it hold what a larger scale left): what is written out is that part.
void crop_to_active(vk::Readback& r, const vk::GpuGraph& gpu, const std::string& name) {
  const auto& g = gpu.plan().graph;
  const auto it = std::find_if(g.resources.begin(), g.resources.end(),
                               [&name](const ResolvedResource& x) { return x.name == name; });
  if (it == g.resources.end() || it->resolution != Resolution::render || r.extent.width == 0 || r.extent.height == 0)
    return;
  const Extent2D e = render_extent_at(g, *it, gpu.render_scale());
  if (e.width >= r.extent.width && e.height >= r.extent.height) return;
  const std::size_t texel = r.bytes.size() / (static_cast<std::size_t>(r.extent.width) * r.extent.height);
  std::vector<std::uint8_t> part(static_cast<std::size_t>(e.width) * e.height * texel);
  for (std::uint32_t y = 0; y < e.height; ++y)
    std::copy_n(r.bytes.begin() + static_cast<std::ptrdiff_t>(y * r.extent.width * texel), e.width * texel,
                part.begin() + static_cast<std::ptrdiff_t>(y * e.width * texel));
  r.bytes = std::move(part);
  r.extent = e;
}

nlohmann::ordered_json run_report(const RunArgs& args, vk::Context& ctx, const scene::Runtime& rt, DeviceGraph& dg,
                                  int rendered, nlohmann::ordered_json frames, const std::vector<std::string>& images,
                                  const nlohmann::ordered_json& ref_report) {
  vk::GpuGraph& gpu = dg.get();
  const auto& plan = gpu.plan();
  const auto counts = ctx.validation_counts();
  nlohmann::ordered_json report;
  report["device"] = ctx.device_name();
  report["graph"] = args.graph;
  report["scene"] = args.scene;
  report["camera"] = rt.path.name;
  report["size"] = {plan.graph.output_size.width, plan.graph.output_size.height};
  report["frames"] = rendered;
  if (dg.live) report["reloads"] = dg.live->reloads();
  report["bypassed"] = gpu.bypassed();
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  for (const auto& sp : gpu.skipped()) skipped.push_back({{"pass", sp.pass}, {"reason", sp.reason}});
  report["skipped"] = skipped;
  report["gpu_ms"] = std::move(frames);
  report["memory"] = {{"unaliased_bytes", plan.memory.unaliased_bytes},
                      {"aliased_bytes", plan.memory.aliased_bytes},
                      {"peak_live_bytes", plan.memory.peak_live_bytes},
                      {"allocated_bytes", gpu.allocated_bytes()}};
  report["validation"] = {
      {"enabled", ctx.validation_enabled()}, {"errors", counts.errors}, {"warnings", counts.warnings}};
  report["images"] = images;
  if (!ref_report.empty()) report["reference"] = ref_report;
  return report;
}

// Renders on the device and writes every output, the reference and the report together.
int render_and_write(const RunArgs& args, const Registry& reg, RunGraph& rg, scene::Runtime& rt, Diagnostics& diags) {
  vk::ContextOptions vo;
  vo.validation = args.validate;
  vo.device = args.device;
  vk::Context ctx(vo);
  const auto lib = pass_library(args.plugins);
  vk::GpuGraphOptions go;
  go.compile = rg.copts;
  go.runtime = &rt;
  go.allow_bypass = args.allow_bypass;
  if (!args.no_skip) go.scene_facts = SceneFacts{scene::smoothest_roughness(rt.scene)};
  DeviceGraph dg = build_device_graph(ctx, args, reg, lib, go, rg, diags);
  std::cerr << diags.format();
  if (!dg.ok()) {
    std::cerr << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  for (const auto& sp : dg.get().skipped()) spdlog::info("skipped pass '{}': {}", sp.pass, sp.reason);
  vk::Runner runner(ctx);
  int rendered = 0;
  nlohmann::ordered_json conditional;
  std::vector<float> scales;
  std::string failure;
  nlohmann::ordered_json frames = render_frames(runner, args, rg.scale_path, dg, rendered, conditional, scales, failure);
  if (!failure.empty()) {
    std::cerr << "fg: --render-scale-path: " << failure << "\nfg: nothing was written to " << args.out << "\n";
    return kExitInvalid;
  }
  if (dg.live) rg.graph = dg.live->desc();
  vk::GpuGraph& gpu = dg.get();
  const auto last = static_cast<std::uint64_t>(rendered - 1);
  Staging stage(args.out);
  std::vector<std::string> written;  // staged paths
  bool ok = true;
  for (const auto& name : rg.graph.outputs) {
    if (std::find(rg.kept_only.begin(), rg.kept_only.end(), name) != rg.kept_only.end()) continue;
    auto r = gpu.read(name, last);
    if (!r) continue;
    crop_to_active(*r, gpu, name);
    const bool dumped = std::find(args.dumps.begin(), args.dumps.end(), name) != args.dumps.end();
    ok = write_resource(*r, stage.dir(), name, dumped, written, diags) && ok;
  }
  nlohmann::ordered_json ref_report;
  if (rg.ref.kind != Reference::Kind::none)
    ok = write_reference(ctx, lib, rg, rt, gpu, last, stage, written, ref_report, diags) && ok;
  std::vector<std::string> images;
  for (const auto& w : written) images.push_back(stage.final_path(w));
  auto report = run_report(args, ctx, rt, dg, rendered, std::move(frames), images, ref_report);
  // Per frame, the conditional passes (those writing cached resources): ran or skipped, and why.
  if (!conditional.empty()) report["conditional"] = std::move(conditional);
  // Under --render-scale-path, each frame's render scale.
  if (!scales.empty()) report["render_scales"] = scales;
  // Async compute: how the batches were submitted (on two queues where the device has a
  // compute-only queue family, else in plan order on one).
  if (dg.get().plan().queues.any())
    report["queues"] = {{"batches", dg.get().plan().queues.batches.size()},
                        {"semaphore_waits", dg.get().plan().queues.wait_count()},
                        {"batched", runner.last_frame_batched()},
                        {"two_queues", runner.last_frame_split()},
                        {"compute_family", ctx.has_compute_family() ? nlohmann::ordered_json(ctx.compute_queue_family())
                                                                    : nlohmann::ordered_json(nullptr)}};
  const std::string staged_report = stage.dir() + "/report.json";
  ok = ok &&
       io::write_text_file(staged_report, report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
                           diags) &&
       stage.commit(written, staged_report, diags);
  std::cerr << diags.format();
  if (!ok) {
    std::cerr << "fg: nothing was written to " << args.out << "\n";
    return kExitInvalid;
  }
  std::cout << "rendered " << rendered << " frame(s) of " << args.graph << " on " << ctx.device_name() << "\n";
  for (const auto& w : images) std::cout << "  " << w << "\n";
  std::cout << "  " << args.out << "/report.json\n";
  if (const auto errors = ctx.validation_counts().errors; errors > 0) {
    std::cerr << "fg: " << errors << " validation error(s)\n";
    return kExitInvalid;
  }
  return kExitOk;
}

}  // namespace

int run_graph(const RunArgs& args, const Registry& reg) {
  Diagnostics diags;
  RunGraph rg;
  if (const int rc = prepare_graph(args, reg, rg, diags); rc != kExitOk) return rc;
  scene::Runtime rt;
  load_runtime(args.scene, args.scene_root, args.scene_options, args.camera, rt, diags, rg.usage);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return rg.usage ? kExitUsage : kExitInvalid;
  }
  if (!outputs_writable(args, rg)) return kExitInvalid;
  try {
    return render_and_write(args, reg, rg, rt, diags);
  } catch (const vk::Error& e) {
    std::cerr << "fg: " << e.what() << "\n";
    return kExitInvalid;
  } catch (const vk::RegistrationError& e) {
    std::cerr << "fg: the pass library is built wrongly: " << e.what() << "\n";
    return kExitInvalid;
  }
}

}  // namespace fg::cli
