#pragma once
// A small YAML document tree built from yaml-cpp's parser events, so the loader controls what
// yaml-cpp's own node API does not: duplicate keys are reported, nesting depth and alias expansion
// are bounded, and every node keeps its line and column.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/core/diagnostics.hpp"

namespace fg::yaml::detail {

struct Node {
  enum class Kind { null, scalar, sequence, map } kind = Kind::null;
  std::string value;    ///< scalars
  bool quoted = false;  ///< a quoted scalar is always a string
  SourceLoc loc;
  std::vector<std::shared_ptr<Node>> items;                                      ///< sequences
  std::vector<std::pair<std::shared_ptr<Node>, std::shared_ptr<Node>>> entries;  ///< maps, in order
  std::size_t weight = 1;  ///< nodes in this subtree, aliases expanded

  bool is_map() const { return kind == Kind::map; }
  bool is_sequence() const { return kind == Kind::sequence; }
  bool is_scalar() const { return kind == Kind::scalar; }
  /// The value of `key` in a map, or nullptr.
  const Node* get(const std::string& key) const;
};

struct Limits {
  int max_depth;
  std::size_t max_nodes;
  const char* empty_hint = "a pipeline starts with `framegraph: 1`";  ///< for a file with no document
};

/// Parses one document. Syntax errors and limit violations go to `diags`; returns nullptr then.
/// Duplicate keys are reported but do not stop parsing (the first value is kept). A file with a
/// NUL byte is refused, naming its line and column; a lone CR ends a line as LF and CRLF do.
std::shared_ptr<Node> parse(const std::string& text, const std::string& filename, const Limits& limits,
                            Diagnostics& diags);

}  // namespace fg::yaml::detail
