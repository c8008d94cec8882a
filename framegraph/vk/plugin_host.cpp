#include "framegraph/vk/plugin_host.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "framegraph/core/format.hpp"
#include "framegraph/core/text.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/plugin/fg_plugin.h"
#include "framegraph/vk/plugin_file.hpp"

namespace fg::vk {

struct PluginHost::Plugin {
  std::string path;
  void* handle = nullptr;
  FgPluginTable table{};
  std::vector<PassType> types;               // converted schemas, in table order
  std::vector<const FgPassTypeDecl*> decls;  // the plugin's own, in the same order
  ~Plugin() {
    if (handle) dlclose(handle);
  }
};

namespace {

// A C string a plugin wrote into a buffer of `n`, cut at the first NUL or at n.
std::string bounded(const char* buf, std::size_t n) { return std::string(buf, strnlen(buf, n)); }

// What a plugin may declare. More is refused, never cut: the host cannot see past the count a
// plugin gives, so a count larger than its array would be read past the array's end.
constexpr std::uint32_t kMaxSlots = 64, kMaxParams = 256, kMaxFormats = 32, kMaxChoices = 64, kMaxSweep = 64;
constexpr std::size_t kMaxNameBytes = 128, kMaxDocBytes = 4096;

// Text a plugin wrote (its reasons and errors, its docs) made safe for a terminal and for JSON:
// control characters and bytes that are not UTF-8 become `\xNN`, and a line break a space.
std::string plugin_text(const char* s, std::size_t max_bytes) {
  if (!s) return {};
  std::string out = printable(bounded(s, max_bytes));
  for (char& c : out)
    if (c == '\n' || c == '\t') c = ' ';
  return out;
}

// A name a plugin gives (a type, family, slot, param, choice or format): graphs and messages use
// it as it is, so it must be printable text of a sane length; anything else refuses the plugin,
// quoted safely. The name returned is printable either way.
std::string name_of(const char* s, const std::string& what, std::vector<std::string>& problems) {
  if (!s) return {};
  const std::size_t n = strnlen(s, kMaxNameBytes + 1);
  std::string name(s, n);
  if (n > kMaxNameBytes) {
    problems.push_back(what + " " + quote(name) + " is longer than " + std::to_string(kMaxNameBytes) + " bytes");
    return printable(name.substr(0, kMaxNameBytes));
  }
  if (printable(name) != name || name.find_first_of("\n\t") != std::string::npos) {
    problems.push_back(what + " " + quote(name) + " holds control characters or bytes that are not UTF-8");
    return printable(name);
  }
  return name;
}

// One slot of a plugin's declaration, added to `t`.
void convert_slot(const FgSlotDecl& sd, const std::string& who, PassType& t, std::vector<std::string>& problems) {
  SlotSchema s;
  s.name = name_of(sd.name, who + ": the slot name", problems);
  s.doc = plugin_text(sd.doc, kMaxDocBytes);
  const std::string what = who + ", slot " + quote(s.name);
  switch (sd.access) {
    case FG_ACCESS_SAMPLED:
      s.access = Access::sampled;
      break;
    case FG_ACCESS_STORAGE_READ:
      s.access = Access::storage_read;
      break;
    case FG_ACCESS_STORAGE_WRITE:
      s.access = Access::storage_write;
      break;
    default:
      problems.push_back(what + ": unknown access " + std::to_string(static_cast<int>(sd.access)));
  }
  if (sd.is_output && s.access != Access::storage_write)
    problems.push_back(what + ": an output must be a storage write");
  if (!sd.is_output && s.access == Access::storage_write)
    problems.push_back(what + ": an input cannot be a storage write");
  if (sd.format_count > 0 && !sd.formats) problems.push_back(what + " declares formats but gives no array");
  if (sd.format_count > kMaxFormats)
    problems.push_back(what + " declares " + std::to_string(sd.format_count) + " formats, more than the " +
                       std::to_string(kMaxFormats) + " a slot may");
  for (std::uint32_t k = 0; sd.formats && k < sd.format_count && k < kMaxFormats; ++k) {
    const std::string name = name_of(sd.formats[k], what + ": the format", problems);
    const auto f = parse_format(name);
    if (!f || *f == Format::undefined)
      problems.push_back(what + ": unknown format " + quote(name));
    else
      s.formats.push_back(*f);
  }
  if (sd.is_output) {
    const std::string name = name_of(sd.default_format, what + ": the default format", problems);
    const auto f = parse_format(name);
    if (!f) problems.push_back(what + ": unknown default format " + quote(name));
    s.default_format = f.value_or(Format::undefined);
    if (sd.history || sd.optional) problems.push_back(what + ": an output cannot be history or optional");
    t.outputs.push_back(std::move(s));
  } else {
    s.expects_prev = sd.history != 0;
    s.optional = sd.optional != 0;
    t.inputs.push_back(std::move(s));
  }
}

// One param of a plugin's declaration, added to `t`.
void convert_param(const FgParamDecl& pd, const std::string& who, PassType& t, std::vector<std::string>& problems) {
  const std::string name = name_of(pd.name, who + ": the param name", problems);
  const std::string doc = plugin_text(pd.doc, kMaxDocBytes);
  const std::string what = who + ", param " + quote(name);
  ParamSchema p;
  const double def = pd.default_number;
  switch (pd.type) {
    case FG_PARAM_BOOL:
      p = param_bool(name, def != 0, doc);
      break;
    case FG_PARAM_INT:
      if (def != std::floor(def) || !std::isfinite(def)) problems.push_back(what + ": the default is not an integer");
      p = param_int(name, static_cast<std::int64_t>(std::isfinite(def) ? def : 0), 0, 0, doc);
      p.min.reset();
      p.max.reset();
      break;
    case FG_PARAM_FLOAT:
      p = param_float(name, def, 0, 0, doc);
      p.min.reset();
      p.max.reset();
      break;
    case FG_PARAM_ENUM: {
      std::vector<std::string> choices;
      if (pd.choice_count > 0 && !pd.choices) problems.push_back(what + " declares choices but gives no array");
      if (pd.choice_count > kMaxChoices)
        problems.push_back(what + " declares " + std::to_string(pd.choice_count) + " choices, more than the " +
                           std::to_string(kMaxChoices) + " an enum may");
      for (std::uint32_t k = 0; pd.choices && k < pd.choice_count && k < kMaxChoices; ++k)
        choices.push_back(name_of(pd.choices[k], what + ": the choice", problems));
      p = param_enum(name, name_of(pd.default_choice, what + ": the default choice", problems), choices, doc);
      break;
    }
    default:
      problems.push_back(what + ": unknown type " + std::to_string(static_cast<int>(pd.type)));
      return;
  }
  if (pd.has_range && (pd.type == FG_PARAM_INT || pd.type == FG_PARAM_FLOAT)) {
    p.min = pd.min;
    p.max = pd.max;
  }
  if (pd.sweep_count > 0 && !pd.sweep) problems.push_back(what + " declares a sweep but gives no array");
  if (pd.sweep_count > kMaxSweep)
    problems.push_back(what + " declares " + std::to_string(pd.sweep_count) + " sweep values, more than the " +
                       std::to_string(kMaxSweep) + " a quality knob may");
  if (pd.sweep && pd.sweep_count > 0 && pd.sweep_count <= kMaxSweep) {
    std::vector<double> values(pd.sweep, pd.sweep + pd.sweep_count);
    if (pd.type == FG_PARAM_ENUM)
      for (double v : values)
        if (v < 0 || v >= static_cast<double>(p.choices.size()) || v != std::floor(v))
          problems.push_back(what + ": sweep index " + std::to_string(v) + " is not a choice");
    if (problems.empty()) p = quality_knob(p, values);
  }
  t.params.push_back(std::move(p));
}

// The plugin's declaration as a schema; problems that conversion itself meets (an unknown
// format, a bad enum default, a name that is not printable, a count over its limit) go to
// `problems`.
PassType convert(const FgPassTypeDecl& d, std::vector<std::string>& problems) {
  PassType t;
  t.name = name_of(d.name, "a type's name", problems);
  const std::string who = "type " + quote(t.name);
  t.family = name_of(d.family, who + ": the family", problems);
  t.doc = plugin_text(d.doc, kMaxDocBytes);
  t.queue = Queue::compute;
  if (!d.create || !d.record || !d.destroy) problems.push_back(who + " lacks its create, record or destroy function");
  if (d.slot_count > 0 && !d.slots) problems.push_back(who + " declares slots but gives no array");
  if (d.param_count > 0 && !d.params) problems.push_back(who + " declares params but gives no array");
  if (d.slot_count > kMaxSlots)
    problems.push_back(who + " declares " + std::to_string(d.slot_count) + " slots, more than the " +
                       std::to_string(kMaxSlots) + " a type may");
  if (d.param_count > kMaxParams)
    problems.push_back(who + " declares " + std::to_string(d.param_count) + " params, more than the " +
                       std::to_string(kMaxParams) + " a type may");
  if (!problems.empty()) return t;
  for (std::uint32_t i = 0; i < d.slot_count; ++i) convert_slot(d.slots[i], who, t, problems);
  for (std::uint32_t i = 0; i < d.param_count; ++i) convert_param(d.params[i], who, t, problems);
  return t;
}

VkImageLayout layout_of(Access a) {
  return a == Access::sampled ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_GENERAL;
}

// fg::View in the ABI's terms (fg_plugin.h): the same fields in the same order.
FgView c_view(const View& v) {
  FgView c{};
  c.struct_size = sizeof(FgView);
  std::copy(v.view.begin(), v.view.end(), c.view);
  std::copy(v.proj.begin(), v.proj.end(), c.proj);
  std::copy(v.prev_view.begin(), v.prev_view.end(), c.prev_view);
  std::copy(v.prev_proj.begin(), v.prev_proj.end(), c.prev_proj);
  std::copy(v.jitter_px.begin(), v.jitter_px.end(), c.jitter_px);
  std::copy(v.prev_jitter_px.begin(), v.prev_jitter_px.end(), c.prev_jitter_px);
  std::copy(v.eye.begin(), v.eye.end(), c.eye);
  std::copy(v.prev_eye.begin(), v.prev_eye.end(), c.prev_eye);
  c.near_plane = v.near;
  c.far_plane = v.far;
  c.width = v.size.width;
  c.height = v.size.height;
  c.depth_direction = v.depth.direction == DepthDirection::reverse ? FG_DEPTH_REVERSE : FG_DEPTH_FORWARD;
  c.depth_range = v.depth.range == DepthRange::zero_to_one ? FG_DEPTH_ZERO_TO_ONE : FG_DEPTH_MINUS_ONE_TO_ONE;
  c.motion_units = v.motion.units == MotionUnits::pixels ? FG_MOTION_PIXELS : FG_MOTION_UV;
  c.motion_direction = v.motion.direction == MotionDirection::current_to_previous ? FG_MOTION_CURRENT_TO_PREVIOUS
                                                                                   : FG_MOTION_PREVIOUS_TO_CURRENT;
  c.motion_scale[0] = v.motion.scale[0];
  c.motion_scale[1] = v.motion.scale[1];
  return c;
}

// One pass of a plugin type: the plugin's instance, and what its record needs each frame.
class PluginPass final : public PassImpl {
 public:
  PluginPass(const FgPassTypeDecl& decl, void* instance, std::vector<SlotRef> refs, std::vector<FgImage> images,
             std::vector<FgParamValue> params)
      : decl_(decl),
        instance_(instance),
        refs_(std::move(refs)),
        images_(std::move(images)),
        params_(std::move(params)) {}
  ~PluginPass() override {
    if (instance_) decl_.destroy(instance_);
  }
  void record(RecordContext& rc) override {
    for (std::size_t i = 0; i < refs_.size(); ++i) {
      if (!refs_[i].bound()) continue;
      const BoundImage* img = rc.res.image(refs_[i], rc.frame.phase);
      if (!img) continue;
      images_[i].image = img->image;
      images_[i].view = img->view;
      images_[i].history_valid = rc.res.history_valid(refs_[i], rc.frame) ? 1 : 0;
    }
    FgRecordInfo info{};
    info.cmd = rc.cmd;
    info.frame_index = rc.frame.index;
    info.images = images_.data();
    info.image_count = static_cast<std::uint32_t>(images_.size());
    info.params = params_.data();
    info.param_count = static_cast<std::uint32_t>(params_.size());
    FgView view{};
    if (const View* v = rc.view()) {
      view = c_view(*v);
      info.view = &view;
    }
    decl_.record(instance_, &info);
  }

