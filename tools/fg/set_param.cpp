// `--set pass.param=value`: one param of one pass of a loaded graph, typed like YAML and checked
// against the param's schema and the type's checks across params.
#include <charconv>

#include "framegraph/registry/params.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {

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
  auto number = [](const std::string& s, double& out) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && ptr == s.data() + s.size();
  };
  std::int64_t i = 0;
  double d = 0;
  if (value == "true" || value == "false") {
    v.value = value == "true";
  } else if (auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), i);
             ec == std::errc() && ptr == value.data() + value.size()) {
    v.value = i;
  } else if (number(value, d)) {
    v.value = d;
  } else if (value.size() >= 2 && value.front() == '[' && value.back() == ']') {
    std::vector<double> xs;
    std::string inner = value.substr(1, value.size() - 2);
    std::size_t start = 0;
    while (start <= inner.size()) {
      auto comma = inner.find(',', start);
      std::string part = inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      part.erase(0, part.find_first_not_of(' '));
      part.erase(part.find_last_not_of(' ') + 1);
      double x = 0;
      if (!number(part, x)) {
        diags.error({}, flag + " " + text + ": '" + part + "' is not a number", "write vectors as [x, y, z]");
        return false;
      }
      xs.push_back(x);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    v.value = xs;
  } else {
    v.value = value;
  }
  auto coerced = coerce_param(*schema, v, pass, diags);
  if (!coerced) return false;
  p->params[param] = *coerced;
  if (type->check) {  // checks across params, as the loader runs them
    const PassDecl decl = decl_of(*p);
    const int before = diags.error_count();
    type->check(decl, *type, diags);
    if (diags.error_count() > before) return false;
  }
  return true;
}

}  // namespace fg::cli
