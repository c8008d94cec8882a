// The tuned graph as an edit of the source text (see bench_tuned_yaml.hpp).
#include "tools/fg/bench_tuned_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "framegraph/core/read.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli::bench {
namespace {

// One change to the text: `erase` bytes at `at` replaced by `insert`.
struct Edit {
  std::size_t at, erase;
  std::string insert;
};

class TextEditor {
 public:
  explicit TextEditor(const std::string& text) : text_(text) {}

  std::size_t line_start(std::size_t pos) const {
    const std::size_t nl = text_.rfind('\n', pos == 0 ? 0 : pos - 1);
    return pos == 0 || nl == std::string::npos ? 0 : nl + 1;
  }
  std::size_t line_end(std::size_t pos) const { return std::min(text_.find('\n', pos), text_.size()); }
  std::string indent_at(std::size_t pos) const {
    const std::size_t s = line_start(pos);
    std::size_t e = s;
    while (e < text_.size() && text_[e] == ' ') ++e;
    return text_.substr(s, e - s);
  }
  // Where the scalar or flow sequence starting at `pos` ends; npos when it cannot be told.
  std::size_t value_end(std::size_t pos, bool flow) const {
    if (pos >= text_.size()) return std::string::npos;
    const char open = text_[pos];
    if (open == '"' || open == '\'') {
      for (std::size_t i = pos + 1; i < text_.size() && text_[i] != '\n'; ++i) {
        if (open == '"' && text_[i] == '\\')
          ++i;
        else if (text_[i] == open && !(open == '\'' && i + 1 < text_.size() && text_[i + 1] == '\''))
          return i + 1;
        else if (open == '\'' && text_[i] == '\'')
          ++i;
      }
      return std::string::npos;
    }
    if (open == '[') {
      const std::size_t close = text_.find(']', pos);
      return close == std::string::npos || text_.find('\n', pos) < close ? std::string::npos : close + 1;
    }
    std::size_t i = pos;
    while (i < text_.size() && text_[i] != '\n' && !(flow && (text_[i] == ',' || text_[i] == '}' || text_[i] == ']')) &&
           !(text_[i] == '#' && i > pos && text_[i - 1] == ' '))
      ++i;
    while (i > pos && (text_[i - 1] == ' ' || text_[i - 1] == '\t')) --i;
    return i;
  }
  // A comment line above the line holding `pos`, at that line's indentation.
  void comment_above(std::size_t pos, const std::string& comment) {
    edits_.push_back({line_start(pos), 0, indent_at(pos) + "# " + comment + "\n"});
  }
  void add(std::size_t at, std::size_t erase, std::string insert) { edits_.push_back({at, erase, std::move(insert)}); }
  const std::string& text() const { return text_; }
  std::string result() {
    std::stable_sort(edits_.begin(), edits_.end(), [](const Edit& a, const Edit& b) { return a.at > b.at; });
    std::string out = text_;
    for (const auto& e : edits_) out.replace(e.at, e.erase, e.insert);
    return out;
  }

