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
  target_compile_options(fg_example_engine_host PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
  target_link_libraries(fg_example_engine_host PRIVATE fg_passes_vk)
  set_target_properties(fg_example_engine_host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
