#!/usr/bin/env bash
# Quick start, step 1: set up, build, and run the main job on the built-in default graph.
# Extra arguments go to `fg plan` (for example --json or --size 1280x720).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/tools/build.sh" >&2
exec "$build/fg" plan "$root/graphs/default.yaml" "$@"
