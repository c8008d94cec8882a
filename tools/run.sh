#!/usr/bin/env bash
# Quick start, step 1: set up, build, and render the built-in default: graphs/default.yaml on the
# default scene, written as out/ldr.png with out/report.json (per-pass GPU times, memory, device).
# Extra arguments go to `fg run` (for example --frames 16, --size 1280x720, --validate).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
"$root/tools/build.sh" >&2
exec "$build/fg" run "$root/graphs/default.yaml" --frames 8 --out out "$@"
