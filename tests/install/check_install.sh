#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs
# tools/examples/find_package out of tree against that prefix alone: what an engine's build sees.
#   check_install.sh BUILD_DIR SOURCE_DIR GENERATOR CXX_COMPILER
set -euo pipefail
build="$1" source="$2" generator="$3" cxx="$4"
prefix="$(mktemp -d "${TMPDIR:-/tmp}/fg-install.XXXXXX")"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/root" > "$prefix/install.log"
test -f "$prefix/root/lib/cmake/framegraph/framegraphConfig.cmake"
test -x "$prefix/root/bin/fg"
test -f "$prefix/root/share/framegraph/graphs/default.yaml"
# The source tree must not be reachable from the example's build: copy the example out.
cp -r "$source/tools/examples/find_package" "$prefix/example"
cmake -S "$prefix/example" -B "$prefix/example-build" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/root" > "$prefix/configure.log" ||
  { cat "$prefix/configure.log"; exit 1; }
cmake --build "$prefix/example-build" > "$prefix/build.log" || { cat "$prefix/build.log"; exit 1; }
# A find_package(framegraph) must not print FindVulkan's "missing components: glslc".
if grep -n "missing components" "$prefix/configure.log"; then
  echo "find_package(framegraph) printed a missing component (above)"; exit 1
fi
# The core component alone, with every package the other components link made unfindable: a
# schedule test builds on a machine without Vulkan, glm, yaml-cpp, spdlog, nlohmann-json or
# tinyexr development packages.
cmake -S "$prefix/example" -B "$prefix/core-build" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/root" -DFG_EXAMPLE_CORE_ONLY=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_Vulkan=ON -DCMAKE_DISABLE_FIND_PACKAGE_glm=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_spdlog=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_tinyexr=ON > "$prefix/core-configure.log" 2>&1 ||
  { cat "$prefix/core-configure.log"; exit 1; }
cmake --build "$prefix/core-build" > "$prefix/core-build.log" || { cat "$prefix/core-build.log"; exit 1; }
if grep -n "Vulkan" "$prefix/root/lib/cmake/framegraph/framegraph_core.cmake"; then
  echo "the core component's targets name Vulkan (above)"; exit 1
fi
# Each component brings what it builds on and the packages they link, and nothing else: yaml
# loads with Vulkan, glm and tinyexr unfindable, and brings no Vulkan target.
mkdir -p "$prefix/components"
cat > "$prefix/components/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(framegraph_components LANGUAGES CXX)
find_package(framegraph 0.1 CONFIG REQUIRED COMPONENTS yaml)
foreach(t framegraph::yaml framegraph::registry framegraph::core)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "COMPONENTS yaml did not bring ${t}")
  endif()
endforeach()
foreach(t framegraph::vk framegraph::scene framegraph::io Vulkan::Vulkan)
  if(TARGET ${t})
    message(FATAL_ERROR "COMPONENTS yaml brought ${t}")
  endif()
endforeach()
CMAKE
cmake -S "$prefix/components" -B "$prefix/components-build" -G "$generator" -DCMAKE_PREFIX_PATH="$prefix/root" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_DISABLE_FIND_PACKAGE_Vulkan=ON -DCMAKE_DISABLE_FIND_PACKAGE_glm=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_tinyexr=ON \
  > "$prefix/components.log" 2>&1 || { cat "$prefix/components.log"; exit 1; }
"$prefix/core-build/schedule_check" > /dev/null
# Nothing installed may point back at the source or build tree.
if grep -rl -e "$source" -e "$build" "$prefix/root/lib/cmake/framegraph"; then
  echo "the installed package refers to the source or build tree (files above)"; exit 1
fi
"$prefix/example-build/schedule_check"
"$prefix/example-build/run_installed_graph"
# The example plugin, out of tree against the prefix (its header comes from the package), loads
# into the installed fg.
cp -r "$source/tools/examples/plugins" "$prefix/plugin"
cmake -S "$prefix/plugin" -B "$prefix/plugin-build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix/root" > "$prefix/plugin-configure.log" 2>&1 ||
  { cat "$prefix/plugin-configure.log"; exit 1; }
cmake --build "$prefix/plugin-build" > "$prefix/plugin-build.log" || { cat "$prefix/plugin-build.log"; exit 1; }
plugin="$prefix/plugin-build/plugins/fg_example_tonemap_reinhard.so"
"$prefix/root/bin/fg" passes --plugin "$plugin" example.tonemap_reinhard | grep -q "display (color)"
# ... and renders: the installed default graph with its tonemapper swapped for the plugin's.
sed 's/^    type: tonemap$/    type: example.tonemap_reinhard/' "$prefix/root/share/framegraph/graphs/default.yaml" \
  > "$prefix/plugin_graph.yaml"
grep -q "type: example.tonemap_reinhard" "$prefix/plugin_graph.yaml"
"$prefix/root/bin/fg" run "$prefix/plugin_graph.yaml" --plugin "$plugin" --size 64x36 --frames 2 \
  --out "$prefix/plugin_run" > "$prefix/plugin_run.log" 2>&1 || { cat "$prefix/plugin_run.log"; exit 1; }
test -s "$prefix/plugin_run/ldr.png"
# The installed fg finds nothing of the build tree either.
"$prefix/root/bin/fg" validate "$prefix/root/share/framegraph/graphs/default.yaml"
"$prefix/root/bin/fg" plan "$prefix/root/share/framegraph/graphs/default.yaml" --size 1280x720 \
  --expect "$source/tools/examples/plan_expectations/default.expect.yaml"
# The example host engines, out of tree against the prefix: its own device, 2 frames in flight, a
# ring of 3 images, 100 frames with synchronization validation.
cp -r "$source/tools/examples/engine_host" "$prefix/engine_host"
cmake -S "$prefix/engine_host" -B "$prefix/engine_host-build" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/root" > "$prefix/host-configure.log" ||
  { cat "$prefix/host-configure.log"; exit 1; }
cmake --build "$prefix/engine_host-build" > "$prefix/host-build.log" || { cat "$prefix/host-build.log"; exit 1; }
"$prefix/engine_host-build/fg_example_engine_host" --frames 100
# ... and the engine drawing its own forward-Z, uv-motion G-buffer, matching ours (PSNR >= 40 dB).
"$prefix/engine_host-build/fg_example_engine_gbuffer" --frames 16
