#include "framegraph/yaml/tree.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <map>
#include <sstream>
#include <stdexcept>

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
  Builder(std::string file, const Limits& limits, Diagnostics& diags)
      : file_(std::move(file)), limits_(limits), diags_(diags) {}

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
    auto n = make(mark, Node::Kind::scalar);
    n->value = value;
    n->quoted = tag == "!";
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
      top.node->entries.emplace_back(std::move(top.pending_key), n);
      top.pending_key = nullptr;
    }
  }

  void check_duplicates(const Node& map) {
    std::map<std::string, SourceLoc> seen;
    for (const auto& [k, v] : map.entries) {
      if (!k->is_scalar()) continue;
      auto [it, inserted] = seen.emplace(k->value, k->loc);
      if (!inserted) {
        diags_.error(k->loc, "duplicate key '" + k->value + "' (first at line " + std::to_string(it->second.line) + ")",
                     "YAML keeps only one of them; remove or rename the duplicate");
      }
    }
  }

  std::string file_;
  Limits limits_;
  Diagnostics& diags_;
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, std::shared_ptr<Node>> anchors_;
  std::shared_ptr<Node> root_;
  std::size_t total_ = 0;
  bool done_ = false;
};

}  // namespace

std::shared_ptr<Node> parse(const std::string& text, const std::string& filename, const Limits& limits,
                            Diagnostics& diags) {
  std::istringstream in(text);
  Builder b(filename, limits, diags);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(b)) {
      diags.error({filename, 1, 1}, "the file is empty", "a pipeline starts with `framegraph: 1`");
      return nullptr;
    }
    // Duplicate-free single document: a second document is almost certainly a mistake.
    Builder rest(filename, limits, diags);
    if (parser.HandleNextDocument(rest)) {
      diags.warning({filename, 0, 0}, "the file holds more than one YAML document; only the first is read",
                    "remove the `---` separators after the first document");
    }
  } catch (const YAML::DeepRecursion& e) {
    diags.error({filename, e.mark.line + 1, e.mark.column + 1}, "nesting too deep for the YAML parser",
                "pipelines nest a few levels at most; flatten the document");
    return nullptr;
  } catch (const YAML::Exception& e) {
    diags.error({filename, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg,
                "check indentation, brackets and quotes near this position");
    return nullptr;
  } catch (const LimitHit& e) {
    diags.error(e.loc, e.what(), e.hint);
    return nullptr;
  }
  return b.root();
}

}  // namespace fg::yaml::detail
