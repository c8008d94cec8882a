#pragma once
// The tuned graph `fg tune` writes: the source file's own text, comments and layout kept, with
// each chosen param's value edited in place (or added to its pass's params) and a comment line
// above it saying what it was and what it measured.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg::cli::bench {

/// Per pass, per param: the chosen value (as param_to_string writes it) and its comment.
using ParamChanges = std::map<std::string, std::map<std::string, std::pair<std::string, std::string>>>;

/// The text of the graph at `path` with `changes` made and `header` (comment lines, without the
/// `#`) on top; every other byte is the source's. It is checked to load back with exactly the
/// changed params (through `reg`); nullopt with an error in `diags` when the source cannot be
/// read or the edit cannot be made.
std::optional<std::string> tuned_yaml(const std::string& path, const ParamChanges& changes,
                                      const std::vector<std::string>& header, const Registry& reg, Diagnostics& diags);

}  // namespace fg::cli::bench
