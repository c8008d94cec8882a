#pragma once
// Diagnostics: every phase that can reject input reports here instead of throwing, so one run
// lists every error, each with where it came from and what to do about it.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace fg {

/// The name of a source file, interned: every location in one file holds the same pointer to one
/// process-wide copy of its name, so a location is 16 bytes, trivially copied, where it held a
/// string of its own (a graph of 10 000 passes has about 50 000 of them). The names live for the
/// rest of the process: a process keeps one copy per distinct file name it has seen.
class SourceFile {
 public:
  SourceFile() = default;
  SourceFile(std::string_view name);  // NOLINT(google-explicit-constructor): a name is a file
  SourceFile(const std::string& name) : SourceFile(std::string_view(name)) {}  // NOLINT
  SourceFile(const char* name) : SourceFile(std::string_view(name ? name : "")) {}  // NOLINT

  const std::string& str() const;
  operator const std::string&() const { return str(); }  // NOLINT(google-explicit-constructor)
  bool empty() const { return name_ == nullptr; }
  std::size_t size() const { return str().size(); }

  friend bool operator==(const SourceFile& a, const SourceFile& b) { return a.name_ == b.name_; }
  friend bool operator==(const SourceFile& a, std::string_view b) { return a.str() == b; }
  friend bool operator==(const SourceFile& a, const std::string& b) { return a.str() == b; }
  friend bool operator==(const SourceFile& a, const char* b) { return a.str() == std::string_view(b ? b : ""); }

 private:
  const std::string* name_ = nullptr;  ///< null: no file
};

std::ostream& operator<<(std::ostream& os, const SourceFile& f);

/// Where a piece of graph description came from. Line and column are 1-based; 0 means unknown.
struct SourceLoc {
  SourceFile file;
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
