find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: no GPU, run in seconds. Every tests/unit/test_*.cpp joins one binary.
file(GLOB FG_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_executable(fg_unit_tests ${FG_UNIT_TEST_SOURCES})
target_compile_options(fg_unit_tests PRIVATE ${FG_WARNINGS})
target_compile_definitions(fg_unit_tests PRIVATE
  FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(fg_unit_tests PRIVATE fg_scene fg_metrics fg_io fg_passes fg_yaml fg_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main GTest::gmock)
gtest_discover_tests(fg_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Vulkan tests: lavapipe (or a real GPU), validation layer on; any validation error fails a test.
file(GLOB FG_VULKAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/test_*.cpp)
add_executable(fg_vulkan_tests ${FG_VULKAN_TEST_SOURCES})
target_compile_options(fg_vulkan_tests PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_vulkan_tests PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(fg_vulkan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vulkan)
target_link_libraries(fg_vulkan_tests PRIVATE fg_passes_vk fg_io fg_vk fg_passes fg_yaml fg_core GTest::gtest GTest::gtest_main)
fg_add_shaders(TARGET fg_vulkan_tests BASE ${CMAKE_CURRENT_SOURCE_DIR}/shaders SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test/fill.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test/mad.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test/accumulate.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test/gradient.comp
)
add_dependencies(fg_vulkan_tests fg)  # the VkRun tests run the command line
gtest_discover_tests(fg_vulkan_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 120)

# Quality tests: passes against ground truth (supersampled references, CPU models), small sizes.
file(GLOB FG_QUALITY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quality/test_*.cpp)
add_executable(fg_quality_tests ${FG_QUALITY_TEST_SOURCES})
target_compile_options(fg_quality_tests PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_quality_tests PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fg_quality_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vulkan)
target_link_libraries(fg_quality_tests PRIVATE fg_passes_vk fg_metrics fg_io fg_vk fg_passes fg_yaml fg_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(fg_quality_tests PROPERTIES LABELS quality DISCOVERY_TIMEOUT 120)
