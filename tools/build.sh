#!/usr/bin/env bash
# Configures and builds framegraph into ${FG_BUILD_DIR:-build}. Used by run.sh and test.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/tools/setup.sh"
if [ ! -f "$build/CMakeCache.txt" ]; then
  # Line tables only (-g1): backtraces by line, and about a third
  # less compile time than -g's full debug information.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" >/dev/null
fi
cmake --build "$build" -j "${FG_JOBS:-$(nproc)}"
