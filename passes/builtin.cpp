#include "passes/builtin.hpp"

namespace fg::passes {

void register_builtins(Registry& reg) {
  register_scene(reg);
  register_hiz(reg);
  register_ssr(reg);
  register_reproject(reg);
  register_composite(reg);
  register_taa(reg);
  register_dof(reg);
  register_tonemap(reg);
}

Registry builtin_registry() {
  Registry reg;
  register_builtins(reg);
  return reg;
}

}  // namespace fg::passes
