# The built-in pass types: one folder per family, each adding itself with fg_add_pass_family
# (cmake/passes.cmake). fg_passes holds their schemas (no Vulkan), fg_passes_vk their Vulkan
# implementations. Adding a family is one folder and one add_subdirectory line here.
fg_pass_library(NAME fg_passes NAMESPACE fg::passes SCHEMAS register_builtins
                IMPLEMENTATIONS register_builtin_implementations)
target_sources(fg_passes PRIVATE builtin.cpp)
target_sources(fg_passes_vk PRIVATE vk_builtin.cpp)
add_library(fg::passes ALIAS fg_passes)

add_subdirectory(scene)
add_subdirectory(hiz)
add_subdirectory(ssr)
add_subdirectory(reproject)
add_subdirectory(composite)
add_subdirectory(taa)
add_subdirectory(dof)
add_subdirectory(tonemap)
