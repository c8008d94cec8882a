cmake_minimum_required(VERSION 3.20)
project(framegraph VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FG_BUILD_TESTS "Build the test suite" ON)
option(FG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FG_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

if(FG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz); needs clang. Every library gets the fuzzer's coverage
# instrumentation; only the fuzz programs link libFuzzer's main.
option(FG_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(FG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FG_FUZZ needs clang (for example -DCMAKE_CXX_COMPILER=clang++-15)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)

set(FG_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# Code whose speed is not measured (the test programs, the fg command line's own sources, the
# examples) is built for build speed: in RelWithDebInfo -O1 with line tables compiles in about
# half the time of -O2 -g and runs as fast, since the work is in the libraries, which keep the
# build type's flags. The sanitizer build (tools/sanitize.sh) is -O1 throughout already; -O0 there
# compiles the tests in half the time but runs the property tests' checkers and the metrics'
# definitions in the test code up to 3x as slowly, which costs more than it saves.
if(FG_SANITIZE)
  set(FG_UNMEASURED_FLAGS)
else()
  set(FG_UNMEASURED_FLAGS "$<$<CONFIG:RelWithDebInfo>:-O1;-g1>")
endif()

include(GNUInstallDirs)
# Headers are included as "framegraph/...", "passes/..." and "shaders/..." from the source tree,
# and from <prefix>/include once installed (cmake/install.cmake).
set(FG_PUBLIC_INCLUDES $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

include(cmake/passes.cmake)

add_subdirectory(framegraph)
add_subdirectory(passes)
add_subdirectory(tools)

include(cmake/install.cmake)

if(FG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Under the sanitizers, the programs that open Vulkan keep its driver and layer loaded to the end
# (tests/sanitize/keep_drivers_loaded.cpp says why).
if(FG_SANITIZE)
  foreach(t fg fg_unit_tests fg_vulkan_tests fg_quality_tests fg_soak_tests fg_example_engine_host fg_example_engine_gbuffer)
    if(TARGET ${t})
      target_sources(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/sanitize/keep_drivers_loaded.cpp)
      target_link_libraries(${t} PRIVATE ${CMAKE_DL_LIBS})
    endif()
  endforeach()
endif()
