find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: no GPU, run in seconds. Every tests/unit/test_*.cpp joins one binary.
file(GLOB FG_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_executable(fg_unit_tests ${FG_UNIT_TEST_SOURCES})
target_compile_options(fg_unit_tests PRIVATE ${FG_WARNINGS})
target_compile_definitions(fg_unit_tests PRIVATE
  FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(fg_unit_tests PRIVATE fg_passes fg_yaml fg_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main GTest::gmock)
gtest_discover_tests(fg_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
