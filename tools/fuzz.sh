#!/usr/bin/env bash
# Runs every libFuzzer target of BUILD (configured with FG_FUZZ=ON) for SECONDS each, starting
# from its seeds (tests/fuzz/CMakeLists.txt lists them; the glTF target also gets Debian's
# assimp-testmodels glTF files). A crash leaves its input in BUILD/fuzz-artifacts and fails the run: keep it
# in tests/fuzz/regressions/TARGET/ with the fix, where every build replays it.
# The targets run side by side, FG_JOBS (default: the core count) at a time. FG_FUZZ_SEED fixes
# libFuzzer's seed (CI passes one, so that a run explores what the last one did and only new code
# finds new inputs); unset, each run draws its own and explores further.
#   tools/fuzz.sh [BUILD] [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-sanitize}"
seconds="${2:-45}"
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
jobs="${FG_JOBS:-$(nproc)}"
targets=(graph gltf image compare expect bench_log)

# One target's run; its verdict goes to BUILD/fuzz-TARGET.verdict (0: no crash).
fuzz_one() {
  local target="$1"
  local bin="$build/tests/fuzz/fg_fuzz_$target"
  local work="$build/fuzz-corpus/$target"
  mkdir -p "$work"
  local seeds
  mapfile -t seeds < "$build/tests/fuzz/fg_fuzz_$target.seeds"
  local models=/usr/share/assimp/models  # Debian's assimp-testmodels
  if [ "$target" = gltf ] && [ -d "$models" ]; then
    local extra="$build/fuzz-seeds-assimp" n=0
    mkdir -p "$extra"
    while IFS= read -r f; do
      n=$((n + 1))
      cp -f "$f" "$extra/$n-$(basename "$f")"
    done < <(find "$models" \( -name '*.gltf' -o -name '*.glb' \) -size -512k | sort)
    seeds+=("$extra")
  fi
  local log="$build/fuzz-$target.log" rc=0
  "$bin" ${FG_FUZZ_SEED:+-seed="$FG_FUZZ_SEED"} -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$target-" "$work" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  echo "$rc" > "$build/fuzz-$target.verdict"
}

# The targets run side by side, as many at once as there are cores (each is one process on one
# core): the time is about SECONDS x targets / cores, not SECONDS x targets.
running=0
for target in "${targets[@]}"; do
  rm -f "$build/fuzz-$target.verdict"
  fuzz_one "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

status=0
for target in "${targets[@]}"; do
  log="$build/fuzz-$target.log"
  if [ "$(cat "$build/fuzz-$target.verdict" 2>/dev/null)" = 0 ]; then
    execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
    cov=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1 | sed -E 's/.*cov: ([0-9]+).*/\1/')
    echo "fuzz $target: ${execs:-?} executions in ${seconds}s, coverage ${cov:-?} edges, no crash"
  else
    echo "fuzz $target: FAILED (input kept in $artifacts); the last lines of $log:" >&2
    tail -40 "$log" >&2
    status=1
  fi
done
exit $status
