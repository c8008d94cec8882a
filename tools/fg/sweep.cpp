#include "tools/fg/sweep.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <regex>
#include <set>

#include "framegraph/registry/params.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli::bench {
namespace {

// Why `v`, written as a number, is not one a param can take (it overflows a double, as 1e999
// does, which YAML would then read as a string); empty when it is no number or a finite one.
std::string number_problem(const std::string& v) {
  static const std::regex kNumber(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  if (!std::regex_match(v, kNumber)) return "";
  errno = 0;
  const double x = std::strtod(v.c_str(), nullptr);
  if (errno == ERANGE && std::isinf(x)) return v + " is beyond the range of a double (about 1.8e308)";
  return "";
}

}  // namespace

std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (auto& v : out) {
    v.erase(0, v.find_first_not_of(' '));
    v.erase(v.find_last_not_of(' ') + 1);
  }
  return out;
}

std::string current_value(const GraphDesc& g, const Registry& reg, const std::string& pass, const std::string& param) {
  if (is_graph_knob(g, pass) && param == kRenderScaleKnob) return param_to_string({static_cast<double>(g.render_scale), {}});
  for (const auto& p : g.passes) {
    if (p.name != pass) continue;
    if (const auto it = p.params.find(param); it != p.params.end()) return param_to_string(it->second);
    if (const PassType* t = reg.find(p.type))
      if (const ParamSchema* s = t->param(param)) return param_to_string(s->default_value);
  }
  return "";
}

bool parse_sweep(const std::string& text, const GraphDesc& g, const Registry& reg, std::vector<Axis>& out,
                 Diagnostics& diags) {
  const auto eq = text.find('=');
  const std::string head = text.substr(0, eq);
  const auto dot = head.find('.');
  const PassDesc* pass = nullptr;
  std::vector<std::string> names;
  for (const auto& p : g.passes) {
    names.push_back(p.name);
    if (p.name == head.substr(0, dot)) pass = &p;
  }
  if (head.empty() || dot == 0 || (dot != std::string::npos && dot + 1 == head.size()) ||
      (dot == std::string::npos && eq != std::string::npos)) {
    diags.error({}, "--sweep takes PASS.PARAM=V1,V2,..., PASS.PARAM or PASS, got '" + text + "'",
                "for example --sweep taa.blend=0.05,0.1,0.2");
    return false;
  }
  if (!pass && dot != std::string::npos && is_graph_knob(g, head.substr(0, dot))) {
    if (head.substr(dot + 1) != kRenderScaleKnob) {
      diags.error({}, "--sweep " + text + ": the graph's own knob is `graph." + std::string(kRenderScaleKnob) + "`",
                  "sweep a pass's param as PASS.PARAM=V1,V2");
      return false;
    }
    Axis axis{kGraphKnobs, kRenderScaleKnob, {}};
    axis.values = eq == std::string::npos ? kRenderScaleSweep : split_values(text.substr(eq + 1));
    std::set<std::string> distinct;
    for (const auto& v : axis.values) {
      GraphDesc probe = g;
      bool usage = false;
      if (!apply_set(std::string(kGraphKnobs) + "." + kRenderScaleKnob + "=" + v, probe, reg, diags, usage, "--sweep"))
        return false;
      if (!distinct.insert(v).second) {
        diags.error({}, "--sweep " + text + " lists " + v + " twice", "list each value once");
        return false;
      }
    }
    out.push_back(std::move(axis));
    return true;
  }
  if (!pass) {
    diags.error({}, "--sweep names unknown pass '" + head.substr(0, dot) + "'",
                suggest(head.substr(0, dot), names, "passes"));
    return false;
  }
  const PassType* type = reg.find(pass->type);
  if (dot == std::string::npos) {  // every knob of the pass
    if (type)
      for (const auto& ps : type->params) {
        if (ps.sweep.empty()) continue;
        Axis a{pass->name, ps.name, {}};
        for (const auto& v : ps.sweep) a.values.push_back(param_to_string(v));
        out.push_back(std::move(a));
      }
    if (out.empty()) {
      diags.error({}, "--sweep " + text + ": pass '" + pass->name + "' (" + pass->type + ") has no quality knobs",
                  "name a param and its values: --sweep " + text + ".PARAM=V1,V2");
      return false;
    }
    return true;
  }
  Axis axis{pass->name, head.substr(dot + 1), {}};
  if (eq != std::string::npos) {
    axis.values = split_values(text.substr(eq + 1));
    std::set<std::string> distinct;
    for (const auto& v : axis.values) {
      if (v.empty()) {
        diags.error({}, "--sweep " + text + " has an empty value", "separate values with single commas");
        return false;
      }
      if (const std::string why = number_problem(v); !why.empty()) {
        diags.error({}, "--sweep " + text + ": " + why, "use a finite number within the param's range");
        return false;
      }
      if (!distinct.insert(v).second) {
        diags.error({}, "--sweep " + text + " lists " + v + " twice", "list each value once");
        return false;
      }
    }
    out.push_back(std::move(axis));
    return true;
  }
  const ParamSchema* schema = type ? type->param(axis.param) : nullptr;
  if (!schema) {
    diags.error({}, "pass '" + pass->name + "' has no param '" + axis.param + "'",
                type ? unknown_param_hint(*type, axis.param) : "its type is unknown");
    return false;
  }
  for (const auto& v : schema->sweep) axis.values.push_back(param_to_string(v));
  if (axis.values.empty()) {
    diags.error({},
                "--sweep " + text + ": '" + axis.param + "' is not a quality knob of pass '" + axis.pass +
                    "', so it has no sweep of its own",
                "give the values: --sweep " + text + "=V1,V2 (fg passes TYPE lists the knobs)");
    return false;
  }
  out.push_back(std::move(axis));
  return true;
}

std::size_t count_combinations(const std::vector<Axis>& axes, bool one_at_a_time) {
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
  std::size_t n = 1;
  if (one_at_a_time) {
    for (const auto& a : axes) n = a.values.size() > kMax - n ? kMax : n + a.values.size();
    return n;
  }
  if (axes.empty()) return 1;
  std::size_t grid = 1;
  for (const auto& a : axes)
    grid = a.values.empty() ? 0 : grid > kMax / a.values.size() ? kMax : grid * a.values.size();
  return grid == kMax ? kMax : grid + 1;
}

std::vector<Combination> combinations(const std::vector<Axis>& axes, bool one_at_a_time) {
  std::vector<Combination> out{Combination{}};
  if (one_at_a_time) {
    for (const auto& a : axes)
      for (const auto& v : a.values) out.push_back({{{a.pass, a.param, v}}});
    return out;
  }
  std::vector<Combination> grid{Combination{}};
  for (const auto& a : axes) {
    std::vector<Combination> next;
    for (const auto& c : grid)
      for (const auto& v : a.values) {
        Combination n = c;
        n.settings.push_back({a.pass, a.param, v});
        next.push_back(std::move(n));
      }
    grid = std::move(next);
  }
  if (!axes.empty()) out.insert(out.end(), grid.begin(), grid.end());
  return out;
}

std::vector<std::string> swept_passes(const std::vector<Axis>& axes) {
  std::vector<std::string> out;
  for (const auto& a : axes)
    if (std::find(out.begin(), out.end(), a.pass) == out.end()) out.push_back(a.pass);
  return out;
}

}  // namespace fg::cli::bench
