#!/usr/bin/env bash
# Speed against accuracy as a chart (`make speed-accuracy`): bench_speed_accuracy sweeps each
# knob alone (update interval with the exact and the first-order update, the interval without
# noise, t_icolmin, the tray area) over several seeds, and figures/speed_accuracy.gp plots each
# observable's error against the cost. Writes OUT/speed_accuracy.{dat,png,pdf}.
# usage: bench/speed_accuracy.sh [BUILD [OUT [bench_speed_accuracy options, e.g. --seeds 6 --jobs 2]]]
set -euo pipefail
build=${1:-build}; out=${2:-figures/out}
shift $(( $# > 2 ? 2 : $# ))
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
"$build/bin/bench_speed_accuracy" "$out/speed_accuracy.dat" "$@"
commit=$(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo unknown)
for term in png pdf; do
  gnuplot -e "dir='$src/figures/'; data='$out/speed_accuracy.dat'; out='$out/speed_accuracy.$term.tmp'; term='$term'; stamp='speed-accuracy chart | commit $commit'" \
    "$src/figures/speed_accuracy.gp"
  mv "$out/speed_accuracy.$term.tmp" "$out/speed_accuracy.$term"
done
echo "bench/speed_accuracy.sh: wrote $out/speed_accuracy.{dat,png,pdf}"
