// GpuGraph construction, as named steps: compile against the device's memory requirements, check
// every scheduled pass against the library (schemas, implementations), create the resources
// (heaps, images, buffers), then the pass instances and the timing queries. Recording lives in
// gpu_graph_record.cpp.
#include "framegraph/vk/gpu_graph.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "framegraph/registry/registry.hpp"
#include "framegraph/vk/bypass.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/detail/gpu_graph_impl.hpp"
#include "framegraph/vk/translate.hpp"

namespace fg::vk {
namespace {

SourceLoc where_resource(const GraphDesc& g, const std::string& name) {
  const auto* r = g.find_resource(name);
  return r && r->loc.known() ? r->loc : SourceLoc{g.source, 0, 0};
}

SourceLoc where(const PassDesc& p, const GraphDesc& g) {
  if (p.loc.known()) return p.loc;
  return {g.source, 0, 0};
}

std::string access_name(Access a) { return std::string(to_string(a)); }

// What bind_pass cannot see in a declaration, a graph built in C++ can get wrong: each slot is
// accessed as its schema says, and a layered output's resource has the layers its param asks
// for (the YAML loader derives both from the schema).
void check_accesses(const PassDesc& p, const PassType& type, const GraphDesc& g, Diagnostics& diags) {
  const std::string who = "pass '" + p.name + "' (" + p.type + ")";
  auto check_side = [&](const AccessList& accesses, const std::vector<SlotSchema>& slots, const char* dir) {
    for (const auto& a : accesses) {
      const SourceLoc loc = a.loc.known() ? a.loc : where(p, g);
      const SlotSchema* s = nullptr;
      for (const auto& x : slots)
        if (x.name == a.slot) s = &x;
      if (!s) continue;  // bind_pass reports it
      if (s->access != a.access)
        diags.error(loc,
                    who + " accesses " + dir + " slot '" + a.slot + "' as " + access_name(a.access) +
                        ", but its type declares " + access_name(s->access),
                    "declare the access the schema gives (`fg passes " + p.type + "`)");
      const ResourceDesc* r = g.find_resource(a.resource);
      if (const std::uint32_t layers = slot_layers(p, *s, type); layers && r && r->layers != layers)
        diags.error(loc,
                    who + " writes " + std::to_string(layers) + " layers (" + s->layers_param + ") into '" +
                        a.resource + "', which has " + std::to_string(r->layers),
                    "give '" + a.resource + "' " + std::to_string(layers) +
                        " layers (fg::resolve_slot_layers does, as the YAML loader does)");
    }
  };
  check_side(p.reads, type.inputs, "input");
  check_side(p.writes, type.outputs, "output");
}

}  // namespace

GpuGraph::GpuGraph(Context& ctx, const GraphDesc& desc, const PassLibrary& lib, const GpuGraphOptions& opts,
                   Diagnostics& diags)
    : ctx_(ctx) {
  // Step 0: scratch slots get their resources, and what the scene does not need is left out.
  GraphDesc work = desc;
  bind_scratch_slots(work, lib.schemas());
  check_slot_resolutions(work, lib.schemas(), diags);
  if (opts.scene_facts) {
    SkipResult r = skip_unneeded_passes(work, lib.schemas(), *opts.scene_facts);
    work = std::move(r.graph);
    skipped_ = std::move(r.skipped);
  }
  const GraphDesc& g = work;
  impl_ = std::make_unique<Impl>(ctx, g);
  auto& im = *impl_;
  if (opts.compile.one_queue) im.res.share_nothing();

  // Step 1: the plan, with this device's memory requirements. Heaps split where the device's
  // largest allocation ends (2 GiB on lavapipe).
  CompileOptions copts = opts.compile;
  copts.max_heap_bytes = std::min<std::uint64_t>(copts.max_heap_bytes, ctx.max_allocation_bytes());
  copts.requirements = [&](const ResolvedResource& r) { return im.res.requirements(r); };
  plan_ = compile(g, copts, diags);
  if (diags.has_errors()) return;
  im.cache.init(plan_);

  // Step 2: every scheduled pass has a type the library knows, binds its slots as the schema
  // says, and has an implementation (or may be bypassed); every import has its image. Before any
  // allocation, so a graph that cannot run costs nothing, and every problem is reported at once.
  std::vector<std::map<std::string, ParamValue>> bound_params(g.passes.size());
  for (int p : plan_.order) {
    const auto& pd = g.passes[static_cast<std::size_t>(p)];
    if (pd.type.empty()) {
      diags.error(where(pd, g), "pass '" + pd.name + "' is abstract (no type), so it cannot run",
                  "abstract passes model a schedule for `fg plan`; give it a type to run it");
      continue;
    }
    const PassType* type = lib.schemas().find(pd.type);
    if (!type) {
      diags.error(where(pd, g), "pass '" + pd.name + "' has type '" + pd.type + "', which the library does not know",
                  suggest(pd.type, lib.schemas().names(), "types"));
      continue;
    }
    // The checks the loader made, for a graph that did not come through it.
    PassDecl decl = decl_of(pd);
    if (!decl.loc.known()) decl.loc = where(pd, g);
    bound_params[static_cast<std::size_t>(p)] = bind_pass(decl, *type, diags, true);
    check_accesses(pd, *type, g, diags);
    if (!type->dynamic_resolution) {
      const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
      const auto on_render = [&](const ResolvedAccess& a) {
        return plan_.graph.resources[static_cast<std::size_t>(a.resource)].resolution == Resolution::render;
      };
      if (std::any_of(rp.reads.begin(), rp.reads.end(), on_render) ||
          std::any_of(rp.writes.begin(), rp.writes.end(), on_render))
        im.fixed_scale_passes.push_back(pd.name + " (" + pd.type + ")");
    }
    if (pd.bypass || lib.find(pd.type)) continue;
    if (opts.allow_bypass) {
      bypassed_.push_back(pd.name);
    } else {
      diags.error(where(pd, g), "pass '" + pd.name + "' has type '" + pd.type + "', which has no implementation yet",
                  "`fg run --allow-bypass` (GpuGraphOptions::allow_bypass) forwards its input to its output "
                  "while the graph is being authored");
    }
  }
  if (!im.fixed_scale_passes.empty() && plan_.graph.render_scale < plan_.graph.max_render_scale) {
    std::string names;
    for (const auto& n : im.fixed_scale_passes) names += (names.empty() ? "" : ", ") + n;
    diags.error(g.render_scale_loc.known() ? g.render_scale_loc : SourceLoc{g.source, 0, 0},
                "the graph renders below its largest render scale, but these passes render only at the largest: " +
                    names,
                "give render_scale no `max` (or one equal to its scale), or use pass types that render a part of "
                "their images (PassType::dynamic_resolution)");
  }
  for (const auto& [name, ring] : opts.per_frame_imports) {
    const auto* r = g.find_resource(name);
    if (!r || !r->imported)
      diags.error(where_resource(g, name), "per-frame import '" + name + "' is not an imported resource of the graph",
                  "declare it imported, or drop it from per_frame_imports");
  }
  im.res.set_per_frame(opts.per_frame_imports);
  im.res.check_imports(plan_, opts.imports, g.source, diags);
  if (diags.has_errors()) return;

  // Before any allocation: a plan larger than the device's largest local heap cannot run.
  std::uint64_t device_local = 0;
  const auto& mp = ctx.memory_properties();
  for (std::uint32_t h = 0; h < mp.memoryHeapCount; ++h)
    if (mp.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      device_local = std::max<std::uint64_t>(device_local, mp.memoryHeaps[h].size);
  if (device_local > 0 && plan_.memory.aliased_bytes > device_local) {
    diags.error({g.source, 0, 0},
                "the graph needs " + std::to_string(plan_.memory.aliased_bytes) + " bytes of device memory, but " +
                    ctx.device_name() + " has " + std::to_string(device_local),
                "render at a smaller size, or with fewer or smaller resources");
    return;
  }

  // Step 3: heaps, images and buffers where the plan put them.
  im.res.create(plan_, opts.imports);
  allocated_bytes_ = im.res.allocated_bytes();

  // Step 4: pass instances, each resolving its own slots and reading its params once.
  im.pass_slots.assign(plan_.graph.passes.size(), {});
  for (int p : plan_.order) {
    auto& slots = im.pass_slots[static_cast<std::size_t>(p)];
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    for (const auto& a : rp.reads) slots.inputs[a.slot] = plan_.lifetimes.physical_of(a);
    for (const auto& a : rp.writes) slots.outputs[a.slot] = plan_.lifetimes.physical_of(a);
  }
  for (int p : plan_.order) {
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    const PassType& type = *lib.schemas().find(rp.type);
    const auto* impl = g.passes[static_cast<std::size_t>(p)].bypass ? nullptr : lib.find(rp.type);
    im.params.push_back(std::make_unique<Params>(type, rp.name, std::move(bound_params[static_cast<std::size_t>(p)]),
                                                 impl ? &impl->enums : nullptr));
    CreateContext cc{ctx,    rp,          type, *im.params.back(), im.pass_slots[static_cast<std::size_t>(p)],
                     im.res, opts.runtime};
    try {
      im.impls.push_back(impl ? impl->create(cc) : make_bypass(cc));
    } catch (const ShaderInterfaceError& e) {
      diags.error(where(g.passes[static_cast<std::size_t>(p)], g),
                  "pass '" + rp.name + "' (" + rp.type + "): " + e.what(),
                  "the implementation of '" + rp.type +
                      "' must list its bindings in the order of the shader's layout(binding = N), with the kinds "
                      "the shader declares, and push at least its push-constant block");
      im.impls.push_back(nullptr);
    } catch (const std::logic_error& e) {  // SchemaError, SlotError: the implementation and its schema disagree
      diags.error(where(g.passes[static_cast<std::size_t>(p)], g), e.what(),
                  "the implementation of '" + rp.type + "' and its schema disagree; fix the implementation");
      im.impls.push_back(nullptr);
    } catch (const PassCreateError& e) {
      diags.error(where(g.passes[static_cast<std::size_t>(p)], g), e.what(), e.hint());
      im.impls.push_back(nullptr);
    }
  }
  if (diags.has_errors()) return;
  if (!bypassed_.empty()) {
    std::string names;
    for (const auto& n : bypassed_) names += (names.empty() ? "" : ", ") + n;
    spdlog::warn("not implemented yet, bypassed (inputs forwarded to outputs): {}", names);
  }

  // Step 5: a timestamp pair per pass and frame parity; debug labels where the instance has them.
  VkDevice dev = ctx.device();
  im.timing = ctx.timestamp_period_ns() > 0 && !plan_.order.empty();
  im.serialize = opts.serialize_for_timing;
  if (im.timing) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = static_cast<std::uint32_t>(2 * plan_.order.size());
    for (auto& q : im.queries) {
      VkQueryPool pool = VK_NULL_HANDLE;
      check(vkCreateQueryPool(dev, &qi, nullptr, &pool), "vkCreateQueryPool");
      q = Unique<VkQueryPool>(pool, [dev](VkQueryPool x) { vkDestroyQueryPool(dev, x, nullptr); });
    }
  }
  im.begin_label = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(ctx.instance(), "vkCmdBeginDebugUtilsLabelEXT"));
  im.end_label = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(ctx.instance(), "vkCmdEndDebugUtilsLabelEXT"));
  ok_ = true;
}

