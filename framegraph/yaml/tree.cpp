#include "framegraph/yaml/tree.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "framegraph/core/text.hpp"

namespace fg::yaml::detail {

const Node* Node::get(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k->is_scalar() && k->value == key) return v.get();
  return nullptr;
}

namespace {

struct LimitHit : std::runtime_error {
  SourceLoc loc;
  std::string hint;
  LimitHit(SourceLoc l, const std::string& msg, std::string h)
      : std::runtime_error(msg), loc(std::move(l)), hint(std::move(h)) {}
};

class Builder : public YAML::EventHandler {
 public:
  Builder(std::string file, const std::string& text, const Limits& limits, Diagnostics& diags)
      : file_(std::move(file)), text_(text), limits_(limits), diags_(diags) {}

  /// Where the innermost open collection starts (for errors raised by the parser itself).
  SourceLoc innermost() const { return stack_.empty() ? SourceLoc{file_, 1, 1} : stack_.back().node->loc; }

  std::shared_ptr<Node> root() const { return root_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override { done_ = true; }

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto n = make(mark, Node::Kind::null);
    finish(n, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) throw LimitHit(loc(mark), "unknown alias", "define the anchor before using it");
    count(it->second->weight, mark);
    attach(it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    std::size_t bad = 0;
    if (!valid_utf8(value, &bad)) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(value[bad])));
      throw LimitHit(loc(mark),
                     "this value is not valid UTF-8 (byte " + std::string(byte) + " at offset " + std::to_string(bad) +
                         " of the value)",
                     "save the file as UTF-8");
    }
    auto n = make(mark, Node::Kind::scalar);
    n->value = value;
    n->quoted = tag == "!";
    if (n->quoted) check_closed_quote(mark);
    finish(n, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(make(mark, Node::Kind::sequence), anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(make(mark, Node::Kind::map), anchor);
  }
  void OnMapEnd() override {
    check_duplicates(*stack_.back().node);
    close();
  }

 private:
  struct Open {
    std::shared_ptr<Node> node;
    YAML::anchor_t anchor;
    std::shared_ptr<Node> pending_key;  // maps: a key waiting for its value
  };

  SourceLoc loc(const YAML::Mark& m) const { return {file_, m.line + 1, m.column + 1}; }

  void count(std::size_t n, const YAML::Mark& mark) {
    total_ += n;
    if (total_ > limits_.max_nodes) {
      throw LimitHit(
          loc(mark),
          "the document has more than " + std::to_string(limits_.max_nodes) + " nodes once aliases are expanded",
          "a pipeline needs far fewer; check for an alias that refers to itself many times over");
    }
  }

  std::shared_ptr<Node> make(const YAML::Mark& mark, Node::Kind kind) {
    count(1, mark);
    auto n = std::make_shared<Node>();
    n->kind = kind;
    n->loc = loc(mark);
    return n;
  }

  void open(std::shared_ptr<Node> n, YAML::anchor_t anchor) {
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      throw LimitHit(n->loc, "nesting deeper than " + std::to_string(limits_.max_depth) + " levels",
                     "pipelines nest a few levels at most; flatten the document");
    }
    stack_.push_back({std::move(n), anchor, nullptr});
  }

  void close() {
    Open o = std::move(stack_.back());
    stack_.pop_back();
    o.node->weight = 1;
    for (const auto& i : o.node->items) o.node->weight += i->weight;
    for (const auto& [k, v] : o.node->entries) o.node->weight += k->weight + v->weight;
    finish(o.node, o.anchor);
  }

  void finish(const std::shared_ptr<Node>& n, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = n;
    attach(n);
  }

  void attach(const std::shared_ptr<Node>& n) {
    if (stack_.empty()) {
      if (!root_) root_ = n;
      return;
    }
    auto& top = stack_.back();
    if (top.node->is_sequence()) {
      top.node->items.push_back(n);
    } else if (!top.pending_key) {
      top.pending_key = n;
    } else {
      // An empty value has no text of its own; point at its key rather than the next token.
      const bool unshared = n.use_count() == 1;  // not an anchor another node may alias
      auto value = n;
      if (n->kind == Node::Kind::null && unshared) value->loc = top.pending_key->loc;
      top.node->entries.emplace_back(std::move(top.pending_key), value);
      top.pending_key = nullptr;
    }
  }

