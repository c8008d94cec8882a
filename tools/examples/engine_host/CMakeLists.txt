# The example host engine (tools/examples/engine_host): its own Vulkan device, 2 frames in flight, a
# ring of 3 images, the graph recorded between its own passes. Built in the tree, and on its own
# against an installed framegraph (tests/install/check_install.sh does both):
#
#   cmake -S tools/examples/engine_host -B build-host -DCMAKE_PREFIX_PATH=/opt/framegraph
#   cmake --build build-host && build-host/fg_example_engine_host
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(framegraph_engine_host_example LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(framegraph 0.1 CONFIG REQUIRED)
  add_executable(fg_example_engine_host engine_host.cpp)
  target_link_libraries(fg_example_engine_host PRIVATE framegraph::passes_vk)
else()
  add_executable(fg_example_engine_host engine_host.cpp)
  target_compile_options(fg_example_engine_host PRIVATE ${FG_WARNINGS} ${FG_UNMEASURED_FLAGS} -Wno-missing-field-initializers)
  target_link_libraries(fg_example_engine_host PRIVATE fg_passes_vk)
  set_target_properties(fg_example_engine_host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# fg_example_engine_gbuffer: an engine drawing its own G-buffer in its own conventions (forward Z,
# uv motion previous-to-current), handed to the graph with an fg::View, against the same scene
# through our G-buffer (engine_gbuffer.cpp). Its shaders are compiled with glslangValidator (on
# the PATH, or -DGLSLANG_VALIDATOR=<path>).
if(NOT GLSLANG_VALIDATOR)
  find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
endif()
set(fg_gbuffer_gen ${CMAKE_CURRENT_BINARY_DIR}/engine_gbuffer_spirv)
set(fg_gbuffer_spirv)
foreach(stage vert frag)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/engine_gbuffer.${stage})
  set(out ${fg_gbuffer_gen}/engine_gbuffer_${stage}_spirv.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${fg_gbuffer_gen}
    COMMAND ${GLSLANG_VALIDATOR} -V --quiet --target-env vulkan1.2 --vn engine_gbuffer_${stage}_spirv -o ${out} ${src}
    DEPENDS ${src}
    COMMENT "glslang engine_gbuffer.${stage}"
    VERBATIM)
  list(APPEND fg_gbuffer_spirv ${out})
endforeach()
add_executable(fg_example_engine_gbuffer engine_gbuffer.cpp ${fg_gbuffer_spirv})
target_include_directories(fg_example_engine_gbuffer PRIVATE ${fg_gbuffer_gen})
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  target_link_libraries(fg_example_engine_gbuffer PRIVATE framegraph::passes_vk)
else()
  target_compile_options(fg_example_engine_gbuffer PRIVATE ${FG_WARNINGS} ${FG_UNMEASURED_FLAGS} -Wno-missing-field-initializers)
  target_link_libraries(fg_example_engine_gbuffer PRIVATE fg_passes_vk)
  set_target_properties(fg_example_engine_gbuffer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
