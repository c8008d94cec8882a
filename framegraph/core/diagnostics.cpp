#include "framegraph/core/diagnostics.hpp"

#include <algorithm>
#include <sstream>
#include <type_traits>

#include "framegraph/core/text.hpp"

namespace fg {

// A graph holds several locations per pass; they are copied into every diagnostic.
static_assert(std::is_trivially_copyable_v<SourceLoc> && sizeof(SourceLoc) <= 16);

void Diagnostics::error(SourceLoc loc, std::string message, std::string hint) {
  add({Severity::error, std::move(loc), std::move(message), std::move(hint)});
}

void Diagnostics::warning(SourceLoc loc, std::string message, std::string hint) {
  add({Severity::warning, std::move(loc), std::move(message), std::move(hint)});
}

void Diagnostics::add(Diagnostic d) {
  // Messages quote input; whatever a call site quoted, what is kept is valid UTF-8 (every writer
  // can print it) and of bounded length.
  constexpr std::size_t kMaxText = 4096;
  auto bounded = [](std::string& t) {
    if (t.size() > kMaxText) t = t.substr(0, kMaxText) + "... (cut)";
    if (!valid_utf8(t)) t = printable(t);
  };
  bounded(d.message);
  bounded(d.hint);
  std::string file = d.loc.file;
  bounded(file);
  if (file != d.loc.file.str()) d.loc.file = file;  // interned again only when cut or escaped
  if (d.severity == Severity::error) ++error_count_;
  items_.push_back(std::move(d));
}

void Diagnostics::append(const Diagnostics& other) {
  for (const auto& d : other.items_) add(d);
}

std::string format_diagnostic(const Diagnostic& d) {
  std::ostringstream out;
  if (!d.loc.file.empty()) {
    out << d.loc.file;
    if (d.loc.known()) out << ':' << d.loc.line << ':' << d.loc.column;
    out << ": ";
  }
  switch (d.severity) {
    case Severity::error:
      out << "error: ";
      break;
    case Severity::warning:
      out << "warning: ";
      break;
    case Severity::note:
      out << "note: ";
      break;
  }
  out << d.message;
  if (!d.hint.empty()) out << "\n  hint: " << d.hint;
  return out.str();
}

std::string Diagnostics::format() const {
  std::string s;
  for (const auto& d : items_) {
    s += format_diagnostic(d);
    s += '\n';
  }
  return s;
}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::vector<std::string> nearest_names(const std::string& word, const std::vector<std::string>& candidates,
                                       std::size_t max_results) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 2);
  // A word much longer than every candidate is near none of them; the edit distance would cost
  // its length times theirs.
  std::size_t longest = 0;
  for (const auto& c : candidates) longest = std::max(longest, c.size());
  if (word.size() > 2 * longest + 8) return {};
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    // A candidate that contains the word (or the reverse) is a strong match: `ssr` -> `ssr.hiz`.
    if (c.find(word) != std::string::npos || word.find(c) != std::string::npos) d = std::min<std::size_t>(d, 1);
    if (d <= limit) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_results; ++i) out.push_back(scored[i].second);
  return out;
}

std::string suggest(const std::string& word, const std::vector<std::string>& candidates, const std::string& what) {
  if (candidates.empty()) return "no " + what + " is defined here";
  auto near = nearest_names(word, candidates);
  auto join = [](const std::vector<std::string>& v, const char* last_sep) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) s += (i + 1 == v.size()) ? last_sep : ", ";
      s += "'" + v[i] + "'";
    }
    return s;
  };
  if (!near.empty()) return "did you mean " + join(near, " or ") + "?";
  return "valid " + what + ": " + join(candidates, ", ");
}

}  // namespace fg
