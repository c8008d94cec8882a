#pragma once
// What many unit tests share, defined once: the test programs are built in batches of several
// files per translation unit (tests/CMakeLists.txt, UNITY_BUILD), where two files' same-named
// helpers would meet. A file takes these with using-declarations.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/diagnostics.hpp"
#include "framegraph/registry/registry.hpp"
#include "passes/builtin.hpp"

namespace fg::test {

/// Compiles `g`; any error fails the test (with the diagnostics) and the plan is returned anyway.
inline CompiledGraph compile_ok(const GraphDesc& g, const CompileOptions& opts = {}) {
  Diagnostics d;
  CompiledGraph plan = compile(g, opts, d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return plan;
}

/// One line per message, indented, for a failure's text.
inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

/// The built-in pass types, made once per program.
inline const Registry& registry() {
  static const Registry reg = passes::builtin_registry();
  return reg;
}

}  // namespace fg::test
