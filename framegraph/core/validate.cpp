// Phase 1: resolve names, extents and versions, build dependency edges, report every error.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "framegraph/core/detail/name_index.hpp"

#include "framegraph/core/compile.hpp"
#include "framegraph/core/detail/recycle.hpp"
#include "framegraph/core/detail/small_sort.hpp"
#include "framegraph/core/detail/sync.hpp"
#include "framegraph/core/text.hpp"

namespace fg {
namespace {

struct Ctx {
  const GraphDesc& g;
  const CompileOptions& opts;
  Diagnostics& d;
  ValidatedGraph& v;
  detail::NameIndex res_index;
  // Every resource is the one res_index finds by its name (no empty or repeated names), so an
  // access's declared_index that names it is what the lookup would give.
  bool index_exact = true;

  SourceLoc loc(SourceLoc l, const SourceLoc& fallback = {}) const {
    if (!l.known() && fallback.known()) l = fallback;
    if (l.file.empty()) l.file = g.source;
    return l;
  }
  std::vector<std::string> resource_names() const {
    std::vector<std::string> n;
    for (const auto& r : g.resources) n.push_back(r.name);
    return n;
  }
};

std::string where(const SourceLoc& l) {
  if (!l.known()) return {};
  return " (first declared at line " + std::to_string(l.line) + ")";
}

// The characters a resource or pass name may hold (README.md, "Pipelines in YAML"): ASCII letters, digits
// and `_ - . : /`, at most kMaxNameBytes. Everything that prints a plan (text, JSON, DOT) can
// then quote a name without escaping.
constexpr std::size_t kMaxNameBytes = 128;

constexpr std::array<bool, 256> kNameChars = [] {
  std::array<bool, 256> t{};
  for (int u = 0; u < 256; ++u)
    t[static_cast<std::size_t>(u)] = (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') ||
                                     u == '_' || u == '-' || u == '.' || u == ':' || u == '/';
  return t;
}();

bool name_char(char ch) { return kNameChars[static_cast<unsigned char>(ch)]; }

// Whether a name keeps the rule: the check every name of every graph goes through.
bool good_name(const Name& name) {
  if (name.size() > kMaxNameBytes) return false;
  for (char ch : name)
    if (!name_char(ch)) return false;
  return true;
}

/// Reports why a name breaks the rule and returns false. Apart from good_name, so that the
/// check the usual name passes carries none of the messages.
bool report_name(Ctx& c, const SourceLoc& loc, const Name& name, const char* what) {
  if (name.size() > kMaxNameBytes) {
    c.d.error(
        c.loc(loc),
        std::string(what) + " name " + quote(name) + " is longer than " + std::to_string(kMaxNameBytes) + " bytes",
        "use a shorter name");
    return false;
  }
  for (char ch : name) {
    if (name_char(ch)) continue;
    if (ch == '@')
      c.d.error(c.loc(loc), std::string(what) + " name " + quote(name) + " contains '@'",
                "'@' is reserved for '@prev' and '@prevK'; rename the " + std::string(what));
    else
      c.d.error(c.loc(loc), std::string(what) + " name " + quote(name) + " contains " + quote(std::string(1, ch)),
                "names are ASCII letters, digits and _ - . : / (at most 128)");
    return false;
  }
  return true;
}

bool check_name(Ctx& c, const SourceLoc& loc, const Name& name, const char* what) {
  return good_name(name) || report_name(c, loc, name, what);
}

void check_names(Ctx& c) {
  for (std::size_t i = 0; i < c.g.resources.size(); ++i) {
    const auto& r = c.g.resources[i];
    if (r.name.empty()) {
      c.d.error(c.loc(r.loc), "a resource has an empty name", "give every resource a unique name");
      c.index_exact = false;
      continue;
    }
    check_name(c, r.loc, r.name, "resource");
    const int first = c.res_index.insert(r.name, static_cast<int>(i));
    if (first != static_cast<int>(i)) {
      c.index_exact = false;
      c.d.error(c.loc(r.loc),
                "resource '" + r.name + "' is declared twice" +
                    where(c.loc(c.g.resources[static_cast<std::size_t>(first)].loc)),
                "rename one of them or remove the duplicate");
    }
  }
  detail::NameIndex pass_index(c.g.passes.size());
  for (std::size_t i = 0; i < c.g.passes.size(); ++i) {
    const auto& p = c.g.passes[i];
    if (p.name.empty()) {
      c.d.error(c.loc(p.loc), "a pass has an empty name", "give every pass a unique name");
      continue;
    }
    check_name(c, p.loc, p.name, "pass");
    const int first = pass_index.insert(p.name, static_cast<int>(i));
    if (first != static_cast<int>(i)) {
      c.d.error(c.loc(p.loc),
                "pass '" + p.name + "' is declared twice" +
                    where(c.loc(c.g.passes[static_cast<std::size_t>(first)].loc)),
                "pass names must be unique; rename one of them");
    }
  }
}

// 1 + floor(log2(the larger side)); 1 for an empty extent.
std::uint32_t full_mip_chain(Extent2D e) {
  return std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::bit_width(std::max(e.width, e.height))));
}

// Resolves extents depth-first so `scale_of` chains work in any declaration order.
void resolve_extent(Ctx& c, int i, std::vector<int>& state) {
  auto& out = c.v.resources[static_cast<std::size_t>(i)];
  const auto& r = c.g.resources[static_cast<std::size_t>(i)];
  if (state[static_cast<std::size_t>(i)] == 2) return;
  if (state[static_cast<std::size_t>(i)] == 1) {
    c.d.error(c.loc(r.loc), "the extent of '" + r.name + "' is defined relative to itself through a chain of resources",
              "make one resource in the chain absolute or relative to the output");
    state[static_cast<std::size_t>(i)] = 2;
    return;
  }
  state[static_cast<std::size_t>(i)] = 1;
  if (r.kind == ResourceKind::buffer) {
    state[static_cast<std::size_t>(i)] = 2;
    return;
  }
  const auto& e = r.extent;
  Extent2D base = e.render ? c.v.render_size : c.v.output_size;
  out.resolution = !e.relative ? Resolution::fixed : e.render ? Resolution::render : Resolution::display;
  out.render_fraction_x = e.scale_x;
  out.render_fraction_y = e.scale_y;
  bool ok = true;
  if (!e.relative) {
    out.extent = e.absolute;
  } else {
    if (!e.relative_to.empty()) {
      const int base_of = c.res_index.find(e.relative_to);
      if (base_of < 0) {
        c.d.error(c.loc(r.loc),
                  "the extent of '" + r.name + "' is relative to unknown resource '" + e.relative_to + "'",
                  suggest(e.relative_to, c.resource_names(), "resources"));
        ok = false;
      } else if (c.g.resources[static_cast<std::size_t>(base_of)].kind != ResourceKind::texture) {
        c.d.error(c.loc(r.loc),
                  "the extent of '" + r.name + "' is relative to '" + e.relative_to + "', which is a buffer",
                  "scale relative to a texture or to the output");
        ok = false;
      } else {
        resolve_extent(c, base_of, state);
        const auto& from = c.v.resources[static_cast<std::size_t>(base_of)];
        base = from.extent;
        out.resolution = from.resolution;
        out.render_fraction_x = from.render_fraction_x * e.scale_x;
        out.render_fraction_y = from.render_fraction_y * e.scale_y;
      }
    }
    if (!(std::isfinite(e.scale_x) && std::isfinite(e.scale_y)) || e.scale_x <= 0 || e.scale_y <= 0) {
      c.d.error(c.loc(r.loc), "the scale of '" + r.name + "' must be a positive number",
                "use a scale such as 0.5 (half the size) or 1 (the same size)");
      ok = false;
    }
    if (ok) {
      // Each side rounded down, then kept within [least, 2^32 - 1]. The products are finite and
      // not negative (the scales were checked above), so converting to an integer is the floor,
      // without std::floor's software rounding on CPUs before SSE4.1.
      const std::uint32_t least = e.at_least_one ? 1 : 0;
      const auto side = [least](double x) {
        return x >= 4294967295.0 ? std::uint32_t{4294967295u} : std::max(least, static_cast<std::uint32_t>(x));
      };
      out.extent = {side(static_cast<double>(base.width) * e.scale_x),
                    side(static_cast<double>(base.height) * e.scale_y)};
    }
  }
  if (ok) {
    const bool base_ok = base.width > 0 && base.height > 0;
    if ((out.extent.width == 0 || out.extent.height == 0) && base_ok) {
      c.d.error(c.loc(r.loc),
                "the extent of '" + r.name + "' resolves to " + std::to_string(out.extent.width) + "x" +
                    std::to_string(out.extent.height),
                "every texture needs at least 1x1 texels; raise the scale or the size");
    } else if (out.extent.width > c.opts.max_extent || out.extent.height > c.opts.max_extent) {
      c.d.error(c.loc(r.loc),
                "the extent of '" + r.name + "' resolves to " + std::to_string(out.extent.width) + "x" +
                    std::to_string(out.extent.height) + ", beyond the limit of " + std::to_string(c.opts.max_extent),
                "lower the scale or the size");
    }
  }
  state[static_cast<std::size_t>(i)] = 2;
}

// resolve_extent for the usual texture, without its reports or the recursion: an absolute extent,
// or a finite positive scale of the output or render size. Sets what resolve_extent sets and
// returns true when the extent breaks no rule; false (setting nothing that matters: resolve_extent
// sets it all again) for anything else, which resolve_extent then resolves and reports. Inline,
// so that the usual texture makes no call.
inline bool resolve_plain_extent(Ctx& c, std::size_t i) {
  const auto& r = c.g.resources[i];
  const auto& e = r.extent;
  if (e.relative && !e.relative_to.empty()) return false;
  auto& out = c.v.resources[i];
  const Extent2D base = e.render ? c.v.render_size : c.v.output_size;
  Extent2D extent = e.absolute;
  if (e.relative) {
    if (!(std::isfinite(e.scale_x) && std::isfinite(e.scale_y)) || e.scale_x <= 0 || e.scale_y <= 0) return false;
    const std::uint32_t least = e.at_least_one ? 1 : 0;
    const auto side = [least](double x) {
      return x >= 4294967295.0 ? std::uint32_t{4294967295u} : std::max(least, static_cast<std::uint32_t>(x));
    };
    extent = {side(static_cast<double>(base.width) * e.scale_x), side(static_cast<double>(base.height) * e.scale_y)};
  }
  const bool base_ok = base.width > 0 && base.height > 0;
  if (((extent.width == 0 || extent.height == 0) && base_ok) || extent.width > c.opts.max_extent ||
      extent.height > c.opts.max_extent)
    return false;
  out.resolution = !e.relative ? Resolution::fixed : e.render ? Resolution::render : Resolution::display;
  out.render_fraction_x = e.scale_x;
  out.render_fraction_y = e.scale_y;
  out.extent = extent;
  return true;
}

// A cached resource is one copy the graph keeps across frames and rewrites when stale: it cannot
// also be a two-copy history resource or the engine's. Every resource comes through here, so the
// quoted name is made for an error only, not for each resource.
void check_cached(Ctx& c, const ResourceDesc& r) {
  const auto who = [&r] { return "'" + r.name + "'"; };
  if (!r.cached) {
    if (r.update != CacheUpdate::on_change || r.every != 0)
      c.d.error(c.loc(r.loc), who() + " has an update policy but is not cached",
                "add `cached: true`, or remove `update:`");
    return;
  }
  if (r.history)
    c.d.error(c.loc(r.loc), who() + " is both cached and history",
              "a cached resource is one copy kept across frames; read it directly, without `@prev`, and drop "
              "`history: true`");
  if (r.imported)
    c.d.error(c.loc(r.loc), who() + " is both cached and imported",
              "the engine owns an imported resource; the graph owns a cached one: keep one of the two");
  if (r.exported)
    c.d.error(c.loc(r.loc), who() + " is both cached and exported",
              "an exported resource leaves the graph in an exit state each frame; copy the cached resource into an "
              "exported one with a pass if the engine needs it");
  if (r.update == CacheUpdate::every && r.every == 0)
    c.d.error(c.loc(r.loc), who() + " is updated every 0 frames", "write `update: { every: N }` with N of 1 or more");
  if (r.update != CacheUpdate::every && r.every != 0)
    c.d.error(c.loc(r.loc),
              who() + " has a period of " + std::to_string(r.every) + " frames but its update is not `every`",
              "write `update: { every: " + std::to_string(r.every) + " }`");
}

// The render scale and the largest one: in (0, kMaxRenderScale], the largest at least the
// scale; the render size at the largest.
void resolve_render_scale(Ctx& c) {
  auto& v = c.v;
  v.render_scale = c.opts.render_scale.value_or(c.g.render_scale);
  float largest = c.opts.max_render_scale.value_or(c.g.allocated_render_scale());
  // An override of the scale alone lifts the largest with it.
  if (c.opts.render_scale && !c.opts.max_render_scale) largest = std::max(largest, v.render_scale);
  v.max_render_scale = largest;
  const auto bad = [](float s) { return !(std::isfinite(s) && s > 0.0f && s <= kMaxRenderScale); };
  if (bad(v.render_scale)) {
    c.d.error(c.loc(c.g.render_scale_loc), "the render scale " + std::to_string(v.render_scale) + " is outside (0, " +
                                               std::to_string(static_cast<int>(kMaxRenderScale)) + "]",
              "use a scale such as 0.667 (FSR's quality mode) or 1 (render at the display size)");
    v.render_scale = v.max_render_scale = 1.0f;
  } else if (bad(v.max_render_scale) || v.max_render_scale < v.render_scale) {
    c.d.error(c.loc(c.g.render_scale_loc),
              "the largest render scale " + std::to_string(v.max_render_scale) + " is below the render scale " +
                  std::to_string(v.render_scale) + " or outside (0, " + std::to_string(static_cast<int>(kMaxRenderScale)) +
                  "]",
              "make `max` at least the scale: render-size images are allocated for it");
    v.max_render_scale = v.render_scale;
  }
  v.render_size = render_size_of(v.output_size, v.max_render_scale);
}

void resolve_resources(Ctx& c) {
  const auto& g = c.g;
  auto& v = c.v;
  if (v.output_size.width == 0 || v.output_size.height == 0 || v.output_size.width > c.opts.max_extent ||
      v.output_size.height > c.opts.max_extent) {
    c.d.error(c.loc({}),
              "the output size " + std::to_string(v.output_size.width) + "x" + std::to_string(v.output_size.height) +
                  " is outside 1.." + std::to_string(c.opts.max_extent),
              "set `size: [width, height]` or pass --size WxH");
  }
  v.resources.resize(g.resources.size());
  for (std::size_t i = 0; i < g.resources.size(); ++i) {
    const auto& r = g.resources[i];
    auto& o = v.resources[i];
    static_cast<ResourceProps&>(o) = r;
    o.name = r.name;
    o.mips = r.mips;
    if (r.kind == ResourceKind::texture && r.format == Format::undefined && !r.reported) {
      c.d.error(c.loc(r.loc), "texture '" + r.name + "' has no format", "add `format:`, for example `format: rgba16f`");
    }
    if (r.kind == ResourceKind::buffer && r.buffer_bytes == 0) {
      c.d.error(c.loc(r.loc), "buffer '" + r.name + "' has size 0", "add `size:` in bytes");
    }
    if (r.kind == ResourceKind::buffer && r.buffer_bytes > kMaxResourceBytes) {
      c.d.error(c.loc(r.loc),
                "buffer '" + r.name + "' has " + std::to_string(r.buffer_bytes) + " bytes, beyond the limit of " +
                    std::to_string(kMaxResourceBytes) + " (1 TiB)",
                "split it or make it smaller");
    }
    if (r.layers > kMaxLayers) {
      c.d.error(c.loc(r.loc),
                "'" + r.name + "' has " + std::to_string(r.layers) + " layers, beyond the limit of " +
                    std::to_string(kMaxLayers),
                "use fewer layers");
    }
    if (r.history && r.imported) {
      c.d.error(c.loc(r.loc), "'" + r.name + "' is both history and imported",
                "the graph owns history resources; import the engine's copy as a separate resource");
    }
    if (r.layers == 0) c.d.error(c.loc(r.loc), "'" + r.name + "' has 0 layers", "use `layers: 1` or more");
    if (r.cube && r.kind != ResourceKind::texture)
      c.d.error(c.loc(r.loc), "buffer '" + r.name + "' is marked as a cube map", "only textures can be cube maps");
    else if (r.cube && r.layers != 6)
      c.d.error(c.loc(r.loc), "cube map '" + r.name + "' has " + std::to_string(r.layers) + " layers",
                "a cube map has 6 layers, one per face: drop `layers:`");
    check_cached(c, r);
  }
  std::vector<int> state(g.resources.size(), 0);
  for (std::size_t i = 0; i < g.resources.size(); ++i) {
    if (g.resources[i].kind != ResourceKind::texture) continue;
    if (state[i] == 0 && resolve_plain_extent(c, i))
      state[i] = 2;
    else
      resolve_extent(c, static_cast<int>(i), state);
    auto& o = v.resources[i];
    if (o.cube && o.extent.width != o.extent.height)
      c.d.error(c.loc(g.resources[i].loc),
                "cube map '" + o.name + "' has faces of " + std::to_string(o.extent.width) + "x" +
                    std::to_string(o.extent.height) + " texels",
                "a cube map's faces are square: give it `extent: [N, N]`");
    const std::uint32_t full = full_mip_chain(o.extent);
    if (o.mips == 0) {
      o.mips = full;
    } else if (o.mips > full && o.extent.width > 0 && o.extent.height > 0) {
      c.d.error(c.loc(g.resources[i].loc),
                "'" + o.name + "' asks for " + std::to_string(o.mips) + " mips but its extent " +
                    std::to_string(o.extent.width) + "x" + std::to_string(o.extent.height) + " has only " +
                    std::to_string(full),
                "use `mips: full` for the whole chain, or fewer mips");
    }
    // Within the extent and layer limits the product cannot overflow (at most about 2^46 bytes).
    // A bound first: every level is at most the first's texels, and a texel at most 16 bytes, so
    // an extent whose first level times its levels and layers at 16 bytes a texel is within the
    // limit needs no sum (the usual texture).
    const auto most = [](std::uint32_t x) { return static_cast<std::uint64_t>(std::max(x, 1u)); };
    if (o.extent.width <= c.opts.max_extent && o.extent.height <= c.opts.max_extent && o.layers <= kMaxLayers &&
        o.mips <= 32 &&
        16 * most(o.extent.width) * most(o.extent.height) * most(o.layers) * most(o.mips) > kMaxResourceBytes) {
      const std::uint64_t bytes = texel_size_model(o, 1).size;
      if (bytes > kMaxResourceBytes)
        c.d.error(c.loc(g.resources[i].loc),
                  "'" + o.name + "' needs " + std::to_string(bytes) + " bytes, beyond the limit of " +
                      std::to_string(kMaxResourceBytes) + " (1 TiB)",
                  "use fewer layers, fewer mips or a smaller extent");
    }
  }
}

void resolve_outputs(Ctx& c) {
  for (std::size_t i = 0; i < c.g.outputs.size(); ++i) {
    const std::string& name = c.g.outputs[i];
    const SourceLoc l = c.loc(i < c.g.output_locs.size() ? c.g.output_locs[i] : SourceLoc{});
    if (const auto ref = split_history_ref(name); ref.frames > 0) {
      c.d.error(l, "output '" + name + "' names a previous-frame copy",
                "outputs name resources; drop '" + history_suffix(ref.frames) + "'");
      continue;
    }
    const int ri = c.res_index.find(name);
    if (ri < 0) {
      c.d.error(l, "output '" + name + "' is not a declared resource", suggest(name, c.resource_names(), "resources"));
      continue;
    }
    c.v.resources[static_cast<std::size_t>(ri)].output = true;
    if (std::find(c.v.outputs.begin(), c.v.outputs.end(), ri) == c.v.outputs.end()) c.v.outputs.push_back(ri);
  }
}

// Whether an access suits its resource's kind and format: what check_access reports otherwise.
inline bool access_fits(const ResolvedResource& r, Access access) {
  if (r.kind == ResourceKind::buffer)
    return !(access == Access::sampled || access == Access::color || needs_depth_format(access) ||
             access == Access::present);
  if (r.format == Format::undefined) return true;
  return !(needs_depth_format(access) && !is_depth(r.format)) && !(forbids_depth_format(access) && is_depth(r.format));
}

// Access kind against the resource's kind and format: reports what access_fits rejects.
void check_access(Ctx& c, const PassDesc& p, const PassAccess& a, int ri) {
  if (p.reported) return;
  const auto& r = c.v.resources[static_cast<std::size_t>(ri)];
  if (access_fits(r, a.access)) return;
  const auto l = c.loc(a.loc, p.loc);
  const std::string what = "pass '" + p.name + "' uses '" + a.resource + "' as " + std::string(to_string(a.access));
  if (r.kind == ResourceKind::buffer) {
    c.d.error(l, what + ", but it is a buffer",
              "buffers take storage_read, storage_write, transfer_src or transfer_dst");
  } else if (needs_depth_format(a.access) && !is_depth(r.format)) {
    c.d.error(l, what + ", which needs a depth format, but it is " + std::string(to_string(r.format)),
              "give it a depth format (d32f) or use another access");
  } else {
    c.d.error(l, what + ", which a depth format (" + std::string(to_string(r.format)) + ") cannot take",
              "depth is written as depth_write and read as sampled or depth_read");
  }
}

// The resource an access names: by its declared index while that resource still has the name
// (declared by handle: no lookup), else by name; -1 for none.
inline int named_resource(const Ctx& c, const PassAccess& a) {
  const auto hint = static_cast<std::size_t>(a.declared_index);
  return c.index_exact && a.declared_index >= 0 && hint < c.g.resources.size() && c.g.resources[hint].name == a.resource
             ? a.declared_index
             : c.res_index.find(a.resource);
}

// resolve_access for an access that breaks a rule: reports the first rule it breaks, in this
// order, and returns -1 (or the resource, when only its kind or format is wrong).
int report_access(Ctx& c, const PassDesc& p, const PassAccess& a, bool is_write_access, int ri) {
  const auto l = [&] { return c.loc(a.loc, p.loc); };
  if (ri < 0) {
    c.d.error(
        l(),
        "pass '" + p.name + "' " + (is_write_access ? "writes" : "reads") + " undefined resource '" + a.resource + "'",
        suggest(a.resource, c.resource_names(), "resources"));
    return -1;
  }
  const auto& r = c.v.resources[static_cast<std::size_t>(ri)];
  const std::string ref = a.resource + history_suffix(a.prev);
  if (a.prev && is_write_access) {
    c.d.error(l(), "pass '" + p.name + "' writes '" + ref + "'",
              "last frame's copy is read-only; write '" + a.resource + "' and read it as '@prev' next frame");
    return -1;
  }
  if (a.prev && !r.history) {
    c.d.error(l(), "pass '" + p.name + "' reads '" + ref + "', but '" + a.resource + "' is not a history resource",
              "add `history: true` to '" + a.resource + "' so the graph keeps last frame's copy");
    return -1;
  }
  if (a.prev > kMaxHistoryDepth) {
    c.d.error(l(),
              "pass '" + p.name + "' reads '" + ref + "', " + std::to_string(a.prev) + " frames back; history keeps " +
                  std::to_string(kMaxHistoryDepth) + " at most",
              "read at most '" + a.resource + history_suffix(kMaxHistoryDepth) +
                  "' (each frame deeper keeps another full copy of '" + a.resource + "')");
    return -1;
  }
  if (is_write(a.access) != is_write_access) {
    c.d.error(l(),
              "pass '" + p.name + "' lists '" + a.resource + "' under " + (is_write_access ? "writes" : "reads") +
                  " with access " + std::string(to_string(a.access)),
              is_write_access ? "writes take storage_write, color, depth_write or transfer_dst"
                              : "reads take sampled, storage_read, depth_read, transfer_src or present");
    return -1;
  }
  check_access(c, p, a, ri);
  return ri;
}

// The resource an access resolves to, or -1 after reporting why it does not. The usual access
// breaks no rule and returns here; report_access takes the rest. Declared inline, as are the two
// helpers above: GCC at -O2 inlines a function of this size into its callers (here resolve_passes'
// two loops) only when it is declared so, and inlined it saves 2 % of a 100-pass compile.
inline int resolve_access(Ctx& c, const PassDesc& p, const PassAccess& a, bool is_write_access) {
  const int ri = named_resource(c, a);
  if (ri >= 0 && !(a.prev && is_write_access) && is_write(a.access) == is_write_access) {
    const auto& r = c.v.resources[static_cast<std::size_t>(ri)];
    if ((!a.prev || (r.history && a.prev <= kMaxHistoryDepth)) && (p.reported || access_fits(r, a.access))) return ri;
  }
  return report_access(c, p, a, is_write_access, ri);
}

// Accesses of one pass to the same physical copy must agree on a layout.
void check_layouts(Ctx& c, const PassDesc& p, const ResolvedPass& rp) {
  if (p.reported) return;
  struct Use {
    int resource;
    bool prev;
    Access access;
    bool write;
  };
  const auto check_pair = [&](const Use& x, const Use& y) {
    if (x.resource != y.resource || x.prev != y.prev || x.resource < 0) return;
    const auto& r = c.v.resources[static_cast<std::size_t>(x.resource)];
    const bool image = r.kind == ResourceKind::texture;
    if (x.write && y.write) {
      c.d.error(c.loc(p.loc), "pass '" + p.name + "' writes '" + r.name + "' twice",
                "write each resource through one slot; declare a second resource for a second output");
      return;
    }
    const auto sx = access_state(x.access, rp.queue, image);
    const auto sy = access_state(y.access, rp.queue, image);
    if (!detail::merge_layouts(sx.layout, sy.layout)) {
      c.d.error(c.loc(p.loc),
                "pass '" + p.name + "' accesses '" + r.name + "' as " + std::string(to_string(x.access)) + " and " +
                    std::string(to_string(y.access)) + " at once, which need different layouts (" +
                    std::string(to_string(sx.layout)) + ", " + std::string(to_string(sy.layout)) + ")",
                "read-modify-write needs storage_read with storage_write; otherwise write a new resource");
    }
  };
  const std::size_t count = rp.reads.size() + rp.writes.size();
  const auto use_of = [&](std::size_t i) {
    const bool w = i >= rp.reads.size();
    const auto& a = w ? rp.writes[i - rp.reads.size()] : rp.reads[i];
    return Use{a.resource, a.prev != 0, a.access, w};
  };
  // Every pair in order (i, j), i < j: directly when the pass has few accesses.
  constexpr std::size_t kDirect = 16;
  if (count <= kDirect) {
    // Only a pair of the same resource can break a rule: the resources compared first, from an
    // array of them alone, and a pair's uses made only when they match.
    std::array<int, kDirect> res;  // the first `count` are set; no need to clear the rest
    for (std::size_t i = 0; i < rp.reads.size(); ++i) res[i] = rp.reads[i].resource;
    for (std::size_t i = 0; i < rp.writes.size(); ++i) res[rp.reads.size() + i] = rp.writes[i].resource;
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t j = i + 1; j < count; ++j)
        if (res[i] == res[j]) check_pair(use_of(i), use_of(j));
    return;
  }
  std::vector<Use> uses(count);
  for (std::size_t i = 0; i < count; ++i) uses[i] = use_of(i);
  // Only uses of the same copy can disagree: the pairs within each (resource, prev) group, in the
  // same (i, j) order as the direct scan, so the diagnostics come out as that scan's would.
  std::vector<std::size_t> by_copy(uses.size());
  for (std::size_t i = 0; i < uses.size(); ++i) by_copy[i] = i;
  std::sort(by_copy.begin(), by_copy.end(), [&](std::size_t a, std::size_t b) {
    if (uses[a].resource != uses[b].resource) return uses[a].resource < uses[b].resource;
    if (uses[a].prev != uses[b].prev) return uses[a].prev < uses[b].prev;
    return a < b;
  });
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t g = 0; g < by_copy.size();) {
    std::size_t end = g + 1;
    while (end < by_copy.size() && uses[by_copy[end]].resource == uses[by_copy[g]].resource &&
           uses[by_copy[end]].prev == uses[by_copy[g]].prev)
      ++end;
    for (std::size_t a = g; a < end; ++a)
      for (std::size_t b = a + 1; b < end; ++b) pairs.emplace_back(by_copy[a], by_copy[b]);
    g = end;
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) check_pair(uses[i], uses[j]);
}

