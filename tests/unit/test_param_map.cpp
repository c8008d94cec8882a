// ParamMap, a pass's params behind one pointer: it reads and writes as the std::map it holds, an
// empty one holds none, and a copy shares nothing.
#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/graph.hpp"

namespace fg {
namespace {
namespace param_map_test {

ParamValue real(double v) { return {v, {}}; }
double real_of(const ParamValue& v) { return std::get<double>(v.value); }

std::vector<std::string> names_of(const ParamMap& m) {
  std::vector<std::string> out;
  for (const auto& [k, v] : m) out.push_back(k);
  return out;
}

// What code that reads a pass's params through a `const std::map&` sees.
std::size_t size_through_map(const std::map<std::string, ParamValue>& m) { return m.size(); }

TEST(ParamMap, AnEmptyOneHoldsNoMapAndReadsAsAnEmptyMap) {
  static_assert(sizeof(ParamMap) == sizeof(void*));
  ParamMap m;
  const ParamMap& c = m;
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.size(), 0u);
  EXPECT_TRUE(m.begin() == m.end());
  EXPECT_TRUE(c.begin() == c.end());
  EXPECT_TRUE(m.find("blend") == m.end());
  EXPECT_TRUE(c.find("blend") == c.end());
  EXPECT_EQ(m.count("blend"), 0u);
  EXPECT_FALSE(m.contains("blend"));
  EXPECT_EQ(m.erase("blend"), 0u);
  EXPECT_THROW((void)c.at("blend"), std::out_of_range);
  EXPECT_THROW((void)m.at("blend"), std::out_of_range);
  EXPECT_EQ(size_through_map(m), 0u);
  EXPECT_TRUE(names_of(m).empty());
  m.clear();
  EXPECT_TRUE(m.empty());
  // Copying or assigning nothing makes no map either; reading never does.
  const ParamMap copy = m;
  EXPECT_TRUE(copy.empty());
  EXPECT_TRUE(copy.find("x") == copy.end());
}

TEST(ParamMap, WritesAndReadsAsTheMapInNameOrder) {
  ParamMap m;
  m["sharpness"] = real(1.0);
  m.insert({"blend", real(0.1)});
  m.emplace("gamma", real(3.0));
  EXPECT_FALSE(m.emplace("gamma", real(9.0)).second);  // a map's emplace keeps the first value
  m.insert_or_assign("blend", real(0.2));
  EXPECT_EQ(names_of(m), (std::vector<std::string>{"blend", "gamma", "sharpness"}));
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(size_through_map(m), 3u);
  EXPECT_DOUBLE_EQ(real_of(m.at("blend")), 0.2);
  EXPECT_THROW((void)m.at("missing"), std::out_of_range);
  m.at("blend") = real(0.3);
  EXPECT_DOUBLE_EQ(real_of(std::as_const(m).at("blend")), 0.3);
  m.insert_or_assign("blend", real(0.2));
  EXPECT_DOUBLE_EQ(real_of(m.find("gamma")->second), 3.0);
  EXPECT_TRUE(m.contains("sharpness"));
  EXPECT_EQ(m.count("sharpness"), 1u);
  m.erase(m.find("gamma"));
  EXPECT_EQ(m.erase("sharpness"), 1u);
  EXPECT_EQ(names_of(m), (std::vector<std::string>{"blend"}));
  // Node handles move between it and a std::map, as the recycling builder moves them.
  std::map<std::string, ParamValue> spare{{"mode", {std::string("exact"), {}}}};
  EXPECT_TRUE(m.insert(spare.extract("mode")).inserted);
  EXPECT_EQ(std::get<std::string>(m.at("mode").value), "exact");
  EXPECT_TRUE(spare.empty());
}

TEST(ParamMap, CopiesShareNothingAndMovesLeaveNothing) {
  ParamMap a{{"blend", real(0.1)}, {"gamma", real(3.0)}};
  ParamMap b = a;
  b["blend"] = real(0.5);
  b.erase("gamma");
  EXPECT_DOUBLE_EQ(real_of(a.at("blend")), 0.1);
  EXPECT_EQ(a.size(), 2u);
  EXPECT_EQ(b.size(), 1u);
  b = a;
  EXPECT_EQ(names_of(b), names_of(a));
  EXPECT_NE(&b.map(), &a.map());

  ParamMap moved = std::move(b);
  EXPECT_EQ(moved.size(), 2u);
  EXPECT_TRUE(b.empty());  // NOLINT(bugprone-use-after-move): a moved-from ParamMap is empty
  EXPECT_TRUE(b.begin() == b.end());

  // From and to a std::map.
  std::map<std::string, ParamValue> plain{{"x", real(1.0)}};
  moved = plain;
  EXPECT_EQ(names_of(moved), std::vector<std::string>{"x"});
  moved = std::map<std::string, ParamValue>{};
  EXPECT_TRUE(moved.empty());
  const std::map<std::string, ParamValue> back = a;
  EXPECT_EQ(back.size(), 2u);
}

TEST(ParamMap, ClearKeepsTheMapForTheNextParams) {
  ParamMap m{{"blend", real(0.1)}};
  const auto* map = &m.map();
  m.clear();
  EXPECT_TRUE(m.empty());
  m["gamma"] = real(3.0);
  EXPECT_EQ(&m.map(), map);
}

// A builder's passes without params hold none, and those with params hold what param() set; a
// recycled pass that had params and now has none is empty.
TEST(ParamMap, BuilderPassesHoldOnlyTheParamsDeclared) {
  GraphBuilder b({64, 64});
  b.texture("a", Format::rgba8);
  b.pass("plain").write("a", Access::storage_write);
  b.pass("typed", "taa").param("blend", real(0.25)).read("a");
  GraphDesc g = std::move(b).build();
  EXPECT_TRUE(g.passes[0].params.empty());
  EXPECT_EQ(names_of(g.passes[1].params), std::vector<std::string>{"blend"});

  GraphBuilder again(std::move(g), {64, 64});
  again.texture("a", Format::rgba8);
  again.pass("typed", "taa").read("a");
  again.pass("plain").param("gamma", real(2.0)).write("a", Access::storage_write);
  const GraphDesc h = std::move(again).build();
  EXPECT_TRUE(h.passes[0].params.empty());
  EXPECT_EQ(names_of(h.passes[1].params), std::vector<std::string>{"gamma"});
}

}  // namespace param_map_test
}  // namespace
}  // namespace fg
