add_executable(fg
  fg/main.cpp
  fg/commands.cpp
)
target_compile_options(fg PRIVATE ${FG_WARNINGS})
target_link_libraries(fg PRIVATE fg_passes fg_yaml fg_core spdlog::spdlog nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(fg PRIVATE CLI11::CLI11)
endif()
set_target_properties(fg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(FG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
