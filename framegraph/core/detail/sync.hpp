#pragma once
// Internal helpers shared by validation and barrier planning.

#include <optional>

#include "framegraph/core/access.hpp"

namespace fg::detail {

/// The one layout that serves both accesses of a pass to one resource, if there is one. A depth
/// test-only read and a depth write share the writable depth layout.
inline std::optional<Layout> merge_layouts(Layout a, Layout b) {
  if (a == b) return a;
  const auto depth = [](Layout l) { return l == Layout::depth_attachment || l == Layout::depth_read_only; };
  if (depth(a) && depth(b)) return Layout::depth_attachment;
  return std::nullopt;
}

}  // namespace fg::detail
