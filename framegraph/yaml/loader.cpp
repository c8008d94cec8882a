#include "framegraph/yaml/loader.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/compile.hpp"
#include "framegraph/core/read.hpp"
#include "framegraph/core/text.hpp"
#include "framegraph/yaml/tree.hpp"

namespace fg::yaml {
namespace {

using detail::Node;

ReadLimit graph_read_limit(const LoadLimits& limits) {
  return {limits.max_file_bytes, "pipeline file", "a pipeline is a few kilobytes; is this the right file?"};
}

struct Loader {
  const Registry& reg;
  Diagnostics& d;
  std::string file;

  void error(const Node& n, const std::string& msg, const std::string& hint) { d.error(n.loc, msg, hint); }

  // Unknown keys in a map with a fixed set of keys.
  void check_keys(const Node& map, const std::vector<std::string>& valid, const std::string& what) {
    for (const auto& [k, v] : map.entries) {
      if (!k->is_scalar()) {
        error(*k, "keys of " + what + " must be plain names", "write `key: value`");
        continue;
      }
      if (std::find(valid.begin(), valid.end(), k->value) == valid.end())
        error(*k, "unknown key " + quote(k->value) + " in " + what, suggest(k->value, valid, "keys"));
    }
  }

  bool expect_map(const Node* n, const std::string& what) {
    if (n && n->is_map()) return true;
    if (n) error(*n, what + " must be a map", "write it as `key: value` lines or `{ key: value }`");
    return false;
  }

  std::optional<std::string> string_of(const Node& n, const std::string& what) {
    if (n.is_scalar()) return n.value;
    error(n, what + " must be a string", "write a plain name");
    return std::nullopt;
  }

  // `max`: the largest value the caller takes, named when the number is beyond what an int64 holds.
  std::optional<std::int64_t> int_of(const Node& n, const std::string& what,
                                     std::int64_t max = std::numeric_limits<std::int64_t>::max()) {
    if (n.is_scalar() && !n.quoted) {
      std::int64_t x = 0;
      const char* b = n.value.data();
      const char* e = b + n.value.size();
      auto [p, ec] = std::from_chars(b, e, x);
      if (ec == std::errc() && p == e) return x;
      if (ec == std::errc::result_out_of_range && p == e) {
        if (n.value.front() == '-')
          error(n, what + " " + quote(n.value) + " is out of range: it is far below zero", "write a positive number");
        else
          error(n, what + " " + quote(n.value) + " is out of range: the limit is " + std::to_string(max),
                "write a whole number of at most " + std::to_string(max));
        return std::nullopt;
      }
    }
    error(n, what + " must be an integer, got " + (n.is_scalar() ? quote(n.value) : std::string("a collection")),
          "write a whole number");
    return std::nullopt;
  }

  std::optional<double> number_of(const Node& n, const std::string& what) {
    if (n.is_scalar() && !n.quoted) {
      double x = 0;
      const char* b = n.value.data();
      const char* e = b + n.value.size();
      auto [p, ec] = std::from_chars(b, e, x);
      if (ec == std::errc() && p == e && std::isfinite(x)) return x;
    }
    error(n, what + " must be a number, got " + (n.is_scalar() ? quote(n.value) : std::string("a collection")),
          "write a number such as 0.5");
    return std::nullopt;
  }

  std::optional<bool> bool_of(const Node& n, const std::string& what) {
    if (n.is_scalar() && !n.quoted) {
      if (n.value == "true") return true;
      if (n.value == "false") return false;
    }
    error(n, what + " must be true or false", "write true or false");
    return std::nullopt;
  }

  // `[w, h]` of positive integers.
  std::optional<Extent2D> extent_of(const Node& n, const std::string& what) {
    if (!n.is_sequence() || n.items.size() != 2) {
      error(n, what + " must be [width, height]", "for example [1920, 1080]");
      return std::nullopt;
    }
    auto w = int_of(*n.items[0], what + " width", 65535);
    auto h = int_of(*n.items[1], what + " height", 65535);
    if (!w || !h) return std::nullopt;
    if (*w <= 0 || *h <= 0 || *w > 65535 || *h > 65535) {
      error(n,
            what + " must be positive and at most 65535, got [" + std::to_string(*w) + ", " + std::to_string(*h) + "]",
            "for example [1920, 1080]");
      return std::nullopt;
    }
    return Extent2D{static_cast<std::uint32_t>(*w), static_cast<std::uint32_t>(*h)};
  }

