# Two programs built against an installed framegraph, the way an engine's build uses it:
#
#   cmake --install build --prefix /opt/framegraph
#   cmake -S tools/examples/find_package -B build-example -DCMAKE_PREFIX_PATH=/opt/framegraph
#   cmake --build build-example && build-example/schedule_check && build-example/run_installed_graph
#
# schedule_check links framegraph::core alone (no Vulkan): a schedule unit test. With
# -DFG_EXAMPLE_CORE_ONLY=ON it is all that is built, from `COMPONENTS core`.
# run_installed_graph links framegraph::passes_vk: it renders an installed graph with the
# built-in passes on the first Vulkan device.
cmake_minimum_required(VERSION 3.20)
project(framegraph_find_package_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# FG_EXAMPLE_CORE_ONLY: schedule_check alone, from the core component, which looks for no other
# package (a machine with no Vulkan, glm, yaml-cpp, ... development packages builds it).
option(FG_EXAMPLE_CORE_ONLY "build only schedule_check, against framegraph's core component" OFF)
if(FG_EXAMPLE_CORE_ONLY)
  find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS core)
else()
  find_package(framegraph 0.1 CONFIG REQUIRED)
endif()

add_executable(schedule_check schedule_check.cpp)
target_link_libraries(schedule_check PRIVATE framegraph::core)
if(FG_EXAMPLE_CORE_ONLY)
  return()
endif()

add_executable(run_installed_graph run_installed_graph.cpp)
target_link_libraries(run_installed_graph PRIVATE framegraph::passes_vk framegraph::yaml framegraph::scene)
target_compile_definitions(run_installed_graph PRIVATE FRAMEGRAPH_GRAPHS_DIR="${FRAMEGRAPH_GRAPHS_DIR}")
