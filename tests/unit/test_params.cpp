// Params: how implementations read their params through the schema, and the enum-map check that
// runs when an implementation is registered. No GPU.
#include <gtest/gtest.h>

#include <type_traits>

#include "framegraph/registry/params.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg {
namespace {
namespace params_test {

PassType sample_type() {
  PassType t;
  t.name = "demo.pass";
  t.family = "demo";
  t.params = {param_enum("mode", "fast", {"fast", "exact", "off"}, "how"),
              param_float("blend", 0.25, 0.0, 1.0, "weight"),
              param_int("steps", 8, 1, 64, "count"),
              param_bool("on", true, "switch"),
              param_vec("dir", {0.0, 1.0, 0.0}, -1.0, 1.0, "direction")};
  return t;
}

const std::vector<EnumMap> kMaps{{"mode", {{"fast", 10}, {"exact", 20}, {"off", 0}}}};

Params complete(const PassType& t, std::map<std::string, ParamValue> given = {}) {
  Diagnostics d;
  auto values = bind_params(t, "p", given, {}, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return Params(t, "p", std::move(values), &kMaps);
}

// Keys: a family declares each param once; its schema is made from the keys and its
// implementation reads through them, each as the key's type.
namespace keys {
constexpr Param<Choice> kMode{"mode"};
constexpr Param<float> kBlend{"blend"};
constexpr Param<double> kBlendExact{"blend"};
constexpr Param<int> kSteps{"steps"};
constexpr Param<bool> kOn{"on"};
constexpr Param<Vec<3>> kDir{"dir"};
}  // namespace keys

TEST(Params, KeysDeclareTheSchemaAndReadEachParamAsTheirType) {
  using namespace keys;
  PassType t;
  t.name = "demo.keyed";
  t.params = {param_enum(kMode, "fast", {"fast", "exact", "off"}, "how"), param_float(kBlend, 0.1, 0.0, 1.0, "w"),
              param_int(kSteps, 8, 1, 64, "count"), param_bool(kOn, true, "switch"),
              param_vec(kDir, {0.0, 1.0, 0.0}, -1.0, 1.0, "direction")};
  EXPECT_EQ(t.params[0].type, ParamType::enumeration);
  EXPECT_EQ(t.params[2].name, "steps");
  EXPECT_EQ(t.params[4].type, ParamType::vec3);
  const Params p = complete(t, {{"mode", {std::string("exact"), {}}}, {"steps", {std::int64_t{3}, {}}}});
  static_assert(std::is_same_v<decltype(p[kBlend]), float>);
  static_assert(std::is_same_v<decltype(p[kBlendExact]), double>);
  static_assert(std::is_same_v<decltype(p[kSteps]), int>);
  static_assert(std::is_same_v<decltype(p[kMode]), std::int32_t>);
  static_assert(std::is_same_v<decltype(p[kDir]), std::array<double, 3>>);
  EXPECT_EQ(p[kMode], 20) << "an enum key reads the implementation's value for the choice";
  EXPECT_EQ(p.choice(kMode), "exact");
  EXPECT_EQ(p.enum_index(kMode), 1u);
  EXPECT_FLOAT_EQ(p[kBlend], 0.1f);
  EXPECT_DOUBLE_EQ(p[kBlendExact], 0.1);
  EXPECT_EQ(p[kSteps], 3);
  EXPECT_TRUE(p[kOn]);
  EXPECT_EQ(p[kDir], (std::array<double, 3>{0.0, 1.0, 0.0}));
  // A key the schema does not declare (left out of it, say) fails as a by-name read does.
  EXPECT_THROW((void)p[Param<float>{"gain"}], SchemaError);
}

TEST(Params, TypedGettersReadDefaultsAndGivenValues) {
  const PassType t = sample_type();
  const Params p = complete(t, {{"mode", {std::string("exact"), {}}}, {"steps", {std::int64_t{3}, {}}}});
  EXPECT_EQ(p.choice("mode"), "exact");
  EXPECT_EQ(p.enum_index("mode"), 1u);
  EXPECT_EQ(p.enum_value("mode"), 20);
  EXPECT_DOUBLE_EQ(p.as_double("blend"), 0.25);
  EXPECT_FLOAT_EQ(p.as_float("blend"), 0.25f);
  EXPECT_EQ(p.as_int("steps"), 3);
  EXPECT_TRUE(p.as_bool("on"));
  EXPECT_EQ((p.vec<3>("dir")), (std::array<double, 3>{0.0, 1.0, 0.0}));
}

TEST(Params, AnUndeclaredNameOrTheWrongTypeThrowsNamingPassTypeAndParam) {
  const PassType t = sample_type();
  const Params p = complete(t);
  try {
    (void)p.as_double("blnd");
    FAIL();
  } catch (const SchemaError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pass 'p' (demo.pass)"), std::string::npos) << m;
    EXPECT_NE(m.find("'blnd'"), std::string::npos) << m;
    EXPECT_NE(m.find("mode, blend, steps, on, dir"), std::string::npos) << m;
  }
  EXPECT_THROW((void)p.as_int("blend"), SchemaError);
  EXPECT_THROW((void)p.as_double("steps"), SchemaError) << "an int param is not read as a float";
  EXPECT_THROW((void)p.vec<2>("dir"), SchemaError);
  EXPECT_THROW((void)p.as_bool("mode"), SchemaError);
}

TEST(Params, EnumValueNeedsTheImplementationsMap) {
  const PassType t = sample_type();
  Diagnostics d;
  const Params unmapped(t, "p", bind_params(t, "p", {}, {}, d));
  EXPECT_EQ(unmapped.enum_index("mode"), 0u);
  EXPECT_THROW((void)unmapped.enum_value("mode"), SchemaError);
}

TEST(Params, EnumMapProblemsNameEveryGap) {
  const PassType t = sample_type();
  EXPECT_TRUE(enum_map_problems(t, kMaps).empty());
  auto joined = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + "\n";
    return s;
  };
  const auto none = enum_map_problems(t, {});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_NE(none[0].find("enum param 'mode' has no value map"), std::string::npos) << none[0];
  const auto gap = joined(enum_map_problems(t, {{"mode", {{"fast", 1}, {"exact", 2}}}}));
  EXPECT_NE(gap.find("choice 'off' of enum param 'mode' maps to no value"), std::string::npos) << gap;
  const auto extra = joined(enum_map_problems(t, {{"mode", {{"fast", 1}, {"exact", 2}, {"off", 3}, {"slow", 4}}}}));
  EXPECT_NE(extra.find("has no choice 'slow'"), std::string::npos) << extra;
  const auto twice = joined(enum_map_problems(t, {{"mode", {{"fast", 1}, {"exact", 2}, {"off", 3}, {"fast", 4}}}}));
  EXPECT_NE(twice.find("'fast' of enum param 'mode' is mapped twice"), std::string::npos) << twice;
  const auto wrong = joined(enum_map_problems(t, {kMaps[0], {"blend", {{"x", 1}}}, {"nope", {}}}));
  EXPECT_NE(wrong.find("'blend', which is a float, not an enum"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("'nope', which the schema does not declare"), std::string::npos) << wrong;
}

TEST(Params, BindParamsChecksValuesAndFillsDefaults) {
  const PassType t = sample_type();
  Diagnostics d;
  const auto v = bind_params(t, "p", {{"blend", {2.0, {"g.yaml", 3, 7}}}, {"stpes", {std::int64_t{1}, {}}}},
                             {"g.yaml", 2, 3}, d);
  EXPECT_EQ(d.error_count(), 2) << d.format();
  const std::string text = d.format();
  EXPECT_NE(text.find("g.yaml:3:7: error: param 'blend' of pass 'p' is 2, outside [0, 1]"), std::string::npos) << text;
  EXPECT_NE(text.find("g.yaml:2:3: error: pass 'p' (demo.pass) has no param 'stpes'"), std::string::npos) << text;
  EXPECT_EQ(v.size(), t.params.size()) << "every param has a value, defaults for the bad ones";
  EXPECT_DOUBLE_EQ(std::get<double>(v.at("blend").value), 0.25);
}

}  // namespace params_test
}  // namespace
}  // namespace fg
