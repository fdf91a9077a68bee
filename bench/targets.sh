#!/usr/bin/env bash
# The figures issue 2's speed targets are judged by: bench_engine's quarter tray, full tray and
# elastic disks, each run alone (no other heavy process of ours on the machine) and pinned,
# alternating between the two cores, ROUNDS times; then the median of each figure per core.
#   bench/targets.sh [BUILD_DIR] [ROUNDS]        e.g. bench/targets.sh build 4
# Alone, not side by side: two runs at once slow each other through the shared cache and memory
# (side_by_side.sh compares builds that way, where only the ratio counts), and one core then
# looks slower than the other (docs/performance.md, session 8).
set -euo pipefail
build=${1:-build}
rounds=${2:-4}
bench=$build/bin/bench_engine
[ -x "$bench" ] || { echo "$0: $bench not found (run 'make build' first)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
figure() { sed -n -E "s/$1/\\1/p" "$out/run"; }
for ((r = 1; r <= rounds; ++r)); do
  for core in 0 1; do
    taskset -c "$core" "$bench" 1 standard elastic > "$out/run"
    quarter=$(figure '^standard scene, quarter tray.*: ([0-9.e+]+) simulated.*')
    full=$(figure '^standard scene, full tray.*: ([0-9.e+]+) simulated.*')
    elastic=$(figure '^elastic disks N=10000.*free flight\): ([0-9.e+]+) collisions.*')
    echo "$core $quarter $full $elastic" >> "$out/figures"
    echo "round $r, core $core: quarter tray $quarter, full tray $full simulated s per wall s; elastic disks N = 10^4 $elastic collisions per wall s"
  done
done
for core in 0 1; do
  awk -v c="$core" '$1 == c' "$out/figures" > "$out/core"
  median() { cut -d' ' -f"$1" "$out/core" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
  echo "core $core, median of $rounds: quarter tray $(median 2) (target 2), full tray $(median 3) (target 0.4) simulated s per wall s; elastic disks N = 10^4 $(median 4) collisions per wall s (target 3.2e6)"
done