void check_compute_queue(Ctx& c, const PassDesc& p, const ResolvedPass& rp);

void resolve_passes(Ctx& c) {
  const auto& g = c.g;
  auto& v = c.v;
  v.passes.resize(g.passes.size());
  // Every pass's accesses go into one array, reserved at its largest size so the slices taken
  // from it stay where they point.
  std::size_t accesses = 0;
  for (const auto& p : g.passes) accesses += p.reads.size() + p.writes.size();
  v.access_pool.reserve(accesses);
  const auto next = [&v] { return v.access_pool.data() + v.access_pool.size(); };
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    const auto& p = g.passes[i];
    auto& rp = v.passes[i];
    rp.name = p.name;
    rp.type = p.type;
    rp.queue = p.queue;
    rp.side_effect = p.side_effect;
    ResolvedAccess* reads = next();
    for (const auto& a : p.reads) {
      const int ri = resolve_access(c, p, a, false);
      if (ri >= 0) v.access_pool.push_back({ri, a.access, a.prev, -1, a.slot});
    }
    rp.reads = {reads, static_cast<std::size_t>(next() - reads)};
    ResolvedAccess* writes = next();
    for (const auto& a : p.writes) {
      const int ri = resolve_access(c, p, a, true);
      if (ri < 0) continue;
      v.access_pool.push_back({ri, a.access, false, -1, a.slot});
      const auto& r = v.resources[static_cast<std::size_t>(ri)];
      if (r.imported || r.exported) rp.side_effect = true;
    }
    rp.writes = {writes, static_cast<std::size_t>(next() - writes)};
    check_layouts(c, p, rp);
    rp.async_compute = p.async_compute && !c.opts.one_queue;
    if (rp.async_compute) check_compute_queue(c, p, rp);
  }
  // Each resource's writers in declaration order, a pass once however often it writes the
  // resource (writing it twice is an error reported above): counted, then filled, into one array.
  // A write's version is its pass's place among them.
  // The starts are made in the table's own array (a recycled one's room), which it then takes
  // over; the last writer seen and the fill cursors share one array.
  const std::size_t n = v.resources.size();
  std::vector<std::uint32_t> begin = v.writers.take_starts();
  begin.assign(n + 1, 0);
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<std::uint32_t> work(2 * n, kNone);
  std::uint32_t* const last = work.data();
  std::uint32_t* const fill = last + n;
  for (std::size_t i = 0; i < v.passes.size(); ++i)
    for (const auto& w : v.passes[i].writes) {
      const auto r = static_cast<std::size_t>(w.resource);
      if (last[r] != static_cast<std::uint32_t>(i)) ++begin[r + 1], last[r] = static_cast<std::uint32_t>(i);
    }
  for (std::size_t r = 0; r < n; ++r) begin[r + 1] += begin[r];
  v.writer_pool.assign(begin[n], -1);
  std::copy(begin.begin(), begin.end() - 1, fill);
  std::fill(last, last + n, kNone);
  for (std::size_t i = 0; i < v.passes.size(); ++i)
    for (auto& w : v.passes[i].writes) {
      const auto r = static_cast<std::size_t>(w.resource);
      if (last[r] != static_cast<std::uint32_t>(i))
        v.writer_pool[fill[r]++] = static_cast<int>(i), last[r] = static_cast<std::uint32_t>(i);
      w.version = static_cast<int>(fill[r] - begin[r]) - 1;
    }
  v.writers.assign(v.writer_pool.data(), std::move(begin));
}