void GpuGraph::set_view(const View& v) {
  if (const std::string problem = view_problem(v); !problem.empty()) throw Error("GpuGraph::set_view: " + problem);
  pending_view_ = v;
}

GpuGraph::~GpuGraph() {
  if (ctx_.device()) vkDeviceWaitIdle(ctx_.device());
  impl_->impls.clear();  // pass objects before the images they reference
}

std::vector<std::string> GpuGraph::carry_history_from(const GpuGraph& old) {
  std::vector<std::string> carried;
  if (!ok_ || !old.ok_ || !old.impl_->recorded || impl_->recorded) return carried;
  auto& im = *impl_;
  const auto& ours = plan_.lifetimes;
  const auto& theirs = old.plan_.lifetimes;
  for (std::size_t l = 0; l < plan_.graph.resources.size(); ++l) {
    const auto& r = plan_.graph.resources[l];
    const int prev = l < ours.prev_of.size() ? ours.prev_of[l] : -1;
    if (prev < 0 || r.kind != ResourceKind::texture) continue;
    for (std::size_t k = 0; k < old.plan_.graph.resources.size(); ++k) {
      const auto& o = old.plan_.graph.resources[k];
      if (o.name != r.name) continue;
      const int cur = k < theirs.current_of.size() ? theirs.current_of[k] : -1;
      const int old_prev = k < theirs.prev_of.size() ? theirs.prev_of[k] : -1;
      if (cur < 0 || old_prev < 0 || o.kind != r.kind || o.format != r.format || o.extent.width != r.extent.width ||
          o.extent.height != r.extent.height || o.mips != r.mips || o.layers != r.layers)
        break;
      // What `old` wrote in its last frame is its current copy then; it is in the layout the
      // next frame would have found it in as `@prev`.
      const BoundImage* src = old.impl_->res.image(cur, old.impl_->res.phase_of(old.impl_->last_recorded));
      if (!src) break;
      GpuGraph::Impl::Carry c;
      c.prev_phys = prev;
      c.src = src->image;
      c.src_layout = to_vk(old.plan_.barriers.initial_layout[static_cast<std::size_t>(old_prev)]);
      c.aspect = aspect_of(r.format);
      c.extent = r.extent;
      c.mips = r.mips;
      c.layers = r.layers;
      im.carries.push_back(c);
      im.res.set_carried(prev);
      carried.push_back(r.name);
      break;
    }
  }
  return carried;
}

