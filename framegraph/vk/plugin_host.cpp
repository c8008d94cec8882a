#include "framegraph/vk/plugin_host.hpp"

#include <dlfcn.h>

#include <cmath>
#include <cstring>
#include <set>

#include "framegraph/core/format.hpp"
#include "framegraph/plugin/fg_plugin.h"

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

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

// A C string a plugin wrote into a buffer of `n`, cut at the first NUL or at n.
std::string bounded(const char* buf, std::size_t n) { return std::string(buf, strnlen(buf, n)); }

// The plugin's declaration as a schema; problems that conversion itself meets (an unknown
// format, a bad enum default) go to `problems`.
PassType convert(const FgPassTypeDecl& d, std::vector<std::string>& problems) {
  PassType t;
  t.name = str(d.name);
  t.family = str(d.family);
  t.doc = str(d.doc);
  t.queue = Queue::compute;
  const std::string who = "type '" + t.name + "'";
  if (!d.create || !d.record || !d.destroy) problems.push_back(who + " lacks its create, record or destroy function");
  if (d.slot_count > 0 && !d.slots) problems.push_back(who + " declares slots but gives no array");
  if (d.param_count > 0 && !d.params) problems.push_back(who + " declares params but gives no array");
  if (d.slot_count > 64 || d.param_count > 256) problems.push_back(who + " declares too many slots or params");
  if (!problems.empty()) return t;
  for (std::uint32_t i = 0; i < d.slot_count; ++i) {
    const FgSlotDecl& sd = d.slots[i];
    SlotSchema s;
    s.name = str(sd.name);
    s.doc = str(sd.doc);
    const std::string what = who + ", slot '" + s.name + "'";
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
    for (std::uint32_t k = 0; sd.formats && k < sd.format_count && k < 32; ++k) {
      const auto f = parse_format(str(sd.formats[k]));
      if (!f || *f == Format::undefined)
        problems.push_back(what + ": unknown format '" + str(sd.formats[k]) + "'");
      else
        s.formats.push_back(*f);
    }
    if (sd.is_output) {
      const auto f = parse_format(str(sd.default_format));
      if (!f) problems.push_back(what + ": unknown default format '" + str(sd.default_format) + "'");
      s.default_format = f.value_or(Format::undefined);
      if (sd.history || sd.optional) problems.push_back(what + ": an output cannot be history or optional");
      t.outputs.push_back(std::move(s));
    } else {
      s.expects_prev = sd.history != 0;
      s.optional = sd.optional != 0;
      t.inputs.push_back(std::move(s));
    }
  }
  for (std::uint32_t i = 0; i < d.param_count; ++i) {
    const FgParamDecl& pd = d.params[i];
    const std::string name = str(pd.name), doc = str(pd.doc);
    const std::string what = who + ", param '" + name + "'";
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
        for (std::uint32_t k = 0; pd.choices && k < pd.choice_count && k < 64; ++k)
          choices.push_back(str(pd.choices[k]));
        p = param_enum(name, str(pd.default_choice), choices, doc);
        break;
      }
      default:
        problems.push_back(what + ": unknown type " + std::to_string(static_cast<int>(pd.type)));
        continue;
    }
    if (pd.has_range && (pd.type == FG_PARAM_INT || pd.type == FG_PARAM_FLOAT)) {
      p.min = pd.min;
      p.max = pd.max;
    }
    if (pd.sweep_count > 0 && !pd.sweep) problems.push_back(what + " declares a sweep but gives no array");
    if (pd.sweep && pd.sweep_count > 0) {
      std::vector<double> values(pd.sweep, pd.sweep + std::min<std::uint32_t>(pd.sweep_count, 64));
      if (pd.type == FG_PARAM_ENUM)
        for (double v : values)
          if (v < 0 || v >= static_cast<double>(p.choices.size()) || v != std::floor(v))
            problems.push_back(what + ": sweep index " + std::to_string(v) + " is not a choice");
      if (problems.empty()) p = quality_knob(p, values);
    }
    t.params.push_back(std::move(p));
  }
  return t;
}

VkImageLayout layout_of(Access a) {
  return a == Access::sampled ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_GENERAL;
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
      const BoundImage* img = rc.res.image(refs_[i], rc.frame.parity);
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
PassRoles roles(FgPluginRoles roles_of, const std::string& type) {
  FgPassRoles r{};
  PassRoles out;
  if (!roles_of(type.c_str(), &r)) return out;
  const auto text = [](const char* s) { return s ? bounded(s, 256) : std::string(); };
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
  auto p = std::make_unique<Plugin>();
  p->path = path;
  p->handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!p->handle) {
    const char* why = dlerror();
    diags.error(at, "cannot load the plugin: " + str(why),
                "check the path; a plugin is a shared library built against framegraph/plugin/fg_plugin.h");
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
    const std::string why = bounded(reason, sizeof reason);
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
    if (roles_of && own.empty()) t.roles = roles(roles_of, t.name);
    if (own.empty())
      for (auto& s : schema_problems(t)) own.push_back(std::move(s));
    if (own.empty() && (reg.find(t.name) || !names.insert(t.name).second))
      own.push_back(
          "type name '" + t.name + "' is taken" +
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
              const std::string why = bounded(error, sizeof error);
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