// A pass on the compute queue must need nothing a compute-only queue lacks: no colour or depth
// attachment, no presentation, shaders in the compute stage.
void check_compute_queue(Ctx& c, const PassDesc& p, const ResolvedPass& rp) {
  bool raster = rp.queue == Queue::graphics;
  std::string what = raster ? "runs in the graphics pipeline" : "";
  for (const auto* list : {&rp.reads, &rp.writes})
    for (const auto& a : *list)
      if (a.access == Access::color || a.access == Access::depth_read || a.access == Access::depth_write ||
          a.access == Access::present) {
        if (!raster) what = "accesses '" + c.v.resources[static_cast<std::size_t>(a.resource)].name + "' as " +
                            std::string(to_string(a.access));
        raster = true;
      }
  if (raster)
    c.d.error(c.loc(p.loc), "pass '" + p.name + "' asks for the compute queue but " + what,
              "only compute passes (storage, sampled and transfer accesses) run on the compute queue; remove `queue: compute`");
}

// A read sees the newest version written by a pass declared before it; with none before, the
// imported contents, or else the final version (so passes may be declared in any order).
void resolve_versions(Ctx& c) {
  const auto& g = c.g;
  auto& v = c.v;
  for (std::size_t i = 0; i < v.passes.size(); ++i) {
    auto& rp = v.passes[i];
    const auto& p = g.passes[i];
    for (std::size_t k = 0; k < rp.reads.size(); ++k) {
      auto& a = rp.reads[k];
      const auto& r = v.resources[static_cast<std::size_t>(a.resource)];
      const auto& ws = v.writers[static_cast<std::size_t>(a.resource)];
      // Where the read was written, looked up only for a diagnostic (the last matching access).
      const auto where = [&] {
        SourceLoc l = c.loc({}, p.loc);
        for (const auto& pa : p.reads)
          if (pa.resource == r.name && pa.prev == a.prev && pa.slot == a.slot) l = c.loc(pa.loc, p.loc);
        return l;
      };
      if (a.prev) {
        if (ws.empty()) {
          c.d.error(where(),
                    "pass '" + p.name + "' reads '" + r.name + history_suffix(a.prev) + "', but no pass writes '" +
                        r.name + "'",
                    "a previous frame's copy exists only if some pass writes the resource each frame");
        }
        continue;
      }
      auto before = std::lower_bound(ws.begin(), ws.end(), static_cast<int>(i));
      if (before != ws.begin()) {
        a.version = static_cast<int>(std::distance(ws.begin(), before)) - 1;
      } else if (r.imported) {
        a.version = -1;
      } else if (ws.empty()) {
        c.d.error(where(), "pass '" + p.name + "' reads '" + r.name + "', but no pass writes it",
                  "add a pass that writes it, mark it `imported: true` if the engine provides it, or remove the read");
      } else if (ws.back() == static_cast<int>(i)) {
        c.d.error(where(), "pass '" + p.name + "' reads '" + r.name + "' before any pass writes it",
                  "declare the pass that produces it first, or read last frame's value as '" + r.name + "@prev'");
      } else {
        a.version = static_cast<int>(ws.size()) - 1;
      }
    }
  }
}

