#include "passes/vk_builtin.hpp"

#include "passes/builtin.hpp"

namespace fg::passes {

vk::PassLibrary builtin_pass_library() {
  vk::PassLibrary lib(builtin_registry());
  register_builtin_implementations(lib);
  return lib;
}

}  // namespace fg::passes
