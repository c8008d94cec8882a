#pragma once
// CompiledGraph: the result of compile(), queryable by tests and printable as text, JSON and DOT.

#include <string>
#include <vector>

#include "framegraph/core/compile.hpp"

namespace fg {

/// The whole plan: every phase's output, kept together.
struct CompiledGraph {
  ValidatedGraph graph;
  CullResult culled;
  std::vector<int> order;  ///< declaration indices of live passes, in execution order
  Lifetimes lifetimes;
  MemoryPlan memory;
  BarrierPlan barriers;  ///< every pass runs (the first frame, and frames where a cached resource is stale)
  Conditional conditional;
  /// Frames where every cached resource is fresh: the conditional passes skipped. Empty when the
  /// graph has no conditional pass; steady_barriers() gives `barriers` then.
  BarrierPlan steady;
  /// Batches per queue and the semaphores between them; empty when every pass is on the main queue.
  QueuePlan queues;

  /// The barriers of a frame on which every cached resource is fresh.
  const BarrierPlan& steady_barriers() const { return conditional.any() ? steady : barriers; }

  /// Schedule position of a pass by name; -1 when culled or unknown.
  int position_of(const std::string& pass) const;
  /// Declaration index of a pass by name; -1 when unknown.
  int pass_index(const std::string& pass) const;
  /// True when the named pass exists and was culled.
  bool is_culled(const std::string& pass) const;
  /// Physical resource by name (`x` or `x@prev`); nullptr when absent or culled.
  const PhysicalResource* physical(const std::string& name) const;
  /// Index of a physical resource by name; -1 when absent.
  int physical_index(const std::string& name) const;
  /// Placement of a physical resource by name; nullptr when absent.
  const Placement* placement(const std::string& name) const;
  /// Barriers recorded before the named pass (empty when culled).
  Slice<const Barrier> barriers_before(const std::string& pass) const;
};

/// The barriers of a frame on which the cached resources with stale[k] != 0 (parallel to
/// plan.conditional.cached) are stale and the others fresh: the passes conditional only on fresh
/// ones are skipped (Conditional::skipped). All stale gives plan.barriers, none stale plan.steady.
BarrierPlan barriers_for(const CompiledGraph& plan, const std::vector<unsigned char>& stale, BarrierPlan storage = {});

/// Runs every phase. On errors `diags` lists them all and the returned plan is incomplete: check
/// `diags.has_errors()` before using it.
///
/// `storage`, when given, is a plan no longer needed, such as last frame's: its arrays' buffers
/// are reused (compile.hpp), so a graph rebuilt every frame at the same shape allocates little.
/// The plan is exactly the one compiled without it.
CompiledGraph compile(const GraphDesc& g, const CompileOptions& opts, Diagnostics& diags, CompiledGraph storage = {});

/// Human-readable plan: order, resources with lifetimes and placements, barriers, memory totals.
std::string to_text(const CompiledGraph& plan);
/// JSON with stable field names (see README).
std::string to_json(const CompiledGraph& plan, int indent = 2);
/// Graphviz DOT: passes as boxes, resources as ellipses, culled ones dashed.
std::string to_dot(const CompiledGraph& plan);

}  // namespace fg
