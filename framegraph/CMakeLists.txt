# core: pure C++, no Vulkan. Everything else builds on it.
add_library(fg_core
  core/access.cpp
  core/arena.cpp
  core/barriers.cpp
  core/builder.cpp
  core/conditional.cpp
  core/cull.cpp
  core/diagnostics.cpp
  core/expect.cpp
  core/format.cpp
  core/memory.cpp
  core/pack_search.cpp
  core/name.cpp
  core/plan.cpp
  core/queues.cpp
  core/print.cpp
  core/schedule_memory.cpp
  core/read.cpp
  core/symbol.cpp
  core/text.cpp
  core/validate.cpp
  core/view.cpp
)
target_include_directories(fg_core PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_core PRIVATE ${FG_WARNINGS})
# Header-only and private: an installed core needs no JSON package (framegraph::core alone needs
# nothing but a C++20 compiler).
target_link_libraries(fg_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
add_library(fg::core ALIAS fg_core)
# Compiled in batches of files (CMake's unity build), as fg_registry, fg_vk, fg_scene and the fg tool
# are: they share the parsing of their headers, and a clean build on two cores takes 249 s instead
# of 295 s. File-local names (anonymous namespaces) must therefore differ between a library's files;
# where two clash, the build says so.
set_target_properties(fg_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

# registry: pass type schemas and the typed-pass binding step.
add_library(fg_registry
  registry/pass_type.cpp
  registry/params.cpp
  registry/skip.cpp
  registry/registry.cpp
  registry/roles.cpp
)
target_include_directories(fg_registry PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_registry PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_registry PUBLIC fg_core)
add_library(fg::registry ALIAS fg_registry)
set_target_properties(fg_registry PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

# cost: the GPU cost model's arithmetic and its GPU table. Pure C++, no Vulkan.
add_library(fg_cost cost/gpu_model.cpp cost/model.cpp)
target_include_directories(fg_cost PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_cost PRIVATE ${FG_WARNINGS})
add_library(fg::cost ALIAS fg_cost)

# yaml: YAML files -> GraphDesc with file:line:column diagnostics.
add_library(fg_yaml
  yaml/expect_rules.cpp
  yaml/loader.cpp
  yaml/tree.cpp
)
target_include_directories(fg_yaml PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_yaml PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_yaml PUBLIC fg_registry PRIVATE yaml-cpp)
add_library(fg::yaml ALIAS fg_yaml)

# vk: the Vulkan backend that executes compiled plans. It knows the registry because the pass
# types' schemas give implementations their typed params and slots.
find_package(Vulkan REQUIRED)

# The plugin C ABI (framegraph/plugin/fg_plugin.h): what a plugin library builds against.
add_library(fg_plugin_api INTERFACE)
target_include_directories(fg_plugin_api INTERFACE ${FG_PUBLIC_INCLUDES})
target_link_libraries(fg_plugin_api INTERFACE Vulkan::Headers)
add_library(framegraph::plugin ALIAS fg_plugin_api)
add_library(fg_vk
  vk/bypass.cpp
  vk/check.cpp
  vk/compute.cpp
  vk/context.cpp
  vk/cost.cpp
  vk/cost_capture.cpp
  vk/gpu_graph.cpp
  vk/gpu_graph_cached.cpp
  vk/gpu_graph_record.cpp
  vk/callback_pass.cpp
  vk/detail/cache_tracker.cpp
  vk/detail/graph_resources.cpp
  vk/null_device.cpp
  vk/observer.cpp
  vk/pass.cpp
  vk/plugin_file.cpp
  vk/plugin_host.cpp
  vk/program_cache.cpp
  vk/runner.cpp
  vk/shader_overrides.cpp
  vk/shader_variants.cpp
  vk/spirv.cpp
  vk/translate.cpp
  vk/upload.cpp
)
target_include_directories(fg_vk PUBLIC ${FG_PUBLIC_INCLUDES})
# `VkFoo x{VK_STRUCTURE_TYPE_FOO}` value-initialises the rest on purpose.
target_compile_options(fg_vk PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_link_libraries(fg_vk PUBLIC fg_core fg_cost fg_registry Vulkan::Vulkan PRIVATE spdlog::spdlog ${CMAKE_DL_LIBS})
fg_add_shaders(TARGET fg_vk SOURCES util/copy.comp util/clear.comp util/cost_probe.comp)
add_library(fg::vk ALIAS fg_vk)
set_target_properties(fg_vk PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

# reload: a pipeline file kept live on the device (hot reload between frames).
add_library(fg_reload reload/live_graph.cpp reload/shader_watcher.cpp)
target_compile_definitions(fg_reload PRIVATE FG_GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}"
                           FG_BUILT_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
target_include_directories(fg_reload PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_reload PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_reload PUBLIC fg_vk fg_yaml)
add_library(fg::reload ALIAS fg_reload)
# The ground truths (supersampling, the lens, the planar mirror): the bench-and-test library's,
# for fg run --reference, fg bench and the quality tests; the shipped passes do not link it.
add_library(fg_truth STATIC truth/reference.cpp)
target_include_directories(fg_truth PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_truth PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_link_libraries(fg_truth PUBLIC fg_vk fg_scene fg_io fg_registry)

add_subdirectory(io)
add_subdirectory(metrics)
add_subdirectory(scene)
