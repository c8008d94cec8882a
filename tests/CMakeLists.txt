find_package(GTest REQUIRED)
include(GoogleTest)

# The test programs' own code is built for build speed (FG_UNMEASURED_FLAGS, top-level CMakeLists).
set(FG_TEST_FLAGS ${FG_UNMEASURED_FLAGS})
# Each build's tests keep their temporary files in its own folder (TMPDIR for the programs and
# the fg runs they start, TEST_TMPDIR for GoogleTest's TempDir()), so two builds' suites, or two
# checkouts', never meet in /tmp.
set(FG_TEST_TMP ${PROJECT_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${FG_TEST_TMP})
set(FG_TEST_ENV ENVIRONMENT "TEST_TMPDIR=${FG_TEST_TMP}/" ENVIRONMENT_MODIFICATION "TMPDIR=set:${FG_TEST_TMP}")

# Unit tests: no GPU, run in seconds. Every tests/unit/test_*.cpp joins one binary.
file(GLOB FG_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_executable(fg_unit_tests ${FG_UNIT_TEST_SOURCES})
target_compile_options(fg_unit_tests PRIVATE ${FG_WARNINGS} ${FG_TEST_FLAGS})
target_compile_definitions(fg_unit_tests PRIVATE
  FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(fg_unit_tests PRIVATE fg_scene fg_metrics fg_io fg_passes fg_yaml fg_cost fg_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main GTest::gmock)
gtest_discover_tests(fg_unit_tests PROPERTIES LABELS unit ${FG_TEST_ENV} DISCOVERY_TIMEOUT 60)
# Twelve files to a translation unit: the unit tests' own code is little beside the headers each
# parses (GoogleTest, the core's), so batching them cuts the program's compile time from 113 to 50
# CPU seconds here. Each file's helpers sit in a namespace of its own (CONTRIBUTING.md).
set_target_properties(fg_unit_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)

# The test pass families (tests/passes/), in a pass library of their own.
fg_pass_library(NAME fg_test_passes NAMESPACE fg::test SCHEMAS register_test_families
                IMPLEMENTATIONS register_test_family_implementations)
add_subdirectory(passes/testkit)

# Vulkan tests: lavapipe (or a real GPU), validation layer on; any validation error fails a test.
file(GLOB FG_VULKAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/test_*.cpp)
add_executable(fg_vulkan_tests ${FG_VULKAN_TEST_SOURCES})
target_compile_options(fg_vulkan_tests PRIVATE ${FG_WARNINGS} ${FG_TEST_FLAGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_vulkan_tests PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(fg_vulkan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vulkan ${CMAKE_CURRENT_SOURCE_DIR}/passes
                           ${CMAKE_CURRENT_BINARY_DIR}/passes/testkit/spirv_testkit_shaders)  # testkit_shaders.hpp
target_link_libraries(fg_vulkan_tests PRIVATE fg_studies fg_test_passes_vk fg_passes_vk fg_reload fg_io fg_vk fg_passes fg_yaml fg_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
add_dependencies(fg_vulkan_tests fg)  # the VkRun tests run the command line
gtest_discover_tests(fg_vulkan_tests PROPERTIES LABELS vulkan ${FG_TEST_ENV} DISCOVERY_TIMEOUT 120)
# Ten files to a translation unit, as the unit tests (116 -> 45 CPU seconds here).
set_target_properties(fg_vulkan_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 10)

# Quality tests: passes against ground truth (supersampled references, CPU models), small sizes.
file(GLOB FG_QUALITY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quality/test_*.cpp)
add_executable(fg_quality_tests ${FG_QUALITY_TEST_SOURCES})
target_compile_options(fg_quality_tests PRIVATE ${FG_WARNINGS} ${FG_TEST_FLAGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_quality_tests PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(fg_quality_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vulkan)
target_link_libraries(fg_quality_tests PRIVATE fg_studies fg_passes_vk fg_metrics fg_io fg_vk fg_passes fg_yaml fg_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(fg_quality_tests PROPERTIES LABELS quality ${FG_TEST_ENV} DISCOVERY_TIMEOUT 120)

# Build-time checks of the pass-family CMake functions: a family listing a shader that does not
# exist stops the configure step, naming the family and the shader.
add_test(NAME cmake.MissingShaderStopsTheConfigure
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/missing_shader
                 -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/cmake_missing_shader -DFG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 "-DEXPECT=pass family 'broken' lists shader 'broken/no_such_shader.comp', which does not exist"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_configure_failure.cmake)
set_tests_properties(cmake.MissingShaderStopsTheConfigure PROPERTIES LABELS unit)
# A family whose register function is misnamed stops the configure step too, naming the function
# the generated registration calls, rather than failing the link in a generated file.
add_test(NAME cmake.MisnamedRegisterStopsTheConfigure
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/misnamed_register
                 -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/cmake_misnamed_register -DFG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCASE=schema
                 "-DEXPECT=pass family 'broken': none of its SCHEMA sources defines `void register_broken(fg::Registry& reg)` in namespace broken, which the generated registration calls (searched ${CMAKE_CURRENT_SOURCE_DIR}/cmake/misnamed_register/schema_misnamed.cpp)"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_configure_failure.cmake)
add_test(NAME cmake.MisnamedVkRegisterStopsTheConfigure
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/misnamed_register
                 -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/cmake_misnamed_register_vk -DFG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCASE=vk
                 "-DEXPECT=pass family 'broken': none of its VK sources defines `void register_broken_vk(fg::vk::PassLibrary& lib)` in namespace broken, which the generated registration calls (searched ${CMAKE_CURRENT_SOURCE_DIR}/cmake/misnamed_register/vk_misnamed.cpp)"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_configure_failure.cmake)
set_tests_properties(cmake.MisnamedRegisterStopsTheConfigure cmake.MisnamedVkRegisterStopsTheConfigure
                     PROPERTIES LABELS unit)

# The soak (tests/soak): thousands of frames with rebuilds and reloads, validation on. Its own
# label, so the sanitizer run (unit and vulkan) leaves it out.
add_executable(fg_soak_tests soak/test_soak.cpp)
target_compile_options(fg_soak_tests PRIVATE ${FG_WARNINGS} ${FG_TEST_FLAGS})
target_compile_definitions(fg_soak_tests PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fg_soak_tests PRIVATE fg_passes_vk fg_vk fg_passes fg_yaml fg_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(fg_soak_tests PROPERTIES LABELS soak ${FG_TEST_ENV} TIMEOUT 1200 DISCOVERY_TIMEOUT 60)

# Fuzz targets: their seeds and kept crash inputs replay as unit tests; FG_FUZZ builds libFuzzer.
add_subdirectory(fuzz)

# The installed package: `cmake --install` into a temporary prefix, then tools/examples/find_package
# built out of tree against it with find_package(framegraph) and run. Label `install`.
add_test(NAME install.FindPackageBuildsAndRunsTheExample
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER})
set_tests_properties(install.FindPackageBuildsAndRunsTheExample PROPERTIES LABELS install TIMEOUT 600)

# Broken builds of the example plugin, and a library with no entry point, for the plugin host's
# error paths (tests/vulkan/test_plugins.cpp).
fg_example_plugin(fg_test_plugin_newer_abi 1)
fg_example_plugin(fg_test_plugin_malformed 2)
fg_example_plugin(fg_test_plugin_create_fails 3)
fg_example_plugin(fg_test_plugin_taken_name 4)
fg_example_plugin(fg_test_plugin_older_abi 5)
fg_example_plugin(fg_test_plugin_bad_role 6)
add_library(fg_test_plugin_no_entry MODULE plugins/no_entry.c)
set_target_properties(fg_test_plugin_no_entry PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
# A library whose constructor leaves a mark, and plugins with hostile strings and counts.
add_library(fg_test_plugin_marker MODULE plugins/marker.c)
set_target_properties(fg_test_plugin_marker PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
# A test plugin from tests/plugins/SOURCE.c built once per variant (fg_test_plugin_SOURCE_<n>,
# with DEFINE=<n>), each beside the example in build/plugins.
function(fg_test_plugin_variants source define)
  foreach(variant ${ARGN})
    set(t fg_test_plugin_${source}_${variant})
    add_library(${t} MODULE plugins/${source}.c)
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
    target_include_directories(${t} SYSTEM PRIVATE ${Vulkan_INCLUDE_DIRS})
    target_compile_definitions(${t} PRIVATE ${define}=${variant})
    set_target_properties(${t} PROPERTIES PREFIX "" C_STANDARD 11 C_VISIBILITY_PRESET hidden
                          LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
  endforeach()
endfunction()
fg_test_plugin_variants(hostile FG_HOSTILE_VARIANT 1 2 3)
# A plugin type declaring a lens, and two that declare it wrongly.
fg_test_plugin_variants(lens FG_LENS_VARIANT 1 2 3)
# A plugin type that keeps the view its record gets (tests/vulkan/test_view.cpp).
fg_test_plugin_variants(view_probe FG_VIEW_PROBE 1)
add_dependencies(fg_vulkan_tests fg_example_tonemap_reinhard fg_test_plugin_newer_abi fg_test_plugin_malformed
                 fg_test_plugin_create_fails fg_test_plugin_taken_name fg_test_plugin_older_abi fg_test_plugin_no_entry
                 fg_test_plugin_bad_role fg_test_plugin_marker fg_test_plugin_hostile_1 fg_test_plugin_hostile_2
                 fg_test_plugin_hostile_3 fg_test_plugin_lens_1 fg_test_plugin_lens_2 fg_test_plugin_lens_3
                 fg_test_plugin_view_probe_1)

# The example host engine in the tree: 100 frames, 2 in flight, synchronization validation on.
add_test(NAME example.EngineHostRecordsTheGraphIntoItsOwnFrames COMMAND fg_example_engine_host --frames 100)
set_tests_properties(example.EngineHostRecordsTheGraphIntoItsOwnFrames PROPERTIES LABELS vulkan TIMEOUT 300)
# The engine drawing its own forward-Z, uv-motion G-buffer: TAA and the SSR chain on it match the
# same scene through our G-buffer (PSNR >= 40 dB), synchronization validation on.
add_test(NAME example.EngineGBufferInItsOwnConventionsMatchesOurs COMMAND fg_example_engine_gbuffer --frames 16)
set_tests_properties(example.EngineGBufferInItsOwnConventionsMatchesOurs PROPERTIES LABELS vulkan TIMEOUT 300)
