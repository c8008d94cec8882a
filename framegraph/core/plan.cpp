// compile() and the CompiledGraph queries.
#include "framegraph/core/plan.hpp"

#include <charconv>

namespace fg {

bool parse_size(const std::string& s, Extent2D& out) {
  const auto x = s.find_first_of("xX");
  if (x == std::string::npos) return false;
  std::uint32_t w = 0, h = 0;
  auto [p1, e1] = std::from_chars(s.data(), s.data() + x, w);
  auto [p2, e2] = std::from_chars(s.data() + x + 1, s.data() + s.size(), h);
  if (e1 != std::errc() || e2 != std::errc() || p1 != s.data() + x || p2 != s.data() + s.size()) return false;
  if (w == 0 || h == 0 || w > CompileOptions{}.max_extent || h > CompileOptions{}.max_extent) return false;
  out = {w, h};
  return true;
}

int CompiledGraph::pass_index(const std::string& pass) const {
  for (std::size_t i = 0; i < graph.passes.size(); ++i)
    if (graph.passes[i].name == pass) return static_cast<int>(i);
  return -1;
}

int CompiledGraph::position_of(const std::string& pass) const {
  const int i = pass_index(pass);
  for (std::size_t pos = 0; pos < order.size(); ++pos)
    if (order[pos] == i) return static_cast<int>(pos);
  return -1;
}

bool CompiledGraph::is_culled(const std::string& pass) const {
  const int i = pass_index(pass);
  return i >= 0 && !culled.pass_alive[static_cast<std::size_t>(i)];
}

int CompiledGraph::physical_index(const std::string& name) const {
  for (std::size_t i = 0; i < lifetimes.phys.size(); ++i)
    if (lifetimes.phys[i].name == name) return static_cast<int>(i);
  return -1;
}

const PhysicalResource* CompiledGraph::physical(const std::string& name) const {
  const int i = physical_index(name);
  return i < 0 ? nullptr : &lifetimes.phys[static_cast<std::size_t>(i)];
}

const Placement* CompiledGraph::placement(const std::string& name) const {
  const int i = physical_index(name);
  return i < 0 ? nullptr : &memory.placements[static_cast<std::size_t>(i)];
}

Slice<const Barrier> CompiledGraph::barriers_before(const std::string& pass) const {
  const int pos = position_of(pass);
  if (pos < 0) return {};
  const auto& list = barriers.before_pass[static_cast<std::size_t>(pos)];
  return {list.data(), list.size()};
}

BarrierPlan barriers_for(const CompiledGraph& plan, const std::vector<unsigned char>& stale, BarrierPlan storage) {
  if (!plan.conditional.any())
    return plan_barriers(plan.graph, plan.order, plan.lifetimes, plan.memory, std::move(storage));
  return plan_barriers(plan.graph, plan.order, plan.lifetimes, plan.memory, plan.conditional.positions(plan.order),
                       plan.conditional.skipped(plan.order, stale), std::move(storage));
}

CompiledGraph compile(const GraphDesc& g, const CompileOptions& opts, Diagnostics& diags, CompiledGraph storage) {
  CompiledGraph plan;
  Diagnostics local;
  plan.graph = validate(g, opts, local, std::move(storage.graph));
  const bool ok = !local.has_errors();
  diags.append(local);
  if (!ok) return plan;
  plan.culled = cull(plan.graph, std::move(storage.culled));
  plan.order = opts.schedule.value_or(g.schedule) == Schedule::memory
                   ? schedule_for_memory(plan.graph, plan.culled, opts, std::move(storage.order))
                   : schedule(plan.graph, plan.culled, std::move(storage.order));
  Diagnostics cached_diags;
  plan.conditional = find_conditional(g, plan.graph, plan.culled, plan.order, cached_diags);
  diags.append(cached_diags);
  if (cached_diags.has_errors()) return plan;
  plan.lifetimes = compute_lifetimes(plan.graph, plan.culled, plan.order, std::move(storage.lifetimes));
  plan.memory = plan_memory(plan.graph, plan.lifetimes, opts, std::move(storage.memory));
  if (plan.conditional.any()) {
    const auto conditional = plan.conditional.positions(plan.order);
    const std::vector<unsigned char> all_stale(plan.conditional.cached.size(), 1), none_stale(all_stale.size(), 0);
    plan.barriers = plan_barriers(plan.graph, plan.order, plan.lifetimes, plan.memory, conditional,
                                  plan.conditional.skipped(plan.order, all_stale), std::move(storage.barriers));
    plan.steady = plan_barriers(plan.graph, plan.order, plan.lifetimes, plan.memory, conditional,
                                plan.conditional.skipped(plan.order, none_stale), std::move(storage.steady));
  } else {
    plan.barriers = plan_barriers(plan.graph, plan.order, plan.lifetimes, plan.memory, std::move(storage.barriers));
  }
  plan.queues = plan_queues(plan.graph, plan.order, plan.lifetimes, plan.memory, plan.barriers,
                            plan.conditional.any() ? plan.conditional.positions(plan.order) : std::vector<unsigned char>{});
  if (plan.order.empty() && !g.passes.empty()) {
    diags.warning({g.source, 0, 0}, "every pass was culled: nothing reaches an output or has a side effect",
                  "list the resources you want under `outputs:`");
  }
  // Bytes, not std::vector<bool>'s bits: a store each instead of a read-modify-write.
  std::vector<unsigned char> used(g.resources.size(), 0);
  for (const auto& a : plan.graph.access_pool) used[static_cast<std::size_t>(a.resource)] = 1;
  for (std::size_t r = 0; r < g.resources.size(); ++r) {
    if (used[r] || plan.graph.resources[r].output) continue;
    SourceLoc l = g.resources[r].loc;
    if (l.file.empty()) l.file = g.source;
    diags.warning(l, "resource '" + g.resources[r].name + "' is declared but no pass uses it", "remove it");
  }
  return plan;
}

}  // namespace fg