// The edges from `first` to the end of `pool` sorted, without repeats or `self`. Always inlined:
// as a lambda, and as a plain inline function once build_edges grew, GCC made it a call, twice
// per pass.
[[gnu::always_inline]] inline void tidy_edges(std::vector<int>& pool, std::size_t first, int self) {
  const std::size_t count = pool.size() - first;
  if (count <= 16) {
    // The usual few edges: insertion sort (no std::sort set-up), then repeats and the pass
    // itself dropped in one walk, and the pool cut once.
    int* const b = pool.data() + first;
    detail::insertion_sort(b, b + count, std::less<>());
    std::size_t kept = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const int x = b[k];
      if (x == self || (k > 0 && x == b[k - 1])) continue;
      b[kept++] = x;
    }
    pool.resize(first + kept);
    return;
  }
  const auto b = pool.begin() + static_cast<std::ptrdiff_t>(first);
  std::sort(b, pool.end());
  auto e = std::unique(b, pool.end());
  e = std::remove(b, e, self);
  pool.erase(e, pool.end());
}

void build_edges(ValidatedGraph& v, bool fresh_pool) {
  // Passes reading each version of each resource, flattened: slot base[r] + version + 1 (version
  // -1: the imported contents) holds readers[offset[slot] .. offset[slot + 1]).
  //
  // base (a start per resource and the end), offset (a start per slot and the end), the fill
  // cursors (one per slot) and each pass's two starts in the pool (`at`) share one array: there
  // are as many slots as resources and writes of them.
  const std::size_t nr = v.resources.size();
  const std::size_t slots = nr + v.writer_pool.size();
  std::vector<std::size_t> index((nr + 1) + (slots + 1) + slots + 2 * v.passes.size(), 0);
  std::size_t* const base = index.data();
  std::size_t* const offset = base + (nr + 1);
  std::size_t* const fill = offset + (slots + 1);
  std::size_t* const at = fill + slots;  // producers' start, deps' start: at[2 i], at[2 i + 1]
  for (std::size_t r = 0; r < nr; ++r) base[r + 1] = base[r] + v.writers[r].size() + 1;
  const auto slot_of = [&](const ResolvedAccess& a) {
    return base[static_cast<std::size_t>(a.resource)] + static_cast<std::size_t>(a.version + 1);
  };
  const auto counted = [](const ResolvedAccess& a) { return !a.prev && a.resource >= 0 && a.version >= -1; };
  for (const auto& rp : v.passes)
    for (const auto& a : rp.reads)
      if (counted(a)) ++offset[slot_of(a) + 1];
  for (std::size_t s = 1; s <= slots; ++s) offset[s] += offset[s - 1];
  std::vector<int> readers(offset[slots]);
  std::copy(offset, offset + slots, fill);
  for (std::size_t i = 0; i < v.passes.size(); ++i)
    for (const auto& a : v.passes[i].reads)
      if (counted(a)) readers[fill[slot_of(a)]++] = static_cast<int>(i);
  // Every pass's producers, then its deps, into one array: reserved at a bound first (a
  // producer per access, the readers each write waits for, the producers again), so that it
  // grows once; trimmed to its length at the end, and the slices taken from where it ends up. A
  // recycled pool is neither reserved nor trimmed: the room it has is what the last compile
  // needed, usually what this one needs.
  auto& pool = v.edge_pool;
  if (fresh_pool) {
    std::size_t bound = 0;
    for (const auto& rp : v.passes) {
      bound += 2 * (rp.reads.size() + rp.writes.size());
      for (const auto& w : rp.writes) {
        const std::size_t s = base[static_cast<std::size_t>(w.resource)] + static_cast<std::size_t>(w.version);
        bound += offset[s + 1] - offset[s];
      }
    }
    pool.reserve(bound);
  }
  for (std::size_t i = 0; i < v.passes.size(); ++i) {
    const auto& rp = v.passes[i];
    const std::size_t producers = pool.size();
    for (const auto& a : rp.reads) {
      if (!a.prev && a.version >= 0)
        pool.push_back(v.writers[static_cast<std::size_t>(a.resource)][static_cast<std::size_t>(a.version)]);
    }
    for (const auto& w : rp.writes)
      if (w.version > 0)
        pool.push_back(v.writers[static_cast<std::size_t>(w.resource)][static_cast<std::size_t>(w.version - 1)]);
    tidy_edges(pool, producers, static_cast<int>(i));
    const std::size_t deps = pool.size();
    for (const auto& w : rp.writes) {
      const std::size_t s = base[static_cast<std::size_t>(w.resource)] + static_cast<std::size_t>(w.version);
      for (std::size_t k = offset[s]; k < offset[s + 1]; ++k) pool.push_back(readers[k]);  // write after read
    }
    for (std::size_t k = producers; k < deps; ++k) pool.push_back(pool[k]);
    tidy_edges(pool, deps, static_cast<int>(i));
    at[2 * i] = producers;
    at[2 * i + 1] = deps;
  }
  if (fresh_pool) pool.shrink_to_fit();
  for (std::size_t i = 0; i < v.passes.size(); ++i) {
    const std::size_t producers = at[2 * i], deps = at[2 * i + 1];
    const std::size_t end = i + 1 < v.passes.size() ? at[2 * (i + 1)] : pool.size();
    v.passes[i].producers = {pool.data() + producers, deps - producers};
    v.passes[i].deps = {pool.data() + deps, end - deps};
  }
}

