# The built-in pass types: one folder per family, each adding itself with fg_add_pass_family
# (cmake/passes.cmake). fg_passes holds their schemas (no Vulkan), fg_passes_vk their Vulkan
# implementations. Adding a family is one folder and one add_subdirectory line here.
fg_pass_library(NAME fg_passes NAMESPACE fg::passes SCHEMAS register_builtins
                IMPLEMENTATIONS register_builtin_implementations)
target_sources(fg_passes PRIVATE builtin.cpp)
target_sources(fg_passes_vk PRIVATE vk_builtin.cpp mesh_pipeline.cpp scene_textures.cpp)
add_library(fg::passes ALIAS fg_passes)

# The bench-and-test library: each family's study (its passes measured against the ground
# truths of framegraph/truth), for the quality tests and the families' benchmark programs
# (fg_add_pass_bench). Families add their sources; nothing shipped links it.
# Their graphs are YAML files in graphs/studies/ (study_graph.hpp), read from the source tree.
add_library(fg_studies STATIC study_graph.cpp)
target_compile_options(fg_studies PRIVATE ${FG_WARNINGS} -Wno-missing-field-initializers)
target_compile_definitions(fg_studies PRIVATE FG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fg_studies PUBLIC fg_truth fg_passes_vk fg_passes fg_metrics fg_scene fg_io fg_yaml)

add_subdirectory(scene)
add_subdirectory(hiz)
add_subdirectory(ssr)
add_subdirectory(reproject)
add_subdirectory(composite)
add_subdirectory(taa)
add_subdirectory(dof)
add_subdirectory(tonemap)
add_subdirectory(view)
add_subdirectory(probe)