  // Param values are typed from the YAML scalar; the registry coerces them to the schema type.
  std::optional<ParamValue> param_of(const Node& n) {
    ParamValue v;
    v.loc = n.loc;
    if (n.is_sequence()) {
      std::vector<double> xs;
      for (const auto& i : n.items) {
        auto x = number_of(*i, "a vector component");
        if (!x) return std::nullopt;
        xs.push_back(*x);
      }
      v.value = xs;
      return v;
    }
    if (!n.is_scalar()) {
      error(n, "a param value must be a scalar or a list of numbers", "write `name: value`");
      return std::nullopt;
    }
    v.value = param_from_text(n.value, n.quoted).value;
    return v;
  }

  // `name`, `name@prev` or `name@prevK`: the name and how many frames back (0, 1, K).
  static std::pair<std::string, std::uint8_t> split_ref(const std::string& s) {
    const HistoryRef ref = split_history_ref(s);
    return {std::string(ref.name), static_cast<std::uint8_t>(ref.frames)};
  }

  void load_resource(GraphBuilder& b, const Node& key, const Node& val) {
    const std::string name = key.value;
    const std::string what = "resource '" + name + "'";
    if (val.is_scalar()) {  // `hdr: rgba16f` shorthand
      auto f = parse_format(val.value);
      if (!f) error(val, "unknown format " + quote(val.value) + " for " + what, format_hint(val.value));
      auto r = b.texture(name, f.value_or(Format::undefined)).at(key.loc);
      if (!f) r.reported();
      return;
    }
    if (!expect_map(&val, what)) return;
    check_keys(val,
               {"kind", "format", "scale", "extent", "relative_to", "resolution", "mips", "layers", "cube", "size", "history",
                "first_frame",
                "imported", "exported", "entry_layout", "exit_layout", "keep_contents", "cached", "update"},
               what);
    ResourceKind kind = ResourceKind::texture;
    if (const Node* k = val.get("kind")) {
      if (k->is_scalar() && k->value == "buffer")
        kind = ResourceKind::buffer;
      else if (!(k->is_scalar() && k->value == "texture"))
        error(*k, "kind must be texture or buffer", "write `kind: texture` or `kind: buffer`");
    }
    Format format = Format::undefined;
    bool format_reported = false;
    if (const Node* f = val.get("format")) {
      format_reported = true;
      if (auto s = string_of(*f, "format")) {
        if (auto pf = parse_format(*s)) {
          format = *pf;
          format_reported = false;
        } else {
          error(*f, "unknown format " + quote(*s) + " for " + what, format_hint(*s));
        }
      }
    } else if (kind == ResourceKind::texture) {
      error(val, what + " has no format", "add `format:`, for example `format: rgba16f`");
      format_reported = true;
    }
    std::uint64_t bytes = 0;
    if (const Node* s = val.get("size")) {
      if (kind != ResourceKind::buffer)
        error(*s, "`size` is for buffers; " + what + " is a texture", "use `extent: [w, h]` or `scale:` for textures");
      else if (auto x = int_of(*s, "buffer size", static_cast<std::int64_t>(kMaxResourceBytes))) {
        if (*x <= 0)
          error(*s, "buffer size must be positive", "give the size in bytes");
        else if (static_cast<std::uint64_t>(*x) > kMaxResourceBytes)
          error(*s, "buffer size " + std::to_string(*x) + " is beyond the limit of " + std::to_string(kMaxResourceBytes) +
                        " bytes (1 TiB)",
                "split the buffer or make it smaller");
        else
          bytes = static_cast<std::uint64_t>(*x);
      }
    } else if (kind == ResourceKind::buffer) {
      error(val, "buffer '" + name + "' has no size", "add `size:` in bytes");
    }
    auto r = kind == ResourceKind::texture ? b.texture(name, format) : b.buffer(name, bytes == 0 ? 1 : bytes);
    r.at(key.loc);
    if (format_reported) r.reported();
    const Node* extent = val.get("extent");
    const Node* scale = val.get("scale");
    const Node* rel = val.get("relative_to");
    if (extent && (scale || rel))
      error(*extent, what + " has both `extent` and `scale`", "an extent is absolute; a scale is relative: keep one");
    if (extent) {
      if (auto e = extent_of(*extent, what + " extent")) r.extent(e->width, e->height);
    } else {
      float sx = 1, sy = 1;
      if (scale) {
        if (scale->is_sequence() && scale->items.size() == 2) {
          auto x = number_of(*scale->items[0], "scale x");
          auto y = number_of(*scale->items[1], "scale y");
          if (x && y) sx = static_cast<float>(*x), sy = static_cast<float>(*y);
        } else if (auto x = number_of(*scale, "scale")) {
          sx = sy = static_cast<float>(*x);
        }
        if (!(sx > 0 && sy > 0)) error(*scale, "scale of " + what + " must be positive", "for example `scale: 0.5`");
      }
      const Node* res = val.get("resolution");
      bool render = false;
      if (res) {
        if (res->is_scalar() && (res->value == "render" || res->value == "display"))
          render = res->value == "render";
        else
          error(*res, "resolution of " + what + " must be `render` or `display`",
                "`resolution: render` sizes it from the render size (the display size times `render_scale`)");
        if (rel)
          error(*res, what + " has both `relative_to` and `resolution`",
                "a resource relative to another has that one's resolution: keep one");
      }
      if (rel) {
        if (auto s = string_of(*rel, "relative_to")) r.scale_of(*s, sx);
        r.scale(sx, sy);
      } else if (render) {
        r.render_scale(1.0f).scale(sx, sy);
      } else {
        r.scale(sx, sy);
      }
    }
    if (extent && val.get("resolution"))
      error(*val.get("resolution"), what + " has both `extent` and `resolution`",
            "an absolute extent follows neither size: keep one");
    if (const Node* m = val.get("mips")) {
      if (m->is_scalar() && m->value == "full")
        r.mips(0);
      else if (auto x = int_of(*m, "mips", 16)) {
        if (*x < 1 || *x > 16)
          error(*m, "mips must be 1..16 or `full`", "use `mips: full` for the whole chain");
        else
          r.mips(static_cast<std::uint32_t>(*x));
      }
    }
    if (const Node* cb = val.get("cube")) {  // before `layers`, so a contrary count is reported
      if (auto x = bool_of(*cb, "cube"); x && *x) r.cube();
    }
    if (const Node* l = val.get("layers")) {
      if (auto x = int_of(*l, "layers", 2048)) {
        if (*x < 1 || *x > 2048)
          error(*l, "layers must be 1..2048", "use `layers: 1` for a plain 2D texture");
        else
          r.layers(static_cast<std::uint32_t>(*x));
      }
    }
    if (const Node* h = val.get("history")) {
      if (auto x = bool_of(*h, "history"); x && *x) r.history(FirstFrame::invalid);
    }
    if (const Node* ff = val.get("first_frame")) {
      if (!val.get("history")) error(*ff, "`first_frame` applies to history resources only", "add `history: true`");
      if (ff->is_scalar() && ff->value == "clear")
        r.history(FirstFrame::clear);
      else if (ff->is_scalar() && ff->value == "invalid")
        r.history(FirstFrame::invalid);
      else
        error(*ff, "first_frame must be clear or invalid",
              "clear: zeroed before the first read; invalid: the reader resets");
    }
    const ExternalState any_write{Layout::undefined, kStageAllCommands, kAccessMemoryWrite};
    const ExternalState any_read{Layout::undefined, kStageAllCommands, kAccessMemoryRead | kAccessMemoryWrite};
    ExternalState entry = any_write, exit = {};
    if (const Node* el = val.get("entry_layout")) {
      if (auto l = layout_of(*el)) entry.layout = *l;
    }
    if (const Node* xl = val.get("exit_layout")) {
      if (auto l = layout_of(*xl)) {
        exit = any_read;
        exit.layout = *l;
      }
    }
    bool keep = true;
    if (const Node* k = val.get("keep_contents")) {
      if (auto x = bool_of(*k, "keep_contents")) keep = *x;
    }
    if (const Node* i = val.get("imported")) {
      if (auto x = bool_of(*i, "imported"); x && *x) r.imported(entry, exit, keep);
    }
    if (const Node* e = val.get("exported")) {
      if (auto x = bool_of(*e, "exported"); x && *x) r.exported(exit);
    }
    load_cached(r, val, what);
  }

