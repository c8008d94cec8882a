#include "passes/vk_builtin.hpp"

namespace fg::passes {

void register_tonemap_vk(vk::PassLibrary& lib);
void register_scene_vk(vk::PassLibrary& lib);
void register_taa_vk(vk::PassLibrary& lib);

vk::PassLibrary builtin_pass_library() {
  vk::PassLibrary lib;
  register_scene_vk(lib);
  register_taa_vk(lib);
  register_tonemap_vk(lib);
  return lib;
}

}  // namespace fg::passes
