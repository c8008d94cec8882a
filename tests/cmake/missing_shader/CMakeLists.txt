# A pass family that lists a shader file that does not exist: configuring must stop, naming the
# family and the shader. Configured by tests/cmake/expect_configure_failure.cmake.
cmake_minimum_required(VERSION 3.20)
project(missing_shader LANGUAGES NONE)
include(${FG_SOURCE_DIR}/cmake/passes.cmake)
fg_pass_library(NAME broken_passes NAMESPACE broken SCHEMAS register_all IMPLEMENTATIONS implement_all)
fg_add_pass_family(NAME broken LIBRARY broken_passes SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
                   VK ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt SHADERS broken/no_such_shader.comp)
