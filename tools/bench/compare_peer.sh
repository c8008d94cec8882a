#!/usr/bin/env bash
# This tree's declare + compile against skaarj1989/FrameGraph's declare + compile + execute, side
# by side in one process (tools/bench/peer_compare.cpp), at 10, 100, 1000 and 10 000 passes.
#
#   tools/bench/compare_peer.sh [PEER] [ROUNDS] [REPS]
#
# PEER: the peer's source tree, or a git repository of it (its HEAD is exported); default
# $FG_PEER_DIR, else a clone of https://github.com/skaarj1989/FrameGraph into the work folder.
# None of the peer's code is in this tree. ROUNDS (default 11) rounds alternate the two, REPS
# repetitions each (default 200, fewer at 1000 passes and more). FG_COMPARE_CPU=N pins the run to
# CPU N (taskset), as compare_compile.sh does. FG_COMPARE_HANDLES=1 adds, after each size's line, one
# with this tree's chain declared by handle (the peer declares by handle too), marked "handles".
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
peer=${1:-${FG_PEER_DIR:-}}
rounds=${2:-11}
reps=${3:-200}
work=${FG_COMPARE_DIR:-$root/build/compare_peer}
rm -rf "$work"
mkdir -p "$work/peer" "$work/include/tools/bench"
if [ -z "$peer" ]; then
  git clone -q --depth 1 https://github.com/skaarj1989/FrameGraph "$work/clone"
  peer=$work/clone
fi
if [ -d "$peer/include/fg" ]; then
  cp -r "$peer/include" "$peer/src" "$work/peer/"
else
  git -C "$peer" archive HEAD include src | tar -x -C "$work/peer"
fi
cp "$root/tools/bench/synthetic.hpp" "$work/include/tools/bench/"
flags=(-std=c++20 -O2 -DNDEBUG)
echo "building with: g++ ${flags[*]} (peer at $(git -C "$peer" rev-parse --short HEAD 2>/dev/null || echo "$peer"))" >&2
# The peer's Graphviz writer (which nothing timed calls) takes <format> in C++20, which GCC 12
# lacks; built as C++17, it takes its other path.
g++ -std=c++17 -O2 -DNDEBUG -I"$work/peer/include" -c "$work/peer/src/GraphvizWriter.cpp" -o "$work/graphviz.o"
g++ "${flags[@]}" -I"$root" -I"$work/include" -I"$work/peer/include" "$root/tools/bench/peer_compare.cpp" \
  "$root"/framegraph/core/*.cpp "$work/peer/src/FrameGraph.cpp" "$work/peer/src/PassNode.cpp" "$work/graphviz.o" \
  -o "$work/peer_compare"
pin=()
if [ -n "${FG_COMPARE_CPU:-}" ]; then pin=(taskset -c "$FG_COMPARE_CPU"); fi
for n in 10 100 1000 10000; do
  r=$reps
  [ "$n" -ge 1000 ] && r=$(( reps / 10 > 5 ? reps / 10 : 5 ))
  [ "$n" -ge 10000 ] && r=5
  "${pin[@]}" "$work/peer_compare" "$n" "$rounds" "$r"
  if [ -n "${FG_COMPARE_HANDLES:-}" ]; then "${pin[@]}" "$work/peer_compare" "$n" "$rounds" "$r" handles; fi
done
