#pragma once
// Diagnostics: every phase that can reject input reports here instead of throwing, so one run
// lists every error, each with where it came from and what to do about it.

#include <string>
#include <vector>

#include "framegraph/core/symbol.hpp"

namespace fg {

/// Where a piece of graph description came from. Line and column are 1-based; 0 means unknown.
struct SourceLoc {
  Symbol file;  ///< empty: unknown
  int line = 0;
  int column = 0;
  bool known() const { return line > 0; }
};

enum class Severity { error, warning, note };

/// One message: where, what, and a hint saying what to do (may be empty).
struct Diagnostic {
  Severity severity = Severity::error;
  SourceLoc loc;
  std::string message;
  std::string hint;
};

/// An ordered list of diagnostics with helpers to add and render them.
class Diagnostics {
 public:
  void error(SourceLoc loc, std::string message, std::string hint = {});
  void warning(SourceLoc loc, std::string message, std::string hint = {});
  void add(Diagnostic d);
  void append(const Diagnostics& other);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& items() const { return items_; }
  bool empty() const { return items_.empty(); }

  /// `file:line:column: error: message` lines, each hint on its own indented line.
  std::string format() const;

 private:
  std::vector<Diagnostic> items_;
  int error_count_ = 0;
};

/// Renders one diagnostic the way compilers do (`graph.yaml:3:5: error: ...`).
std::string format_diagnostic(const Diagnostic& d);

/// The candidates closest to `word` by edit distance (at most `max_results`, best first), for
/// "did you mean" hints. Only candidates within a sensible distance are returned.
std::vector<std::string> nearest_names(const std::string& word, const std::vector<std::string>& candidates,
                                       std::size_t max_results = 3);

/// "did you mean 'a' or 'b'?" from nearest_names, or the full list when nothing is close.
std::string suggest(const std::string& word, const std::vector<std::string>& candidates, const std::string& what);

}  // namespace fg