 private:
  const FgPassTypeDecl& decl_;
  void* instance_;
  std::vector<SlotRef> refs_;
  std::vector<FgImage> images_;
  std::vector<FgParamValue> params_;  // names and choices point into the plugin's static tables
};

}  // namespace

PluginHost::PluginHost() = default;
PluginHost::~PluginHost() = default;

namespace {

// A type's roles as the plugin's fg_plugin_roles gives them (schema_problems checks the names).
// The lens role from the float params the plugin names (FgPassRoles::lens_*): empty when it names
// no focus distance and f-number; a problem in `problems` when a name is not a float param.
std::function<scene::ThinLens(const Params&)> lens_role(const FgPassRoles& r, const PassType& type,
                                                        std::vector<std::string>& problems) {
  const auto text = [](const char* s) { return plugin_text(s, kMaxNameBytes); };
  const std::string focus = text(r.lens_focus_distance), f_number = text(r.lens_f_number);
  const std::string focal = text(r.lens_focal_length), sensor = text(r.lens_sensor_width),
                    coc = text(r.lens_max_coc);
  if (focus.empty() && f_number.empty() && focal.empty() && sensor.empty() && coc.empty()) return {};
  if (focus.empty() || f_number.empty()) {
    problems.push_back("role lens: it needs both lens_focus_distance and lens_f_number");
    return {};
  }
  for (const auto& [field, name] : {std::pair<const char*, const std::string&>{"lens_focus_distance", focus},
                                    {"lens_f_number", f_number},
                                    {"lens_focal_length", focal},
                                    {"lens_sensor_width", sensor},
                                    {"lens_max_coc", coc}}) {
    if (name.empty()) continue;
    const ParamSchema* p = type.param(name);
    if (!p || p->type != ParamType::number)
      problems.push_back("role lens: " + std::string(field) + " names " + quote(name) + ", which is not a float param of " +
                         quote(type.name));
  }
  if (!problems.empty()) return {};
  return [focus, f_number, focal, sensor, coc](const Params& p) {
    const scene::ThinLens plain;
    scene::ThinLens l;
    l.focus_m = p.as_double(focus);
    l.f_number = p.as_double(f_number);
    l.focal_m = focal.empty() ? plain.focal_m : p.as_double(focal) / 1000.0;
    l.sensor_m = sensor.empty() ? plain.sensor_m : p.as_double(sensor) / 1000.0;
    l.max_coc_px = coc.empty() ? plain.max_coc_px : p.as_double(coc);
    return l;
  };
}

PassRoles roles(FgPluginRoles roles_of, const PassType& type, std::vector<std::string>& problems) {
  FgPassRoles r{};
  PassRoles out;
  if (!roles_of(type.name.c_str(), &r)) return out;
  out.lens = lens_role(r, type, problems);
  const auto text = [](const char* s) { return plugin_text(s, kMaxNameBytes); };
  out.scene_color = text(r.scene_color);
  out.scene_depth = text(r.scene_depth);
  out.scene_normal = text(r.scene_normal);
  out.display = text(r.display);
  out.estimate_from = text(r.estimate_from);
  out.estimate_to = text(r.estimate_to);
  out.temporal = r.temporal != 0;
  out.reflection = text(r.reflection);
  out.reflection_normal = text(r.reflection_normal);
  out.reflection_fade = text(r.reflection_fade);
  return out;
}

}  // namespace

bool PluginHost::load(const std::string& path, Registry& reg, Diagnostics& diags) {
  const SourceLoc at{path, 0, 0};
  const std::string kind = "a plugin is a shared library built against framegraph/plugin/fg_plugin.h";
  if (const std::string why = plugin_file_problem(path); !why.empty()) {
    const bool missing = why.rfind("file not found", 0) == 0;
    diags.error(at, "cannot load the plugin: " + why,
                missing ? "check the path (a relative one is the working directory's); " + kind
                        : "give the path of a whole shared library for this machine (built with -shared), built "
                          "against framegraph/plugin/fg_plugin.h; build or copy it again");
    return false;
  }
  // dlopen searches LD_LIBRARY_PATH and the system's folders for a name without a slash: an
  // absolute path makes it open the file that was checked, and only that.
  std::error_code ec;
  const std::string open_path = std::filesystem::absolute(path, ec).string();
  if (ec || open_path.find('/') == std::string::npos) {
    diags.error(at, "cannot load the plugin: its absolute path is unknown (" + ec.message() + ")", kind);
    return false;
  }
  auto p = std::make_unique<Plugin>();
  p->path = path;
  p->handle = dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!p->handle) {
    diags.error(at, "cannot load the plugin: " + plugin_text(dlerror(), 1024), "check the path; " + kind);
    return false;
  }
  dlerror();
  void* sym = dlsym(p->handle, FG_PLUGIN_ENTRY_NAME);
  if (!sym) {
    diags.error(at, std::string("the library has no '") + FG_PLUGIN_ENTRY_NAME + "' entry point",
                "a plugin exports `int fg_plugin_entry(uint32_t, FgPluginTable*, char*, size_t)` with C linkage");
    return false;
  }
  FgPluginEntry entry = nullptr;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof(entry));
  char reason[512] = {0};
  if (!entry(FG_PLUGIN_ABI_VERSION, &p->table, reason, sizeof reason)) {
    const std::string why = plugin_text(reason, sizeof reason);
    diags.error(at,
                "the plugin refused this host (plugin ABI version " + std::to_string(FG_PLUGIN_ABI_VERSION) +
                    "): " + (why.empty() ? std::string("it gave no reason") : why),
                "rebuild the plugin against this framegraph's fg_plugin.h");
    return false;
  }
  if (p->table.abi_version != FG_PLUGIN_ABI_VERSION) {
    diags.error(at,
                "the plugin was built for plugin ABI version " + std::to_string(p->table.abi_version) +
                    ", and this host speaks version " + std::to_string(FG_PLUGIN_ABI_VERSION),
                "rebuild the plugin against this framegraph's fg_plugin.h");
    return false;
  }
  if (p->table.type_count == 0 || !p->table.types || p->table.type_count > 1024) {
    diags.error(at, "the plugin declares no pass types", "fill FgPluginTable::types");
    return false;
  }
  std::vector<std::string> problems;
  std::set<std::string> names;
  FgPluginRoles roles_of = nullptr;  // optional
  if (void* r = dlsym(p->handle, FG_PLUGIN_ROLES_NAME)) {
    static_assert(sizeof(roles_of) == sizeof(r));
    std::memcpy(&roles_of, &r, sizeof(roles_of));
  }
  for (std::uint32_t i = 0; i < p->table.type_count; ++i) {
    const FgPassTypeDecl& d = p->table.types[i];
    std::vector<std::string> own;
    PassType t = convert(d, own);
    if (roles_of && own.empty()) t.roles = roles(roles_of, t, own);
    if (own.empty())
      for (auto& s : schema_problems(t)) own.push_back(std::move(s));
    if (own.empty() && (reg.find(t.name) || !names.insert(t.name).second))
      own.push_back(
          "type name " + quote(t.name) + " is taken" +
          (reg.find(t.name)
               ? " (by " + (source_of(t.name).empty() ? std::string("a built-in type") : source_of(t.name)) + ")"
               : ""));
    for (auto& s : own) problems.push_back(std::move(s));
    p->types.push_back(std::move(t));
    p->decls.push_back(&d);
  }
  if (!problems.empty()) {
    for (const auto& s : problems)
      diags.error(at, "the plugin's schema is malformed: " + s, "fix the plugin's FgPassTypeDecl table");
    return false;
  }
  for (const auto& t : p->types) reg.add(t);
  plugins_.push_back(std::move(p));
  return true;
}