  // `cached: true`, with `update: on_change` (the default), `update: once` or `update: { every: N }`.
  void load_cached(ResourceBuilder& r, const Node& val, const std::string& what) {
    const Node* c = val.get("cached");
    const Node* u = val.get("update");
    bool cached = false;
    if (c)
      if (auto x = bool_of(*c, "cached")) cached = *x;
    if (u && !cached) {
      error(*u, "`update` applies to cached resources only, and " + what + " is not cached", "add `cached: true`");
      return;
    }
    if (!cached) return;
    constexpr const char* kUpdateHint =
        "write `update: on_change` (rewritten when invalidated), `update: once` or `update: { every: N }`";
    CacheUpdate update = CacheUpdate::on_change;
    std::uint32_t every = 0;
    if (u && u->is_scalar() && u->value == "once") {
      update = CacheUpdate::once;
    } else if (u && u->is_map()) {
      check_keys(*u, {"every"}, "the update of " + what);
      if (const Node* n = u->get("every")) {
        if (auto x = int_of(*n, "update period", 1000000)) {
          if (*x < 1 || *x > 1000000)
            error(*n, "the update period of " + what + " must be 1..1000000 frames", "for example `update: { every: 8 }`");
          else
            update = CacheUpdate::every, every = static_cast<std::uint32_t>(*x);
        }
      } else {
        error(*u, "the update of " + what + " has no `every`", kUpdateHint);
      }
    } else if (u && !(u->is_scalar() && u->value == "on_change")) {
      error(*u, "unknown update " + quote(u->is_scalar() ? u->value : std::string()) + " for " + what, kUpdateHint);
    }
    r.cached(update, every);
  }

