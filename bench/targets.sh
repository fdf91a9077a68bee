#!/usr/bin/env bash
# The figures the speed targets are judged by: bench_engine's quarter tray, full tray and
# elastic disks, each run alone (no other heavy process of ours on the machine) and pinned,
# alternating between the two cores, ROUNDS times; then the median of each figure per core.
#   bench/targets.sh [BUILD_DIR] [ROUNDS]        e.g. bench/targets.sh build 4
# Alone, not side by side: two runs at once slow each other through the shared cache and memory
# (side_by_side.sh compares builds that way, where only the ratio counts), and one core then
# looks slower than the other (docs/performance.md).
set -euo pipefail
build=${1:-build}
rounds=${2:-4}
bench=$build/bin/bench_engine
[ -x "$bench" ] || { echo "$0: $bench not found (run 'make build' first)" >&2; exit 2; }
if awk '{ exit !($1 > 0.5) }' /proc/loadavg; then
  echo "$0: warning: load average $(cut -d' ' -f1 /proc/loadavg) before the start; the runs are meant to be alone" >&2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
figure() { sed -n -E "s/$1/\\1/p" "$out/run"; }
# median_of CORE FIELD: the median of one figure over the runs on one core.
median_of() {
  awk -v c="$1" -v f="$2" '$1 == c { print $f }' "$out/figures" | sort -g |
    awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
for ((r = 1; r <= rounds; ++r)); do
  for core in 0 1; do
    taskset -c "$core" "$bench" 1 standard elastic > "$out/run"
    quarter=$(figure '^standard scene, quarter tray.*: ([0-9.e+]+) simulated.*')
    full=$(figure '^standard scene, full tray.*: ([0-9.e+]+) simulated.*')
    elastic=$(figure '^elastic disks N=10000.*fast path[^:]*: ([0-9.e+]+) collisions.*')
    echo "$core $quarter $full $elastic" >> "$out/figures"
    echo "round $r, core $core: quarter tray $quarter, full tray $full simulated s per wall s; elastic disks N = 10^4 $elastic collisions per wall s"
  done
done
for core in 0 1; do
  echo "core $core, median of $rounds: quarter tray $(median_of "$core" 2) (target 2), full tray $(median_of "$core" 3) (target 0.4) simulated s per wall s; elastic disks N = 10^4 $(median_of "$core" 4) collisions per wall s (target 3.2e6)"
done
