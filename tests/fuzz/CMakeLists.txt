# Fuzz targets (tests/fuzz/fuzz_*.cpp). Each builds as a replay program that runs its seed corpus
# and kept crash inputs once (a unit test in every build), and, with FG_FUZZ (clang), as a
# libFuzzer binary that tools/fuzz.sh runs for a bounded time under the sanitizers.
set(FG_FUZZ_TARGETS graph gltf image compare expect bench_log)
set(FG_FUZZ_LIBS_graph fg_passes fg_yaml fg_core)
set(FG_FUZZ_LIBS_gltf fg_scene)
set(FG_FUZZ_LIBS_image fg_io)
set(FG_FUZZ_LIBS_compare fg_metrics fg_io)
set(FG_FUZZ_LIBS_expect fg_yaml fg_core)
# fg bench's results.jsonl reader: its one source, and the headers it includes.
set(FG_FUZZ_LIBS_bench_log fg_truth fg_scene fg_io fg_registry nlohmann_json::nlohmann_json)
set(FG_FUZZ_SOURCES_bench_log ${PROJECT_SOURCE_DIR}/tools/fg/bench_log.cpp)
# Seeds: inputs from the tree that exercise each target (tools/fuzz.sh adds installed test models).
set(FG_FUZZ_SEEDS_graph ${PROJECT_SOURCE_DIR}/graphs ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/graph)
set(FG_FUZZ_SEEDS_gltf ${PROJECT_SOURCE_DIR}/tests/data/gltf)
set(FG_FUZZ_SEEDS_image ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/image)
set(FG_FUZZ_SEEDS_compare ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/compare)
set(FG_FUZZ_SEEDS_expect ${PROJECT_SOURCE_DIR}/tools/examples/plan_expectations ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/expect)
set(FG_FUZZ_SEEDS_bench_log ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/bench_log)

foreach(t ${FG_FUZZ_TARGETS})
  add_executable(fg_fuzz_${t}_replay fuzz_${t}.cpp replay_main.cpp ${FG_FUZZ_SOURCES_${t}})
  target_include_directories(fg_fuzz_${t}_replay PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fg_fuzz_${t}_replay PRIVATE ${FG_FUZZ_LIBS_${t}})
  target_compile_options(fg_fuzz_${t}_replay PRIVATE ${FG_WARNINGS})
  add_test(NAME fuzz.${t}.SeedsAndKeptCrashesReplayClean
           COMMAND fg_fuzz_${t}_replay ${FG_FUZZ_SEEDS_${t}} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(fuzz.${t}.SeedsAndKeptCrashesReplayClean PROPERTIES LABELS unit)
  if(FG_FUZZ)
    add_executable(fg_fuzz_${t} fuzz_${t}.cpp ${FG_FUZZ_SOURCES_${t}})
    target_include_directories(fg_fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(fg_fuzz_${t} PRIVATE ${FG_FUZZ_LIBS_${t}})
    target_link_options(fg_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    if(t STREQUAL "image")  # the decoders themselves, instrumented (decoders_instrumented.cpp)
      find_package(ZLIB REQUIRED)
      target_sources(fg_fuzz_image PRIVATE decoders_instrumented.cpp)
      target_include_directories(fg_fuzz_image SYSTEM PRIVATE ${FG_STB_INCLUDE_DIR})
      target_link_libraries(fg_fuzz_image PRIVATE ZLIB::ZLIB)
    endif()
    # The seed folders, one per line, for tools/fuzz.sh.
    string(REPLACE ";" "\n" seeds "${FG_FUZZ_SEEDS_${t}};${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fg_fuzz_${t}.seeds "${seeds}\n")
  endif()
endforeach()
