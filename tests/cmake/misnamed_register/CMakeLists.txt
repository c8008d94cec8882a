# A pass family whose register function is misnamed: configuring must stop, naming the family,
# the sources searched and the function expected. FG_CASE picks which one is wrong: `schema`
# (register_broken) or `vk` (register_broken_vk). Configured by
# tests/cmake/expect_configure_failure.cmake.
cmake_minimum_required(VERSION 3.20)
project(misnamed_register LANGUAGES NONE)
include(${FG_SOURCE_DIR}/cmake/passes.cmake)
fg_pass_library(NAME broken_passes NAMESPACE broken SCHEMAS register_all IMPLEMENTATIONS implement_all)
if(FG_CASE STREQUAL "schema")
  fg_add_pass_family(NAME broken LIBRARY broken_passes SCHEMA schema_misnamed.cpp)
else()
  fg_add_pass_family(NAME broken LIBRARY broken_passes SCHEMA schema.cpp VK vk_misnamed.cpp)
endif()