// Tarjan's strongly connected components, iterative so 10 000-pass graphs do not overflow the stack.
std::vector<std::vector<int>> find_cycles(const ValidatedGraph& v) {
  const int n = static_cast<int>(v.passes.size());
  // Every edge pointing to an earlier declaration: no cycle is possible.
  bool backwards_only = true;
  for (int i = 0; i < n && backwards_only; ++i)
    for (int d : v.passes[static_cast<std::size_t>(i)].deps)
      if (d >= i) {
        backwards_only = false;
        break;
      }
  if (backwards_only) return {};
  std::vector<int> index(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0);
  std::vector<bool> on_stack(static_cast<std::size_t>(n), false);
  std::vector<int> stack;
  std::vector<std::vector<int>> sccs;
  int counter = 0;
  struct Frame {
    int node;
    std::size_t next;
  };
  std::vector<Frame> call;
  for (int s = 0; s < n; ++s) {
    if (index[static_cast<std::size_t>(s)] >= 0) continue;
    call.assign(1, Frame{s, 0});
    index[static_cast<std::size_t>(s)] = low[static_cast<std::size_t>(s)] = counter++;
    stack.push_back(s);
    on_stack[static_cast<std::size_t>(s)] = true;
    while (!call.empty()) {
      auto& f = call.back();
      const auto u = static_cast<std::size_t>(f.node);
      const auto& deps = v.passes[u].deps;
      if (f.next < deps.size()) {
        const int w = deps[f.next++];
        const auto wi = static_cast<std::size_t>(w);
        if (index[wi] < 0) {
          index[wi] = low[wi] = counter++;
          stack.push_back(w);
          on_stack[wi] = true;
          call.push_back({w, 0});
        } else if (on_stack[wi]) {
          low[u] = std::min(low[u], index[wi]);
        }
        continue;
      }
      if (low[u] == index[u]) {
        std::vector<int> comp;
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[static_cast<std::size_t>(w)] = false;
          comp.push_back(w);
        } while (w != f.node);
        if (comp.size() > 1) {
          std::sort(comp.begin(), comp.end());
          sccs.push_back(std::move(comp));
        }
      }
      const int done = f.node;
      call.pop_back();
      if (!call.empty()) {
        const auto parent = static_cast<std::size_t>(call.back().node);
        low[parent] = std::min(low[parent], low[static_cast<std::size_t>(done)]);
      }
    }
  }
  std::sort(sccs.begin(), sccs.end());
  return sccs;
}

