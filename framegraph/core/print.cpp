// Text, JSON and Graphviz DOT renderings of a compiled plan.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "framegraph/core/plan.hpp"

namespace fg {
namespace {

std::string_view role_name(Role r) {
  switch (r) {
    case Role::transient:
      return "transient";
    case Role::imported:
      return "imported";
    case Role::history_current:
      return "history_current";
    case Role::history_prev:
      return "history_prev";
    case Role::cached:
      return "cached";
  }
  return "transient";
}

std::string_view heap_role_name(HeapRole r) {
  switch (r) {
    case HeapRole::general:
      return "general";
    case HeapRole::history_prev_slot:
      return "history_prev_slot";
    case HeapRole::history_current_slot:
      return "history_current_slot";
    case HeapRole::cached:
      return "cached";
  }
  return "general";
}

std::string access_resource_name(const CompiledGraph& plan, const ResolvedAccess& a) {
  const int pi = plan.culled.pass_alive.empty() ? -1 : plan.lifetimes.physical_of(a);
  if (pi >= 0) return plan.lifetimes.phys[static_cast<std::size_t>(pi)].name;
  const auto& name = plan.graph.resources[static_cast<std::size_t>(a.resource)].name;
  return name + history_suffix(a.prev);
}

// How many copies of a logical resource rotate across frames: 1 + its older copies.
int copies_of(const CompiledGraph& plan, int logical) {
  const auto& life = plan.lifetimes;
  const auto l = static_cast<std::size_t>(logical);
  if (l >= life.prev_of.size() || life.prev_of[l] < 0) return 1;
  int copies = 2;
  while (life.older_of(l, copies) >= 0) ++copies;
  return copies;
}

// The deepest `@prevK` any pass reads of each resource, culled passes too (the DOT's nodes).
std::vector<int> deepest_reads(const ValidatedGraph& g) {
  std::vector<int> deepest(g.resources.size(), 0);
  for (const auto& p : g.passes)
    for (const auto& a : p.reads)
      if (a.resource >= 0)
        deepest[static_cast<std::size_t>(a.resource)] =
            std::max<int>(deepest[static_cast<std::size_t>(a.resource)], a.prev);
  return deepest;
}

nlohmann::ordered_json barrier_json(const CompiledGraph& plan, const Barrier& b) {
  return {{"resource", plan.lifetimes.phys[static_cast<std::size_t>(b.resource)].name},
          {"old_layout", to_string(b.old_layout)},
          {"new_layout", to_string(b.new_layout)},
          {"src_stage", stage_names(b.src_stages)},
          {"dst_stage", stage_names(b.dst_stages)},
          {"src_access", access_bit_names(b.src_access)},
          {"dst_access", access_bit_names(b.dst_access)},
          {"aliasing", b.aliasing}};
}

std::string human_bytes(std::uint64_t b) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  if (b >= (1ull << 20))
    o << static_cast<double>(b) / (1 << 20) << " MiB";
  else if (b >= 1024)
    o << static_cast<double>(b) / 1024 << " KiB";
  else
    o << b << " B";
  return o.str();
}

// The cached resources a conditional pass runs for, by name: "probe, lut".
std::vector<std::string> conditional_names(const CompiledGraph& plan, std::size_t pass) {
  std::vector<std::string> names;
  if (pass >= plan.conditional.on.size()) return names;
  for (int k : plan.conditional.on[pass])
    names.emplace_back(
        plan.graph.resources[static_cast<std::size_t>(plan.conditional.cached[static_cast<std::size_t>(k)])].name);
  return names;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

nlohmann::ordered_json update_json(const ResolvedResource& r) {
  switch (r.update) {
    case CacheUpdate::once:
      return "once";
    case CacheUpdate::every:
      return {{"every", r.every}};
    case CacheUpdate::on_change:
      break;
  }
  return "on_change";
}

std::string extent_text(const ResolvedResource& r) {
  if (r.kind == ResourceKind::buffer) return std::to_string(r.buffer_bytes) + " B buffer";
  return std::to_string(r.extent.width) + "x" + std::to_string(r.extent.height) + " " +
         std::string(to_string(r.format)) + (r.resolution == Resolution::render ? " (render size)" : "");
}

// Whether the graph renders at another size than it displays: only then do plans name the two.
bool two_sizes(const ValidatedGraph& g) {
  return g.render_scale != 1.0f || g.max_render_scale != 1.0f ||
         std::any_of(g.resources.begin(), g.resources.end(),
                     [](const ResolvedResource& r) { return r.resolution == Resolution::render; });
}

std::string scale_text(float s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

std::string_view queue_name(SubmitQueue q) { return q == SubmitQueue::compute ? "compute" : "main"; }

// The queue a live pass is submitted to; "main" for a plan on one queue.
std::string_view submit_queue_of(const CompiledGraph& plan, int pos) {
  return plan.queues.any() ? queue_name(plan.queues.queue_of[static_cast<std::size_t>(pos)]) : "main";
}

// Names of the passes of one batch, for the text and DOT.
std::string batch_passes(const CompiledGraph& plan, const SubmitBatch& b) {
  std::string s;
  for (int pos = b.first; pos < b.end; ++pos)
    s += (s.empty() ? "" : ", ") + plan.graph.passes[static_cast<std::size_t>(plan.order[static_cast<std::size_t>(pos)])].name.str();
  return s.empty() ? "(none)" : s;
}

nlohmann::ordered_json queues_json(const CompiledGraph& plan) {
  using json = nlohmann::ordered_json;
  const auto& q = plan.queues;
  json batches = json::array();
  for (std::size_t i = 0; i < q.batches.size(); ++i) {
    const auto& b = q.batches[i];
    json waits = json::array();
    for (const auto& w : b.waits) waits.push_back({{"batch", w.batch}, {"stages", stage_names(w.stages)}});
    json passes = json::array();
    for (int pos = b.first; pos < b.end; ++pos)
      passes.push_back(plan.graph.passes[static_cast<std::size_t>(plan.order[static_cast<std::size_t>(pos)])].name);
    batches.push_back({{"index", i},
                       {"queue", queue_name(b.queue)},
                       {"first", b.first},
                       {"end", b.end},
                       {"passes", passes},
                       {"waits", waits},
                       {"signals", b.signals}});
  }
  json shared = json::array();
  for (int l : q.shared) shared.push_back(plan.graph.resources[static_cast<std::size_t>(l)].name);
  return {{"batches", batches},
          {"semaphore_waits", q.wait_count()},
          {"sharing", "concurrent"},
          {"shared_resources", shared}};
}

}  // namespace

std::string to_json(const CompiledGraph& plan, int indent) {
  using json = nlohmann::ordered_json;
  const auto& g = plan.graph;
  json passes = json::array();
  std::vector<int> position(g.passes.size(), -1);
  for (std::size_t pos = 0; pos < plan.order.size(); ++pos)
    position[static_cast<std::size_t>(plan.order[pos])] = static_cast<int>(pos);
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    const auto& p = g.passes[i];
    json j;
    j["name"] = p.name;
    j["type"] = p.type.empty() ? json(nullptr) : json(p.type);
    j["queue"] = to_string(p.queue);
    const bool alive = position[i] >= 0;
    j["order"] = alive ? json(position[i]) : json(nullptr);
    j["culled"] = !alive;
    if (plan.queues.any()) j["submit_queue"] = alive ? json(submit_queue_of(plan, position[i])) : json(nullptr);
    auto list = [&](const Slice<ResolvedAccess>& v) {
      json a = json::array();
      for (const auto& x : v) {
        json e{{"resource", access_resource_name(plan, x)}, {"access", to_string(x.access)}};
        if (!x.slot.empty()) e["slot"] = x.slot.str();
        a.push_back(e);
      }
      return a;
    };
    j["reads"] = list(p.reads);
    j["writes"] = list(p.writes);
    json bs = json::array();
    if (alive)
      for (const auto& b : plan.barriers.before_pass[static_cast<std::size_t>(position[i])])
        bs.push_back(barrier_json(plan, b));
    j["barriers"] = bs;
    if (plan.conditional.any()) {
      // Conditional passes run only when one of these is stale; steady_barriers are what a frame
      // with every cached resource fresh records before the pass (none where the pass is skipped).
      j["conditional_on"] = conditional_names(plan, i);
      json steady = json::array();
      if (alive)
        for (const auto& b : plan.steady.before_pass[static_cast<std::size_t>(position[i])])
          steady.push_back(barrier_json(plan, b));
      j["steady_barriers"] = steady;
    }
    passes.push_back(j);
  }
  json resources = json::array();
  for (std::size_t i = 0; i < plan.lifetimes.phys.size(); ++i) {
    const auto& p = plan.lifetimes.phys[i];
    const auto& r = g.resources[static_cast<std::size_t>(p.logical)];
    const auto& pl = plan.memory.placements[i];
    json j{{"name", p.name},
           {"kind", r.kind == ResourceKind::texture ? "texture" : "buffer"},
           {"format", r.kind == ResourceKind::texture ? json(to_string(r.format)) : json(nullptr)},
           {"extent", json::array({r.extent.width, r.extent.height})},
           {"mips", r.mips},
           {"layers", r.layers},
           {"bytes", pl.size},
           {"history", r.history},
           {"imported", r.imported},
           {"exported", r.exported},
           {"output", r.output},
           {"role", role_name(p.role)},
           {"first_use", p.first_use},
           {"last_use", p.last_use},
           {"heap", pl.heap},
           {"offset", pl.offset},
           {"initial_layout", to_string(plan.barriers.initial_layout[i])}};
    if (r.history) j["first_frame"] = r.first_frame == FirstFrame::clear ? "clear" : "invalid";
    if (p.role == Role::history_current || p.role == Role::history_prev) {
      j["age"] = p.age;
      j["copies"] = copies_of(plan, p.logical);
    }
    if (r.cached) {
      j["cached"] = true;
      j["update"] = update_json(r);
    }
    if (two_sizes(g) && r.kind == ResourceKind::texture) j["resolution"] = to_string(r.resolution);
    resources.push_back(j);
  }
  json heaps = json::array();
  for (const auto& h : plan.memory.heaps) {
    json j{{"index", h.index}, {"bytes", h.bytes}, {"role", heap_role_name(h.role)}};
    if (h.history_resource >= 0) j["history"] = g.resources[static_cast<std::size_t>(h.history_resource)].name;
    if (h.copies > 0) {
      j["age"] = h.age;
      j["copies"] = h.copies;
      j["partner"] = h.partner;
    }
    heaps.push_back(j);
  }
  json frame_end = json::array();
  for (const auto& b : plan.barriers.frame_end) frame_end.push_back(barrier_json(plan, b));
  json out{{"output_size", json::array({g.output_size.width, g.output_size.height})},
           {"passes", passes},
           {"resources", resources},
           {"memory",
            {{"unaliased_bytes", plan.memory.unaliased_bytes},
             {"aliased_bytes", plan.memory.aliased_bytes},
             {"peak_live_bytes", plan.memory.peak_live_bytes},
             {"heaps", heaps}}},
           {"frame_end_barriers", frame_end}};
  if (two_sizes(g)) {
    out["render_size"] = json::array({g.render_size.width, g.render_size.height});
    out["render_scale"] = g.render_scale;
    out["max_render_scale"] = g.max_render_scale;
  }
  if (plan.conditional.any()) {
    json steady_end = json::array();
    for (const auto& b : plan.steady.frame_end) steady_end.push_back(barrier_json(plan, b));
    out["steady_frame_end_barriers"] = steady_end;
  }
  if (plan.queues.any()) out["queues"] = queues_json(plan);
  return out.dump(indent, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string to_text(const CompiledGraph& plan) {
  const auto& g = plan.graph;
  std::ostringstream o;
  o << "output " << g.output_size.width << "x" << g.output_size.height;
  if (two_sizes(g)) {
    const Extent2D now = render_size_of(g.output_size, g.render_scale);
    o << " (display), render " << now.width << "x" << now.height << " (scale " << scale_text(g.render_scale);
    if (g.max_render_scale != g.render_scale)
      o << "; render-size images allocated for " << g.render_size.width << "x" << g.render_size.height << ", scale "
        << scale_text(g.max_render_scale);
    o << ")";
  }
  o << ", " << plan.order.size() << " of " << g.passes.size() << " passes live\n\npasses (execution order):\n";
  for (std::size_t pos = 0; pos < plan.order.size(); ++pos) {
    const auto& p = g.passes[static_cast<std::size_t>(plan.order[pos])];
    const auto on = conditional_names(plan, static_cast<std::size_t>(plan.order[pos]));
    o << "  " << pos << ". " << p.name << (p.type.empty() ? " (abstract)" : " [" + p.type + "]")
      << (on.empty() ? "" : "  conditional: runs when " + joined(on) + (on.size() == 1 ? " is" : " are") + " stale")
      << (plan.queues.any() && plan.queues.queue_of[pos] == SubmitQueue::compute ? "  on the compute queue" : "")
      << "\n";
    const auto barrier_line = [&](const char* what, const Barrier& b) {
      o << "       " << what << " " << plan.lifetimes.phys[static_cast<std::size_t>(b.resource)].name << ": "
        << to_string(b.old_layout) << " -> " << to_string(b.new_layout) << ", " << stage_names(b.src_stages) << " -> "
        << stage_names(b.dst_stages) << (b.aliasing ? " (aliasing)" : "") << "\n";
    };
    for (const auto& b : plan.barriers.before_pass[pos]) barrier_line("barrier", b);
    // Frames with every cached resource fresh: a skipped pass records nothing; the others may
    // record other barriers than on the frames the conditional passes run, shown where they do.
    if (plan.conditional.any() && on.empty()) {
      const auto full = plan.barriers.before_pass[pos];
      const auto steady = plan.steady.before_pass[pos];
      const bool same = full.size() == steady.size() &&
                        std::equal(full.begin(), full.end(), steady.begin(), [](const Barrier& a, const Barrier& b) {
                          return a.resource == b.resource && a.old_layout == b.old_layout &&
                                 a.new_layout == b.new_layout && a.src_stages == b.src_stages &&
                                 a.dst_stages == b.dst_stages && a.aliasing == b.aliasing;
                        });
      if (!same) {
        std::string gone;
        for (const auto& b : full) {
          const bool kept =
              std::any_of(steady.begin(), steady.end(), [&](const Barrier& s) { return s.resource == b.resource; });
          if (!kept)
            gone += (gone.empty() ? "" : ", ") + plan.lifetimes.phys[static_cast<std::size_t>(b.resource)].name.str();
        }
        o << "       on steady frames" << (gone.empty() ? "" : " (no barrier on " + gone + ")") << ":\n";
        for (const auto& b : steady) barrier_line("  barrier", b);
      }
    }
    for (const auto& a : p.reads)
      o << "       reads  " << access_resource_name(plan, a) << " as " << to_string(a.access) << "\n";
    for (const auto& a : p.writes)
      o << "       writes " << access_resource_name(plan, a) << " as " << to_string(a.access) << "\n";
  }
  bool any_culled = false;
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    if (plan.culled.pass_alive[i]) continue;
    if (!any_culled) o << "\nculled (nothing live reads their outputs):\n";
    any_culled = true;
    o << "  " << g.passes[i].name << "\n";
  }
  o << "\nresources:\n";
  for (std::size_t i = 0; i < plan.lifetimes.phys.size(); ++i) {
    const auto& p = plan.lifetimes.phys[i];
    const auto& r = g.resources[static_cast<std::size_t>(p.logical)];
    const auto& pl = plan.memory.placements[i];
    o << "  " << p.name << "  " << extent_text(r) << "  " << role_name(p.role) << "  uses " << p.first_use << ".."
      << p.last_use;
    if (pl.heap >= 0) o << "  heap " << pl.heap << " @ " << pl.offset << "  " << human_bytes(pl.size);
    // History deeper than @prev: which of the rotating copies this is (two copies say nothing new).
    if (const int copies = copies_of(plan, p.logical); copies > 2)
      o << "  copy " << static_cast<int>(p.age) << " of " << copies << " ("
        << (p.age == 0 ? std::string("this frame's")
                       : std::to_string(p.age) + (p.age == 1 ? " frame old" : " frames old"))
        << ")";
    o << "\n";
  }
  const auto& m = plan.memory;
  o << "\nmemory: unaliased " << human_bytes(m.unaliased_bytes) << ", aliased " << human_bytes(m.aliased_bytes)
    << ", peak live " << human_bytes(m.peak_live_bytes) << ", " << m.heaps.size() << " heap(s)\n";
  for (const auto& b : plan.barriers.frame_end) {
    o << "frame end: " << plan.lifetimes.phys[static_cast<std::size_t>(b.resource)].name << " "
      << to_string(b.old_layout) << " -> " << to_string(b.new_layout) << "\n";
  }
  if (plan.conditional.any()) {
    std::size_t skipped = 0;
    for (int p : plan.order) skipped += plan.conditional.conditional(p);
    o << "steady frames (every cached resource fresh): " << skipped << " conditional pass(es) skipped\n";
    for (const auto& b : plan.steady.frame_end)
      o << "steady frame end: " << plan.lifetimes.phys[static_cast<std::size_t>(b.resource)].name << " "
        << to_string(b.old_layout) << " -> " << to_string(b.new_layout) << "\n";
  }
  if (plan.queues.any()) {
    const auto& q = plan.queues;
    o << "\nqueues: " << q.batches.size() << " batches, " << q.wait_count() << " semaphore wait(s)";
    std::string shared;
    for (int l : q.shared) shared += (shared.empty() ? "" : ", ") + g.resources[static_cast<std::size_t>(l)].name.str();
    o << (shared.empty() ? std::string() : "; concurrent sharing for " + shared) << "\n";
    for (std::size_t i = 0; i < q.batches.size(); ++i) {
      const auto& b = q.batches[i];
      o << "  batch " << i << " (" << queue_name(b.queue) << "): " << batch_passes(plan, b)
        << (b.signals ? "  signals" : "") << "\n";
      for (const auto& w : b.waits)
        o << "       waits for batch " << w.batch << " (" << queue_name(q.batches[static_cast<std::size_t>(w.batch)].queue)
          << ") at " << stage_names(w.stages) << "\n";
    }
  }
  return o.str();
}

std::string to_dot(const CompiledGraph& plan) {
  const auto& g = plan.graph;
  auto esc = [](const std::string& s) {
    std::string r;
    for (char ch : s) {
      if (ch == '"' || ch == '\\') r += '\\';
      r += ch;
    }
    return r;
  };
  auto q = [&](const std::string& s) { return '"' + esc(s) + '"'; };
  // Two-line labels: each line escaped, joined by DOT's own line break.
  auto label2 = [&](const std::string& a, const std::string& b) { return '"' + esc(a) + "\\n" + esc(b) + '"'; };
  std::ostringstream o;
  o << "digraph framegraph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  std::vector<int> position(g.passes.size(), -1);
  for (std::size_t pos = 0; pos < plan.order.size(); ++pos)
    position[static_cast<std::size_t>(plan.order[pos])] = static_cast<int>(pos);
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    const auto& p = g.passes[i];
    const bool alive = position[i] >= 0;
    const std::string title = (alive ? std::to_string(position[i]) + ". " : std::string()) + p.name;
    const auto on = conditional_names(plan, i);
    const bool compute = alive && plan.queues.any() &&
                         plan.queues.queue_of[static_cast<std::size_t>(position[i])] == SubmitQueue::compute;
    const std::string second = (p.type.empty() ? "" : "[" + p.type + "]") +
                               (on.empty() ? "" : " when " + joined(on) + " stale") +
                               (compute ? (p.type.empty() && on.empty() ? "" : " ") + std::string("compute queue") : "");
    o << "  " << q("pass:" + p.name) << " [shape=box, label=" << (second.empty() ? q(title) : label2(title, second))
      << (alive ? "" : ", style=dashed, color=gray") << (on.empty() ? "" : ", style=\"rounded,dashed\", color=blue")
      << (compute ? ", style=filled, fillcolor=lightgoldenrod1" : "") << "];\n";
  }
  // The semaphores: each wait as an edge from the last pass of the batch waited for to the first
  // pass of the waiting one (the frame's framing batches, when empty, as small points).
  if (plan.queues.any()) {
    const auto& bs = plan.queues.batches;
    const auto node_of = [&](std::size_t bi, bool last) {
      const auto& b = bs[bi];
      if (b.first == b.end) return q("batch:" + std::to_string(bi));
      const int pos = last ? b.end - 1 : b.first;
      return q("pass:" + g.passes[static_cast<std::size_t>(plan.order[static_cast<std::size_t>(pos)])].name.str());
    };
    for (std::size_t bi = 0; bi < bs.size(); ++bi)
      if (bs[bi].first == bs[bi].end)
        o << "  " << q("batch:" + std::to_string(bi)) << " [shape=point, xlabel="
          << q(bi == 0 ? "frame start" : "join") << "];\n";
    for (std::size_t bi = 0; bi < bs.size(); ++bi)
      for (const auto& w : bs[bi].waits)
        o << "  " << node_of(static_cast<std::size_t>(w.batch), true) << " -> " << node_of(bi, false)
          << " [style=bold, color=red, label=" << q("semaphore: " + stage_names(w.stages)) << "];\n";
  }
  const auto deepest = deepest_reads(g);
  for (std::size_t r = 0; r < g.resources.size(); ++r) {
    const auto& res = g.resources[r];
    const bool alive = !plan.culled.resource_alive.empty() && plan.culled.resource_alive[r];
    o << "  " << q("res:" + res.name) << " [shape=ellipse, label=" << label2(res.name, extent_text(res))
      << (alive ? "" : ", style=dashed, color=gray") << (res.output ? ", peripheries=2" : "")
      << (res.cached ? ", shape=octagon, color=blue" : "") << "];\n";
    if (res.history) {
      for (int k = 1; k <= std::max(1, deepest[r]); ++k) {
        const std::string copy = res.name + history_suffix(static_cast<std::uint32_t>(k));
        o << "  " << q("res:" + copy) << " [shape=ellipse, style=dotted, label=" << q(copy) << "];\n";
      }
    }
  }
  for (std::size_t i = 0; i < g.passes.size(); ++i) {
    const auto& p = g.passes[i];
    for (const auto& a : p.reads) {
      const auto& name = g.resources[static_cast<std::size_t>(a.resource)].name;
      o << "  " << q("res:" + name + history_suffix(a.prev)) << " -> " << q("pass:" + p.name) << " [label=\""
        << to_string(a.access) << "\"" << (a.prev ? ", style=dotted" : "") << "];\n";
    }
    for (const auto& a : p.writes) {
      o << "  " << q("pass:" + p.name) << " -> " << q("res:" + g.resources[static_cast<std::size_t>(a.resource)].name)
        << " [label=\"" << to_string(a.access) << "\"];\n";
    }
  }
  o << "}\n";
  return o.str();
}

}  // namespace fg
