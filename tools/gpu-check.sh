#!/usr/bin/env bash
# On a machine with a GPU (the device machine, when one is lent): builds, runs the test suite on
# the real device, then measures the default graph's passes at 1920x1080 with `fg bench` and
# prints them against the cost model's times (`fg cost --measured`), with their rank correlation.
# Meant to finish in under 10 minutes on 16 cores. Everything it writes goes to
# ${FG_GPU_CHECK_OUT:-gpu-check}/ (and $OUT when the device tool sets it).
#   FG_DEVICE  the device to use (a substring of its name; default: the best, a discrete GPU first)
#   FG_BUILD_DIR, FG_JOBS  as for tools/build.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FG_BUILD_DIR:-$root/build}"
out="${FG_GPU_CHECK_OUT:-${OUT:-$root/gpu-check}}"
jobs="${FG_JOBS:-$(nproc)}"
mkdir -p "$out"
start=$(date +%s)
step() { echo "== $(($(date +%s) - start)) s: $*" | tee -a "$out/summary.txt"; }

step "build"
FG_JOBS="$jobs" "$root/tools/build.sh" > "$out/build.log" 2>&1 || { tail -n 30 "$out/build.log"; exit 1; }

step "devices"
"$build/fg" run "$root/graphs/default.yaml" --frames 1 --size 64x36 --out "$out/probe" > "$out/probe.log" 2>&1 || true
grep -m1 "rendered" "$out/probe.log" | tee -a "$out/summary.txt" || { cat "$out/probe.log"; exit 1; }

step "tests on the device (unit, vulkan, quality)"
(cd "$build" && ctest -j "$jobs" -L 'unit|vulkan|quality' --timeout 300 --output-on-failure > "$out/ctest.log" 2>&1) ||
  { grep -E "tests passed|FAILED|Failed" "$out/ctest.log" | tail -n 20; status=1; }
grep -E "tests passed|tests failed" "$out/ctest.log" | tee -a "$out/summary.txt" || true

step "async compute: graphs/async.yaml on two queues (synchronization validation) against graphs/default.yaml"
for g in default async; do
  "$build/fg" run "$root/graphs/$g.yaml" --frames 8 --size 1920x1080 --camera static --validate \
    --out "$out/queues-$g" > "$out/queues-$g.log" 2>&1 || { tail -n 20 "$out/queues-$g.log"; status=1; }
done
python3 - "$out" <<'PY' | tee -a "$out/summary.txt" || status=1
import json, sys, filecmp
out = sys.argv[1]
a = json.load(open(f"{out}/queues-async/report.json"))
d = json.load(open(f"{out}/queues-default/report.json"))
q = a.get("queues", {})
same = filecmp.cmp(f"{out}/queues-async/ldr.png", f"{out}/queues-default/ldr.png", shallow=False)
print(f"async: {q.get('batches')} batches, {q.get('semaphore_waits')} waits, two queues: {q.get('two_queues')}, "
      f"compute family: {q.get('compute_family')}; validation errors {a['validation']['errors']}, "
      f"warnings {a['validation']['warnings']}; ldr.png identical to the one-queue plan's: {same}")
sys.exit(0 if a["validation"]["errors"] == 0 and d["validation"]["errors"] == 0 else 1)
PY

step "fg bench: the default graph at 1920x1080, measured"
rm -rf "$out/bench"
"$build/fg" bench "$root/graphs/default.yaml" --size 1920x1080 --frames 24 --repeat 5 --camera static \
  --reference ssaa:1 --out "$out/bench" > "$out/bench.log" 2>&1 || { tail -n 20 "$out/bench.log"; exit 1; }

step "measured against modelled"
"$build/fg" cost "$root/graphs/default.yaml" --size 1920x1080 --camera static --gpu all \
  --measured "$out/bench/results.json" > "$out/cost.txt"
sed -n '/^measured (/,$p' "$out/cost.txt" | tee -a "$out/summary.txt"
step "done"
exit "${status:-0}"
