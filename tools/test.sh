#!/usr/bin/env bash
# Quick start, step 2: set up, build, and run the whole test suite through CTest.
# Extra arguments go to ctest (for example -L unit).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
cd "$build"
exec ctest --output-on-failure -j "${FG_JOBS:-$(nproc)}" "$@"
