#!/usr/bin/env bash
# CI, second half: the unit and Vulkan suites built with AddressSanitizer and UndefinedBehavior-
# Sanitizer (clang), then every libFuzzer target for a bounded time (tools/fuzz.sh). Non-zero on
# any test failure, sanitizer report or fuzzer crash.
#   FG_SANITIZE_BUILD_DIR (default build-sanitize), FG_FUZZ_SECONDS (default 10 per target),
#   FG_FUZZ_SEED (default 1; empty for a seed of libFuzzer's own)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
jobs="${FG_JOBS:-$(nproc)}"
"$root/tools/setup.sh" --sanitize
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 with line tables: symbolised reports at a fraction of a full debug build's compile time.
  # (The build type's own flags are replaced: an empty build type becomes RelWithDebInfo, whose
  # -O2 -g would come after these and win.)
  flags="-O1 -gline-tables-only -DNDEBUG"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" \
    -DCMAKE_CXX_COMPILER=clang++-15 -DCMAKE_C_COMPILER=clang-15 -DFG_SANITIZE=ON -DFG_FUZZ=ON -DFG_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" -j "$jobs" --target fg fg_unit_tests fg_vulkan_tests fg_example_engine_host fg_example_engine_gbuffer \
  fg_fuzz_graph fg_fuzz_gltf fg_fuzz_image fg_fuzz_compare fg_fuzz_expect fg_fuzz_bench_log \
  fg_fuzz_graph_replay fg_fuzz_gltf_replay fg_fuzz_image_replay fg_fuzz_compare_replay fg_fuzz_expect_replay \
  fg_fuzz_bench_log_replay

# Leaks inside the Vulkan driver, its LLVM and the validation layer are theirs, not ours: they are
# suppressed by library (tests/sanitize/lsan.supp), never globally; the programs keep those
# libraries loaded to the end so that the library can be named (tests/sanitize/keep_drivers_loaded.cpp).
symbolizer="$(command -v llvm-symbolizer-15 || command -v llvm-symbolizer || true)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1${symbolizer:+:external_symbolizer_path=$symbolizer}"
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The command-line tests that run fg bench, fg tune and fg run --watch for many frames run in the
# main suite; here fg bench's refusals stand for them, to keep CI within its time. So do the
# dynamic-resolution tests that run the upscaled default graph for 120 to 300 frames: here the
# ones that change the scale over a few frames (read(), fg run's path, a lower scale against a
# graph compiled for it) take our code through the same steps.
(cd "$build" && ctest --output-on-failure -j "$jobs" -L 'unit|vulkan' \
  -E '^(FgBench\.(Sweep|TheGroundTruth|AutoPicks|ReportLoads|AnInterrupted)|FgTune\.|HotReload\.FgRunWatch|VkDynamicResolution\.(ASineOfScales|TheUpscaledDefaultGraphNeverReads))')
# A fixed seed: CI reproduces; tools/fuzz.sh alone (no FG_FUZZ_SEED) explores afresh each run.
FG_FUZZ_SEED="${FG_FUZZ_SEED-1}" "$root/tools/fuzz.sh" "$build" "${FG_FUZZ_SECONDS:-10}"