const BoundImage* GpuGraph::image(const std::string& name, std::uint64_t frame_index) const {
  return impl_->res.image(plan_.physical_index(name), impl_->res.phase_of(frame_index));
}

}  // namespace fg::vk

namespace fg::vk {

bool GpuGraph::set_render_scale(float scale, std::string* why) {
  const auto fail = [&](std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  };
  if (!ok_) return fail("the graph did not build");
  const float largest = plan_.graph.max_render_scale;
  if (!(std::isfinite(scale) && scale > 0.0f && scale <= largest))
    return fail("render scale " + std::to_string(scale) + " is outside (0, " + std::to_string(largest) +
                "], the largest the graph's render-size images are allocated for (render_scale's `max`)");
  auto& im = *impl_;
  if (!im.fixed_scale_passes.empty() && scale != plan_.graph.max_render_scale) {
    std::string names;
    for (const auto& n : im.fixed_scale_passes) names += (names.empty() ? "" : ", ") + n;
    return fail("these passes render only at the largest render scale: " + names);
  }
  im.render_scale = scale;
  return true;
}

float GpuGraph::render_scale() const {
  if (!impl_) return 1.0f;
  return impl_->render_scale > 0 ? impl_->render_scale : plan_.graph.render_scale;
}

}  // namespace fg::vk
