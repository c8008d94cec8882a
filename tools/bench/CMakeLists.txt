find_package(benchmark REQUIRED)
add_executable(fg_bench_compile bench_compile.cpp)
target_compile_options(fg_bench_compile PRIVATE ${FG_WARNINGS})
target_compile_definitions(fg_bench_compile PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fg_bench_compile PRIVATE fg_passes fg_yaml fg_core benchmark::benchmark)

# The driver tools/bench/compare_compile.sh builds against this tree and a baseline revision;
# built here too so that it keeps compiling against the current compiler.
add_executable(fg_compile_compare compile_compare.cpp)
target_compile_options(fg_compile_compare PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_compile_compare PRIVATE fg_core)

add_executable(fg_bench_gpu bench_gpu.cpp)
target_compile_options(fg_bench_gpu PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_bench_gpu PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fg_bench_gpu PRIVATE fg_commands fg_passes_vk fg_yaml fg_passes fg_core spdlog::spdlog nlohmann_json::nlohmann_json)


# `schedule: memory` against the declaration order: peak-live reduction and compile time.
add_executable(fg_bench_schedule schedule_memory.cpp)
target_compile_options(fg_bench_schedule PRIVATE ${FG_WARNINGS})
target_include_directories(fg_bench_schedule PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fg_bench_schedule PRIVATE fg_core)

# The memory plan against its peak-live bound: the default graph and seeded random DAGs.
add_executable(fg_bench_placement placement.cpp)
target_compile_options(fg_bench_placement PRIVATE ${FG_WARNINGS})
target_compile_definitions(fg_bench_placement PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fg_bench_placement PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fg_bench_placement PRIVATE fg_passes fg_yaml fg_core)
