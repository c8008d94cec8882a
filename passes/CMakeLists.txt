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
