// `--set pass.param=value`: one param of one pass of a loaded graph, typed like YAML and checked
// against the param's schema and the type's checks across params.

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "framegraph/core/compile.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {

namespace {

// A render scale: a number in (0, kMaxRenderScale], the whole text.
bool parse_scale(const std::string& text, float& out) {
  char* end = nullptr;
  const double s = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(s > 0 && s <= kMaxRenderScale)) return false;
  out = static_cast<float>(s);
  return true;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

}  // namespace

float RenderScalePath::at(int frame) const {
  if (!scales.empty()) return scales[static_cast<std::size_t>(frame) % scales.size()];
  const double phase = 2.0 * 3.14159265358979 * static_cast<double>(frame % period) / period;
  return static_cast<float>(lo + (hi - lo) * (0.5 - 0.5 * std::cos(phase)));
}

float RenderScalePath::largest() const {
  return scales.empty() ? hi : *std::max_element(scales.begin(), scales.end());
}

bool parse_render_scale_path(const std::string& text, RenderScalePath& out, std::string& why) {
  const std::string range = "a render scale is a number in (0, " + std::to_string(static_cast<int>(kMaxRenderScale)) + "]";
  out = {};
  if (text.rfind("sine:", 0) == 0) {
    const auto parts = split(text.substr(5), ':');
    if (parts.size() < 2 || parts.size() > 3 || !parse_scale(parts[0], out.lo) || !parse_scale(parts[1], out.hi)) {
      why = "sine takes sine:LO:HI[:PERIOD] (" + range + ")";
      return false;
    }
    if (out.lo > out.hi) {
      why = "sine:LO:HI needs LO <= HI";
      return false;
    }
    if (parts.size() == 3) {
      char* end = nullptr;
      const long n = std::strtol(parts[2].c_str(), &end, 10);
      if (parts[2].empty() || *end != '\0' || n < 2 || n > 100000) {
        why = "the sine's PERIOD is a whole number of frames in 2..100000";
        return false;
      }
      out.period = static_cast<int>(n);
    }
    return true;
  }
  for (const auto& part : split(text, ',')) {
    float s = 0;
    if (!parse_scale(part, s)) {
      why = "'" + part + "' is not a render scale (" + range + "; give S1,S2,... or sine:LO:HI[:PERIOD])";
      out = {};
      return false;
    }
    out.scales.push_back(s);
  }
  return true;
}

bool is_graph_knob(const GraphDesc& g, const std::string& pass) {
  return pass == kGraphKnobs && std::none_of(g.passes.begin(), g.passes.end(), [](const PassDesc& p) {
           return p.name == kGraphKnobs;
         });
}

bool has_render_size(const GraphDesc& g) {
  return std::any_of(g.resources.begin(), g.resources.end(),
                     [&g](const ResourceDesc& r) { return g.resolution_of(r) == Resolution::render; });
}

bool apply_set(const std::string& text, GraphDesc& g, const Registry& reg, Diagnostics& diags, bool& usage,
               const std::string& flag) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
    usage = true;
    diags.error({}, flag + " takes pass.param=value, got '" + text + "'", "for example " + flag + " taa.blend=0.05");
    return false;
  }
  const std::string pass = text.substr(0, dot), param = text.substr(dot + 1, eq - dot - 1), value = text.substr(eq + 1);
  if (is_graph_knob(g, pass)) {
    if (param != kRenderScaleKnob) {
      diags.error({}, flag + " " + text + ": the graph's own knob is `graph." + std::string(kRenderScaleKnob) + "`",
                  "set a pass's param as pass.param=value");
      return false;
    }
    float s = 0;
    if (!parse_scale(value, s)) {
      diags.error({}, flag + " " + text + ": the render scale must be a number in (0, " +
                          std::to_string(static_cast<int>(kMaxRenderScale)) + "]",
                  "for example " + flag + " graph.render_scale=0.667");
      return false;
    }
    g.render_scale = s;
    g.max_render_scale = 0;  // allocated for the scale set
    return true;
  }
  PassDesc* p = nullptr;
  std::vector<std::string> names;
  for (auto& x : g.passes) {
    names.push_back(x.name);
    if (x.name == pass) p = &x;
  }
  if (!p) {
    diags.error({}, flag + " names unknown pass '" + pass + "'", suggest(pass, names, "passes"));
    return false;
  }
  const PassType* type = reg.find(p->type);
  const ParamSchema* schema = type ? type->param(param) : nullptr;
  if (!schema) {
    diags.error({}, "pass '" + pass + "' has no param '" + param + "'",
                type ? unknown_param_hint(*type, param) : "its type is unknown");
    return false;
  }
  ParamValue v;
  if (value.size() >= 2 && value.front() == '[' && value.back() == ']') {
    std::vector<double> xs;
    const std::string inner = value.substr(1, value.size() - 2);
    for (std::size_t start = 0; start <= inner.size();) {
      const auto comma = inner.find(',', start);
      std::string part = inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      part.erase(0, part.find_first_not_of(' '));
      part.erase(part.find_last_not_of(' ') + 1);
      const ParamValue x = param_from_text(part);
      if (const auto* i = std::get_if<std::int64_t>(&x.value))
        xs.push_back(static_cast<double>(*i));
      else if (const auto* d = std::get_if<double>(&x.value))
        xs.push_back(*d);
      else {
        diags.error({}, flag + " " + text + ": '" + part + "' is not a number", "write vectors as [x, y, z]");
        return false;
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    v.value = xs;
  } else {
    v = param_from_text(value);
  }
  // The pass with the new value is checked as the loader checks one: the value coerced to the
  // param's type and in range, and the type's checks across its params.
  PassDecl decl = decl_of(*p);
  decl.params[param] = v;
  const int before = diags.error_count();
  auto params = bind_pass(decl, *type, diags);
  if (diags.error_count() > before) return false;
  p->params = std::move(params);
  return true;
}

}  // namespace fg::cli
