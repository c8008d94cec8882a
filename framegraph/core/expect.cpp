#include "framegraph/core/expect.hpp"

#include <cstdio>
#include <string>

#include "framegraph/core/text.hpp"

namespace fg::expect {
namespace {

Result fail(std::string message) { return {false, std::move(message)}; }

std::string q(std::string_view s) { return quote(std::string(s)); }

// The pass's declaration index, or a failure naming the passes there are.
int pass_or(const CompiledGraph& plan, std::string_view name, Result& why) {
  const int i = plan.pass_index(std::string(name));
  if (i >= 0) return i;
  std::string names;
  for (std::size_t k = 0; k < plan.graph.passes.size() && k < 12; ++k)
    names += (k ? ", " : "") + plan.graph.passes[k].name;
  if (plan.graph.passes.size() > 12) names += ", ...";
  why = fail("the graph has no pass " + q(name) + " (its passes: " + names + ")");
  return -1;
}

// Why the plan has no physical copy `name`: never declared, not a history resource, or culled.
std::string missing_resource(const CompiledGraph& plan, std::string_view name) {
  const auto ref = split_history_ref(name);
  const bool prev = ref.frames > 0;
  const std::string base(ref.name);
  const ResolvedResource* res = nullptr;
  for (const auto& r : plan.graph.resources)
    if (r.name == base) res = &r;
  if (!res) {
    std::string names;
    for (std::size_t k = 0; k < plan.graph.resources.size() && k < 12; ++k)
      names += (k ? ", " : "") + std::string(plan.graph.resources[k].name);
    if (plan.graph.resources.size() > 12) names += ", ...";
    return "the graph declares no resource " + q(base) + " (its resources: " + (names.empty() ? "none" : names) + ")";
  }
  if (prev && !res->history) return q(base) + " is not a history resource, so it has no copy " + q(name);
  if (prev) return "no live pass reads " + q(name) + ", so the plan keeps no previous-frame copy of " + q(base);
  return "resource " + q(name) + " is culled with every pass that uses it, so the plan gives it no memory";
}

int physical_or(const CompiledGraph& plan, std::string_view name, Result& why) {
  const int i = plan.physical_index(std::string(name));
  if (i >= 0) return i;
  why = fail(missing_resource(plan, name));
  return -1;
}

// Two names of one rule that must differ: the same resource compared with itself says nothing.
bool distinct_or(std::string_view a, std::string_view b, Result& why) {
  if (a != b) return true;
  why = fail("it names " + q(a) + " twice: a resource always shares memory with itself; name two different resources");
  return false;
}

std::string bytes_text(std::uint64_t b) {
  const double mib = static_cast<double>(b) / (1024.0 * 1024.0);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu bytes (%.2f MiB)", static_cast<unsigned long long>(b), mib);
  return buf;
}

std::string where(const CompiledGraph& plan, int phys) {
  const auto& p = plan.memory.placements[static_cast<std::size_t>(phys)];
  if (p.heap < 0) return "not placed (imported)";
  return "heap " + std::to_string(p.heap) + ", bytes " + std::to_string(p.offset) + ".." +
         std::to_string(p.offset + p.size);
}

bool overlap(const Placement& a, const Placement& b) {
  return a.heap >= 0 && a.heap == b.heap && a.offset < b.offset + b.size && b.offset < a.offset + a.size;
}

}  // namespace

Result runs_before(const CompiledGraph& plan, std::string_view first, std::string_view second) {
  Result why;
  if (pass_or(plan, first, why) < 0 || pass_or(plan, second, why) < 0) return why;
  if (first == second) return fail("it names pass " + q(first) + " twice: a pass does not run before itself");
  const int a = plan.position_of(std::string(first)), b = plan.position_of(std::string(second));
  if (a < 0) return fail("pass " + q(first) + " is culled, so it does not run before " + q(second));
  if (b < 0) return fail("pass " + q(second) + " is culled, so " + q(first) + " does not run before it");
  if (a >= b)
    return fail("pass " + q(first) + " runs at position " + std::to_string(a) + ", after " + q(second) +
                " at position " + std::to_string(b));
  return {};
}

Result culled(const CompiledGraph& plan, std::string_view pass) {
  Result why;
  if (pass_or(plan, pass, why) < 0) return why;
  const int pos = plan.position_of(std::string(pass));
  if (pos >= 0) return fail("pass " + q(pass) + " is live: it runs at position " + std::to_string(pos));
  return {};
}

Result live(const CompiledGraph& plan, std::string_view pass) {
  Result why;
  if (pass_or(plan, pass, why) < 0) return why;
  if (plan.position_of(std::string(pass)) < 0)
    return fail("pass " + q(pass) + " is culled: no output, exported resource or side effect needs what it writes");
  return {};
}

Result share_memory(const CompiledGraph& plan, std::string_view a, std::string_view b) {
  Result why;
  if (!distinct_or(a, b, why)) return why;
  const int i = physical_or(plan, a, why), j = i < 0 ? -1 : physical_or(plan, b, why);
  if (i < 0 || j < 0) return why;
  const auto& pa = plan.memory.placements[static_cast<std::size_t>(i)];
  const auto& pb = plan.memory.placements[static_cast<std::size_t>(j)];
  if (!overlap(pa, pb))
    return fail(q(a) + " (" + where(plan, i) + ") and " + q(b) + " (" + where(plan, j) + ") do not share memory");
  return {};
}

Result never_share_memory(const CompiledGraph& plan, std::string_view a, std::string_view b) {
  Result why;
  if (!distinct_or(a, b, why)) return why;
  // A name the plan lacks is a failure, never a vacuous pass: the rule would check nothing.
  const int i = physical_or(plan, a, why), j = i < 0 ? -1 : physical_or(plan, b, why);
  if (i < 0 || j < 0) return why;
  const auto& pa = plan.memory.placements[static_cast<std::size_t>(i)];
  const auto& pb = plan.memory.placements[static_cast<std::size_t>(j)];
  if (overlap(pa, pb))
    return fail(q(a) + " (" + where(plan, i) + ") and " + q(b) + " (" + where(plan, j) +
                ") share memory: their lifetimes do not overlap, so the placer aliased them");
  return {};
}

Result memory_at_most(const CompiledGraph& plan, std::uint64_t bytes) {
  if (plan.memory.aliased_bytes > bytes)
    return fail("the plan allocates " + bytes_text(plan.memory.aliased_bytes) + ", over " + bytes_text(bytes) +
                " (peak live " + bytes_text(plan.memory.peak_live_bytes) + ", unaliased " +
                bytes_text(plan.memory.unaliased_bytes) + ")");
  return {};
}

Result no_barrier_between(const CompiledGraph& plan, std::string_view first, std::string_view second,
                          std::string_view resource) {
  Result why = runs_before(plan, first, second);
  if (!why) return why;
  const int r = physical_or(plan, resource, why);
  if (r < 0) return why;
  const int a = plan.position_of(std::string(first)), b = plan.position_of(std::string(second));
  for (int pos = a + 1; pos <= b; ++pos)
    for (const auto& barrier : plan.barriers.before_pass[static_cast<std::size_t>(pos)])
      if (barrier.resource == r) {
        const auto& pass = plan.graph.passes[static_cast<std::size_t>(plan.order[static_cast<std::size_t>(pos)])];
        return fail("a barrier on " + q(resource) + " is recorded before pass " + quote(pass.name) + " (" +
                    std::string(to_string(barrier.old_layout)) + " -> " + std::string(to_string(barrier.new_layout)) +
                    (barrier.aliasing ? ", taking over aliased memory" : "") + "), between " + q(first) + " and " +
                    q(second));
      }
  return {};
}

Result two_copies(const CompiledGraph& plan, std::string_view history_resource) {
  const std::string name(history_resource);
  Result why;
  if (const auto ref = split_history_ref(name); ref.frames > 0)
    return fail("name the history resource itself, " + q(std::string(ref.name)) + ": " + q(name) +
                " is its previous-frame copy");
  const int cur = physical_or(plan, name, why);
  if (cur < 0) return why;
  const int prev = plan.physical_index(name + "@prev");
  if (prev < 0) {
    for (const auto& res : plan.graph.resources)
      if (res.name == name && !res.history)
        return fail(q(name) + " is not a history resource (add `history: true`)");
    return fail(q(name) + " has one copy: no live pass reads " + q(name + "@prev"));
  }
  const auto& pc = plan.memory.placements[static_cast<std::size_t>(cur)];
  const auto& pp = plan.memory.placements[static_cast<std::size_t>(prev)];
  if (overlap(pc, pp))
    return fail(q(name) + " and " + q(name + "@prev") + " share memory (" + where(plan, cur) + ")");
  return {};
}

// The cached resources a conditional pass runs for, by name.
std::string conditional_on(const CompiledGraph& plan, int pass) {
  std::string names;
  for (int k : plan.conditional.on[static_cast<std::size_t>(pass)])
    names += (names.empty() ? "" : ", ") +
             q(plan.graph.resources[static_cast<std::size_t>(plan.conditional.cached[static_cast<std::size_t>(k)])].name.str());
  return names;
}

Result conditional(const CompiledGraph& plan, std::string_view pass) {
  Result why = live(plan, pass);
  if (!why) return why;
  const int i = plan.pass_index(std::string(pass));
  if (plan.conditional.conditional(i)) return {};
  if (!plan.conditional.any())
    return fail("pass " + q(pass) + " runs every frame: the graph has no live cached resource");
  return fail("pass " + q(pass) +
              " runs every frame: it writes no cached resource, and something that runs every frame (or an output, "
              "a side effect, a history resource) needs what it writes");
}

Result every_frame(const CompiledGraph& plan, std::string_view pass) {
  Result why = live(plan, pass);
  if (!why) return why;
  const int i = plan.pass_index(std::string(pass));
  if (!plan.conditional.conditional(i)) return {};
  return fail("pass " + q(pass) + " is conditional: it runs only on frames where " + conditional_on(plan, i) +
              (plan.conditional.on[static_cast<std::size_t>(i)].size() == 1 ? " is" : " are") + " stale");
}

Result cached_untouched_when_fresh(const CompiledGraph& plan, std::string_view resource) {
  Result why;
  const int r = physical_or(plan, resource, why);
  if (r < 0) return why;
  const auto& phys = plan.lifetimes.phys[static_cast<std::size_t>(r)];
  if (phys.role != Role::cached) return fail(q(resource) + " is not cached (add `cached: true`)");
  const auto& mine = plan.memory.placements[static_cast<std::size_t>(r)];
  for (std::size_t j = 0; j < plan.memory.placements.size(); ++j)
    if (static_cast<int>(j) != r && plan.memory.placements[j].heap == mine.heap)
      return fail(q(resource) + " shares heap " + std::to_string(mine.heap) + " with " +
                  quote(plan.lifetimes.phys[j].name.str()));
  const auto& steady = plan.steady_barriers();
  for (std::size_t pos = 0; pos < steady.before_pass.size(); ++pos)
    for (const auto& b : steady.before_pass[pos])
      if (b.resource == r) {
        const auto& pass = plan.graph.passes[static_cast<std::size_t>(plan.order[pos])];
        return fail("on frames where every cached resource is fresh, a barrier on " + q(resource) +
                    " is recorded before pass " + quote(pass.name.str()) + " (" + std::string(to_string(b.old_layout)) +
                    " -> " + std::string(to_string(b.new_layout)) + ")");
      }
  for (const auto& b : steady.frame_end)
    if (b.resource == r)
      return fail("on frames where every cached resource is fresh, a barrier on " + q(resource) +
                  " is recorded at frame end (" + std::string(to_string(b.old_layout)) + " -> " +
                  std::string(to_string(b.new_layout)) + ")");
  return {};
}

}  // namespace fg::expect