  // Reports every repeated key and drops the repeats, so every reader of the tree sees the first.
  void check_duplicates(Node& map) {
    std::map<std::string, SourceLoc> seen;
    std::erase_if(map.entries, [&](const auto& entry) {
      const auto& k = entry.first;
      if (!k->is_scalar()) return false;
      auto [it, inserted] = seen.emplace(k->value, k->loc);
      if (inserted) return false;
      diags_.error(k->loc, "duplicate key '" + k->value + "' (first at line " + std::to_string(it->second.line) + ")",
                   "a map holds each key once; remove or rename the duplicate (the first one is used)");
      return true;
    });
  }

  // yaml-cpp accepts a quoted scalar left open to the end of the input; find its closing quote.
  void check_closed_quote(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return;
    const char q = text_[static_cast<std::size_t>(mark.pos)];
    if (q != '"' && q != '\'') return;
    for (std::size_t i = static_cast<std::size_t>(mark.pos) + 1; i < text_.size(); ++i) {
      if (q == '"' && text_[i] == '\\') {
        ++i;
      } else if (text_[i] == q) {
        if (q == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is an escaped quote
        } else {
          return;
        }
      }
    }
    throw LimitHit(
        loc(mark),
        std::string("YAML syntax error: unterminated ") + (q == '"' ? "double" : "single") + "-quoted string",
        std::string("close it with ") + q);
  }

  std::string file_;
  const std::string& text_;
  Limits limits_;
  Diagnostics& diags_;
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, std::shared_ptr<Node>> anchors_;
  std::shared_ptr<Node> root_;
  std::size_t total_ = 0;
  bool done_ = false;
};

// Where the first NUL byte is, as a 1-based line and column (any of LF, CRLF and CR ends a
// line); false when there is none. yaml-cpp reads a NUL as the start of an escape, which says
// nothing useful, so the file is refused before it is parsed.
bool find_nul(const std::string& text, SourceLoc& at) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return false;
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < nul; ++i)
    if (text[i] == '\n' || (text[i] == '\r' && text[i + 1] != '\n')) {
      ++line;
      line_start = i + 1;
    }
  at.line = line;
  at.column = static_cast<int>(nul - line_start) + 1;
  return true;
}

// YAML ends a line at LF, CRLF or a lone CR (old Mac files); yaml-cpp knows only the first two,
// so a lone CR becomes LF. One byte for one byte: every offset, line and column stays put.
std::string with_lf_line_breaks(const std::string& text) {
  std::string out = text;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i] == '\r' && (i + 1 == out.size() || out[i + 1] != '\n')) out[i] = '\n';
  return out;
}

}  // namespace

std::shared_ptr<Node> parse(const std::string& raw, const std::string& filename, const Limits& limits,
                            Diagnostics& diags) {
  if (SourceLoc at{filename, 0, 0}; find_nul(raw, at)) {
    diags.error(
        at, "the file contains a NUL byte at line " + std::to_string(at.line) + ", column " + std::to_string(at.column),
        "YAML is text with no NUL bytes: is this a binary file, or one saved as UTF-16? save it as UTF-8");
    return nullptr;
  }
  const std::string text = with_lf_line_breaks(raw);
  std::istringstream in(text);
  Builder b(filename, text, limits, diags);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(b)) {
      diags.error({filename, 1, 1}, "the file is empty", limits.empty_hint);
      return nullptr;
    }
    // Duplicate-free single document: a second document is almost certainly a mistake.
    Builder rest(filename, text, limits, diags);
    if (parser.HandleNextDocument(rest)) {
      diags.warning({filename, 0, 0}, "the file holds more than one YAML document; only the first is read",
                    "remove the `---` separators after the first document");
    }
  } catch (const YAML::DeepRecursion& e) {
    diags.error(b.innermost(), "nesting too deep for the YAML parser (" + std::to_string(e.depth()) + " levels)",
                "pipelines nest a few levels at most; flatten the document");
    return nullptr;
  } catch (const YAML::Exception& e) {
    diags.error({filename, std::max(e.mark.line + 1, 1), std::max(e.mark.column + 1, 1)}, "YAML syntax error: " + e.msg,
                "check indentation, brackets and quotes near this position");
    return nullptr;
  } catch (const LimitHit& e) {
    diags.error(e.loc, e.what(), e.hint);
    return nullptr;
  }
  return b.root();
}

}  // namespace fg::yaml::detail
