#pragma once
// The test pass library (tests/passes/): families added with fg_add_pass_family like the
// built-ins, into their own library so they never appear in `fg passes`.

#include "framegraph/vk/pass.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::test {

/// Generated: the schemas of every test family.
void register_test_families(Registry& reg);
/// Generated: the implementations of every test family.
void register_test_family_implementations(vk::PassLibrary& lib);

/// The test families, and the built-ins beside them when `with_builtins`.
inline vk::PassLibrary test_pass_library(bool with_builtins = false) {
  Registry reg = with_builtins ? passes::builtin_registry() : Registry{};
  register_test_families(reg);
  vk::PassLibrary lib(std::move(reg));
  if (with_builtins) passes::register_builtin_implementations(lib);
  register_test_family_implementations(lib);
  return lib;
}

}  // namespace fg::test
