# The example pass plugin (tools/examples/plugins/tonemap_reinhard): a MODULE library, loaded with
# `fg run --plugin build/plugins/fg_example_tonemap_reinhard.so`. It builds in framegraph's tree
# (where fg_example_plugin() also builds the broken variants the host's tests feed it,
# FG_EXAMPLE_VARIANT, see the source) and on its own against an installed framegraph, as a
# plugin's own project does:
#
#   cmake -S tools/examples/plugins -B build-plugin -DCMAKE_PREFIX_PATH=/opt/framegraph
#   cmake --build build-plugin && fg passes --plugin build-plugin/plugins/fg_example_tonemap_reinhard.so
cmake_minimum_required(VERSION 3.20)
project(framegraph_example_plugin LANGUAGES C)

if(NOT TARGET framegraph::plugin)  # on its own: the installed package's plugin header
  find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS plugin)
endif()
if(NOT GLSLANG_VALIDATOR)
  find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
endif()

set(FG_EXAMPLE_PLUGIN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tonemap_reinhard)
set(FG_EXAMPLE_PLUGIN_GEN ${CMAKE_CURRENT_BINARY_DIR}/tonemap_reinhard)
add_custom_command(
  OUTPUT ${FG_EXAMPLE_PLUGIN_GEN}/tonemap_reinhard_spirv.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FG_EXAMPLE_PLUGIN_GEN}
  COMMAND ${GLSLANG_VALIDATOR} -V --quiet --target-env vulkan1.2 --vn tonemap_reinhard_spirv
          -o ${FG_EXAMPLE_PLUGIN_GEN}/tonemap_reinhard_spirv.h ${FG_EXAMPLE_PLUGIN_DIR}/tonemap_reinhard.comp
  DEPENDS ${FG_EXAMPLE_PLUGIN_DIR}/tonemap_reinhard.comp
  COMMENT "glslang tonemap_reinhard.comp (example plugin)")
add_custom_target(fg_example_plugin_spirv DEPENDS ${FG_EXAMPLE_PLUGIN_GEN}/tonemap_reinhard_spirv.h)
set_property(GLOBAL PROPERTY FG_EXAMPLE_PLUGIN_GEN ${FG_EXAMPLE_PLUGIN_GEN})

# The plugins land in <top build folder>/plugins, where the tests and the README look. Callable
# from other folders (tests/CMakeLists.txt builds the variants).
function(fg_example_plugin name variant)
  get_property(gen GLOBAL PROPERTY FG_EXAMPLE_PLUGIN_GEN)
  add_library(${name} MODULE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/tonemap_reinhard/tonemap_reinhard.c)
  add_dependencies(${name} fg_example_plugin_spirv)
  target_include_directories(${name} PRIVATE ${gen})
  target_link_libraries(${name} PRIVATE framegraph::plugin m)
  target_compile_definitions(${name} PRIVATE FG_EXAMPLE_VARIANT=${variant})
  # `VkFoo x = {VK_STRUCTURE_TYPE_FOO}` zero-initialises the rest on purpose.
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers)
  set_target_properties(${name} PROPERTIES PREFIX "" C_STANDARD 11 C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
endfunction()

fg_example_plugin(fg_example_tonemap_reinhard 0)
