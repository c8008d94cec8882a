#include "framegraph/registry/params.hpp"

#include <algorithm>

#include "framegraph/registry/registry.hpp"

namespace fg {

namespace {

std::string param_names(const PassType& t) {
  std::string s;
  for (const auto& p : t.params) s += (s.empty() ? "" : ", ") + p.name;
  return s.empty() ? "none" : s;
}

const EnumMap* map_for(const std::vector<EnumMap>* maps, std::string_view param) {
  if (!maps) return nullptr;
  for (const auto& m : *maps)
    if (m.param == param) return &m;
  return nullptr;
}

}  // namespace

std::vector<std::string> enum_map_problems(const PassType& type, const std::vector<EnumMap>& maps) {
  std::vector<std::string> out;
  const std::string who = "type '" + type.name + "': ";
  for (const auto& p : type.params) {
    if (p.type != ParamType::enumeration) continue;
    const EnumMap* m = map_for(&maps, p.name);
    if (!m) {
      out.push_back(who + "enum param '" + p.name + "' has no value map in its implementation");
      continue;
    }
    for (const auto& c : p.choices) {
      const bool mapped =
          std::any_of(m->values.begin(), m->values.end(), [&](const auto& kv) { return kv.first == c; });
      if (!mapped) out.push_back(who + "choice '" + c + "' of enum param '" + p.name + "' maps to no value");
    }
    for (const auto& kv : m->values) {
      const std::string& c = kv.first;
      if (std::find(p.choices.begin(), p.choices.end(), c) == p.choices.end())
        out.push_back(who + "enum param '" + p.name + "' has no choice '" + c + "', which its value map names");
    }
    for (std::size_t i = 0; i < m->values.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (m->values[i].first == m->values[j].first)
          out.push_back(who + "choice '" + m->values[i].first + "' of enum param '" + p.name + "' is mapped twice");
  }
  for (const auto& m : maps) {
    const ParamSchema* s = type.param(m.param);
    if (!s)
      out.push_back(who + "the value map names param '" + m.param + "', which the schema does not declare (params: " +
                    param_names(type) + ")");
    else if (s->type != ParamType::enumeration)
      out.push_back(who + "the value map names param '" + m.param + "', which is a " + std::string(to_string(s->type)) +
                    ", not an enum");
  }
  return out;
}

Params::Params(const PassType& type, std::string pass, std::map<std::string, ParamValue> values,
               const std::vector<EnumMap>* enums)
    : type_(&type), pass_(std::move(pass)), values_(std::move(values)), enums_(enums) {}

void Params::fail(const std::string& what) const {
  throw SchemaError("pass '" + pass_ + "' (" + type_->name + ") " + what);
}

const ParamSchema& Params::schema(std::string_view name, ParamType want) const {
  const ParamSchema* s = type_->param(std::string(name));
  if (!s)
    fail("reads param '" + std::string(name) + "', which its schema does not declare (params: " + param_names(*type_) +
         ")");
  if (s->type != want)
    fail("reads param '" + std::string(name) + "' as a " + std::string(to_string(want)) + ", but the schema declares a " +
         std::string(to_string(s->type)));
  if (!values_.count(s->name)) fail("has no value for param '" + s->name + "' (params were not bound)");
  return *s;
}

bool Params::as_bool(std::string_view name) const {
  const auto& s = schema(name, ParamType::boolean);
  return std::get<bool>(values_.at(s.name).value);
}

std::int64_t Params::as_int(std::string_view name) const {
  const auto& s = schema(name, ParamType::integer);
  return std::get<std::int64_t>(values_.at(s.name).value);
}

double Params::as_double(std::string_view name) const {
  const auto& s = schema(name, ParamType::number);
  return std::get<double>(values_.at(s.name).value);
}

const std::vector<double>& Params::vector(std::string_view name, std::size_t n) const {
  const ParamType want = n == 2 ? ParamType::vec2 : n == 3 ? ParamType::vec3 : ParamType::vec4;
  const auto& s = schema(name, want);
  return std::get<std::vector<double>>(values_.at(s.name).value);
}

const std::string& Params::choice(std::string_view name) const {
  const auto& s = schema(name, ParamType::enumeration);
  return std::get<std::string>(values_.at(s.name).value);
}

std::size_t Params::enum_index(std::string_view name) const {
  const auto& s = schema(name, ParamType::enumeration);
  const auto& c = std::get<std::string>(values_.at(s.name).value);
  return static_cast<std::size_t>(std::find(s.choices.begin(), s.choices.end(), c) - s.choices.begin());
}

std::int32_t Params::enum_value(std::string_view name) const {
  const auto& c = choice(name);
  const EnumMap* m = map_for(enums_, name);
  if (!m) fail("reads enum param '" + std::string(name) + "' as a value, but its implementation maps it to none");
  for (const auto& [k, v] : m->values)
    if (k == c) return v;
  fail("has choice '" + c + "' of enum param '" + std::string(name) + "', which its implementation maps to no value");
}

std::map<std::string, ParamValue> bind_params(const PassType& type, const std::string& pass,
                                                            const std::map<std::string, ParamValue>& given,
                                                            const SourceLoc& loc, Diagnostics& diags,
                                                            const std::map<std::string, SourceLoc>* key_locs) {
  std::map<std::string, ParamValue> out;
  for (const auto& [name, value] : given) {
    const ParamSchema* s = type.param(name);
    if (!s) {
      const auto kl = key_locs ? key_locs->find(name) : std::map<std::string, SourceLoc>::const_iterator{};
      diags.error(key_locs && kl != key_locs->end() ? kl->second : value.loc.known() ? value.loc : loc,
                  "pass '" + pass + "' (" + type.name + ") has no param '" + name + "'",
                  unknown_param_hint(type, name));
      continue;
    }
    ParamValue v = value;
    if (!v.loc.known()) v.loc = loc;
    if (auto c = coerce_param(*s, v, pass, diags)) out[name] = *c;
  }
  for (const auto& s : type.params)
    if (!out.count(s.name)) out[s.name] = s.default_value;
  return out;
}

}  // namespace fg
