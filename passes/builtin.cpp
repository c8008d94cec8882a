#include "passes/builtin.hpp"

namespace fg::passes {

Registry builtin_registry() {
  Registry reg;
  register_builtins(reg);
  return reg;
}

}  // namespace fg::passes
