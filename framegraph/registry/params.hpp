#pragma once
// A pass's params as its implementation reads them: complete (the schema's defaults fill what the
// graph leaves out), checked against the schema, and read through typed getters that fail loudly
// on a name the schema does not declare. Implementations never carry fallback defaults.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "framegraph/registry/pass_type.hpp"

namespace fg {

/// A pass implementation disagrees with its type's schema: it read a param the schema does not
/// declare, read one as the wrong type, or left an enum choice unmapped. A bug in the
/// implementation, not in the user's graph; the message names the pass, the type and the param.
class SchemaError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// What an implementation maps one enum param's choices to: the constants its shader tests for.
struct EnumMap {
  using Values = std::vector<std::pair<std::string, std::int32_t>>;
  EnumMap(std::string p, Values v) : param(std::move(p)), values(std::move(v)) {}
  EnumMap(Param<Choice> key, Values v) : param(key.name), values(std::move(v)) {}
  std::string param;
  Values values;
};

/// Where `maps` and `type`'s schema disagree, one line each: an enum param with no map, a choice
/// with no value, a mapped param or choice the schema does not have. Empty when every choice of
/// every enum param maps to a value.
std::vector<std::string> enum_map_problems(const PassType& type, const std::vector<EnumMap>& maps);

/// What a key of type T reads as (Param<T>).
template <class T>
struct ParamRead {
  using type = T;
};
template <>
struct ParamRead<Choice> {
  using type = std::int32_t;
};
template <std::size_t N>
struct ParamRead<Vec<N>> {
  using type = std::array<double, N>;
};

/// One pass's params, complete and typed. Implementations read them by key (`params[kBlend]`);
/// the by-name getters are for code that knows params only at run time (the plugin host, the
/// tools), and fail with SchemaError on a name the schema lacks or a type it does not declare.
class Params {
 public:
  /// `values` must be complete and coerced to the schema's types (bind_params makes them so).
  Params(const PassType& type, std::string pass, std::map<std::string, ParamValue> values,
         const std::vector<EnumMap>* enums = nullptr);

  /// The param of `key`, as its type says (ParamRead): bool, int, float, double, the enum's
  /// mapped value (Choice) or std::array<double, N> (Vec<N>).
  template <class T>
  typename ParamRead<T>::type operator[](Param<T> key) const {
    if constexpr (std::is_same_v<T, bool>)
      return as_bool(key.name);
    else if constexpr (std::is_same_v<T, int>)
      return static_cast<int>(as_int(key.name));
    else if constexpr (std::is_same_v<T, float>)
      return as_float(key.name);
    else if constexpr (std::is_same_v<T, double>)
      return as_double(key.name);
    else if constexpr (std::is_same_v<T, Choice>)
      return enum_value(key.name);
    else
      return vec<std::tuple_size_v<typename ParamRead<T>::type>>(key.name);
  }
  /// An enum param's choice, as the schema spells it.
  const std::string& choice(Param<Choice> key) const { return choice(key.name); }
  /// An enum param's choice as an index into the schema's own list of choices.
  std::size_t enum_index(Param<Choice> key) const { return enum_index(key.name); }

  // By name, the type in the getter's name: a "bool", "int" (64-bit), "float" param (as a double
  // or as a float) or a vecN param.
  bool as_bool(std::string_view name) const;
  std::int64_t as_int(std::string_view name) const;
  double as_double(std::string_view name) const;
  float as_float(std::string_view name) const { return static_cast<float>(as_double(name)); }
  template <std::size_t N>
  std::array<double, N> vec(std::string_view name) const {
    const auto& v = vector(name, N);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  const std::string& choice(std::string_view name) const;
  std::size_t enum_index(std::string_view name) const;
  /// An enum param's choice as the value the implementation's EnumMap gives it.
  std::int32_t enum_value(std::string_view name) const;

  const std::string& pass() const { return pass_; }
  const PassType& type() const { return *type_; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamSchema& schema(std::string_view name, ParamType want) const;
  const std::vector<double>& vector(std::string_view name, std::size_t n) const;
  [[noreturn]] void fail(const std::string& what) const;

  const PassType* type_;
  std::string pass_;
  std::map<std::string, ParamValue> values_;
  const std::vector<EnumMap>* enums_;
};

/// The complete params of pass `pass` of `type` from the values a graph gave it: each checked
/// and coerced against the schema (as the YAML loader does), defaults for the rest. Problems in
/// the values are the graph's, reported to `diags` (at each value's location, else its key's in
/// `key_locs`, else `loc`); a value with a problem is left at its default.
std::map<std::string, ParamValue> bind_params(const PassType& type, const std::string& pass,
                                              const std::map<std::string, ParamValue>& given, const SourceLoc& loc,
                                              Diagnostics& diags,
                                              const std::map<std::string, SourceLoc>* key_locs = nullptr);

}  // namespace fg
