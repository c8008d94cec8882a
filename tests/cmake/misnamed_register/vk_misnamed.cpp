// The Vulkan half of the `broken` family, named without the `_vk` suffix the generated
// registration calls (register_broken_vk), the name of the schema half instead.
#include "framegraph/vk/pass.hpp"

namespace broken {
void register_broken(fg::vk::PassLibrary& lib) { (void)lib; }
}  // namespace broken
