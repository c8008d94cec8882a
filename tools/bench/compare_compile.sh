#!/usr/bin/env bash
# Declare + compile of this tree's compiler against a baseline revision's, side by side: the same
# driver (tools/bench/compile_compare.cpp) and the same synthetic graphs built against each
# compiler with the same flags, then run alternately, ROUNDS rounds of REPS repetitions each.
# Prints per shape and size the median over rounds of each build's median, and their ratio; the
# peak heap and peak RSS of one declare + compile; and, where valgrind is installed, the
# instructions one declare + compile executes (callgrind's count: the same on every run, so it
# shows a difference the wall-clock noise of a shared machine hides).
#
#   tools/bench/compare_compile.sh [BASELINE_REV] [ROUNDS] [REPS]
#
# The default baseline, 67ee735, is the compiler as it was before the work of the performance
# issue (placement, validation and allocation changes).
#
# Rows marked "recycled" time this tree as an engine that rebuilds its graph every frame into
# last frame's storage (compile_compare's time-recycled) against the baseline's fresh declare +
# compile, since the baseline cannot recycle. Rows of the shape "handles" declare the chain's
# accesses by handle in this tree and by name in the baseline, which has no handles: the same
# graph, declared each way the builder allows.
#
# FG_COMPARE_CPU=N runs every timed program on CPU N alone (taskset), both builds on the same one:
# on a shared machine one core can be much slower than another for minutes at a time (here, at
# times, 65 us against 40 us for the same 100-pass run), and a run that moves between them mixes
# the two into both builds' figures.
set -euo pipefail
base_rev=${1:-67ee735}
rounds=${2:-5}
reps=${3:-72}
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${FG_COMPARE_DIR:-$root/build/compare_compile}
rm -rf "$work"
mkdir -p "$work/base" "$work/include/tools/bench"
git -C "$root" archive "$base_rev" framegraph/core | tar -x -C "$work/base"
cp "$root/tools/bench/synthetic.hpp" "$work/include/tools/bench/"
flags=(-std=c++20 -O2 -DNDEBUG)
echo "building the baseline ($base_rev) and this tree's compiler with: g++ ${flags[*]}" >&2
g++ "${flags[@]}" -I"$work/base" -I"$work/include" "$root/tools/bench/compile_compare.cpp" \
  "$work"/base/framegraph/core/*.cpp -o "$work/baseline" &
g++ "${flags[@]}" -I"$root" -I"$work/include" "$root/tools/bench/compile_compare.cpp" \
  "$root"/framegraph/core/*.cpp -o "$work/current"
wait

pin=()
if [ -n "${FG_COMPARE_CPU:-}" ]; then pin=(taskset -c "$FG_COMPARE_CPU"); fi
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
# The time table: with malloc's thresholds fixed (compile_compare.cpp says why), then the chain
# again with glibc's defaults. A spec is SHAPE:PASSES, or SHAPE:PASSES:recycled.
time_table() {
  printf '%-8s %7s %9s %14s %14s %8s\n' shape passes mode "baseline_us" "current_us" "speedup"
  for spec in "$@"; do
    IFS=: read -r shape n mode <<< "$spec"
    mode=${mode:-fresh}
    cur_cmd=time
    [ "$mode" = recycled ] && cur_cmd=time-recycled
    r=$reps
    [ "$n" -ge 2000 ] && r=$(( reps / 4 > 5 ? reps / 4 : 5 ))
    : > "$work/b.txt"
    : > "$work/c.txt"
    for ((i = 0; i < rounds; ++i)); do
      "${pin[@]}" "$work/baseline" time "$shape" "$n" "$r" | awk '{print $2}' >> "$work/b.txt"
      "${pin[@]}" "$work/current" "$cur_cmd" "$shape" "$n" "$r" | awk '{print $2}' >> "$work/c.txt"
    done
    b=$(median < "$work/b.txt")
    c=$(median < "$work/c.txt")
    printf '%-8s %7d %9s %14.1f %14.1f %7.2fx\n' "$shape" "$n" "$mode" "$b" "$c" "$(echo "$b / $c" | bc -l)"
  done
}
time_table chain:10 chain:100 chain:1000 chain:10000 gather:250 gather:1000 gather:2000 long:1000 long:4000 \
  chain:100:recycled chain:1000:recycled chain:10000:recycled handles:100 handles:1000 handles:10000 \
  handles:100:recycled handles:1000:recycled
echo
echo "glibc's default malloc thresholds (FG_COMPARE_DEFAULT_MALLOC=1):"
FG_COMPARE_DEFAULT_MALLOC=1 time_table chain:100 chain:1000 chain:10000 chain:100:recycled chain:1000:recycled \
  chain:10000:recycled
echo
# Recycled: the peak of one frame counts the storage it took over (last frame's description and
# plan), which a fresh declare + compile has freed; and the allocations that frame makes.
printf '%-8s %7s %9s %16s %16s %8s %12s %12s %12s\n' shape passes mode "baseline_heap_B" "current_heap_B" "ratio" \
  "base_allocs" "cur_allocs" "cur_rss_kb"
for spec in chain:100 chain:1000 chain:10000 chain:100:recycled chain:1000:recycled chain:10000:recycled \
  handles:100 handles:1000; do
  IFS=: read -r shape n mode <<< "$spec"
  mode=${mode:-fresh}
  cur_cmd=memory
  [ "$mode" = recycled ] && cur_cmd=memory-recycled
  read -r _ bh _ ba _ _ < <("$work/baseline" memory "$shape" "$n")
  read -r _ ch _ ca _ crss < <("$work/current" "$cur_cmd" "$shape" "$n")
  printf '%-8s %7d %9s %16d %16d %7.2fx %12d %12d %12d\n' "$shape" "$n" "$mode" "$bh" "$ch" "$(echo "$ch / $bh" | bc -l)" \
    "$ba" "$ca" "$crss"
done
if command -v valgrind > /dev/null; then
  echo
  printf '%-8s %7s %9s %18s %18s %8s\n' shape passes mode "baseline_instr" "current_instr" "ratio"
  # Instructions of K declare + compiles, less those of the program with one (its start-up and warm-up).
  instructions() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  for spec in chain:100 chain:1000 chain:10000 gather:1000 chain:100:recycled chain:1000:recycled \
    chain:10000:recycled handles:100 handles:1000 handles:100:recycled handles:1000:recycled; do
    IFS=: read -r shape n mode <<< "$spec"
    mode=${mode:-fresh}
    k=5
    [ "$shape" = gather ] && k=2
    per=()
    for b in baseline current; do
      cmd=time
      [ "$b" = current ] && [ "$mode" = recycled ] && cmd=time-recycled
      one=$(instructions "$work/$b" "$cmd" "$shape" "$n" 1)
      many=$(instructions "$work/$b" "$cmd" "$shape" "$n" $((k + 1)))
      per+=($(( (many - one) / k )))
    done
    printf '%-8s %7d %9s %18d %18d %7.2fx\n' "$shape" "$n" "$mode" "${per[0]}" "${per[1]}" \
      "$(echo "${per[0]} / ${per[1]}" | bc -l)"
  done
fi