  std::optional<Layout> layout_of(const Node& n) {
    if (n.is_scalar())
      if (auto l = parse_layout(n.value); l && *l != Layout::none) return l;
    error(n, "unknown layout " + quote(n.is_scalar() ? n.value : std::string()),
          "layouts: undefined, general, color_attachment, depth_attachment, depth_read_only, shader_read_only, "
          "transfer_src, transfer_dst, present_src");
    return std::nullopt;
  }

  static std::string format_hint(const std::string& s) {
    std::vector<std::string> names;
    for (auto f : all_formats()) names.emplace_back(to_string(f));
    return suggest(s, names, "formats");
  }

  std::vector<SlotBinding> bindings_of(const Node& map, const std::string& what) {
    std::vector<SlotBinding> out;
    for (const auto& [k, v] : map.entries) {
      if (!k->is_scalar() || !v->is_scalar()) {
        error(*k, what + " bind a slot name to a resource name", "write `slot: resource` or `slot: resource@prev`");
        continue;
      }
      auto [res, prev] = split_ref(v->value);
      out.push_back({k->value, res, prev, v->loc, k->loc});
    }
    return out;
  }

  // Abstract passes: `reads: { res: access }`, with `storage`, `depth` and `transfer` short forms.
  void abstract_accesses(PassBuilder& p, const Node& map, bool writes) {
    for (const auto& [k, v] : map.entries) {
      if (!k->is_scalar() || !v->is_scalar()) {
        error(*k, std::string(writes ? "writes" : "reads") + " map a resource to an access",
              "write `resource: access`");
        continue;
      }
      std::string a = v->value;
      if (a == "storage")
        a = writes ? "storage_write" : "storage_read";
      else if (a == "depth")
        a = writes ? "depth_write" : "depth_read";
      else if (a == "transfer")
        a = writes ? "transfer_dst" : "transfer_src";
      auto access = parse_access(a);
      if (!access) {
        error(
            *v, "unknown access " + quote(v->value),
            writes
                ? "writes take storage (storage_write), color, depth (depth_write) or transfer (transfer_dst)"
                : "reads take sampled, storage (storage_read), depth (depth_read), transfer (transfer_src) or present");
        continue;
      }
      auto [res, prev] = split_ref(k->value);
      if (writes && prev) {
        error(*k, "cannot write '" + k->value + "'", "last frame's copy is read-only; write '" + res + "' instead");
        continue;
      }
      if (writes)
        p.write(res, *access).access_at(k->loc);
      else if (prev)
        p.read_prev(res, prev, *access).access_at(k->loc);
      else
        p.read(res, *access).access_at(k->loc);
    }
  }