// One concrete cycle through the component, producer before consumer, starting at its first pass.
std::vector<int> cycle_path(const ValidatedGraph& v, const std::vector<int>& comp) {
  const int start = comp.front();
  auto in_comp = [&](int x) { return std::binary_search(comp.begin(), comp.end(), x); };
  // Walk dependency edges backwards from start (consumer -> producer) until we return to start,
  // breadth-first for the shortest cycle, then reverse into producer-first order.
  std::unordered_map<int, int> parent;
  std::vector<int> queue{start};
  parent[start] = -1;
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const int u = queue[qi];
    for (int w : v.passes[static_cast<std::size_t>(u)].deps) {
      if (!in_comp(w)) continue;
      if (w == start) {
        // parent links run consumer -> producer: u ... start. Producer-first is start, u, ...
        std::vector<int> result{start};
        for (int x = u; x != start; x = parent[x]) result.push_back(x);
        return result;
      }
      if (!parent.count(w)) {
        parent[w] = u;
        queue.push_back(w);
      }
    }
  }
  return comp;
}

void report_cycles(Ctx& c) {
  for (const auto& comp : find_cycles(c.v)) {
    const auto path = cycle_path(c.v, comp);
    std::string names;
    for (int p : path) names += "'" + c.v.passes[static_cast<std::size_t>(p)].name + "' -> ";
    names += "'" + c.v.passes[static_cast<std::size_t>(path.front())].name + "'";
    c.d.error(c.loc(c.g.passes[static_cast<std::size_t>(path.front())].loc), "dependency cycle: " + names,
              "each pass needs the output of the one before it; break the cycle by reading last frame's value "
              "(a history resource read as '@prev') or by writing a separate resource");
  }
}

