# The commands' shared helpers (loading a graph and its scene, printing plans), compiled once for
# fg and the GPU benchmark.
add_library(fg_commands STATIC fg/commands.cpp)
target_compile_options(fg_commands PRIVATE ${FG_WARNINGS} ${FG_UNMEASURED_FLAGS} -Wno-missing-field-initializers)
target_link_libraries(fg_commands PUBLIC fg_passes_vk fg_scene fg_yaml fg_passes fg_core
                      PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(fg
  fg/main.cpp
  fg/cmd_run.cpp
  fg/cmd_validate.cpp
  fg/cmd_compare.cpp
  fg/cmd_cost.cpp
  fg/cmd_bench.cpp
  fg/cmd_tune.cpp
  fg/bench_driver.cpp
  fg/bench_files.cpp
  fg/bench_log.cpp
  fg/bench_tuned_yaml.cpp
  fg/bench_measure.cpp
  fg/bench_session.cpp
  fg/bench_report.cpp
  fg/sweep.cpp
  fg/set_param.cpp
)
target_compile_options(fg PRIVATE ${FG_WARNINGS} ${FG_UNMEASURED_FLAGS})
target_compile_options(fg PRIVATE -Wno-missing-field-initializers)
target_link_libraries(fg PRIVATE fg_commands fg_truth fg_reload fg_passes_vk fg_metrics fg_io fg_passes fg_yaml fg_core spdlog::spdlog nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(fg PRIVATE CLI11::CLI11)
endif()
set_target_properties(fg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# In batches, as framegraph/CMakeLists.txt says for fg_core: the commands share heavy headers.
set_target_properties(fg PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)

add_subdirectory(examples/plugins)
add_subdirectory(examples/engine_host)

if(FG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