 private:
  const std::string& text_;
  std::vector<Edit> edits_;
};

// `k: v, k: v` for params not yet written.
std::string flow_entries(const std::map<std::string, std::pair<std::string, std::string>>& params) {
  std::string s;
  for (const auto& [k, v] : params) s += (s.empty() ? "" : ", ") + k + ": " + v.first;
  return s;
}

// The edits for one pass; false when its layout is one this cannot edit.
bool edit_pass(TextEditor& ed, const YAML::Node& pass,
               const std::map<std::string, std::pair<std::string, std::string>>& change) {
  const YAML::Node params = pass["params"];
  if (params && params.IsMap()) {
    const bool flow = params.Style() == YAML::EmitterStyle::Flow;
    std::map<std::string, std::pair<std::string, std::string>> missing;
    for (const auto& [pname, v] : change) {
      const YAML::Node value = params[pname];
      if (!value) {
        missing[pname] = v;
        continue;
      }
      const std::size_t at = static_cast<std::size_t>(value.Mark().pos);
      const std::size_t end = ed.value_end(at, flow);
      if (value.Mark().is_null() || end == std::string::npos || !(value.IsScalar() || value.IsSequence())) return false;
      ed.add(at, end - at, v.first);
      ed.comment_above(at, v.second);
    }
    if (missing.empty()) return true;
    const std::size_t at = static_cast<std::size_t>(params.Mark().pos);
    if (flow) {
      if (ed.text()[at] != '{') return false;
      const bool empty = params.size() == 0;
      ed.add(at + 1, 0, " " + flow_entries(missing) + (empty ? " " : ","));
      for (const auto& m : missing) ed.comment_above(at, m.second.second);
      return true;
    }
    std::string lines;
    for (const auto& [k, v] : missing)
      lines += ed.indent_at(at) + "# " + v.second + "\n" + ed.indent_at(at) + k + ": " + v.first + "\n";
    if (ed.line_start(at) + ed.indent_at(at).size() != at) return false;  // the first key is not first on its line
    ed.add(ed.line_start(at), 0, lines);
    return true;
  }
  if (params) return false;
  // No params yet: a flow map gets them after its brace, a block map on a line after its type.
  const std::size_t at = static_cast<std::size_t>(pass.Mark().pos);
  if (pass.Style() == YAML::EmitterStyle::Flow) {
    if (ed.text()[at] != '{') return false;
    ed.add(at + 1, 0, " params: { " + flow_entries(change) + " },");
    for (const auto& c : change) ed.comment_above(at, c.second.second);
    return true;
  }
  for (const auto& kv : pass) {
    if (kv.first.as<std::string>() != "type" || !kv.second.IsScalar()) continue;
    const std::size_t key = static_cast<std::size_t>(kv.first.Mark().pos);
    const std::string indent(static_cast<std::size_t>(kv.first.Mark().column), ' ');
    std::string lines;
    for (const auto& [k, v] : change) lines += indent + "# " + v.second + "\n";
    lines += indent + "params: { " + flow_entries(change) + " }";
    ed.add(ed.line_end(static_cast<std::size_t>(kv.second.Mark().pos)), 0, "\n" + lines);
    return key < ed.text().size();
  }
  return false;
}

// Whether `text` loads with the source's passes and exactly `changes` made to their params.
bool loads_as_expected(const std::string& text, const std::string& path, const ParamChanges& changes,
                       const Registry& reg) {
  Diagnostics d;
  const auto source = yaml::load_graph_file(path, reg, d);
  const auto edited = yaml::load_graph_string(text, path, reg, d);
  if (!source || !edited || source->passes.size() != edited->passes.size()) return false;
  float want_scale = source->render_scale;
  if (const auto it = changes.find(kGraphKnobs); it != changes.end())
    if (const auto s = it->second.find(kRenderScaleKnob); s != it->second.end())
      want_scale = std::strtof(s->second.first.c_str(), nullptr);
  if (edited->render_scale != want_scale) return false;
  for (std::size_t i = 0; i < source->passes.size(); ++i) {
    const PassDesc& a = source->passes[i];
    const PassDesc& b = edited->passes[i];
    if (a.name != b.name || a.type != b.type) return false;
    std::map<std::string, std::string> want, got;
    for (const auto& [k, v] : a.params) want[k] = param_to_string(v);
    if (const auto it = changes.find(a.name); it != changes.end())
      for (const auto& [k, v] : it->second) want[k] = v.first;
    for (const auto& [k, v] : b.params) got[k] = param_to_string(v);
    if (want != got) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> tuned_yaml(const std::string& path, const ParamChanges& changes,
                                      const std::vector<std::string>& header, const Registry& reg, Diagnostics& diags) {
  const auto text = read_bounded(path, {yaml::LoadLimits{}.max_file_bytes, "pipeline file", ""}, diags);
  if (!text) return std::nullopt;
  TextEditor ed(*text);
  bool ok = true;
  try {
    const YAML::Node root = YAML::Load(*text);
    const YAML::Node passes = root["passes"];
    // The graph's own knob: the top-level `render_scale:` (a scalar, edited in place, or added
    // after `framegraph:`).
    if (const auto it = changes.find(kGraphKnobs); it != changes.end()) {
      for (const auto& [knob, v] : it->second) {
        if (knob != kRenderScaleKnob) {
          ok = false;
          continue;
        }
        const YAML::Node value = root[kRenderScaleKnob];
        if (value && value.IsScalar() && !value.Mark().is_null()) {
          const auto at = static_cast<std::size_t>(value.Mark().pos);
          const std::size_t end = ed.value_end(at, false);
          if (end == std::string::npos) {
            ok = false;
            continue;
          }
          ed.comment_above(at, v.second);
          ed.add(at, end - at, v.first);
        } else if (!value && root["framegraph"] && !root["framegraph"].Mark().is_null()) {
          const std::size_t after = ed.line_end(static_cast<std::size_t>(root["framegraph"].Mark().pos));
          ed.add(after, 0, "\n# " + v.second + "\n" + std::string(kRenderScaleKnob) + ": " + v.first);
        } else {
          ok = false;  // a map (`{ scale: .., max: .. }`): set it by hand
        }
      }
    }
    for (std::size_t i = 0; ok && passes && passes.IsSequence() && i < passes.size(); ++i) {
      const YAML::Node pass = passes[i];
      const YAML::Node name = pass.IsMap() ? pass["name"] : YAML::Node();
      if (!name || !name.IsScalar()) continue;
      if (const auto it = changes.find(name.as<std::string>()); it != changes.end() && !it->second.empty())
        ok = edit_pass(ed, pass, it->second);
    }
  } catch (const YAML::Exception& e) {
    diags.error({path, 0, 0}, std::string("cannot re-read the graph: ") + e.what(), "");
    return std::nullopt;
  }
  std::string top;
  for (const auto& h : header) top += "# " + h + "\n";
  std::string out = top + ed.result();
  if (!ok || !loads_as_expected(out, path, changes, reg)) {
    diags.error({path, 0, 0}, "cannot write the tuned graph: the chosen params cannot be set in this file's layout",
                "set them by hand from the report, or write the pass's params as a map");
    return std::nullopt;
  }
  return out;
}

}  // namespace fg::cli::bench
