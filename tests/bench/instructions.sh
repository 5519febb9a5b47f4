#!/bin/bash
# Instructions executed by one steady-state call of verify() or plan() on the default
# 50 x 150 mm box, counted by valgrind's callgrind: a noise-free figure for comparing two builds
# on a machine whose speed drifts (time it with the Google Benchmark programs as well: the count
# does not see cache misses or page faults).
#
#   tests/bench/instructions.sh [BUILD_DIR] [verify|plan]      (defaults: build, verify)
#
# It runs BM_VerifyCertified or BM_Plan (defaults) with 4 repetitions under callgrind, dumps
# the counters each time a call of verify() (or the planner's final assemblePlan()) ends, and
# prints the counts between the ends of the 2nd and 3rd and of the 3rd and 4th calls: one whole
# call each, with its caches warm (the first call also builds the collision geometry). Takes
# about a minute. Needs valgrind (apt-get install valgrind).
set -euo pipefail
build="${1:-build}"
what="${2:-verify}"
case "$what" in
  verify)
    bench="$build/tests/bench/clearstep_bench_verify"
    filter='BM_VerifyCertified'
    after='clearstep::verify(clearstep::Plan const&, clearstep::RobotModel const&, clearstep::RobotProfile const&*'
    ;;
  plan)
    bench="$build/tests/bench/clearstep_bench"
    filter='BM_Plan/h_mm:150/paper:0'
    after='clearstep::detail::assemblePlan*'
    ;;
  *)
    echo "instructions.sh: unknown target '$what' (verify or plan)" >&2
    exit 2
    ;;
esac
if ! command -v valgrind > /dev/null || ! command -v callgrind_annotate > /dev/null; then
  echo "instructions.sh: valgrind is not installed (apt-get install valgrind)" >&2
  exit 2
fi
if [ ! -x "$bench" ]; then
  echo "instructions.sh: $bench not found (build with -DCLEARSTEP_BUILD_TESTS=ON)" >&2
  exit 2
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" --dump-after="$after" \
  "$bench" --benchmark_filter="$filter" --benchmark_repetitions=4 > "$dir/log.txt" 2>&1 || {
  echo "instructions.sh: the benchmark failed under valgrind; its output:" >&2
  cat "$dir/log.txt" >&2
  exit 1
}
for k in 3 4; do
  if [ ! -f "$dir/cg.out.$k" ]; then
    echo "instructions.sh: no dump $k (the benchmark made fewer than $k calls)" >&2
    exit 1
  fi
  n=$(callgrind_annotate "$dir/cg.out.$k" 2> /dev/null | awk '/PROGRAM TOTALS/ {print $1; exit}')
  echo "$what() call $k: $n instructions"
done