void PluginHost::add_to(PassLibrary& lib) const {
  for (const auto& p : plugins_)
    for (std::size_t i = 0; i < p->types.size(); ++i) {
      const PassType& type = p->types[i];
      const FgPassTypeDecl* decl = p->decls[i];
      lib.add_schema(type);
      std::vector<EnumMap> enums;
      for (const auto& ps : type.params)
        if (ps.type == ParamType::enumeration) {
          EnumMap m{ps.name, {}};
          for (std::size_t k = 0; k < ps.choices.size(); ++k)
            m.values.push_back({ps.choices[k], static_cast<std::int32_t>(k)});
          enums.push_back(std::move(m));
        }
      const std::string path = p->path;
      lib.add(
          type.name,
          [decl, path](CreateContext& cc) -> std::unique_ptr<PassImpl> {
            std::vector<SlotRef> refs;
            std::vector<FgImage> images;
            for (std::uint32_t k = 0; k < decl->slot_count; ++k) {
              const FgSlotDecl& sd = decl->slots[k];
              SlotRef ref =
                  sd.is_output ? cc.output(sd.name) : (sd.optional ? cc.optional_input(sd.name) : cc.input(sd.name));
              FgImage img{};
              img.slot = sd.name;
              img.is_output = sd.is_output;
              if (ref.bound()) {
                const BoundImage& b = cc.image(ref);
                img.bound = 1;
                img.image = b.image;
                img.view = b.view;
                img.format = b.format;
                img.width = b.extent.width;
                img.height = b.extent.height;
                img.layout = layout_of(sd.access == FG_ACCESS_SAMPLED        ? Access::sampled
                                       : sd.access == FG_ACCESS_STORAGE_READ ? Access::storage_read
                                                                             : Access::storage_write);
                img.history_valid = 1;
              }
              refs.push_back(ref);
              images.push_back(img);
            }
            std::vector<FgParamValue> params;
            for (std::uint32_t k = 0; k < decl->param_count; ++k) {
              const FgParamDecl& pd = decl->params[k];
              FgParamValue v{};
              v.name = pd.name;
              v.type = pd.type;
              switch (pd.type) {
                case FG_PARAM_BOOL:
                  v.number = cc.params.as_bool(pd.name) ? 1.0 : 0.0;
                  break;
                case FG_PARAM_INT:
                  v.number = static_cast<double>(cc.params.as_int(pd.name));
                  break;
                case FG_PARAM_FLOAT:
                  v.number = cc.params.as_double(pd.name);
                  break;
                case FG_PARAM_ENUM: {
                  // The plugin's own choice string (static storage), found by index.
                  const std::size_t idx = cc.params.enum_index(pd.name);
                  v.choice = idx < pd.choice_count ? pd.choices[idx] : "";
                  v.number = static_cast<double>(idx);
                  break;
                }
              }
              params.push_back(v);
            }
            FgCreateInfo info{};
            info.abi_version = FG_PLUGIN_ABI_VERSION;
            info.instance = cc.ctx.instance();
            info.physical_device = cc.ctx.physical();
            info.device = cc.ctx.device();
            info.get_instance_proc_addr = vkGetInstanceProcAddr;
            info.get_device_proc_addr = vkGetDeviceProcAddr;
            info.pass_name = cc.pass.name.c_str();
            info.images = images.data();
            info.image_count = static_cast<std::uint32_t>(images.size());
            info.params = params.data();
            info.param_count = static_cast<std::uint32_t>(params.size());
            char error[512] = {0};
            void* instance = decl->create(&info, error, sizeof error);
            if (!instance) {
              const std::string why = plugin_text(error, sizeof error);
              throw PassCreateError(
                  "pass '" + cc.pass.name + "' (type '" + cc.pass.type + "' from the plugin " + path +
                      ") could not be created: " + (why.empty() ? std::string("no reason given") : why),
                  "check the pass's params and the formats bound to its slots");
            }
            return std::make_unique<PluginPass>(*decl, instance, std::move(refs), std::move(images), std::move(params));
          },
          std::move(enums));
    }
}

std::vector<std::string> PluginHost::type_names() const {
  std::vector<std::string> out;
  for (const auto& p : plugins_)
    for (const auto& t : p->types) out.push_back(t.name);
  return out;
}

std::string PluginHost::source_of(const std::string& type) const {
  for (const auto& p : plugins_)
    for (const auto& t : p->types)
      if (t.name == type) return p->path;
  return "";
}

}  // namespace fg::vk
