# The plugin SDK's CMake helper, installed beside framegraph's package (and used by this tree):
#
#   find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS plugin)
#   framegraph_add_plugin(my_passes SOURCES my_passes.c SHADERS my_pass.comp)
#
# makes `my_passes.so`, a MODULE library built against framegraph::plugin (the installed
# fg_plugin.h) with hidden visibility, whose code includes "my_pass_spirv.h": the shader compiled
# by glslangValidator into an array named my_pass_spirv (--vn). OUTPUT_DIRECTORY picks where the
# library goes (default: the current binary folder). glslangValidator is found on the PATH, or
# named by GLSLANG_VALIDATOR.
function(framegraph_add_plugin name)
  cmake_parse_arguments(PLUGIN "" "OUTPUT_DIRECTORY;TARGET_ENV" "SOURCES;SHADERS;DEFINITIONS" ${ARGN})
  if(NOT PLUGIN_SOURCES)
    message(FATAL_ERROR "framegraph_add_plugin(${name}): give its C or C++ SOURCES")
  endif()
  if(NOT PLUGIN_TARGET_ENV)
    set(PLUGIN_TARGET_ENV vulkan1.2)
  endif()
  add_library(${name} MODULE ${PLUGIN_SOURCES})
  target_link_libraries(${name} PRIVATE framegraph::plugin)
  target_compile_definitions(${name} PRIVATE ${PLUGIN_DEFINITIONS})
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
  if(PLUGIN_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PLUGIN_OUTPUT_DIRECTORY})
  endif()
  if(PLUGIN_SHADERS)
    if(NOT GLSLANG_VALIDATOR)
      find_program(GLSLANG_VALIDATOR glslangValidator)
      if(NOT GLSLANG_VALIDATOR)
        message(FATAL_ERROR "framegraph_add_plugin(${name}): its SHADERS need glslangValidator "
                            "(Debian: glslang-tools), or -DGLSLANG_VALIDATOR=<path>")
      endif()
    endif()
    set(gen ${CMAKE_CURRENT_BINARY_DIR}/${name}_spirv)
    set(headers)
    foreach(shader ${PLUGIN_SHADERS})
      get_filename_component(src ${shader} ABSOLUTE)
      get_filename_component(stem ${shader} NAME_WE)
      add_custom_command(
        OUTPUT ${gen}/${stem}_spirv.h
        COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
        COMMAND ${GLSLANG_VALIDATOR} -V --quiet --target-env ${PLUGIN_TARGET_ENV} --vn ${stem}_spirv
                -o ${gen}/${stem}_spirv.h ${src}
        DEPENDS ${src}
        COMMENT "glslang ${shader} (plugin ${name})")
      list(APPEND headers ${gen}/${stem}_spirv.h)
    endforeach()
    target_sources(${name} PRIVATE ${headers})
    target_include_directories(${name} PRIVATE ${gen})
  endif()
endfunction()
