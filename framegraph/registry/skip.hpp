#pragma once
// Model only what a scene requires: the passes a scene does not need are taken out of the graph
// before it is compiled, and so is everything only they needed (their inputs' producers are then
// culled by the compiler, their history is never read and costs no memory).

#include <string>
#include <vector>

#include "framegraph/registry/registry.hpp"

namespace fg {

/// A pass taken out, and why (for reports).
struct SkippedPass {
  std::string pass;
  std::string reason;
};

struct SkipResult {
  GraphDesc graph;                    ///< the graph without the skipped passes
  std::vector<SkippedPass> skipped;   ///< in declaration order
};

/// The graph without the passes `facts` say it does not need. A pass is not needed when its
/// type's `needed` says so for its params, or when an input it requires comes from a skipped pass
/// that forwards nothing into it. A skipped pass's output is forwarded: readers of it read the
/// pass's input of the same slot name instead (when both have the same format, extent, mips and
/// layers). An output with no such input is gone: readers that require it are skipped in turn,
/// readers with an optional slot lose the access. When an output can be neither forwarded nor
/// dropped (a graph output, an imported, exported or multiply-written resource, one whose history
/// a live pass reads, or a forward between unlike resources), the pass stays and runs as a
/// bypass (PassDesc::bypass). Resources no pass uses any more are removed.
SkipResult skip_unneeded_passes(const GraphDesc& g, const Registry& reg, const SceneFacts& facts);

}  // namespace fg
