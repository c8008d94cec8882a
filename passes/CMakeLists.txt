# Built-in pass types: one folder per family, each registering its schema.
add_library(fg_passes
  builtin.cpp
  composite/composite.cpp
  dof/dof.cpp
  hiz/hiz.cpp
  reproject/reproject.cpp
  scene/scene.cpp
  ssr/ssr.cpp
  taa/taa.cpp
  tonemap/tonemap.cpp
)
target_include_directories(fg_passes PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(fg_passes PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_passes PUBLIC fg_registry)
add_library(fg::passes ALIAS fg_passes)

# The Vulkan side of the built-in passes.
add_library(fg_passes_vk
  vk_builtin.cpp
  scene/gbuffer_vk.cpp
  scene/reference.cpp
  taa/taa_vk.cpp
  tonemap/tonemap_vk.cpp
)
target_include_directories(fg_passes_vk PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(fg_passes_vk PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_link_libraries(fg_passes_vk PUBLIC fg_vk fg_passes fg_scene fg_io)
add_subdirectory(scene)
fg_add_shaders(TARGET fg_passes_vk SOURCES
  ${PROJECT_SOURCE_DIR}/shaders/scene/gbuffer.vert
  ${PROJECT_SOURCE_DIR}/shaders/scene/gbuffer.frag
  ${PROJECT_SOURCE_DIR}/shaders/scene/gbuffer_no_motion.frag
  ${PROJECT_SOURCE_DIR}/shaders/scene/lighting.comp
  ${PROJECT_SOURCE_DIR}/shaders/taa/taa.comp
  ${PROJECT_SOURCE_DIR}/shaders/taa/taa_fast.comp
  ${PROJECT_SOURCE_DIR}/shaders/tonemap/tonemap.comp
)
