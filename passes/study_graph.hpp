#pragma once
// The studies' graphs are YAML files in graphs/studies/, as a user's would be: a study loads one
// and turns its knobs on it by pass name (params, a swapped type, which slots are bound), so the
// study code of one family never spells out another family's passes. Part of the bench-and-test
// library (fg_studies).

#include <string>
#include <string_view>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg::passes {

/// `path` (relative to the source tree, like graphs/default.yaml) loaded with the built-in types,
/// at `size`. An empty graph with the loader's errors in `diags` when it cannot be loaded.
GraphDesc load_source_graph(std::string_view path, Extent2D size, Diagnostics& diags);

/// graphs/studies/`file` of the source tree, loaded with the built-in types, at `size`. An empty
/// graph with the loader's errors in `diags` when it cannot be loaded.
GraphDesc load_study_graph(std::string_view file, Extent2D size, Diagnostics& diags);

/// The file names in graphs/studies/ that start with `prefix` and end in .yaml, in name order.
std::vector<std::string> study_graph_files(std::string_view prefix);

/// A study graph's pass by name; a study's graph is its own, so a missing pass is a logic error.
PassDesc& study_pass(GraphDesc& g, std::string_view name);

/// Sets `param` of `pass` when its type declares it (a swapped type may not: a linear tracer's
/// stride means nothing to a hierarchical one).
void set_declared_param(PassDesc& pass, const Registry& reg, const std::string& param, ParamValue value);

/// Drops `pass`'s access on `slot` (an optional slot the study's settings leave unbound).
void unbind_slot(PassDesc& pass, std::string_view slot);

/// Takes `resource` out of the graph's outputs (one the study's settings do not read).
void drop_output(GraphDesc& g, std::string_view resource);

}  // namespace fg::passes
