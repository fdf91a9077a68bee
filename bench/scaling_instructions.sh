#!/usr/bin/env bash
# The engine's work per particle and update window on the standard scene scaled from 10^3 to
# 10^5 particles, in instructions (callgrind, the timed part of bench_window_cost only): unlike
# time on this shared machine it is the same from run to run, and it shows whether the cost per
# particle is flat in work, whatever the caches make of it in time (docs/performance.md).
#   bench/scaling_instructions.sh [BUILD_DIR] [WINDOWS]     e.g. bench/scaling_instructions.sh build 39
# Needs valgrind; about 3 minutes.
set -euo pipefail
build=${1:-build}
windows=${2:-39}
command -v valgrind > /dev/null || { echo "$0: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
bench=$build/bin/bench_window_cost
[ -x "$bench" ] || { echo "$0: $bench not found (run 'make build' first)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "# N  instructions per particle and window  (standard scene at C = 0.60, $windows windows after 0.02 s)"
for n in 1000 3000 10000 30000 100000; do
  valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out/cg.$n" "$bench" "$n" "$windows" \
    > "$out/run.$n" 2> "$out/log.$n"
  count=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$out/log.$n")
  particles=$(sed -n 's/^N=\([0-9]*\) .*/\1/p' "$out/run.$n")
  awk -v n="$particles" -v c="$count" -v w="$windows" 'BEGIN { printf "%6d  %.1f\n", n, c / (n * w) }'
done
