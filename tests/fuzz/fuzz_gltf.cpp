// libFuzzer target: the glTF loader on bytes in memory (.gltf text or .glb), with no folder to
// read from: only data URIs and the GLB's own buffer. Nothing may crash or throw.
#include <cstddef>
#include <cstdint>
#include <span>

#include "framegraph/scene/gltf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fg::Diagnostics d;
  const auto scene = fg::scene::load_gltf_memory(std::span<const unsigned char>(data, size), "fuzz.gltf", d);
  if (scene.has_value() == d.has_errors()) __builtin_trap();  // a scene exactly when there is no error
  (void)d.format();
  return 0;
}