void check_outputs_written(Ctx& c) {
  for (std::size_t i = 0; i < c.g.outputs.size(); ++i) {
    const int ri = c.res_index.find(c.g.outputs[i]);
    if (ri < 0) continue;
    const auto r = static_cast<std::size_t>(ri);
    if (c.v.writers[r].empty() && !c.v.resources[r].imported) {
      const SourceLoc l = c.loc(i < c.g.output_locs.size() ? c.g.output_locs[i] : SourceLoc{});
      c.d.error(l, "output '" + c.g.outputs[i] + "' is never written",
                "add a pass that writes it, or remove it from outputs");
    }
  }
}

}  // namespace

Extent2D render_size_of(Extent2D display, float scale) {
  const auto side = [scale](std::uint32_t d) {
    return std::max<std::uint32_t>(1, static_cast<std::uint32_t>(static_cast<double>(d) * static_cast<double>(scale)));
  };
  return {side(display.width), side(display.height)};
}

Extent2D render_extent_at(const ValidatedGraph& g, const ResolvedResource& r, float scale) {
  if (r.resolution != Resolution::render || scale >= g.max_render_scale) return r.extent;
  const Extent2D base = render_size_of(g.output_size, scale);
  const auto side = [](std::uint32_t b, float f, std::uint32_t most) {
    return std::clamp<std::uint32_t>(static_cast<std::uint32_t>(static_cast<double>(b) * static_cast<double>(f)), 1,
                                     std::max<std::uint32_t>(most, 1));
  };
  return {side(base.width, r.render_fraction_x, r.extent.width), side(base.height, r.render_fraction_y, r.extent.height)};
}

