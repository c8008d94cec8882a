# `cmake --install`: headers, the libraries, the `fg` tool, the graphs and a CMake package, so an
# engine's build does
#
#   find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS core)  # schedules: needs no other package
#   target_link_libraries(my_tests PRIVATE framegraph::core)
#
#   find_package(framegraph 0.1 CONFIG REQUIRED)                  # everything
#   target_link_libraries(my_engine PRIVATE framegraph::passes_vk)  # the backend and built-in passes
#
# Targets (namespace framegraph::): core, registry, yaml, io, metrics, scene, vk, reload (hot
# reload), passes (the built-in pass types' schemas, CPU only), passes_vk (their Vulkan
# implementations, SPIR-V compiled in) and plugin (the plugin C ABI's header, for a plugin
# library, with framegraph_add_plugin() of framegraphPlugin.cmake to build one and its shaders).
# Each is exported on its own (framegraph_<name>.cmake), so that asking for a component looks for
# the packages it links and no others: the core component needs none. The graphs go to
# <prefix>/share/framegraph/graphs; FRAMEGRAPH_GRAPHS_DIR names it.
include(CMakePackageConfigHelpers)

set(FG_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/framegraph)
# One export set per library, so that a component brings only the packages it and its own
# dependencies link (framegraphConfig.cmake knows which: keep the two lists in step).
set(FG_INSTALLED_LIBRARIES fg_core fg_cost fg_registry fg_io fg_metrics fg_scene fg_yaml fg_vk fg_reload fg_passes
                           fg_passes_vk fg_plugin_api)
foreach(t ${FG_INSTALLED_LIBRARIES})
  string(REGEX REPLACE "^fg_" "" name ${t})
  if(t STREQUAL fg_plugin_api)
    set(name plugin)
  endif()
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${t} EXPORT framegraph_${name}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT framegraph_${name} FILE framegraph_${name}.cmake NAMESPACE framegraph::
          DESTINATION ${FG_INSTALL_CMAKEDIR})
endforeach()
install(TARGETS fg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY framegraph passes DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(DIRECTORY shaders DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/framegraph/graphs FILES_MATCHING PATTERN "*.yaml")

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/framegraphConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/framegraphConfig.cmake
                              INSTALL_DESTINATION ${FG_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/framegraphConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/framegraphConfig.cmake ${PROJECT_BINARY_DIR}/framegraphConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/framegraphPlugin.cmake
        DESTINATION ${FG_INSTALL_CMAKEDIR})
