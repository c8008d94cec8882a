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
# Nothing installed may point back at the source or build tree.
if grep -rl -e "$source" -e "$build" "$prefix/root/lib/cmake/framegraph"; then
  echo "the installed package refers to the source or build tree (files above)"; exit 1
fi
"$prefix/example-build/schedule_check"
"$prefix/example-build/run_installed_graph"
# The installed fg finds nothing of the build tree either.
"$prefix/root/bin/fg" validate "$prefix/root/share/framegraph/graphs/default.yaml"
"$prefix/root/bin/fg" plan "$prefix/root/share/framegraph/graphs/default.yaml" --size 1280x720 \
  --expect "$source/tools/examples/plan_expectations/default.expect.yaml"
# The example host engine, out of tree against the prefix: its own device, 2 frames in flight, a
# ring of 3 images, 100 frames with synchronization validation.
cp -r "$source/tools/examples/engine_host" "$prefix/engine_host"
cmake -S "$prefix/engine_host" -B "$prefix/engine_host-build" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/root" > "$prefix/host-configure.log" ||
  { cat "$prefix/host-configure.log"; exit 1; }
cmake --build "$prefix/engine_host-build" > "$prefix/host-build.log" || { cat "$prefix/host-build.log"; exit 1; }
"$prefix/engine_host-build/fg_example_engine_host" --frames 100
