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

if(NOT TARGET framegraph::plugin)  # on its own: the installed package's plugin SDK
  find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS plugin)
else()  # in framegraph's tree: the same helper, from the source
  include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/framegraphPlugin.cmake)
endif()

# The plugins land in <top build folder>/plugins, where the tests and the README look. Callable
# from other folders (tests/CMakeLists.txt builds the variants); each variant compiles the shader
# into its own header.
function(fg_example_plugin name variant)
  set(dir ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/tonemap_reinhard)
  framegraph_add_plugin(${name} SOURCES ${dir}/tonemap_reinhard.c SHADERS ${dir}/tonemap_reinhard.comp
                        DEFINITIONS FG_EXAMPLE_VARIANT=${variant} OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
  # `VkFoo x = {VK_STRUCTURE_TYPE_FOO}` zero-initialises the rest on purpose.
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers)
  target_link_libraries(${name} PRIVATE m)
  set_target_properties(${name} PROPERTIES C_STANDARD 11)
endfunction()

fg_example_plugin(fg_example_tonemap_reinhard 0)
