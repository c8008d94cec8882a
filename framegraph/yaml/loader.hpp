#pragma once
// YAML pipelines -> GraphDesc. Every problem is reported as `file:line:column: error: ...` with a
// hint, all of them in one run; a malformed file never crashes the loader.

#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg::yaml {

/// Limits that keep hostile input (deep nesting, alias bombs, huge files) cheap to reject.
struct LoadLimits {
  std::size_t max_file_bytes = 8u << 20;
  int max_depth = 64;              ///< nesting of maps and sequences
  std::size_t max_nodes = 200000;  ///< nodes in the document, aliases counted expanded
};

/// The schema versions this loader reads.
inline constexpr int kSchemaVersion = 1;

/// Parses YAML text (named `filename` in diagnostics) into a graph. Returns the graph when there
/// were no errors; diagnostics are appended either way. A graph with errors is still returned
/// through `partial` when given, so later phases can report their errors in the same run.
std::optional<GraphDesc> load_graph_string(const std::string& text, const std::string& filename, const Registry& reg,
                                           Diagnostics& diags, const LoadLimits& limits = {},
                                           GraphDesc* partial = nullptr);

/// Reads and parses a file; an unreadable file is an error naming it.
std::optional<GraphDesc> load_graph_file(const std::string& path, const Registry& reg, Diagnostics& diags,
                                         const LoadLimits& limits = {}, GraphDesc* partial = nullptr);

/// A plugin a pipeline file asks for in its `plugins:` list, the path resolved against the file's
/// folder, with where the file names it.
struct PluginRequest {
  std::string path;     ///< absolute: a relative entry is the pipeline file's folder's
  std::string written;  ///< the entry as the file writes it
  SourceLoc loc;
};

/// The `plugins:` list of a pipeline (empty when it has none, or the file does not parse: loading
/// it reports that). Loading a plugin runs its code, so a caller loads these only when the user
/// allowed it (`fg run --allow-plugins`). Each path is absolute, relative ones resolved against
/// the folder of `filename`: never a bare name for dlopen to search for.
std::vector<PluginRequest> plugin_requests(const std::string& text, const std::string& filename, Diagnostics& diags,
                                           const LoadLimits& limits = {});
std::vector<PluginRequest> plugin_requests_file(const std::string& path, Diagnostics& diags,
                                                const LoadLimits& limits = {});

}  // namespace fg::yaml