  void load_pass(GraphBuilder& b, const Node& n, std::size_t index) {
    const std::string fallback = "passes[" + std::to_string(index) + "]";
    if (!expect_map(&n, fallback)) return;
    check_keys(n, {"name", "type", "params", "inputs", "outputs", "reads", "writes", "queue", "side_effect"}, "a pass");
    std::string name;
    if (const Node* nm = n.get("name")) {
      if (auto s = string_of(*nm, "a pass name")) name = *s;
    } else {
      error(n, fallback + " has no name", "add `name:`");
      return;
    }
    const Node* type = n.get("type");
    const Node* params = n.get("params");
    const Node* inputs = n.get("inputs");
    const Node* outputs = n.get("outputs");
    const Node* reads = n.get("reads");
    const Node* writes = n.get("writes");
    std::optional<Queue> queue;
    if (const Node* q = n.get("queue")) {
      if (q->is_scalar()) queue = parse_queue(q->value);
      if (!queue) error(*q, "queue must be graphics, compute or transfer", "abstract passes default to compute");
    }
    bool side_effect = false;
    if (const Node* s = n.get("side_effect")) side_effect = bool_of(*s, "side_effect").value_or(false);

    if (!type) {
      for (const Node* x : {params, inputs, outputs})
        if (x)
          error(*x, "pass '" + name + "' has no type, so it cannot take params, inputs or outputs",
                "give it a `type:` (see `fg passes`), or declare accesses with `reads:` and `writes:`");
      auto p = b.pass(name).at(n.loc).side_effect(side_effect);
      if (reads && expect_map(reads, "reads")) abstract_accesses(p, *reads, false);
      if (writes && expect_map(writes, "writes")) abstract_accesses(p, *writes, true);
      // Colour or depth attachments mean a graphics pass unless the author says otherwise.
      bool raster = false;
      for (const auto& a : b.peek().passes.back().writes)
        raster = raster || a.access == Access::color || a.access == Access::depth_write;
      for (const auto& a : b.peek().passes.back().reads) raster = raster || a.access == Access::depth_read;
      p.queue(queue.value_or(raster ? Queue::graphics : Queue::compute));
      return;
    }
    for (const Node* x : {reads, writes})
      if (x)
        error(*x, "pass '" + name + "' has a type, so it binds slots with `inputs:` and `outputs:`",
              "`reads:` and `writes:` are for abstract passes (no type)");
    // A typed pass's pipeline comes from its type; `queue:` picks the hardware queue it is
    // submitted to: `compute` for the compute queue (async compute), `graphics` for the main one.
    bool async_compute = false;
    if (const Node* q = n.get("queue")) {
      if (queue && *queue == Queue::transfer)
        error(*q, "the queue of a typed pass must be graphics (the main queue) or compute (the compute queue)",
              "write `queue: compute` to run it on the compute queue, or remove `queue:`");
      async_compute = queue == Queue::compute;
    }
    PassDecl decl;
    decl.name = name;
    decl.loc = n.loc;
    decl.type_loc = type->loc;
    if (auto t = string_of(*type, "type")) decl.type = *t;
    if (params && expect_map(params, "params")) {
      for (const auto& [k, v] : params->entries) {
        if (!k->is_scalar()) continue;
        if (auto pv = param_of(*v)) {
          decl.params[k->value] = *pv;
          decl.param_key_locs[k->value] = k->loc;
        }
      }
    }
    if (inputs && expect_map(inputs, "inputs")) decl.inputs = bindings_of(*inputs, "inputs");
    if (outputs && expect_map(outputs, "outputs")) decl.outputs = bindings_of(*outputs, "outputs");
    const std::size_t before = b.peek().passes.size();
    if (!add_typed_pass(b, reg, decl, d)) add_placeholder(b, decl);
    if (async_compute && b.peek().passes.size() > before) b.edit().passes.back().async_compute = true;
  }

  // A pass that failed its schema check still takes part in validation with format-neutral
  // accesses, so the same run reports cycles and undefined resources around it without piling
  // up errors caused by the first one.
  void add_placeholder(GraphBuilder& b, const PassDecl& decl) {
    const PassType* type = reg.find(decl.type);
    for (const auto& o : decl.outputs) {
      if (b.peek().find_resource(o.resource)) continue;
      const SlotSchema* s = type ? type->output(o.slot) : nullptr;
      b.texture(o.resource, s ? s->default_format : Format::rgba16f).at(o.loc);
    }
    auto p = b.pass(decl.name, decl.type).at(decl.loc).reported();
    for (const auto& i : decl.inputs) {
      const SlotSchema* s = type ? type->input(i.slot) : nullptr;
      if (s && s->expects_prev && !i.prev) continue;  // already reported; as a this-frame read it would mislead
      (i.prev ? p.read_prev(i.resource, i.prev, Access::transfer_src, i.slot)
              : p.read(i.resource, Access::transfer_src, i.slot))
          .access_at(i.loc);
    }
    for (const auto& o : decl.outputs) p.write(o.resource, Access::transfer_dst, o.slot).access_at(o.loc);
  }

