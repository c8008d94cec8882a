// The one TINYGLTF_IMPLEMENTATION in fg_scene. The target compiles tinygltf with
// TINYGLTF_NO_STB_IMAGE and TINYGLTF_NO_STB_IMAGE_WRITE (see CMakeLists.txt): the loader installs
// its own image callback and decodes with stb_image in image_decode.cpp, so tinygltf needs neither.
// Debian's libtinygltf-dev also ships libtinygltf.so; fg_scene does not link it, and nothing that
// links fg_scene should link it as well, or the program would carry two copies of tinygltf.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
