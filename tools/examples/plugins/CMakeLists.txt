# The example pass plugin (tools/examples/plugins/tonemap_reinhard): a MODULE library, loaded with
# `fg run --plugin build/plugins/fg_example_tonemap_reinhard.so`. fg_example_plugin() also builds
# the broken variants the host's tests feed it (FG_EXAMPLE_VARIANT, see the source).
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard_spirv.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/tools/examples/plugins/tonemap_reinhard
  COMMAND ${GLSLANG_VALIDATOR} -V --quiet --target-env vulkan1.2 --vn tonemap_reinhard_spirv
          -o ${PROJECT_BINARY_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard_spirv.h
          ${PROJECT_SOURCE_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard.comp
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard.comp
  COMMENT "glslang tonemap_reinhard.comp (example plugin)")
add_custom_target(fg_example_plugin_spirv
                  DEPENDS ${PROJECT_BINARY_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard_spirv.h)

function(fg_example_plugin name variant)
  add_library(${name} MODULE ${PROJECT_SOURCE_DIR}/tools/examples/plugins/tonemap_reinhard/tonemap_reinhard.c)
  add_dependencies(${name} fg_example_plugin_spirv)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/tools/examples/plugins/tonemap_reinhard)
  target_include_directories(${name} SYSTEM PRIVATE ${Vulkan_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE FG_EXAMPLE_VARIANT=${variant})
  # `VkFoo x = {VK_STRUCTURE_TYPE_FOO}` zero-initialises the rest on purpose.
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers)
  target_link_libraries(${name} PRIVATE m)
  set_target_properties(${name} PROPERTIES PREFIX "" C_STANDARD 11 C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
endfunction()

fg_example_plugin(fg_example_tonemap_reinhard 0)