ValidatedGraph::ValidatedGraph(const ValidatedGraph& o)
    : output_size(o.output_size),
      render_size(o.render_size),
      render_scale(o.render_scale),
      max_render_scale(o.max_render_scale),
      resources(o.resources),
      passes(o.passes),
      outputs(o.outputs),
      writers(o.writers),
      access_pool(o.access_pool),
      edge_pool(o.edge_pool),
      writer_pool(o.writer_pool) {
  for (auto& p : passes) {
    p.reads = p.reads.rebased(o.access_pool.data(), access_pool.data());
    p.writes = p.writes.rebased(o.access_pool.data(), access_pool.data());
    p.deps = p.deps.rebased(o.edge_pool.data(), edge_pool.data());
    p.producers = p.producers.rebased(o.edge_pool.data(), edge_pool.data());
  }
  writers.rebase(writer_pool.data());
}

ValidatedGraph& ValidatedGraph::operator=(const ValidatedGraph& o) {
  if (this != &o) *this = ValidatedGraph(o);
  return *this;
}

ValidatedGraph validate(const GraphDesc& g, const CompileOptions& opts, Diagnostics& diags, ValidatedGraph storage) {
  ValidatedGraph v;
  const bool fresh_edges = storage.edge_pool.capacity() == 0;
  detail::reuse(v.resources, std::move(storage.resources));
  detail::reuse(v.passes, std::move(storage.passes));
  detail::reuse(v.outputs, std::move(storage.outputs));
  v.writers = std::move(storage.writers);  // its room only
  v.writers.clear();
  detail::reuse(v.access_pool, std::move(storage.access_pool));
  detail::reuse(v.edge_pool, std::move(storage.edge_pool));
  detail::reuse(v.writer_pool, std::move(storage.writer_pool));
  v.output_size = opts.output_size.value_or(g.output_size);
  Ctx c{g, opts, diags, v, detail::NameIndex(g.resources.size())};
  resolve_render_scale(c);
  check_names(c);
  resolve_resources(c);
  resolve_outputs(c);
  resolve_passes(c);
  resolve_versions(c);
  check_outputs_written(c);
  build_edges(v, fresh_edges);
  report_cycles(c);
  return v;
}

}  // namespace fg
