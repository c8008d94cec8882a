#pragma once
// Assertions over a compiled plan, for users' schedule tests: each returns whether it holds and,
// when it does not, a message in the graph's own names that says what the plan did instead. No
// test framework is assumed:
//
//   const auto r = fg::expect::runs_before(plan, "gbuffer", "lighting");
//   EXPECT_TRUE(r) << r;                 // GoogleTest
//   if (!r) { std::cerr << r << "\n"; }  // anything else
//
// Resources are named as the plan names its physical copies: `x`, or `x@prev` for a history
// resource's previous-frame copy. An assertion never holds vacuously: one that names a pass or
// resource the plan lacks, or the same one twice where it compares two, does not hold, and says
// so. `fg plan GRAPH --expect RULES.yaml` checks the same rules.

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

#include "framegraph/core/plan.hpp"

namespace fg::expect {

struct Result {
  bool ok = true;
  std::string message;  ///< why it does not hold (empty when it does)
  explicit operator bool() const { return ok; }
};
inline std::ostream& operator<<(std::ostream& out, const Result& r) { return out << (r.ok ? "holds" : r.message); }

/// Both passes are live, they differ, and `first` runs before `second`.
Result runs_before(const CompiledGraph& plan, std::string_view first, std::string_view second);
/// The pass exists and was culled (nothing needed what it writes).
Result culled(const CompiledGraph& plan, std::string_view pass);
/// The pass exists and runs.
Result live(const CompiledGraph& plan, std::string_view pass);
/// Two different resources are placed in the same heap with overlapping bytes (they alias).
Result share_memory(const CompiledGraph& plan, std::string_view a, std::string_view b);
/// Two different resources of the plan never share a byte (different heaps, or disjoint ranges,
/// or one is imported and so not placed). A resource the plan lacks (undeclared, or culled with
/// every pass that uses it) fails: there is nothing to check.
Result never_share_memory(const CompiledGraph& plan, std::string_view a, std::string_view b);
/// The device memory the plan allocates (MemoryPlan::aliased_bytes) is at most `bytes`.
Result memory_at_most(const CompiledGraph& plan, std::uint64_t bytes);
/// No barrier on `resource` is recorded after `first` up to and including `second` (both live,
/// `first` before `second`): what they do to it needs no synchronisation between them.
Result no_barrier_between(const CompiledGraph& plan, std::string_view first, std::string_view second,
                          std::string_view resource);
/// The history resource is kept as two physical copies (`name` and `name@prev`, in different
/// memory), because a live pass reads `name@prev`. `name` is the resource's own name, not `x@prev`.
Result two_copies(const CompiledGraph& plan, std::string_view history_resource);

/// The pass is live and conditional: it runs only on frames where a cached resource it serves is
/// stale (CompiledGraph::conditional), and the steady plan skips it.
Result conditional(const CompiledGraph& plan, std::string_view pass);
/// The pass is live and runs every frame (it is not conditional).
Result every_frame(const CompiledGraph& plan, std::string_view pass);
/// The resource is cached, alone in memory of its own that nothing else of the plan uses, and on
/// frames where every cached resource is fresh no barrier is recorded on it (before any pass or
/// at frame end): nothing waits for it or moves it.
Result cached_untouched_when_fresh(const CompiledGraph& plan, std::string_view resource);

}  // namespace fg::expect
