#pragma once
// Expectations about a compiled plan written in YAML, for `fg plan GRAPH --expect RULES.yaml`: a
// pipeline repository gates its graphs in CI with them. The file is
//
//   expect:
//     - runs_before: [gbuffer, lighting]
//     - culled: debug_view
//     - live: taa
//     - share_memory: [gbuffer_normal, bloom]
//     - never_share_memory: [depth, depth@prev]
//     - memory_at_most: 256 MiB            # bytes, or a number with KiB, MiB or GiB
//     - no_barrier_between: [ssr, composite, depth]
//     - two_copies: taa_out
//     - conditional: [probe_capture, probe_prefilter]   # run only when a cached resource is stale
//     - every_frame: [composite]                         # not conditional
//     - cached_untouched_when_fresh: probe               # alone in memory; no barrier on fresh frames
//
// each rule being the fg::expect assertion of the same name (framegraph/core/expect.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/expect.hpp"

namespace fg::yaml {

struct ExpectRule {
  std::string kind;               ///< the rule's name (runs_before, culled, ...)
  std::vector<std::string> args;  ///< pass and resource names, in the order the rule takes them
  std::uint64_t bytes = 0;        ///< memory_at_most
  std::string text;               ///< the rule as written, for messages: `runs_before: [a, b]`
  SourceLoc loc;
};

/// The rules of a file, or nullopt with every problem in `diags` (file:line:column).
std::optional<std::vector<ExpectRule>> load_expect_rules_file(const std::string& path, Diagnostics& diags);
std::optional<std::vector<ExpectRule>> load_expect_rules_string(const std::string& text, const std::string& filename,
                                                                Diagnostics& diags);

/// Whether `rule` holds for `plan`.
expect::Result check_rule(const CompiledGraph& plan, const ExpectRule& rule);

}  // namespace fg::yaml