  // `render_scale: S` or `render_scale: { scale: S, max: M }`: the render size as a scale of the
  // display size, and the largest it may be switched to while the graph runs.
  void render_scale_of(const Node& root, GraphDesc& g) {
    const Node* v = root.get("render_scale");
    if (!v) return;
    g.render_scale_loc = v->loc;
    const auto in_range = [&](const Node& n, const char* what) -> std::optional<float> {
      auto x = number_of(n, what);
      if (!x) return std::nullopt;
      if (!(*x > 0 && *x <= kMaxRenderScale)) {
        error(n, std::string(what) + " must be in (0, " + std::to_string(static_cast<int>(kMaxRenderScale)) + "]",
              "for example 0.667 (FSR's quality mode: render at 2/3 of the display per axis)");
        return std::nullopt;
      }
      return static_cast<float>(*x);
    };
    if (v->is_map()) {
      check_keys(*v, {"scale", "max"}, "render_scale");
      const Node* sc = v->get("scale");
      if (!sc) {
        error(*v, "render_scale has no `scale`", "write `render_scale: { scale: 0.667, max: 1.0 }`");
        return;
      }
      if (auto x = in_range(*sc, "render_scale's scale")) g.render_scale = *x;
      if (const Node* m = v->get("max")) {
        if (auto x = in_range(*m, "render_scale's max")) {
          if (*x < g.render_scale)
            error(*m, "render_scale's max is below its scale", "make `max` at least the scale: images are allocated for it");
          else
            g.max_render_scale = *x;
        }
      }
      return;
    }
    if (auto x = in_range(*v, "render_scale")) g.render_scale = *x;
  }

  // `schedule: declaration | memory`: how independent passes are ordered.
  Schedule schedule_of(const Node& root) {
    const Node* v = root.get("schedule");
    if (!v) return Schedule::declaration;
    if (v->is_scalar() && v->value == "declaration") return Schedule::declaration;
    if (v->is_scalar() && v->value == "memory") return Schedule::memory;
    error(*v, "schedule must be `declaration` or `memory`" + (v->is_scalar() ? ", not " + quote(v->value) : std::string()),
          "write `schedule: memory` to reorder independent passes for less memory, or leave it out for the declared "
          "order");
    return Schedule::declaration;
  }

