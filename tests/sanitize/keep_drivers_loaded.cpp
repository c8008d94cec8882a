// Linked into the test programs and `fg` when FG_SANITIZE is on. The Vulkan loader unloads the
// drivers (lavapipe, and RADV, whose compiler the cost model uses) and the validation layer when the last instance
// goes; allocations they never freed are then reported by LeakSanitizer against an "unknown module", which no
// suppression can name. Loading both once more, local and never unloaded, keeps their modules mapped until exit, so
// tests/sanitize/lsan.supp suppresses their leaks by library and ours are still reported.
#include <dlfcn.h>

#include <initializer_list>

namespace {

struct KeepLoaded {
  KeepLoaded() {
    for (const char* lib :
         {"libvulkan_lvp.so", "libvulkan_radeon.so", "libVkLayer_khronos_validation.so", "libvulkan.so.1"})
      dlopen(lib, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);  // absent on this machine: nothing to keep
  }
};
const KeepLoaded keep_loaded;

}  // namespace
