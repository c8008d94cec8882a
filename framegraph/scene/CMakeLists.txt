# fg_scene: the CPU side of the scene passes (no Vulkan): built-in scenes, scripted cameras,
# reverse-Z projection and motion-vector reference helpers, and a glTF 2.0 loader.
find_package(glm CONFIG REQUIRED)
# Debian's libtinygltf-dev is header-only for us (we compile TINYGLTF_IMPLEMENTATION ourselves); it
# includes <nlohmann/json.hpp> and <stb_image.h>, the latter living in /usr/include/stb.
find_path(FG_TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(FG_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

add_library(fg_scene STATIC
  builtin_scenes.cpp
  camera_path.cpp
  gltf_loader.cpp
  mip_chain.cpp
  primitives.cpp
  projection.cpp
  raycast.cpp
  scene_data.cpp
  thin_lens.cpp
  view_camera.cpp
  detail/gltf_accessor.cpp
  detail/gltf_files.cpp
  detail/gltf_mesh.cpp
  detail/gltf_schema.cpp
  detail/image_decode.cpp
  detail/tiny_gltf_impl.cpp
)
target_include_directories(fg_scene PUBLIC ${FG_PUBLIC_INCLUDES})
target_include_directories(fg_scene SYSTEM PRIVATE ${FG_TINYGLTF_INCLUDE_DIR} ${FG_STB_INCLUDE_DIR})
# tinygltf's own image hooks stay off: the loader decodes images itself after bounds-checking them
# (see detail/tiny_gltf_impl.cpp). These must be the same in every file that includes tiny_gltf.h,
# which is why they are set for the whole target and tiny_gltf.h stays out of public headers.
target_compile_definitions(fg_scene PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)
target_compile_options(fg_scene PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_scene PUBLIC fg_core glm::glm PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
add_library(fg::scene ALIAS fg_scene)
# In batches (as fg_vk and fg_core), but for the files that compile a library's implementation
# (tinygltf's, the image decoders'): their macros must not reach the other files.
set_target_properties(fg_scene PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
set_source_files_properties(detail/tiny_gltf_impl.cpp detail/image_decode.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