  std::optional<GraphDesc> load(const Node& root, GraphDesc* partial) {
    if (!root.is_map()) {
      error(root, "a pipeline file must be a map at the top level", "start it with `framegraph: 1`");
      return std::nullopt;
    }
    check_keys(root, {"framegraph", "size", "render_scale", "schedule", "resources", "passes", "outputs", "plugins"},
               "the pipeline");
    // `plugins:` is read apart (plugin_requests), before the types it adds are needed; here only
    // its shape is checked.
    if (const Node* pl = root.get("plugins")) {
      if (pl->kind != Node::Kind::null && !pl->is_sequence())
        error(*pl, "plugins must be a list", "write `plugins: [ path/to/plugin.so ]`");
      else if (pl->is_sequence())
        for (const auto& item : pl->items)
          if (!item->is_scalar() || item->value.empty())
            error(*item, "a plugin is the path of a shared library", "write `plugins: [ path/to/plugin.so ]`");
    }
    if (const Node* v = root.get("framegraph")) {
      std::optional<std::int64_t> x;
      if (v->is_scalar() && !v->quoted)
        x = int_of(*v, "framegraph");
      else
        error(*v, "the schema version must be a number", "write `framegraph: 1`");
      if (x && *x != kSchemaVersion) {
        error(*v, "schema version " + std::to_string(*x) + " is not supported",
              "this build reads version " + std::to_string(kSchemaVersion) + "; write `framegraph: 1`");
      }
    } else {
      error(root, "missing the schema version", "add `framegraph: 1` at the top");
    }
    Extent2D size{1920, 1080};
    if (const Node* s = root.get("size"))
      if (auto e = extent_of(*s, "size")) size = *e;
    GraphBuilder b(size, file);
    if (const Node* res = root.get("resources")) {
      if (res->kind == Node::Kind::null) {
      } else if (expect_map(res, "resources")) {
        for (const auto& [k, v] : res->entries) {
          if (!k->is_scalar()) {
            error(*k, "resource names must be plain names", "write `name: { format: ... }`");
            continue;
          }
          load_resource(b, *k, *v);
        }
      }
    }
    if (const Node* ps = root.get("passes")) {
      if (ps->is_sequence()) {
        for (std::size_t i = 0; i < ps->items.size(); ++i) load_pass(b, *ps->items[i], i);
      } else if (ps->kind != Node::Kind::null) {
        error(*ps, "passes must be a list", "write each pass as `- name: ...`");
      }
    } else {
      error(root, "the pipeline has no passes", "add `passes:` with at least one pass");
    }
    if (const Node* outs = root.get("outputs")) {
      if (outs->is_scalar()) {
        b.output(outs->value, outs->loc);
      } else if (outs->is_sequence()) {
        for (const auto& o : outs->items)
          if (auto s = string_of(*o, "an output")) b.output(*s, o->loc);
      } else {
        error(*outs, "outputs must be a list of resource names", "for example `outputs: [ ldr ]`");
      }
    } else {
      error(root, "the pipeline has no outputs, so every pass would be culled", "add `outputs: [ <resource> ]`");
    }
    bind_scratch_slots(b.edit(), reg);
    resolve_slot_layers(b.edit(), reg, d);
    check_slot_formats(b.peek(), reg, d);
    check_slot_resolutions(b.peek(), reg, d);
    GraphDesc g = std::move(b).build();
    g.schedule = schedule_of(root);
    render_scale_of(root, g);
    if (partial) *partial = g;
    return g;
  }
};

}  // namespace

std::optional<GraphDesc> load_graph_string(const std::string& text, const std::string& filename, const Registry& reg,
                                           Diagnostics& diags, const LoadLimits& limits, GraphDesc* partial) {
  const int errors_before = diags.error_count();
  if (text.size() > limits.max_file_bytes) {
    diags.error({filename, 0, 0},
                "the file is " + std::to_string(text.size()) + " bytes, over the limit of " +
                    std::to_string(limits.max_file_bytes),
                "a pipeline is a few kilobytes; is this the right file?");
    return std::nullopt;
  }
  auto root = detail::parse(text, filename, {limits.max_depth, limits.max_nodes}, diags);
  if (!root) return std::nullopt;
  Loader l{reg, diags, filename};
  auto g = l.load(*root, partial);
  if (diags.error_count() > errors_before) return std::nullopt;
  return g;
}

std::vector<PluginRequest> plugin_requests(const std::string& text, const std::string& filename, Diagnostics& diags,
                                           const LoadLimits& limits) {
  std::vector<PluginRequest> out;
  if (text.size() > limits.max_file_bytes) return out;  // load_graph_string reports it
  Diagnostics scratch;  // syntax errors: load_graph_string reports them
  auto root = detail::parse(text, filename, {limits.max_depth, limits.max_nodes}, scratch);
  if (!root || !root->is_map()) return out;
  const detail::Node* pl = root->get("plugins");
  if (!pl || !pl->is_sequence()) return out;
  // Absolute, so the path keeps a slash: dlopen would search LD_LIBRARY_PATH and the system's
  // folders for `x.so` (what `./x.so` of a graph in the working directory normalises to).
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(filename, ec).parent_path();
  if (ec) return out;
  for (const auto& item : pl->items) {
    if (!item->is_scalar() || item->value.empty()) continue;
    std::filesystem::path p = item->value;
    if (p.is_relative()) p = dir / p;
    out.push_back({p.lexically_normal().string(), item->value, item->loc});
  }
  (void)diags;
  return out;
}

std::vector<PluginRequest> plugin_requests_file(const std::string& path, Diagnostics& diags, const LoadLimits& limits) {
  Diagnostics scratch;  // an unreadable file: load_graph_file reports it
  const auto text = read_bounded(path, graph_read_limit(limits), scratch);
  if (!text) return {};
  return plugin_requests(*text, path, diags, limits);
}

std::optional<GraphDesc> load_graph_file(const std::string& path, const Registry& reg, Diagnostics& diags,
                                         const LoadLimits& limits, GraphDesc* partial) {
  const auto text = read_bounded(path, graph_read_limit(limits), diags);
  if (!text) return std::nullopt;
  return load_graph_string(*text, path, reg, diags, limits, partial);
}

}  // namespace fg::yaml
